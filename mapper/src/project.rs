//! The per-pixel pass: depth -> world cell -> saturating evidence counts, plus the per-bearing
//! ranges that the explored carving needs. One pass over the frame; no allocation once the
//! scratch buffers have their frame width.

use crate::channels::CategoryLut;
use crate::frame_marks::FrameMarks;
use crate::pixel::{first_phase, to_i32};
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
    /// Stair points within this many cells of the camera (squared) count for `near_stair_top`.
    pub near_r2_cells: f32,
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
    /// Highest stair point per cell (`stair_height_code`).
    pub stair_height: &'a mut [u8],
    /// Per semantic plane: cells that reached the evidence threshold in this pass (stairs here;
    /// objects when `marks` are applied).
    pub crossed: &'a mut [u32],
    /// The object classes each cell got this frame; applied to the object planes after the pass.
    pub marks: &'a mut FrameMarks,
    /// Grows over the stair cells that reached the threshold.
    pub stairs_box: &'a mut CellBox,
    pub bins: &'a mut BearingBins,
    /// Highest `stair_height_code` of this pass within `near_r2_cells` of the camera (0: none).
    pub near_stair_top: u8,
}

/// Per-row scratch of the vectorisable first phase, plus the column accumulators of the bins.
pub(crate) struct RowScratch {
    pub(crate) idx: Vec<u32>,
    pub(crate) fwd: Vec<f32>,
    pub(crate) near: Vec<f32>,
    /// Obstacle point in the map (0/1).
    pub(crate) obstacle: Vec<u8>,
    /// Candidate for a semantic plane: in the map, confident, object or stair id in its band.
    pub(crate) semantic: Vec<u8>,
    /// `stair_height_code` of the point's height above the floor.
    pub(crate) height: Vec<u8>,
    /// Rows whose bin index per column is (nearly) identical are reduced column-wise
    /// (vectorised) and scattered into the bins once: for a level camera once per frame.
    /// The bins depend on the row only through `1/a`, so a block is keyed by it.
    pub(crate) block_ia: f32,
    pub(crate) block_bin: Vec<u32>,
    pub(crate) block_far: Vec<f32>,
    pub(crate) block_near: Vec<f32>,
    pub(crate) block_open: bool,
}

impl RowScratch {
    pub fn new() -> Self {
        Self {
            idx: Vec::new(),
            fwd: Vec::new(),
            near: Vec::new(),
            obstacle: Vec::new(),
            semantic: Vec::new(),
            height: Vec::new(),
            block_bin: Vec::new(),
            block_far: Vec::new(),
            block_near: Vec::new(),
            block_ia: 0.0,
            block_open: false,
        }
    }

    fn resize(&mut self, w: usize) {
        for v in [&mut self.idx, &mut self.block_bin] {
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
        self.height.resize(w, 0);
        self.block_open = false;
    }
}

/// Two phases per row: a branch-free pass the compiler vectorises (cell index, forward distance,
/// flags per pixel), then short scatter loops into the planes and bins. The stages are kept out
/// of line (`inline(never)`) so that profiles attribute time per stage; it costs nothing here.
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
            accumulate_bins(f, v, row, out.bins);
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

/// Semantic evidence. Stair points are counted; like the obstacles, runs of pixels on the same
/// cell are summed first, and the evidence threshold is crossed at most once per cell. Object
/// points only mark their (class, cell) for this frame: objects count frames.
#[inline(never)]
fn scatter_semantic(cfg: &PassConfig, crow: &[u8], row: &RowScratch, out: &mut PassOutput) {
    let nn = cfg.n * cfg.n;
    let stairs = cfg.lut.plane[STAIRS as usize];
    let (mut prev, mut acc) = (0usize, 0u32);
    let mut prev_mark = usize::MAX;
    for_each_set(&row.semantic, |u| {
        let p = cfg.lut.plane[crow[u] as usize];
        if p != CategoryLut::UNMAPPED {
            let i = row.idx[u] as usize;
            if p != stairs {
                let key = p as usize * nn + i;
                if key != prev_mark {
                    out.marks.mark(i, p as usize);
                    prev_mark = key;
                }
                return;
            }
            let code = row.height[u];
            let h = &mut out.stair_height[i];
            *h = (*h).max(code);
            // The distance only for a new maximum: a few pixels per frame.
            if code > out.near_stair_top && near_camera(cfg, i) {
                out.near_stair_top = code;
            }
            let key = p as usize * nn + i;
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
fn near_camera(cfg: &PassConfig, i: usize) -> bool {
    let dr = (i / cfg.n) as f32 + 0.5 - cfg.cam_row;
    let dc = (i % cfg.n) as f32 + 0.5 - cfg.cam_col;
    dr * dr + dc * dc <= cfg.near_r2_cells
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
    // only stair points are counted here (objects count frames, `FrameMarks`)
    if old <= before && old + acc > before {
        let nn = cfg.n * cfg.n;
        let (p, i) = (key / nn, key % nn);
        out.crossed[p] += 1;
        out.stairs_box.add((i / cfg.n) as u32, (i % cfg.n) as u32);
    }
}

/// Adds a row to the open block of rows with (nearly) the same bins, flushing the block first if
/// this row's bins would differ by more than `BIN_TOLERANCE` at some column.
#[inline(never)]
fn accumulate_bins(f: &FrameFactors, v: usize, row: &mut RowScratch, bins: &mut BearingBins) {
    let ia = f.row_inv_a[v];
    // bin = floor(col_bin * ia + offset): rows differ by <= |d ia| * max|col_bin| + 1 bins
    if row.block_open && (ia - row.block_ia).abs() * f.col_bin_max > (BIN_TOLERANCE - 1) as f32 {
        flush_bins(row, bins);
    }
    if !row.block_open {
        let last = (BEARING_BINS - 1) as f32;
        for (b, &cb) in row.block_bin.iter_mut().zip(&f.col_bin) {
            *b = to_i32(cb * ia + f.bin_offset, last) as u32;
        }
        row.block_ia = ia;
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
