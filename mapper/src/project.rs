//! The per-pixel pass: depth -> world cell -> saturating evidence counts, plus the per-bearing
//! ranges that the explored carving needs. One pass over the frame, no allocation.

use crate::channels::CategoryLut;
use crate::projector::{FrameFactors, BEARING_BINS};
use mfnp_shared::category::{OBJECT_BASE, STAIRS};

/// Pixel outcome counts of one frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct PixelCounts {
    /// Points that reached the map (inside the range and the full map).
    pub mapped: u32,
    /// NaN, infinite, zero or negative depth.
    pub invalid: u32,
    /// Finite depth at or beyond the sensor's max depth.
    pub max_range: u32,
    /// Valid points farther than the vision range (horizontally).
    pub beyond_range: u32,
    /// Valid points outside the full map.
    pub outside_map: u32,
}

/// Inclusive cell bounding box (rows, cols); empty when `r0 > r1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct CellBox {
    pub r0: u32,
    pub r1: u32,
    pub c0: u32,
    pub c1: u32,
}

impl CellBox {
    pub const EMPTY: Self = Self {
        r0: u32::MAX,
        r1: 0,
        c0: u32::MAX,
        c1: 0,
    };

    pub fn is_empty(&self) -> bool {
        self.r0 > self.r1
    }

    pub fn add(&mut self, r: u32, c: u32) {
        self.r0 = self.r0.min(r);
        self.r1 = self.r1.max(r);
        self.c0 = self.c0.min(c);
        self.c1 = self.c1.max(c);
    }
}

/// Scratch per bearing bin, in metres of forward-horizontal distance.
pub(crate) struct BearingBins {
    /// Nearest obstacle-band point.
    pub near_obstacle: Vec<f32>,
    /// Farthest return in the explored band.
    pub far_return: Vec<f32>,
}

impl BearingBins {
    pub fn new() -> Self {
        Self {
            near_obstacle: vec![f32::INFINITY; BEARING_BINS],
            far_return: vec![0.0; BEARING_BINS],
        }
    }

    pub fn reset(&mut self) {
        self.near_obstacle.fill(f32::INFINITY);
        self.far_return.fill(0.0);
    }
}

/// Constant inputs of one pass.
pub(crate) struct PassConfig<'a> {
    pub n: usize,
    /// Camera position in continuous cell coordinates (col, row) of the full map.
    pub cam_col: f32,
    pub cam_row: f32,
    /// Camera height above the ground under the agent.
    pub cam_h: f32,
    pub max_depth: f32,
    pub range2_m: f32,
    pub explored_lo: f32,
    pub obstacle_lo: f32,
    pub obstacle_hi: f32,
    /// Height bands for object and stair evidence.
    pub object_band: (f32, f32),
    pub stairs_band: (f32, f32),
    pub min_conf: u8,
    /// `evidence_min_points - 1`: the count a cell has just before it starts to count.
    pub evidence_before: u8,
    pub max_range_carves: bool,
    pub lut: &'a CategoryLut,
    pub f: &'a FrameFactors,
}

/// Output planes and counters of one pass.
pub(crate) struct PassOutput<'a> {
    pub obstacle: &'a mut [u8],
    /// All semantic planes (objects then stairs), contiguous.
    pub semantic: &'a mut [u8],
    /// Per semantic plane: cells that reached the evidence threshold in this pass.
    pub crossed: &'a mut [u32],
    /// Grows over the stair cells that reached the threshold.
    pub stairs_box: &'a mut CellBox,
    pub bins: &'a mut BearingBins,
}

/// Per-row scratch of the vectorisable first phase, plus the column accumulators of the bins.
pub(crate) struct RowScratch {
    idx: Vec<u32>,
    fwd: Vec<f32>,
    near: Vec<f32>,
    bin: Vec<u32>,
    /// Obstacle point in the map (0/1).
    obstacle: Vec<u8>,
    /// Candidate for a semantic plane: in the map, confident, object or stair id in its band.
    semantic: Vec<u8>,
    /// Rows whose bin index per column is (nearly) identical are reduced column-wise
    /// (vectorised) and scattered into the bins once: for a level camera once per frame.
    block_bin: Vec<u32>,
    block_far: Vec<f32>,
    block_near: Vec<f32>,
    block_open: bool,
}

impl RowScratch {
    pub fn new() -> Self {
        Self {
            idx: Vec::new(),
            fwd: Vec::new(),
            near: Vec::new(),
            bin: Vec::new(),
            obstacle: Vec::new(),
            semantic: Vec::new(),
            block_bin: Vec::new(),
            block_far: Vec::new(),
            block_near: Vec::new(),
            block_open: false,
        }
    }

    fn resize(&mut self, w: usize) {
        for v in [&mut self.idx, &mut self.bin, &mut self.block_bin] {
            v.resize(w, 0);
        }
        for v in [
            &mut self.fwd,
            &mut self.near,
            &mut self.block_far,
            &mut self.block_near,
        ] {
            v.resize(w, 0.0);
        }
        self.obstacle.resize(w, 0);
        self.semantic.resize(w, 0);
        self.block_open = false;
    }
}

/// Two phases per row: a branch-free pass the compiler vectorises (cell index, height, flags,
/// bearing bin per pixel), then short scatter loops into the planes and bins.
pub(crate) fn project(
    cfg: &PassConfig,
    depth: &[f32],
    cat: &[u8],
    conf: &[u8],
    row: &mut RowScratch,
    out: &mut PassOutput,
) -> PixelCounts {
    let f = cfg.f;
    let w = f.col_x.len();
    row.resize(w);
    let mut k = PixelCounts::default();
    for (v, ((drow, crow), qrow)) in depth
        .chunks_exact(w)
        .zip(cat.chunks_exact(w))
        .zip(conf.chunks_exact(w))
        .enumerate()
    {
        k.mapped += first_phase(cfg, v, drow, crow, qrow, row, &mut k);
        scatter_obstacles(row, out.obstacle);
        scatter_semantic(cfg, crow, row, out);
        if f.row_inv_a[v] > 0.0 {
            accumulate_bins(row, out.bins);
        }
    }
    flush_bins(row, out.bins);
    k
}

/// Chunks of 16 flags that are all zero are skipped with one compare.
#[inline(always)]
fn for_each_set(flags: &[u8], mut f: impl FnMut(usize)) {
    for (c, chunk) in flags.chunks(16).enumerate() {
        if chunk.iter().fold(0u8, |a, &b| a | b) == 0 {
            continue;
        }
        for (j, &b) in chunk.iter().enumerate() {
            if b != 0 {
                f(c * 16 + j);
            }
        }
    }
}

/// Obstacle counts; neighbouring pixels mostly hit the same cell, so runs are summed in a
/// register instead of chaining read-modify-writes through memory.
#[inline(never)]
fn scatter_obstacles(row: &RowScratch, obstacle: &mut [u8]) {
    let (mut prev, mut acc) = (0usize, 0u32);
    for_each_set(&row.obstacle, |u| {
        let i = row.idx[u] as usize;
        if i != prev {
            if acc > 0 {
                let c = &mut obstacle[prev];
                *c = (*c as u32 + acc).min(255) as u8;
            }
            (prev, acc) = (i, 0);
        }
        acc += 1;
    });
    if acc > 0 {
        let c = &mut obstacle[prev];
        *c = (*c as u32 + acc).min(255) as u8;
    }
}

/// Semantic counts; like the obstacles, runs of pixels on the same cell of the same plane are
/// summed first. The evidence threshold is crossed at most once per cell.
#[inline(never)]
fn scatter_semantic(cfg: &PassConfig, crow: &[u8], row: &RowScratch, out: &mut PassOutput) {
    let nn = cfg.n * cfg.n;
    let (mut prev, mut acc) = (0usize, 0u32);
    for_each_set(&row.semantic, |u| {
        let p = cfg.lut.plane[crow[u] as usize];
        if p != CategoryLut::UNMAPPED {
            let key = p as usize * nn + row.idx[u] as usize;
            if key != prev {
                add_semantic(cfg, out, prev, acc);
                (prev, acc) = (key, 0);
            }
            acc += 1;
        }
    });
    add_semantic(cfg, out, prev, acc);
}

#[inline(always)]
fn add_semantic(cfg: &PassConfig, out: &mut PassOutput, key: usize, acc: u32) {
    if acc == 0 {
        return;
    }
    let cell = &mut out.semantic[key];
    let old = *cell as u32;
    *cell = (old + acc).min(255) as u8;
    let before = cfg.evidence_before as u32;
    if old <= before && old + acc > before {
        let nn = cfg.n * cfg.n;
        let (p, i) = (key / nn, key % nn);
        out.crossed[p] += 1;
        if p == cfg.lut.plane[STAIRS as usize] as usize {
            out.stairs_box.add((i / cfg.n) as u32, (i % cfg.n) as u32);
        }
    }
}

/// Adds a row to the open block of identical bin rows, flushing the block if the bins differ.
#[inline(never)]
fn accumulate_bins(row: &mut RowScratch, bins: &mut BearingBins) {
    if row.block_open && !bins_close(&row.bin, &row.block_bin) {
        flush_bins(row, bins);
    }
    if !row.block_open {
        std::mem::swap(&mut row.bin, &mut row.block_bin);
        row.block_far.copy_from_slice(&row.fwd);
        row.block_near.copy_from_slice(&row.near);
        row.block_open = true;
        return;
    }
    for (a, &b) in row.block_far.iter_mut().zip(&row.fwd) {
        *a = if b > *a { b } else { *a };
    }
    for (a, &b) in row.block_near.iter_mut().zip(&row.near) {
        *a = if b < *a { b } else { *a };
    }
}

/// Rows whose bins differ by at most this many at every column share a block (the block uses
/// its first row's bins): at most ~0.006 rad of bearing, under 3 cm at 5 m.
const BIN_TOLERANCE: i32 = 2;

fn bins_close(a: &[u32], b: &[u32]) -> bool {
    a.iter()
        .zip(b)
        .fold(0i32, |m, (&x, &y)| m.max((x as i32 - y as i32).abs()))
        <= BIN_TOLERANCE
}

fn flush_bins(row: &mut RowScratch, bins: &mut BearingBins) {
    if !row.block_open {
        return;
    }
    row.block_open = false;
    for ((&b, &fw), &nr) in row
        .block_bin
        .iter()
        .zip(&row.block_far)
        .zip(&row.block_near)
    {
        let b = b as usize;
        let far = &mut bins.far_return[b];
        *far = if fw > *far { fw } else { *far };
        let near = &mut bins.near_obstacle[b];
        *near = if nr < *near { nr } else { *near };
    }
}

/// Branch-free per-pixel geometry of one row; returns the mapped point count. On x86-64 the
/// body is also compiled for AVX2+FMA and picked at run time (the baseline SSE2 build spills
/// registers); aarch64 NEON is baseline.
fn first_phase(
    cfg: &PassConfig,
    v: usize,
    drow: &[f32],
    crow: &[u8],
    qrow: &[u8],
    row: &mut RowScratch,
    k: &mut PixelCounts,
) -> u32 {
    #[cfg(target_arch = "x86_64")]
    {
        if has_avx2() {
            // SAFETY: the CPU supports AVX2 and FMA (checked above).
            return unsafe { first_phase_avx2(cfg, v, drow, crow, qrow, row, k) };
        }
    }
    first_phase_generic(cfg, v, drow, crow, qrow, row, k)
}

#[cfg(target_arch = "x86_64")]
fn has_avx2() -> bool {
    use std::sync::OnceLock;
    static HAS: OnceLock<bool> = OnceLock::new();
    *HAS.get_or_init(|| is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"))
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn first_phase_avx2(
    cfg: &PassConfig,
    v: usize,
    drow: &[f32],
    crow: &[u8],
    qrow: &[u8],
    row: &mut RowScratch,
    k: &mut PixelCounts,
) -> u32 {
    first_phase_generic(cfg, v, drow, crow, qrow, row, k)
}

#[inline(always)]
fn first_phase_generic(
    cfg: &PassConfig,
    v: usize,
    drow: &[f32],
    crow: &[u8],
    qrow: &[u8],
    row: &mut RowScratch,
    k: &mut PixelCounts,
) -> u32 {
    let f = cfg.f;
    let (rx, ry, a, b) = (f.row_x[v], f.row_y[v], f.row_a[v], f.row_b[v]);
    let (ia, a2) = (f.row_inv_a[v], f.row_a2[v]);
    let nf = cfg.n as f32;
    let n = cfg.n as i32;
    let last_bin = (BEARING_BINS - 1) as f32;
    let w = drow.len();
    let (mut invalid, mut maxr_n, mut beyond, mut outside, mut mapped) =
        (0u32, 0u32, 0u32, 0u32, 0u32);
    let (idx, fwd, near) = (&mut row.idx[..w], &mut row.fwd[..w], &mut row.near[..w]);
    let (bins, obs, sem) = (
        &mut row.bin[..w],
        &mut row.obstacle[..w],
        &mut row.semantic[..w],
    );
    let (cx, cy, xu2, cb) = (
        &f.col_x[..w],
        &f.col_y[..w],
        &f.col_xu2[..w],
        &f.col_bin[..w],
    );
    let (crow, qrow) = (&crow[..w], &qrow[..w]);
    for u in 0..w {
        let raw = drow[u];
        // NaN fails both comparisons
        let valid = (raw > 0.0) & (raw < f32::INFINITY);
        let maxr = raw >= cfg.max_depth;
        let d = if maxr { cfg.max_depth } else { raw };
        let d = if valid { d } else { 0.0 };
        let inrange = d * d * (a2 + xu2[u]) <= cfg.range2_m;
        let h = cfg.cam_h + d * b;
        let fc = cfg.cam_col + d * (rx + cx[u]);
        let fr = cfg.cam_row + d * (ry + cy[u]);
        let inmap = (fc >= 0.0) & (fc < nf) & (fr >= 0.0) & (fr < nf);
        let measured = valid & !maxr & inrange;
        let point = measured & inmap;
        // max-range rays may run past the vision range: the carve clamps to it
        let carves = valid & ((inrange & !maxr) | (maxr & cfg.max_range_carves));
        let ret = carves & (h >= cfg.explored_lo) & (h <= cfg.obstacle_hi);
        let c = crow[u];
        let ob = (h >= cfg.obstacle_lo) & (h <= cfg.obstacle_hi) & (c != STAIRS) & point;
        let (ob_lo, ob_hi, st_lo, st_hi) = (
            cfg.object_band.0,
            cfg.object_band.1,
            cfg.stairs_band.0,
            cfg.stairs_band.1,
        );
        let labelled = ((c >= OBJECT_BASE) & (h >= ob_lo) & (h <= ob_hi))
            | ((c == STAIRS) & (h >= st_lo) & (h <= st_hi));
        // n*n < 2^31 is validated, so the clamped i32 arithmetic cannot overflow
        let cell = to_i32(fr, nf).wrapping_mul(n).wrapping_add(to_i32(fc, nf));
        idx[u] = if point { cell as u32 } else { 0 };
        let fw = if ret { d * a } else { 0.0 };
        fwd[u] = fw;
        near[u] = if ob { fw } else { f32::INFINITY };
        bins[u] = to_i32(cb[u] * ia + f.bin_offset, last_bin) as u32;
        obs[u] = ob as u8;
        sem[u] = (point & labelled & (qrow[u] >= cfg.min_conf)) as u8;
        invalid += (!valid) as u32;
        maxr_n += (valid & maxr) as u32;
        beyond += (valid & !maxr & !inrange) as u32;
        outside += (measured & !inmap) as u32;
        mapped += point as u32;
    }
    k.invalid += invalid;
    k.max_range += maxr_n;
    k.beyond_range += beyond;
    k.outside_map += outside;
    mapped
}

/// Truncation of `x` clamped to `[0, hi]` (NaN -> 0). Rust's saturating `as i32` is scalarised by
/// LLVM on x86; clamping first makes the unchecked conversion sound and vectorisable.
#[inline(always)]
fn to_i32(x: f32, hi: f32) -> i32 {
    // max/min return the non-NaN operand, so a NaN becomes 0
    let c = x.max(0.0).min(hi);
    // SAFETY: c is finite and within [0, hi] with hi < 2^31.
    unsafe { c.to_int_unchecked::<i32>() }
}
