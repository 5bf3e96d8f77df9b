//! The planner's local window: a `window x window` crop of the current floor's full map, copied
//! channel by channel, row by row (one memcpy per row) into a caller buffer.

use crate::floor::FloorMap;
use serde::{Deserialize, Serialize};

/// Describes a copied window. Cell (row r, col c) of the window covers world
/// `x in [origin_x_m + c*res, origin_x_m + (c+1)*res)`, `y in [origin_y_m + r*res, ...)`:
/// columns grow east (+x), rows grow north (+y). Buffer layout `[channel][row][col]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WindowHeader {
    pub update: u64,
    pub floor_id: u32,
    pub floor_count: u32,
    pub floor_height_m: f32,
    /// World coordinates of the south-west corner of window cell (0, 0).
    pub origin_x_m: f32,
    pub origin_y_m: f32,
    pub resolution_m: f32,
    pub rows: u32,
    pub cols: u32,
    pub channels: u32,
    /// Offset of window cell (0, 0) in the floor's full map.
    pub full_row0: u32,
    pub full_col0: u32,
    /// Agent (camera) position in continuous window cell coordinates (row, col).
    pub agent_row: f32,
    pub agent_col: f32,
}

/// Copies the window of `map` into `dst` (exactly `channels * window * window` bytes).
pub(crate) fn copy(map: &FloorMap, window: usize, dst: &mut [u8]) {
    let n = map.n;
    let (r0, c0) = map.window_rc;
    for (ch, out) in dst.chunks_exact_mut(window * window).enumerate() {
        let plane = map.plane(ch);
        for (r, row) in out.chunks_exact_mut(window).enumerate() {
            let start = (r0 + r) * n + c0;
            row.copy_from_slice(&plane[start..start + window]);
        }
    }
}

/// Window offset keeping the agent cell at least `margin` cells inside the window; re-centres
/// (clamped to the map) only when the agent came closer to an edge than that.
pub(crate) fn recentre(
    cur: (usize, usize),
    agent_rc: (f32, f32),
    n: usize,
    window: usize,
    margin: usize,
) -> (usize, usize) {
    let axis = |o: usize, a: f32| -> usize {
        let rel = a - o as f32;
        let margin = margin.min(window / 2) as f32;
        if rel >= margin && rel < window as f32 - margin {
            return o;
        }
        let centred = (a - window as f32 / 2.0).round();
        centred.clamp(0.0, (n - window) as f32) as usize
    };
    (axis(cur.0, agent_rc.0), axis(cur.1, agent_rc.1))
}

#[cfg(test)]
mod tests {
    use super::recentre;

    #[test]
    fn recentres_only_near_the_edge_and_clamps() {
        assert_eq!(
            recentre((240, 240), (480.0, 480.0), 960, 480, 120),
            (240, 240)
        );
        assert_eq!(
            recentre((240, 240), (700.0, 480.0), 960, 480, 120),
            (460, 240)
        );
        assert_eq!(recentre((240, 240), (950.0, 5.0), 960, 480, 120), (480, 0));
    }
}
