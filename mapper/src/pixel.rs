//! The vectorised first phase of the projection: per pixel of one row, the map cell, the
//! forward distance for the bearing bins and the obstacle/semantic flags, without branches.

use crate::project::{PassConfig, PixelCounts, RowScratch};
use mfnp_shared::category::{OBJECT_BASE, STAIRS};
use mfnp_shared::msg::STAIR_HEIGHT_STEP_M;

/// Branch-free per-pixel geometry of one row; returns the mapped point count. On x86-64 the
/// body is also compiled for AVX2+FMA and AVX-512 and picked at run time (the baseline SSE2 build spills
/// registers); aarch64 NEON is baseline.
pub(crate) fn first_phase(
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
        match simd_level() {
            // SAFETY: the CPU supports the enabled features (checked by simd_level).
            2 => return unsafe { first_phase_avx512(cfg, v, drow, crow, qrow, row, k) },
            1 => return unsafe { first_phase_avx2(cfg, v, drow, crow, qrow, row, k) },
            _ => {}
        }
    }
    first_phase_generic(cfg, v, drow, crow, qrow, row, k)
}

/// 2 = AVX-512 (32 vector registers: the loop does not spill), 1 = AVX2 + FMA, 0 = baseline.
/// `MFNP_MAPPER_SIMD=0|1|2` caps the level (to compare or to rule a path out).
#[cfg(target_arch = "x86_64")]
fn simd_level() -> u8 {
    use std::sync::OnceLock;
    static LEVEL: OnceLock<u8> = OnceLock::new();
    *LEVEL.get_or_init(|| {
        let cap = std::env::var("MFNP_MAPPER_SIMD")
            .ok()
            .and_then(|v| v.parse::<u8>().ok())
            .unwrap_or(2);
        detected_level().min(cap)
    })
}

#[cfg(target_arch = "x86_64")]
fn detected_level() -> u8 {
    let avx2 = is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma");
    let avx512 = avx2
        && is_x86_feature_detected!("avx512f")
        && is_x86_feature_detected!("avx512bw")
        && is_x86_feature_detected!("avx512vl");
    if avx512 {
        2
    } else {
        avx2 as u8
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512bw,avx512vl,avx2,fma")]
fn first_phase_avx512(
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
    let a2 = f.row_a2[v];
    let nf = cfg.n as f32;
    let n = cfg.n as i32;
    let w = drow.len();
    let (ob_lo, ob_hi) = cfg.object_band;
    let (st_lo, st_hi) = cfg.stairs_band;
    let (idx, fwd, near) = (&mut row.idx[..w], &mut row.fwd[..w], &mut row.near[..w]);
    let (obs, sem) = (&mut row.obstacle[..w], &mut row.semantic[..w]);
    let hq = &mut row.height[..w];
    let (cx, cy, xu2) = (&f.col_x[..w], &f.col_y[..w], &f.col_xu2[..w]);
    let (crow, qrow) = (&crow[..w], &qrow[..w]);
    // few accumulators keep the vector loop in registers; the other counts follow from them
    let (mut measured_n, mut mapped) = (0u32, 0u32);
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
        let labelled = ((c >= OBJECT_BASE) & (h >= ob_lo) & (h <= ob_hi))
            | ((c == STAIRS) & (h >= st_lo) & (h <= st_hi));
        // n*n < 2^31 is validated, so the clamped i32 arithmetic cannot overflow
        let cell = to_i32(fr, nf).wrapping_mul(n).wrapping_add(to_i32(fc, nf));
        idx[u] = if point { cell as u32 } else { 0 };
        let fw = if ret { d * a } else { 0.0 };
        fwd[u] = fw;
        near[u] = if ob { fw } else { f32::INFINITY };
        obs[u] = ob as u8;
        sem[u] = (point & labelled & (qrow[u] >= cfg.min_conf)) as u8;
        hq[u] = height_code(h);
        measured_n += measured as u32;
        mapped += point as u32;
    }
    let (mut invalid, mut maxr_n) = (0u32, 0u32);
    for &raw in drow {
        let valid = (raw > 0.0) & (raw < f32::INFINITY);
        invalid += (!valid) as u32;
        maxr_n += (valid & (raw >= cfg.max_depth)) as u32;
    }
    k.invalid += invalid;
    k.max_range += maxr_n;
    k.beyond_range += w as u32 - invalid - maxr_n - measured_n;
    k.outside_map += measured_n - mapped;
    mapped
}

/// `mfnp_shared::msg::stair_height_code` in a form that vectorises (h is finite here: the depth
/// is clamped).
#[inline(always)]
fn height_code(h: f32) -> u8 {
    to_i32(h * (1.0 / STAIR_HEIGHT_STEP_M) + 128.5, 255.0).max(1) as u8
}

/// Truncation of `x` clamped to `[0, hi]` (NaN -> 0). Rust's saturating `as i32` is scalarised by
/// LLVM on x86; clamping first makes the unchecked conversion sound and vectorisable.
#[inline(always)]
pub(crate) fn to_i32(x: f32, hi: f32) -> i32 {
    // max/min return the non-NaN operand, so a NaN becomes 0
    let c = x.max(0.0).min(hi);
    // SAFETY: c is finite and within [0, hi] with hi < 2^31.
    unsafe { c.to_int_unchecked::<i32>() }
}

#[cfg(test)]
mod tests {
    use super::height_code;
    use mfnp_shared::msg::stair_height_code;

    #[test]
    fn inline_height_code_matches_the_contract() {
        for k in -700..=700 {
            let h = k as f32 * 0.0131;
            assert_eq!(height_code(h), stair_height_code(h), "h = {h}");
        }
    }
}
