//! Steepest descent over a distance field on the 8-connected grid: the path the planner's
//! policies aim along, and the way the decider reads a frontier's bearing off its field.

use crate::fmm::FastMarcher;
use crate::local_policy::{free_at, segment_clear};

/// The 8 neighbours of a cell, sides first: a descent over them follows a way, not a staircase.
pub const NEIGHBOURS_8: [(isize, isize); 8] = [
    (-1, 0),
    (1, 0),
    (0, -1),
    (0, 1),
    (-1, -1),
    (-1, 1),
    (1, -1),
    (1, 1),
];

/// Follow the steepest-descent path of `field` up to `n` cells; returns the last cell reached.
pub fn descent_path_point(
    field: &FastMarcher,
    trav: &[u8],
    start: (isize, isize),
    n: usize,
) -> (isize, isize) {
    descent_path_point_seen_from(field, trav, start, n, None)
}

/// [`descent_path_point`], stopping before the first path cell that cannot be reached in a
/// straight line from `eye` (x, y in cells): a lookahead behind a corner would point the robot
/// at the corner, and the safety check would then hold it there for good. The first path cell
/// is kept even when hidden, so that the robot still turns the right way.
pub fn descent_path_point_seen_from(
    field: &FastMarcher,
    trav: &[u8],
    start: (isize, isize),
    n: usize,
    eye: Option<(f32, f32)>,
) -> (isize, isize) {
    let (rows, cols) = (field.rows(), field.cols());
    let seen = |(r, c): (isize, isize)| {
        eye.is_none_or(|(x, y)| {
            segment_clear(trav, rows, cols, x, y, c as f32 + 0.5, r as f32 + 0.5)
        })
    };
    let mut cur = start;
    let mut v = field.distance(cur.0, cur.1);
    let mut len = 0.0f32;
    let free = |(r, c): (isize, isize)| free_at(trav, rows, cols, r, c);
    while len < n as f32 {
        let Some(step) = steepest_step(field, cur, v, free) else {
            break;
        };
        if len > 0.0 && !seen(step.cell) {
            break;
        }
        cur = step.cell;
        v = step.distance;
        len += step.length;
    }
    cur
}

/// One step of a steepest descent: the neighbour below `value` with the lowest distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DescentStep {
    pub cell: (isize, isize),
    pub distance: f32,
    /// 1 for a side, 1.414 for a diagonal (cells).
    pub length: f32,
}

/// The step from `cell` (at `value` in `field`) to its lowest neighbour below `value` among
/// those `allowed`; the first of equals in [`NEIGHBOURS_8`]'s order. None at a minimum.
pub fn steepest_step(
    field: &FastMarcher,
    cell: (isize, isize),
    value: f32,
    allowed: impl Fn((isize, isize)) -> bool,
) -> Option<DescentStep> {
    let mut best: Option<DescentStep> = None;
    for (dr, dc) in NEIGHBOURS_8 {
        let n = (cell.0 + dr, cell.1 + dc);
        let w = field.distance(n.0, n.1);
        if w < value && allowed(n) && best.is_none_or(|b| w < b.distance) {
            best = Some(DescentStep {
                cell: n,
                distance: w,
                length: if dr != 0 && dc != 0 { 1.414 } else { 1.0 },
            });
        }
    }
    best
}
