//! The per-pixel pass: depth -> world cell -> saturating evidence counts, plus the per-bearing
//! ranges that the explored carving needs. One pass over the frame, no allocation.

use crate::channels::CategoryLut;
use crate::projector::{FrameFactors, BEARING_BINS};
use mfnp_shared::category::STAIRS;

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
    pub const EMPTY: Self = Self { r0: u32::MAX, r1: 0, c0: u32::MAX, c1: 0 };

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
        Self { near_obstacle: vec![f32::INFINITY; BEARING_BINS], far_return: vec![0.0; BEARING_BINS] }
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

/// Per-row scratch of the vectorisable first phase.
pub(crate) struct RowScratch {
    idx: Vec<u32>,
    fwd: Vec<f32>,
    h: Vec<f32>,
    bin: Vec<u32>,
    obstacle: Vec<u8>,
    point: Vec<u8>,
}

impl RowScratch {
    pub fn new() -> Self {
        Self { idx: Vec::new(), fwd: Vec::new(), h: Vec::new(), bin: Vec::new(), obstacle: Vec::new(), point: Vec::new() }
    }

    fn resize(&mut self, w: usize) {
        self.idx.resize(w, 0);
        self.fwd.resize(w, 0.0);
        self.h.resize(w, 0.0);
        self.bin.resize(w, 0);
        self.obstacle.resize(w, 0);
        self.point.resize(w, 0);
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
    let (n, nn) = (cfg.n, cfg.n * cfg.n);
    let stairs_plane = cfg.lut.plane[STAIRS as usize] as usize;
    let mut k = PixelCounts::default();
    for (v, ((drow, crow), qrow)) in
        depth.chunks_exact(w).zip(cat.chunks_exact(w)).zip(conf.chunks_exact(w)).enumerate()
    {
        let feeds_bins = f.row_inv_a[v] > 0.0;
        let c = first_phase(cfg, v, drow, crow, row, &mut k);
        k.mapped += c;
        scatter_obstacles(row, out.obstacle);
        for u in 0..w {
            if row.point[u] == 0 || qrow[u] < cfg.min_conf {
                continue;
            }
            let (ci, h) = (crow[u] as usize, row.h[u]);
            if h >= cfg.lut.lo[ci] && h <= cfg.lut.hi[ci] {
                let p = cfg.lut.plane[ci] as usize;
                let i = row.idx[u] as usize;
                let cell = &mut out.semantic[p * nn + i];
                let old = *cell;
                *cell = old.saturating_add(1);
                if old == cfg.evidence_before {
                    out.crossed[p] += 1;
                    if p == stairs_plane {
                        out.stairs_box.add((i / n) as u32, (i % n) as u32);
                    }
                }
            }
        }
        if feeds_bins {
            scatter_bins(row, out.bins);
        }
    }
    k
}

#[inline(never)]
fn scatter_obstacles(row: &RowScratch, obstacle: &mut [u8]) {
    for ((&i, &o), &p) in row.idx.iter().zip(&row.obstacle).zip(&row.point) {
        // the add is 0 for non-obstacle pixels, and the index is valid for all
        let cell = &mut obstacle[i as usize];
        *cell = cell.saturating_add(o & p);
    }
}

#[inline(never)]
fn scatter_bins(row: &RowScratch, bins: &mut BearingBins) {
    for ((&b, &fw), &o) in row.bin.iter().zip(&row.fwd).zip(&row.obstacle) {
        let b = b as usize;
        let far = &mut bins.far_return[b];
        *far = if fw > *far { fw } else { *far };
        let near = &mut bins.near_obstacle[b];
        let cand = if o != 0 { fw } else { f32::INFINITY };
        *near = if cand < *near { cand } else { *near };
    }
}

/// Branch-free per-pixel geometry of one row; returns the mapped point count. On x86-64 the
/// body is also compiled for AVX2+FMA and picked at run time (the baseline SSE2 build spills
/// registers); aarch64 NEON is baseline.
fn first_phase(cfg: &PassConfig, v: usize, drow: &[f32], crow: &[u8], row: &mut RowScratch, k: &mut PixelCounts) -> u32 {
    #[cfg(target_arch = "x86_64")]
    {
        if has_avx2() {
            // SAFETY: the CPU supports AVX2 and FMA (checked above).
            return unsafe { first_phase_avx2(cfg, v, drow, crow, row, k) };
        }
    }
    first_phase_generic(cfg, v, drow, crow, row, k)
}

#[cfg(target_arch = "x86_64")]
fn has_avx2() -> bool {
    use std::sync::OnceLock;
    static HAS: OnceLock<bool> = OnceLock::new();
    *HAS.get_or_init(|| is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"))
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn first_phase_avx2(cfg: &PassConfig, v: usize, drow: &[f32], crow: &[u8], row: &mut RowScratch, k: &mut PixelCounts) -> u32 {
    first_phase_generic(cfg, v, drow, crow, row, k)
}

#[inline(always)]
fn first_phase_generic(cfg: &PassConfig, v: usize, drow: &[f32], crow: &[u8], row: &mut RowScratch, k: &mut PixelCounts) -> u32 {
    let f = cfg.f;
    let (rx, ry, a, b) = (f.row_x[v], f.row_y[v], f.row_a[v], f.row_b[v]);
    let (ia, a2) = (f.row_inv_a[v], f.row_a2[v]);
    let nf = cfg.n as f32;
    let n = cfg.n as i32;
    let last_bin = (BEARING_BINS - 1) as f32;
    let w = drow.len();
    let (mut invalid, mut maxr_n, mut beyond, mut outside, mut mapped) = (0u32, 0u32, 0u32, 0u32, 0u32);
    let (idx, fwd, hs, bins, obs, pts) =
        (&mut row.idx[..w], &mut row.fwd[..w], &mut row.h[..w], &mut row.bin[..w], &mut row.obstacle[..w], &mut row.point[..w]);
    let (cx, cy, xu2, cb) = (&f.col_x[..w], &f.col_y[..w], &f.col_xu2[..w], &f.col_bin[..w]);
    let crow = &crow[..w];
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
        let carves = valid & inrange & (cfg.max_range_carves | !maxr);
        let ret = carves & (h >= cfg.explored_lo) & (h <= cfg.obstacle_hi);
        let ob = (h >= cfg.obstacle_lo) & (h <= cfg.obstacle_hi) & (crow[u] != STAIRS) & measured;
        // n*n < 2^31 is validated, so the clamped i32 arithmetic cannot overflow
        let cell = to_i32(fr, nf).wrapping_mul(n).wrapping_add(to_i32(fc, nf));
        idx[u] = if point { cell as u32 } else { 0 };
        fwd[u] = if ret { d * a } else { 0.0 };
        hs[u] = h;
        bins[u] = to_i32(cb[u] * ia + f.bin_offset, last_bin) as u32;
        obs[u] = ob as u8;
        pts[u] = point as u8;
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
