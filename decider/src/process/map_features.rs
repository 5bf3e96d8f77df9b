//! What the policy reads off the map window: target evidence, the stair region, and the
//! surroundings of a frontier candidate.

use mfnp_shared::category;
pub use mfnp_shared::label_share::LabelShare;
use mfnp_shared::msg::{stair_height_m, CH_TAG_OBJECT_FRAMES, CH_TAG_STAIR_HEIGHT};

use super::flights::{self, Axis};
use super::way::Way;
use crate::inter_floor::{Direction, StairRegion};
use crate::Point2;

/// A window of the map as the decider sees it (channel-major u8, rows north, columns east).
#[derive(Debug, Clone, Copy)]
pub struct MapWindow<'a> {
    pub cells: &'a [u8],
    pub rows: usize,
    pub cols: usize,
    pub channel_ids: &'a [u8],
    pub channels: usize,
    pub origin_x: f32,
    pub origin_y: f32,
    pub resolution_m: f32,
}

impl<'a> MapWindow<'a> {
    pub fn plane(&self, ch: usize) -> &'a [u8] {
        let n = self.rows * self.cols;
        if ch >= self.channels || (ch + 1) * n > self.cells.len() {
            return &[];
        }
        &self.cells[ch * n..(ch + 1) * n]
    }

    /// The channel that holds category `id` (object or stairs).
    pub fn channel_of(&self, id: u8) -> Option<usize> {
        (4..self.channels.min(self.channel_ids.len())).find(|&c| self.channel_ids[c] == id)
    }

    pub fn world(&self, r: usize, c: usize) -> Point2 {
        Point2::new(
            self.origin_x + (c as f32 + 0.5) * self.resolution_m,
            self.origin_y + (r as f32 + 0.5) * self.resolution_m,
        )
    }

    pub fn cell(&self, p: Point2) -> Option<(usize, usize)> {
        let c = ((p.x - self.origin_x) / self.resolution_m).floor();
        let r = ((p.y - self.origin_y) / self.resolution_m).floor();
        (c >= 0.0 && r >= 0.0 && (c as usize) < self.cols && (r as usize) < self.rows)
            .then_some((r as usize, c as usize))
    }
}

/// The target evidence in a window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetCells {
    /// Cells that count.
    pub cells: u32,
    /// The one nearest the agent.
    pub nearest: Point2,
    /// Over the cells that count: the frames that gave them the target class over the frames
    /// that gave them any object class (1 without the object frames channel).
    pub share: f32,
}

/// Cells of the target channel with at least `min_points` that `share` accepts, less those
/// `ignored` (near a rejected or abandoned detection), and the one nearest the agent.
pub fn target_cells(
    w: &MapWindow,
    target: u8,
    min_points: u8,
    share: LabelShare,
    agent: Point2,
    ignored: impl Fn(Point2) -> bool,
) -> Option<TargetCells> {
    let plane = w.plane(w.channel_of(target)?);
    let frames = w
        .channel_of(CH_TAG_OBJECT_FRAMES)
        .map(|ch| w.plane(ch))
        .filter(|f| f.len() == plane.len());
    let share = if frames.is_some() {
        share
    } else {
        LabelShare::ANY
    };
    let (mut n, mut best) = (0u32, None::<(f32, Point2)>);
    let (mut labelled, mut seen) = (0u64, 0u64);
    for (i, &v) in plane.iter().enumerate() {
        if v < min_points.max(1) {
            continue;
        }
        // a frame that labelled the cell with the target is one of its object frames
        let f = frames.map_or(v, |f| f[i].max(v));
        if !share.accepts(v, f) {
            continue;
        }
        let p = w.world(i / w.cols, i % w.cols);
        if ignored(p) {
            continue;
        }
        n += 1;
        (labelled, seen) = (labelled + v as u64, seen + f as u64);
        let d = p.dist(agent);
        if best.is_none_or(|b| d < b.0) {
            best = Some((d, p));
        }
    }
    best.map(|(_, nearest)| TargetCells {
        cells: n,
        nearest,
        share: labelled as f32 / seen.max(1) as f32,
    })
}

/// The flights in the window, each with its entry and direction read off the stair heights;
/// `None` when the map has no stair channel or no height channel.
pub(super) fn mapped_flights(w: &MapWindow, min_points: u8) -> Option<Vec<flights::Flight>> {
    let plane = w.plane(w.channel_of(category::STAIRS)?);
    let heights = stair_heights(w, plane)?;
    let found = flights::flights(w, plane, heights, min_points);
    tracing::trace!(?found, "flights");
    Some(found)
}

/// The stair height plane, if the map has one the size of the stair plane.
fn stair_heights<'a>(w: &MapWindow<'a>, plane: &[u8]) -> Option<&'a [u8]> {
    w.channel_of(CH_TAG_STAIR_HEIGHT)
        .map(|ch| w.plane(ch))
        .filter(|h| h.len() == plane.len())
}

/// The flight to take, as mapped. With the stair height channel the stair cells are split into
/// flights and each one's entry (the end level with this floor) and direction are read off the
/// heights ([`mapped_flights`]); among those `way` allows, one going its way, else
/// the nearest, is taken. Without the height channel, or with no flight told apart among at
/// least [`GUESS_MIN_CELLS`] stair cells, `axis_region` guesses from the floor around the ends.
pub fn stair_region(
    w: &MapWindow,
    min_points: u8,
    agent: Point2,
    floor: i32,
    way: Way,
) -> Option<StairRegion> {
    let found = mapped_flights(w, min_points);
    region_among(w, found.as_deref(), min_points, agent, floor, way)
}

/// [`stair_region`] among flights already found.
pub(super) fn region_among(
    w: &MapWindow,
    found: Option<&[flights::Flight]>,
    min_points: u8,
    agent: Point2,
    floor: i32,
    way: Way,
) -> Option<StairRegion> {
    let plane = w.plane(w.channel_of(category::STAIRS)?);
    if let Some(found) = found {
        let allowed: Vec<flights::Flight> = found
            .iter()
            .copied()
            .filter(|f| way.allows(f.direction))
            .collect();
        let prefer = match way {
            Way::Any => None,
            Way::Rather(d) | Way::Only(d) => Some(d),
        };
        if let Some(f) = flights::choose(&allowed, agent, prefer) {
            return Some(region_of(&f.axis, f.entry_sign, f.direction));
        }
        // No flight told apart. A few stair cells seen from afar (the edge of a flight overhead,
        // all at one height) are too little to guess an axis from: a guess sent agents into
        // walls for the whole floor-change timeout. A flight seen in two pieces (its foot close
        // by, the rest in a sparse line) has enough cells for the guess.
        let cells = plane.iter().filter(|&&v| v >= min_points).count();
        if !found.is_empty() || cells < GUESS_MIN_CELLS {
            return None;
        }
    }
    axis_region(w, plane, min_points, agent, floor).filter(|r| way.allows(r.direction))
}

/// With the height channel, the axis is guessed only from at least this many stair cells
/// (0.25 m²).
const GUESS_MIN_CELLS: usize = 100;

/// Entrance 0.35 m outside the entry end along the axis (a flight cannot be stepped onto from its
/// sides); far end 0.8 m beyond the last stair seen, so that the agent walks off the flight.
fn region_of(axis: &Axis, entry_sign: f32, direction: Direction) -> StairRegion {
    let (entry, far) = if entry_sign < 0.0 {
        (axis.tmin, axis.tmax)
    } else {
        (axis.tmax, axis.tmin)
    };
    StairRegion {
        direction,
        centroid: axis.centroid,
        entrance: axis.at(entry + entry_sign * 0.35),
        far_end: axis.at(far - entry_sign * 0.8),
    }
}

/// The fallback when no flight is told apart: all stair cells reduced to one principal axis.
/// With heights whose ends differ (a flight seen in pieces: its foot close by, the rest far off
/// at another height), the entrance is the end nearer the floor's level and the direction is
/// read off the other. Otherwise the entrance is the axis end that adjoins more explored free
/// floor (the far end of a flight seen from below is not floor), the nearer one on a tie, and
/// the direction is a guess: up from the start floor, down above it.
fn axis_region(
    w: &MapWindow,
    plane: &[u8],
    min_points: u8,
    agent: Point2,
    floor: i32,
) -> Option<StairRegion> {
    let cells: Vec<usize> = (0..plane.len())
        .filter(|&i| plane[i] >= min_points)
        .collect();
    if cells.len() < 10 {
        return None;
    }
    let pts: Vec<Point2> = cells
        .iter()
        .map(|&i| w.world(i / w.cols, i % w.cols))
        .collect();
    let axis = Axis::of(&pts)?;
    if let Some(heights) = stair_heights(w, plane) {
        let hs: Vec<f32> = cells
            .iter()
            .map(|&i| stair_height_m(heights[i]).unwrap_or(0.0))
            .collect();
        if let Some(ends) = flights::Ends::of(&axis, &pts, &hs) {
            return Some(region_of(&axis, ends.entry_sign, ends.direction()));
        }
    }
    let (ux, uy) = (axis.ux, axis.uy);
    let (e0, e1) = (axis.at(axis.tmin), axis.at(axis.tmax));
    // Free, explored, non-stair cells just outside each end.
    let walkable_beyond = |e: Point2, sign: f32| -> u32 {
        let probe = Point2::new(e.x + sign * ux * 0.5, e.y + sign * uy * 0.5);
        let mut k = 0;
        for dr in -6i32..=6 {
            for dc in -6i32..=6 {
                let q = Point2::new(
                    probe.x + dc as f32 * w.resolution_m,
                    probe.y + dr as f32 * w.resolution_m,
                );
                if let Some((r, c)) = w.cell(q) {
                    let i = r * w.cols + c;
                    if w.plane(1)[i] > 0 && w.plane(0)[i] == 0 && plane[i] == 0 {
                        k += 1;
                    }
                }
            }
        }
        k
    };
    let (s0, s1) = (walkable_beyond(e0, -1.0), walkable_beyond(e1, 1.0));
    // Ties (nothing seen beyond either end): the end nearer the agent.
    let first = if s0 != s1 {
        s0 > s1
    } else {
        e0.dist(agent) <= e1.dist(agent)
    };
    let direction = if floor <= 0 {
        Direction::Up
    } else {
        Direction::Down
    };
    Some(region_of(&axis, if first { -1.0 } else { 1.0 }, direction))
}

/// Objects (id, cells) and the explored fraction in a square of `half` cells around (r, c).
/// With `with_stairs`, stair evidence counts as an object too (the search for stairs).
pub fn surroundings(
    w: &MapWindow,
    r: usize,
    c: usize,
    half: usize,
    min_points: u8,
    with_stairs: bool,
) -> (Vec<(u8, u32)>, f32) {
    let (r0, r1) = (r.saturating_sub(half), (r + half + 1).min(w.rows));
    let (c0, c1) = (c.saturating_sub(half), (c + half + 1).min(w.cols));
    let explored = w.plane(1);
    let mut seen = 0u32;
    for rr in r0..r1 {
        seen += explored[rr * w.cols + c0..rr * w.cols + c1]
            .iter()
            .filter(|&&v| v > 0)
            .count() as u32;
    }
    let area = ((r1 - r0) * (c1 - c0)).max(1) as f32;
    let mut objects = Vec::new();
    for ch in 4..w.channels.min(w.channel_ids.len()) {
        let id = w.channel_ids[ch];
        if category::object_index(id).is_none() && !(with_stairs && id == category::STAIRS) {
            continue;
        }
        let plane = w.plane(ch);
        let mut n = 0u32;
        for rr in r0..r1 {
            n += plane[rr * w.cols + c0..rr * w.cols + c1]
                .iter()
                .filter(|&&v| v >= min_points)
                .count() as u32;
        }
        if n > 0 {
            objects.push((id, n));
        }
    }
    (objects, seen as f32 / area)
}
