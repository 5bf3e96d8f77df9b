//! Where a goal lies on the grid: the source cells of the planner's distance field, and the
//! stand-ins when the goal cannot be reached as given.

use crate::navigate::{GoalSpec, MapView};
use crate::sight::Sight;

/// A cell the agent can reach and see an object goal from stands in for the goal up to this far
/// from its point: the view points of ObjectNav lie within 1 m of the object.
const SIGHT_REACH_M: f32 = 1.0;
/// An object goal hidden from its whole disc is laid out again this far from its point, the
/// agent's stop radius (0.25 m) short of [`SIGHT_REACH_M`]: it stops that far from a goal cell.
const SIGHT_DISC_M: f32 = 0.75;

/// Lays `goal` on the grid as source cells in `mask` (all zero on entry) over the traversible
/// `trav`: the disc of its radius; for an object goal only its explored free cells (or the
/// nearest ones), and of those, with `sight`, the ones it is in sight from (`keep_in_sight`);
/// when every cell is blocked, the nearest free cells. Returns false when the disc misses the
/// map.
pub(crate) fn lay_goal(
    mask: &mut [u8],
    trav: &[u8],
    map: &MapView,
    goal: &GoalSpec,
    sight: Option<&Sight>,
) -> bool {
    let radius = goal.radius_m.max(map.resolution_m);
    if disc(mask, map, goal.x, goal.y, radius) == 0 {
        let (cx, cy) = map.to_cells(goal.x, goal.y);
        tracing::debug!(
            cx,
            cy,
            rows = map.rows,
            cols = map.cols,
            "goal off the map window"
        );
        return false;
    }
    if goal.stop_at_goal {
        if let Some(explored) = map.explored.filter(|e| e.len() == trav.len()) {
            let known = |i: usize| trav[i] != 0 && explored[i] != 0;
            if !keep_known_goal_cells(mask, known) {
                nearest_free(mask, known, map, goal.x, goal.y);
            }
            if let Some(sight) = sight {
                keep_in_sight(mask, known, |i| trav[i] != 0, map, goal, sight);
            }
        }
    }
    if !mask.iter().zip(trav).any(|(&g, &t)| g != 0 && t != 0) {
        // Every goal cell is blocked (a stair entrance placed on the flight, a point in an
        // inflated wall): approach the free cells nearest to it instead of turning on the spot
        // with no distance field.
        let found = nearest_free(mask, |i| trav[i] != 0, map, goal.x, goal.y);
        tracing::debug!(found, "goal blocked; heading for the nearest free cells");
    }
    true
}

/// The cell that `reached` holds for (the agent's side of the map) that is nearest to the goal
/// point, with its squared distance in cells; `None` when there is none. With `sight`, the
/// nearest one the goal is in sight from, where there is one within [`SIGHT_REACH_M`].
pub(crate) fn nearest_reached(
    reached: impl Fn(usize, usize) -> bool,
    map: &MapView,
    goal: &GoalSpec,
    sight: Option<&Sight>,
) -> Option<(f32, usize, usize)> {
    let (gx, gy) = map.to_cells(goal.x, goal.y);
    // Only an object goal is stopped at, so only its approach needs the target in sight.
    let sight = sight.filter(|_| goal.stop_at_goal);
    let reach2 = (SIGHT_REACH_M / map.resolution_m).powi(2);
    let mut best: Option<(f32, usize, usize)> = None;
    let mut best_seen: Option<(f32, usize, usize)> = None;
    for r in 0..map.rows {
        for c in 0..map.cols {
            if !reached(r, c) {
                continue;
            }
            let (dx, dy) = (c as f32 + 0.5 - gx, r as f32 + 0.5 - gy);
            let d2 = dx * dx + dy * dy;
            if best.is_none_or(|b| d2 < b.0) {
                best = Some((d2, r, c));
            }
            if d2 <= reach2
                && best_seen.is_none_or(|b| d2 < b.0)
                && sight.is_some_and(|s| s.sees((r, c), (gx, gy)))
            {
                best_seen = Some((d2, r, c));
            }
        }
    }
    best_seen.or(best)
}

/// Drops the cells of an object goal's `mask` that the object is hidden from. When that would
/// leave none, the `known` cells within [`SIGHT_DISC_M`] of the goal point that it is in sight
/// from stand in; failing those, the `open` ones (free or not yet explored: an object seen
/// through a door, its room unexplored, is approached through the door and not from the far
/// side of the wall it stands against); when there are none either, `mask` stays as it was (a
/// map that hides the object from everywhere near it is more likely wrong than the object).
fn keep_in_sight(
    mask: &mut [u8],
    known: impl Fn(usize) -> bool,
    open: impl Fn(usize) -> bool,
    map: &MapView,
    goal: &GoalSpec,
    sight: &Sight,
) {
    let (gx, gy) = map.to_cells(goal.x, goal.y);
    let cols = map.cols;
    let sees = |i: usize| sight.sees((i / cols, i % cols), (gx, gy));
    let (mut seen, mut hidden) = (0usize, 0usize);
    for (i, &m) in mask.iter().enumerate() {
        if m != 0 {
            if sees(i) {
                seen += 1;
            } else {
                hidden += 1;
            }
        }
    }
    if hidden == 0 {
        return;
    }
    if seen > 0 {
        for (i, m) in mask.iter_mut().enumerate() {
            if *m != 0 && !sees(i) {
                *m = 0;
            }
        }
        tracing::debug!(
            seen,
            hidden,
            "goal cells out of sight of the object dropped"
        );
        return;
    }
    let reach = SIGHT_DISC_M.max(goal.radius_m);
    let in_sight = |usable: &dyn Fn(usize) -> bool| {
        disc_cells(map, goal.x, goal.y, reach)
            .map(|(r, c)| r * cols + c)
            .filter(move |&i| usable(i) && sees(i))
            .collect::<Vec<_>>()
    };
    let (cells, explored) = match in_sight(&known) {
        cells if !cells.is_empty() => (cells, true),
        _ => (in_sight(&open), false),
    };
    if cells.is_empty() {
        tracing::debug!(
            hidden,
            "object hidden from every goal cell near it; goal kept"
        );
        return;
    }
    mask.fill(0);
    for &i in &cells {
        mask[i] = 1;
    }
    tracing::debug!(
        hidden,
        in_sight = cells.len(),
        explored,
        "object hidden from its goal disc; goal moved into sight"
    );
}

/// Keeps only the `known` cells (explored and free) of an object goal's disc, if it has any;
/// returns whether it had. Unknown cells are free to the planner, and the disc around an object
/// against a wall reaches through it: the agent then went round the building to reach the far
/// side of the wall.
fn keep_known_goal_cells(mask: &mut [u8], known: impl Fn(usize) -> bool) -> bool {
    if !(0..mask.len()).any(|i| mask[i] != 0 && known(i)) {
        return false;
    }
    for (i, m) in mask.iter_mut().enumerate() {
        if !known(i) {
            *m = 0;
        }
    }
    true
}

/// Free cells this far from a blocked goal still stand in for it, metres.
const BLOCKED_GOAL_REACH_M: f32 = 1.0;

/// Replaces `mask` by the `free` cells within [`BLOCKED_GOAL_REACH_M`] of world (x, y) that are
/// nearest to it (within one cell of the nearest); returns how many. Leaves `mask` alone when
/// there are none.
fn nearest_free(
    mask: &mut [u8],
    free: impl Fn(usize) -> bool,
    map: &MapView,
    x: f32,
    y: f32,
) -> usize {
    let (cx, cy) = map.to_cells(x, y);
    let rc = BLOCKED_GOAL_REACH_M / map.resolution_m;
    let ((r0, r1), (c0, c1)) = cell_box(map, cx, cy, rc);
    let d2 = |r: usize, c: usize| {
        let (dx, dy) = (c as f32 + 0.5 - cx, r as f32 + 0.5 - cy);
        dx * dx + dy * dy
    };
    let mut best = f32::INFINITY;
    for r in r0..r1 {
        for c in c0..c1 {
            if free(r * map.cols + c) && d2(r, c) <= rc * rc {
                best = best.min(d2(r, c));
            }
        }
    }
    if !best.is_finite() {
        return 0;
    }
    let limit = (best.sqrt() + 1.0).powi(2).min(rc * rc);
    mask.fill(0);
    let mut n = 0;
    for r in r0..r1 {
        for c in c0..c1 {
            if free(r * map.cols + c) && d2(r, c) <= limit {
                mask[r * map.cols + c] = 1;
                n += 1;
            }
        }
    }
    n
}

/// The rows and columns (half-open ranges) of the square of half side `rc` cells around cell
/// coordinates (cx, cy), clipped to the map.
fn cell_box(map: &MapView, cx: f32, cy: f32, rc: f32) -> ((usize, usize), (usize, usize)) {
    (
        (
            (cy - rc).floor().max(0.0) as usize,
            ((cy + rc).ceil().max(0.0) as usize).min(map.rows),
        ),
        (
            (cx - rc).floor().max(0.0) as usize,
            ((cx + rc).ceil().max(0.0) as usize).min(map.cols),
        ),
    )
}

/// Sets the cells within `radius` of world (x, y); returns how many are inside the map.
pub(crate) fn disc(mask: &mut [u8], map: &MapView, x: f32, y: f32, radius: f32) -> usize {
    let mut n = 0;
    for (r, c) in disc_cells(map, x, y, radius) {
        mask[r * map.cols + c] = 1;
        n += 1;
    }
    n
}

/// The (row, col) cells of the map whose centres lie within `radius` metres of world (x, y).
fn disc_cells(
    map: &MapView,
    x: f32,
    y: f32,
    radius: f32,
) -> impl Iterator<Item = (usize, usize)> + use<> {
    let (cx, cy) = map.to_cells(x, y);
    let rc = radius / map.resolution_m;
    let ((r0, r1), (c0, c1)) = cell_box(map, cx, cy, rc);
    (r0..r1)
        .flat_map(move |r| (c0..c1).map(move |c| (r, c)))
        .filter(move |&(r, c)| {
            let (dx, dy) = (c as f32 + 0.5 - cx, r as f32 + 0.5 - cy);
            dx * dx + dy * dy <= rc * rc
        })
}
