//! Flights of stairs read off the stair and stair height channels.
//!
//! The mapper keeps, per stair cell, the highest stair point seen there relative to this floor.
//! Along a flight's principal axis one end is level with this floor, where the flight is
//! entered, and the other is a floor above (up) or below (down), seen from either floor.

use mfnp_shared::msg::stair_height_m;

use super::map_features::MapWindow;
use crate::inter_floor::Direction;
use crate::Point2;

/// Neighbouring cells of one flight differ by less than this (a riser is ~0.18 m, a cell 5 cm);
/// across the shared edge of two flights side by side heights differ by metres.
const JOIN_M: f32 = 0.5;
/// Stair cells this far above (below) the floor belong to a flight going up (down); cells within
/// it of the floor can be the level end of either.
const SPLIT_M: f32 = 0.4;
/// Stair cells of a flight down this many cells apart (0.6 m, two treads) still belong to it.
/// Looking down a flight from near its head, each tread's nosing hides the back of the tread
/// below: the map holds a stripe of one or two cells per tread, 0.28 m apart (val 00088: a
/// flight beside the start, in stripes from step 11, never told apart as one); from the landing
/// beside the head, every other tread is hidden as well, stripes 0.55 m apart (val 00012: the
/// flight on to the sofa's floor never told apart, the robot stayed a floor above it).
const GAP_CELLS: i32 = 12;
/// Only cells this far below the floor bridge such gaps: treads seen from above are below it,
/// while level stair cells are also where flights meet (val 00040: the foot of a flight up
/// beside the head of the flight down joined it across the wall between them, and the robot
/// walked down the flight aiming 1.4 m off its axis, into the wall).
const BRIDGE_BELOW_M: f32 = 0.1;
/// Fewer cells than this are not a flight.
const MIN_CELLS: usize = 10;
/// The two ends must differ by this much for the direction to be read off the heights.
const MIN_RISE_M: f32 = 0.4;
/// The entry end must be this close to the floor's level.
const LEVEL_M: f32 = 0.6;
/// Less rise per metre than this is not a flight (a real one rises ~0.6 m per metre).
const MIN_SLOPE: f32 = 0.1;
/// Length of the end bands whose heights are averaged, metres (at most a third of the flight).
const END_BAND_M: f32 = 0.5;

/// The sums of a least-squares plane h = h0 + b (x - cx) + c (y - cy) through heights at points,
/// about a centre (cx, cy) and a mean height.
#[derive(Debug, Clone, Copy)]
pub(super) struct HeightFit {
    sxx: f32,
    sxy: f32,
    syy: f32,
    sxh: f32,
    syh: f32,
    /// Determinant of the normal equations: 0 when the points lie on one line.
    pub det: f32,
}

impl HeightFit {
    pub fn of(cells: impl Iterator<Item = (Point2, f32)>, centre: Point2, mean_h: f32) -> Self {
        let (mut sxx, mut sxy, mut syy, mut sxh, mut syh) = (0.0f32, 0.0, 0.0, 0.0, 0.0);
        for (p, h) in cells {
            let (dx, dy, dh) = (p.x - centre.x, p.y - centre.y, h - mean_h);
            sxx += dx * dx;
            sxy += dx * dy;
            syy += dy * dy;
            sxh += dx * dh;
            syh += dy * dh;
        }
        let det = sxx * syy - sxy * sxy;
        Self {
            sxx,
            sxy,
            syy,
            sxh,
            syh,
            det,
        }
    }

    /// Sum of squared distances from the centre (the points' spread).
    pub fn spread(&self) -> f32 {
        self.sxx + self.syy
    }

    /// (b, c): the height gained per metre along x and y (non-finite when `det` is 0).
    pub fn gradient(&self) -> (f32, f32) {
        (
            (self.syy * self.sxh - self.sxy * self.syh) / self.det,
            (self.sxx * self.syh - self.sxy * self.sxh) / self.det,
        )
    }
}

/// Principal axis of a set of points: centroid, unit direction, projection range.
#[derive(Debug, Clone, Copy)]
pub(super) struct Axis {
    pub centroid: Point2,
    pub ux: f32,
    pub uy: f32,
    pub tmin: f32,
    pub tmax: f32,
}

impl Axis {
    pub fn of(pts: &[Point2]) -> Option<Axis> {
        if pts.is_empty() {
            return None;
        }
        let n = pts.len() as f32;
        let (sx, sy) = pts.iter().fold((0.0, 0.0), |(x, y), p| (x + p.x, y + p.y));
        let centroid = Point2::new(sx / n, sy / n);
        let (mut cxx, mut cxy, mut cyy) = (0.0f32, 0.0f32, 0.0f32);
        for p in pts {
            let (dx, dy) = (p.x - centroid.x, p.y - centroid.y);
            cxx += dx * dx;
            cxy += dx * dy;
            cyy += dy * dy;
        }
        // Principal axis of the 2x2 covariance.
        let angle = 0.5 * (2.0 * cxy).atan2(cxx - cyy);
        let (uy, ux) = angle.sin_cos();
        let mut a = Axis {
            centroid,
            ux,
            uy,
            tmin: f32::MAX,
            tmax: f32::MIN,
        };
        for p in pts {
            let t = a.proj(p);
            a.tmin = a.tmin.min(t);
            a.tmax = a.tmax.max(t);
        }
        Some(a)
    }

    /// The axis along which heights `hs` of points `pts` rise fastest (least-squares plane
    /// h = a + b x + c y; the axis is (b, c)): a flight's direction whatever the shape of the part
    /// seen (a flight seen half-way is about as wide as long). `None` when nothing slopes.
    pub fn uphill(pts: &[Point2], hs: &[f32]) -> Option<Axis> {
        let mut a = Axis::of(pts)?;
        let hm = hs.iter().sum::<f32>() / hs.len().max(1) as f32;
        let fit = HeightFit::of(pts.iter().copied().zip(hs.iter().copied()), a.centroid, hm);
        if fit.det.abs() < 1e-9 {
            // All points on one line: the shape axis, pointed uphill.
            let up = pts
                .iter()
                .zip(hs)
                .map(|(p, &h)| a.proj(p) * (h - hm))
                .sum::<f32>();
            if up == 0.0 {
                return None;
            }
            let k = up.signum();
            (a.ux, a.uy) = (a.ux * k, a.uy * k);
        } else {
            let (b, c) = fit.gradient();
            let g = (b * b + c * c).sqrt();
            if g.is_nan() || g <= MIN_SLOPE {
                return None;
            }
            (a.ux, a.uy) = (b / g, c / g);
        }
        a.tmin = f32::MAX;
        a.tmax = f32::MIN;
        for p in pts {
            let t = a.proj(p);
            a.tmin = a.tmin.min(t);
            a.tmax = a.tmax.max(t);
        }
        Some(a)
    }

    pub fn proj(&self, p: &Point2) -> f32 {
        (p.x - self.centroid.x) * self.ux + (p.y - self.centroid.y) * self.uy
    }

    pub fn at(&self, t: f32) -> Point2 {
        Point2::new(self.centroid.x + self.ux * t, self.centroid.y + self.uy * t)
    }
}

/// One flight whose direction the heights tell.
#[derive(Debug, Clone, Copy)]
pub(super) struct Flight {
    pub axis: Axis,
    /// +1 when the entry is the `tmax` end, -1 when it is the `tmin` end.
    pub entry_sign: f32,
    pub direction: Direction,
}

impl Flight {
    pub fn entry_end(&self) -> Point2 {
        self.axis.at(if self.entry_sign > 0.0 {
            self.axis.tmax
        } else {
            self.axis.tmin
        })
    }
}

/// The flights in the window (`stairs`: evidence counts, `heights`: stair height codes, same
/// size), each with its entry end and direction; flights whose ends are not told apart are left
/// out. Up flights are looked for among the stair cells not below the floor, down flights among
/// those not above it, and neighbours join only where their heights are close, so that two
/// flights side by side (one up, one down, as in a stairwell) come out apart while each keeps its
/// level end.
pub(super) fn flights(w: &MapWindow, stairs: &[u8], heights: &[u8], min_points: u8) -> Vec<Flight> {
    let mut out = Vec::new();
    for direction in [Direction::Up, Direction::Down] {
        let member = |i: usize| {
            stairs[i] >= min_points
                && stair_height_m(heights[i]).is_some_and(|h| match direction {
                    Direction::Up => h >= -SPLIT_M,
                    Direction::Down => h <= SPLIT_M,
                })
        };
        let height = |i: usize| stair_height_m(heights[i]).unwrap_or(0.0);
        let joined = |i: usize, j: usize| (height(i) - height(j)).abs() <= JOIN_M;
        let bridged = |i: usize, j: usize| {
            joined(i, j) && height(i) <= -BRIDGE_BELOW_M && height(j) <= -BRIDGE_BELOW_M
        };
        // Only a flight going down is seen in stripes (from above, treads hide treads); a flight
        // up shows its risers. Bridging gaps there joined a flight up with the top of the one
        // down beside it, and climbs ran at a far end off the flight (tuning: 7 climbs timed out).
        let reach = match direction {
            Direction::Up => 1,
            Direction::Down => GAP_CELLS,
        };
        for cells in components(w.rows, w.cols, reach, member, joined, bridged) {
            out.extend(classify(w, heights, &cells).filter(|f| f.direction == direction));
        }
    }
    out
}

/// Components of the cells for which `member` holds: neighbours (8-connected) joined where
/// `joined` says so, cells up to `reach` apart where `bridged` does.
fn components(
    rows: usize,
    cols: usize,
    reach: i32,
    member: impl Fn(usize) -> bool,
    joined: impl Fn(usize, usize) -> bool,
    bridged: impl Fn(usize, usize) -> bool,
) -> Vec<Vec<usize>> {
    let mut seen = vec![false; rows * cols];
    let mut stack = Vec::new();
    let mut out = Vec::new();
    for seed in 0..rows * cols {
        if seen[seed] || !member(seed) {
            continue;
        }
        let mut cells = Vec::new();
        seen[seed] = true;
        stack.push(seed);
        while let Some(i) = stack.pop() {
            cells.push(i);
            let (r, c) = (i / cols, i % cols);
            for dr in -reach..=reach {
                for dc in -reach..=reach {
                    let (nr, nc) = (r as i32 + dr, c as i32 + dc);
                    if nr < 0 || nc < 0 || nr as usize >= rows || nc as usize >= cols {
                        continue;
                    }
                    let j = nr as usize * cols + nc as usize;
                    let near = dr.abs() <= 1 && dc.abs() <= 1;
                    if !seen[j] && member(j) && (if near { joined(i, j) } else { bridged(i, j) }) {
                        seen[j] = true;
                        stack.push(j);
                    }
                }
            }
        }
        out.push(cells);
    }
    out
}

/// Entry end and direction of one component, if its ends are told apart.
fn classify(w: &MapWindow, heights: &[u8], members: &[usize]) -> Option<Flight> {
    if members.len() < MIN_CELLS {
        return None;
    }
    let pts: Vec<Point2> = members
        .iter()
        .map(|&i| w.world(i / w.cols, i % w.cols))
        .collect();
    let hs: Vec<f32> = members
        .iter()
        .map(|&i| stair_height_m(heights[i]).unwrap_or(0.0))
        .collect();
    let axis = Axis::uphill(&pts, &hs)?;
    let ends = Ends::of(&axis, &pts, &hs)?;
    if ends.h_entry.abs() > LEVEL_M {
        return None;
    }
    Some(Flight {
        axis,
        entry_sign: ends.entry_sign,
        direction: ends.direction(),
    })
}

/// The two ends of stair cells along an axis, read off their heights.
#[derive(Debug, Clone, Copy)]
pub(super) struct Ends {
    /// -1: the entry is at `tmin`, 1: at `tmax`.
    pub entry_sign: f32,
    /// Mean height of the entry end band (the one nearer the floor's level) and of the other.
    pub h_entry: f32,
    pub h_far: f32,
}

impl Ends {
    /// `None` if an end band is empty or the ends differ by less than [`MIN_RISE_M`].
    pub fn of(axis: &Axis, pts: &[Point2], hs: &[f32]) -> Option<Ends> {
        let band = END_BAND_M.min((axis.tmax - axis.tmin) / 3.0);
        let (mut lo, mut hi) = ((0.0f32, 0u32), (0.0f32, 0u32));
        for (p, &h) in pts.iter().zip(hs) {
            let t = axis.proj(p);
            if t <= axis.tmin + band {
                lo = (lo.0 + h, lo.1 + 1);
            }
            if t >= axis.tmax - band {
                hi = (hi.0 + h, hi.1 + 1);
            }
        }
        if lo.1 == 0 || hi.1 == 0 {
            return None;
        }
        let (h_lo, h_hi) = (lo.0 / lo.1 as f32, hi.0 / hi.1 as f32);
        if (h_lo - h_hi).abs() < MIN_RISE_M {
            return None;
        }
        Some(if h_lo.abs() <= h_hi.abs() {
            Ends {
                entry_sign: -1.0,
                h_entry: h_lo,
                h_far: h_hi,
            }
        } else {
            Ends {
                entry_sign: 1.0,
                h_entry: h_hi,
                h_far: h_lo,
            }
        })
    }

    pub fn direction(&self) -> Direction {
        if self.h_far > self.h_entry {
            Direction::Up
        } else {
            Direction::Down
        }
    }
}

/// The flight to take: one going `prefer` if any, then the one whose entry is nearest.
pub(super) fn choose(
    flights: &[Flight],
    agent: Point2,
    prefer: Option<Direction>,
) -> Option<Flight> {
    flights.iter().copied().min_by(|a, b| {
        let key = |f: &Flight| {
            (
                prefer.is_some_and(|d| d != f.direction),
                f.entry_end().dist(agent),
            )
        };
        let (ka, kb) = (key(a), key(b));
        ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
    })
}
