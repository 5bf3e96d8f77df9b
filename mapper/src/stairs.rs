//! The stair region: the largest 8-connected component of stair cells (evidence at or above the
//! threshold). Its centroid is the stair waypoint; recomputed only when stair cells were added,
//! and only inside the bounding box of the stair cells.

use crate::project::CellBox;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StairRegion {
    /// Cells in the largest component.
    pub cells: u32,
    /// Centroid in continuous full-map cell coordinates (row, col) of cell centres.
    pub centroid_rc: (f32, f32),
    /// Bounding box of the component (rows, cols, inclusive).
    pub bbox: CellBox,
}

/// Reusable buffers for the labelling.
#[derive(Debug, Default)]
pub(crate) struct StairScratch {
    seen: Vec<bool>,
    stack: Vec<(u32, u32)>,
}

pub(crate) fn largest_region(
    plane: &[u8],
    n: usize,
    bx: CellBox,
    thr: u8,
    s: &mut StairScratch,
) -> Option<StairRegion> {
    if bx.is_empty() {
        return None;
    }
    let (r0, c0) = (bx.r0 as usize, bx.c0 as usize);
    let (h, w) = (bx.r1 as usize - r0 + 1, bx.c1 as usize - c0 + 1);
    s.seen.clear();
    s.seen.resize(h * w, false);
    let mut best: Option<StairRegion> = None;
    for sr in 0..h {
        for sc in 0..w {
            if s.seen[sr * w + sc] || plane[(r0 + sr) * n + c0 + sc] < thr {
                continue;
            }
            s.seen[sr * w + sc] = true;
            s.stack.push((sr as u32, sc as u32));
            let (mut cells, mut sum_r, mut sum_c) = (0u32, 0f64, 0f64);
            let mut cb = CellBox::EMPTY;
            while let Some((r, c)) = s.stack.pop() {
                cells += 1;
                sum_r += r as f64;
                sum_c += c as f64;
                cb.add(r + r0 as u32, c + c0 as u32);
                for dr in -1i32..=1 {
                    for dc in -1i32..=1 {
                        let (nr, nc) = (r as i32 + dr, c as i32 + dc);
                        if nr < 0 || nc < 0 || nr >= h as i32 || nc >= w as i32 {
                            continue;
                        }
                        let j = nr as usize * w + nc as usize;
                        if !s.seen[j] && plane[(r0 + nr as usize) * n + c0 + nc as usize] >= thr {
                            s.seen[j] = true;
                            s.stack.push((nr as u32, nc as u32));
                        }
                    }
                }
            }
            if best.is_none_or(|b| cells > b.cells) {
                let k = cells as f64;
                best = Some(StairRegion {
                    cells,
                    centroid_rc: (
                        (sum_r / k + r0 as f64 + 0.5) as f32,
                        (sum_c / k + c0 as f64 + 0.5) as f32,
                    ),
                    bbox: cb,
                });
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picks_the_largest_component() {
        let n = 20;
        let mut plane = vec![0u8; n * n];
        let mut bx = CellBox::EMPTY;
        let mut set = |r: usize, c: usize, v: u8| {
            plane[r * n + c] = v;
            bx.add(r as u32, c as u32);
        };
        for r in 2..4 {
            for c in 2..4 {
                set(r, c, 9); // 4 cells
            }
        }
        for c in 10..16 {
            set(12, c, 9); // 6 cells in a row, one diagonal step
        }
        set(13, 16, 9);
        set(0, 19, 1); // below threshold
        let reg = largest_region(&plane, n, bx, 5, &mut StairScratch::default()).unwrap();
        assert_eq!(reg.cells, 7);
        assert!((reg.centroid_rc.0 - (12.0 + 1.0 / 7.0 + 0.5)).abs() < 1e-4);
        assert_eq!((reg.bbox.c0, reg.bbox.c1), (10, 16));
    }
}
