//! Explored space: carve the ground cells swept by the frame's rays.
//!
//! The projection records, per bearing bin (uniform in tan(bearing) relative to the heading), the
//! forward distance of the nearest obstacle-band point and of the farthest return in the explored
//! band. A cell is explored when its bearing bin has returns and its forward distance is within
//! `min(nearest obstacle, farthest return) + slack`. This is a ray cast on the ground plane, done
//! as a sweep over the cells of the viewed sector (bounded by the vision range), so it covers the
//! blind zone under the camera and the cell of the first obstacle, but nothing behind that
//! obstacle. Comparing forward distances (not ranges) needs no square root: within one bin the
//! bearing is constant. Max-range pixels only count when `max_range_carves` is set.

use crate::project::BearingBins;
use crate::projector::{FrameFactors, BEARING_BINS};

/// Marks explored cells (value 255) and returns how many were newly explored.
#[allow(clippy::too_many_arguments)]
pub(crate) fn carve(
    explored: &mut [u8],
    n: usize,
    cam_col: f32,
    cam_row: f32,
    yaw: f32,
    f: &FrameFactors,
    bins: &mut BearingBins,
    inv_res: f32,
    range_m: f32,
) -> u32 {
    // Per-bin limit in cells, written over far_return; slack of one cell keeps the hit cell.
    let lim = &mut bins.far_return;
    let (mut b_lo, mut b_hi, mut reach) = (usize::MAX, 0usize, 0.0f32);
    for (b, (l, &near)) in lim.iter_mut().zip(bins.near_obstacle.iter()).enumerate() {
        if *l <= 0.0 {
            continue;
        }
        *l = (l.min(near) * inv_res) + 1.0;
        let t = (b as f32 + 0.5 - f.bin_offset) / f.bin_scale;
        reach = reach.max(*l * (1.0 + t * t).sqrt());
        b_lo = b_lo.min(b);
        b_hi = b;
    }
    if b_lo == usize::MAX {
        return 0;
    }
    let reach = reach.min(range_m * inv_res + 1.0);
    let t_lo = (b_lo as f32 - f.bin_offset) / f.bin_scale;
    let t_hi = (b_hi as f32 + 1.0 - f.bin_offset) / f.bin_scale;
    let (a_lo, a_hi) = (yaw + t_lo.atan(), yaw + t_hi.atan());
    let (mut x0, mut x1, mut y0, mut y1) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
    let mut grow = |ang: f32| {
        let (s, c) = ang.sin_cos();
        x0 = x0.min(c * reach);
        x1 = x1.max(c * reach);
        y0 = y0.min(s * reach);
        y1 = y1.max(s * reach);
    };
    grow(a_lo);
    grow(a_hi);
    // axis directions inside the sector extend its bounding box
    let quarter = std::f32::consts::FRAC_PI_2;
    let mut k = (a_lo / quarter).ceil();
    while k * quarter < a_hi {
        grow(k * quarter);
        k += 1.0;
    }
    let clamp = |v: f32| v.clamp(0.0, n as f32 - 1.0) as usize;
    let (c0, c1) = (clamp((cam_col + x0).floor()), clamp((cam_col + x1).floor()));
    let (r0, r1) = (clamp((cam_row + y0).floor()), clamp((cam_row + y1).floor()));
    let (sy, cy) = yaw.sin_cos();
    let reach2 = reach * reach;
    let mut newly = 0u32;
    for r in r0..=r1 {
        let dy = r as f32 + 0.5 - cam_row;
        let row = &mut explored[r * n..][..n];
        for (c, cell) in row.iter_mut().enumerate().take(c1 + 1).skip(c0) {
            let dx = c as f32 + 0.5 - cam_col;
            let fwd = dx * cy + dy * sy;
            if fwd <= 0.0 || dx * dx + dy * dy > reach2 {
                continue;
            }
            let left = dy * cy - dx * sy;
            let bf = left / fwd * f.bin_scale + f.bin_offset;
            if !(0.0..BEARING_BINS as f32).contains(&bf) {
                continue;
            }
            if fwd <= lim[bf as usize] {
                newly += (*cell == 0) as u32;
                *cell = 255;
            }
        }
    }
    newly
}
