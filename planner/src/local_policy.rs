//! From a goal distance field to the next motion: Habitat discrete actions for lockstep
//! evaluation and a continuous (vx, vy, yaw rate) command for the Go1.
//!
//! The field is a `FastMarcher` solved from the (inflated) goal over the traversible map;
//! `traversible` is that same map (1 free, 0 inflated obstacle / collision mark). Poses are
//! in cells: x = column, y = row, heading = atan2(d_row, d_col) (see the crate doc).

use crate::descent::{descent_path_point, descent_path_point_seen_from};
use crate::fmm::FastMarcher;
use crate::footprint::Footprint;
use std::f32::consts::PI;

/// Agent pose in grid cells.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose2 {
    pub x: f32,
    pub y: f32,
    pub heading: f32,
}

impl Pose2 {
    pub fn cell(&self) -> (isize, isize) {
        (self.y.floor() as isize, self.x.floor() as isize)
    }
}

/// Habitat ObjectNav actions (ids as in Habitat). The planner never emits LookUp/LookDown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    Stop = 0,
    MoveForward = 1,
    TurnLeft = 2,
    TurnRight = 3,
    LookUp = 4,
    LookDown = 5,
}

/// Wrap to (-pi, pi].
pub fn wrap(a: f32) -> f32 {
    let mut r = a % (2.0 * PI);
    if r <= -PI {
        r += 2.0 * PI;
    } else if r > PI {
        r -= 2.0 * PI;
    }
    r
}

pub(crate) fn free_at(trav: &[u8], rows: usize, cols: usize, r: isize, c: isize) -> bool {
    r >= 0
        && c >= 0
        && (r as usize) < rows
        && (c as usize) < cols
        && trav[r as usize * cols + c as usize] > 0
}

/// True when the straight segment from (x0, y0) to (x1, y1) crosses no blocked cell, the
/// start cell excepted (the agent may stand in an inflated band after a slide).
pub fn segment_clear(
    trav: &[u8],
    rows: usize,
    cols: usize,
    x0: f32,
    y0: f32,
    x1: f32,
    y1: f32,
) -> bool {
    segment_cells((x0, y0), (x1, y1)).all(|(r, c)| free_at(trav, rows, cols, r, c))
}

/// The (row, col) cells under the segment from `from` to `to` (x, y in cells), sampled every
/// quarter cell, each once in a row (a cell spans up to four samples, and the footprint's test
/// of one is a disc), the start cell left out.
pub(crate) fn segment_cells(
    from: (f32, f32),
    to: (f32, f32),
) -> impl Iterator<Item = (isize, isize)> {
    let ((x0, y0), (x1, y1)) = (from, to);
    let len = ((x1 - x0).powi(2) + (y1 - y0).powi(2)).sqrt();
    let steps = (len / 0.25).ceil().max(1.0) as usize;
    let start = (y0.floor() as isize, x0.floor() as isize);
    let mut last = start;
    (1..=steps)
        .map(move |k| {
            let f = k as f32 / steps as f32;
            (
                (y0 + f * (y1 - y0)).floor() as isize,
                (x0 + f * (x1 - x0)).floor() as isize,
            )
        })
        .filter(move |&cell| {
            let new = cell != last && cell != start;
            last = cell;
            new
        })
}

/// Discrete policy tunables (SemExp/L3MVN values as defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteParams {
    /// Forward step and short-term-goal ring radius, cells (0.25 m).
    pub step_cells: f32,
    /// Turn increment (30 deg) and dead band (half of it).
    pub turn_rad: f32,
    pub deadband_rad: f32,
    /// STOP / reached when the field at the agent is below this (cells).
    pub stop_radius_cells: f32,
    /// Candidate cells whose decrease exceeds ratio * offset are inconsistent jumps.
    pub inconsistency_ratio: f32,
    /// Clearance cost (L3MVN's, our form): within this many cells of a blocked cell (a 9x9
    /// window for 4) a cell costs `clearance_weight * (band + 1 - distance)` cells on top of
    /// its goal distance, so short-term goals keep off walls and centre in doorways. 0 = off.
    pub clearance_band_cells: usize,
    pub clearance_weight: f32,
    /// Steer at the farthest cell in line of sight along the field's descent from the
    /// short-term goal, up to this many cells, rather than at the short-term goal itself: a
    /// ring cell one step away swings from side to side with the field's cell-scale noise,
    /// and each swing past the dead band costs a turn. 0 = steer at the short-term goal.
    pub aim_cells: usize,
    /// The aim is used only beyond the short-term goal and within this angle of it (seen from
    /// the agent); at PI or more (the default), always.
    pub aim_within_rad: f32,
    /// Dead band while walking (hysteresis): after a step forward the agent steps on until
    /// the aim is this far off its heading (20 degrees); at `deadband_rad` or less, none.
    pub walk_deadband_rad: f32,
    /// STOP at a target goal from up to this far (cells) when no cell on the ring is nearer
    /// to it: the agent stands as close as the inflated map lets it, and walking on would
    /// only lead away and back.
    pub stall_stop_cells: f32,
    /// A target goal cut off from the agent is approached at the reachable cell nearest to
    /// it; STOP there when that cell is at most this far (cells) from the goal point. The
    /// success zone reaches 1 m from the object's surface, so the nearest free cell beside an
    /// object on a stand or against a wall is usually in it.
    pub approach_stop_cells: f32,
}

impl Default for DiscreteParams {
    fn default() -> Self {
        Self {
            step_cells: 5.0,
            turn_rad: 30f32.to_radians(),
            deadband_rad: 15f32.to_radians(),
            stop_radius_cells: 5.0,
            inconsistency_ratio: 1.5,
            clearance_band_cells: 4,
            clearance_weight: 1.0,
            aim_cells: 20,
            aim_within_rad: PI,
            walk_deadband_rad: 20f32.to_radians(),
            stall_stop_cells: 10.0,
            approach_stop_cells: 21.0,
        }
    }
}

/// Extra cost of cell (r, c) for being near a blocked cell: `weight * (band + 1 - d)` with d
/// the Euclidean distance (cells) to the nearest blocked cell in the (2 band + 1)^2 window, 0
/// when none is there. Cells off the grid count as blocked.
pub fn clearance_cost(
    trav: &[u8],
    rows: usize,
    cols: usize,
    r: isize,
    c: isize,
    band: usize,
    weight: f32,
) -> f32 {
    if band == 0 || weight == 0.0 {
        return 0.0;
    }
    let b = band as isize;
    let mut best2 = isize::MAX;
    for dr in -b..=b {
        for dc in -b..=b {
            let d2 = dr * dr + dc * dc;
            if d2 < best2 && !free_at(trav, rows, cols, r + dr, c + dc) {
                best2 = d2;
            }
        }
    }
    if best2 == isize::MAX {
        return 0.0;
    }
    weight * (band as f32 + 1.0 - (best2 as f32).sqrt()).max(0.0)
}

/// What the discrete policy decided and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    pub action: Action,
    /// Short-term goal cell (row, col).
    pub stg: Option<(usize, usize)>,
    /// Within the stop radius of the goal.
    pub reached: bool,
    /// No cell ahead decreases the distance (or the agent is unreachable): re-plan.
    pub replan: bool,
    /// Field value at the agent, cells.
    pub distance_cells: f32,
    /// No whole-turn heading has a clear step: the agent is ringed in (by collision marks,
    /// usually), and turning alone would spin it in place.
    pub boxed_in: bool,
}

/// Stateful discrete policy: remembers a committed heading when the straight step toward the
/// short-term goal is blocked, so it does not flip between left and right turns.
#[derive(Debug, Clone, Default)]
pub struct DiscretePolicy {
    pub params: DiscreteParams,
    committed: Option<f32>,
    /// The last action executed was a step forward (the walking dead band applies). The
    /// caller says what it executed (`executed`): it may override a decision or decide twice.
    walking: bool,
}

impl DiscretePolicy {
    pub fn new(params: DiscreteParams) -> Self {
        Self {
            params,
            committed: None,
            walking: false,
        }
    }

    /// Forget the committed heading (new goal or new episode).
    pub fn reset(&mut self) {
        self.committed = None;
        self.walking = false;
    }

    /// Next action. `goal_is_target`: STOP on arrival (object goal) instead of only flagging
    /// `reached` (frontier goal; the decider then picks a new goal).
    pub fn act(
        &mut self,
        field: &FastMarcher,
        trav: &[u8],
        pose: Pose2,
        goal_is_target: bool,
    ) -> Decision {
        let dec = self.act_with(field, trav, None, pose, goal_is_target);
        self.executed(dec.action);
        dec
    }

    /// The action the agent took after the last decision.
    pub fn executed(&mut self, action: Action) {
        self.walking = action == Action::MoveForward;
    }

    /// `act`, with the robot's `footprint` for a step along the planned heading that the
    /// inflated map refuses while every heading it allows leads uphill: a passage the inflation
    /// leaves two or three cells wide can lie between two headings of the turn lattice, and
    /// the agent would walk away from it and back for the rest of the episode (val 00277).
    /// Unlike `act`, the caller reports what the agent did with [`executed`](Self::executed).
    pub fn act_with(
        &mut self,
        field: &FastMarcher,
        trav: &[u8],
        footprint: Option<Footprint<'_>>,
        pose: Pose2,
        goal_is_target: bool,
    ) -> Decision {
        let p = self.params;
        let (rows, cols) = (field.rows(), field.cols());
        let (ar, ac) = pose.cell();
        let d0 = field.distance(ar, ac);
        let mut dec = Decision {
            action: Action::TurnLeft,
            stg: None,
            reached: false,
            replan: false,
            distance_cells: d0,
            boxed_in: false,
        };
        if trav.len() != rows * cols || !d0.is_finite() {
            dec.replan = true;
            return dec;
        }
        if d0 <= p.stop_radius_cells {
            dec.reached = true;
            dec.action = if goal_is_target {
                Action::Stop
            } else {
                Action::TurnLeft
            };
            return dec;
        }
        // Short-term goal: the lowest consistent, visible cell on the ring (step-1, step], goal
        // distance plus clearance cost; consistency and re-planning read the distance alone.
        let k = p.step_cells.ceil() as isize;
        let cost = |r: isize, c: isize| {
            clearance_cost(
                trav,
                rows,
                cols,
                r,
                c,
                p.clearance_band_cells,
                p.clearance_weight,
            )
        };
        let mut best: Option<(f32, f32, isize, isize)> = None;
        for dr in -k..=k {
            for dc in -k..=k {
                let (r, c) = (ar + dr, ac + dc);
                let (cx, cy) = (c as f32 + 0.5, r as f32 + 0.5);
                let e = ((cx - pose.x).powi(2) + (cy - pose.y).powi(2)).sqrt();
                if e <= p.step_cells - 1.0 || e > p.step_cells {
                    continue;
                }
                let v = field.distance(r, c);
                if !v.is_finite() || v - d0 < -p.inconsistency_ratio * e {
                    continue;
                }
                if !segment_clear(trav, rows, cols, pose.x, pose.y, cx, cy) {
                    continue;
                }
                let score = v + cost(r, c);
                if best.is_none_or(|b| score < b.0) {
                    best = Some((score, v, r, c));
                }
            }
        }
        let best = best.map(|(_, v, r, c)| (v, r, c));
        // Nothing on the ring is usable (a pocket of marks and inflation around the agent)
        // but the goal is reachable: follow the field's steepest descent out instead of
        // turning on the spot until the goal times out.
        let best = best.or_else(|| {
            let (r, c) = descent_path_point(field, trav, (ar, ac), k as usize);
            ((r, c) != (ar, ac)).then(|| (field.distance(r, c), r, c))
        });
        let Some((v, r, c)) = best else {
            dec.replan = true;
            return dec;
        };
        dec.stg = Some((r as usize, c as usize));
        dec.replan = v - d0 > -1e-4;
        if dec.replan && goal_is_target && d0 <= p.stall_stop_cells {
            dec.reached = true;
            dec.action = Action::Stop;
            return dec;
        }
        let (r, c) = if p.aim_cells > 0 {
            let aim = descent_path_point_seen_from(
                field,
                trav,
                (r, c),
                p.aim_cells,
                Some((pose.x, pose.y)),
            );
            // Only an aim beyond the ring and within `aim_within_rad` of the short-term goal: a way
            // that bends back past the agent would put the aim beside it, where the bearing can
            // sit between two whole turns on either side of the dead band and the agent spins.
            let bearing =
                |(r, c): (isize, isize)| (r as f32 + 0.5 - pose.y).atan2(c as f32 + 0.5 - pose.x);
            let reach =
                |(r, c): (isize, isize)| (c as f32 + 0.5 - pose.x).hypot(r as f32 + 0.5 - pose.y);
            let ahead = p.aim_within_rad >= PI
                || (reach(aim) >= reach((r, c))
                    && wrap(bearing(aim) - bearing((r, c))).abs() <= p.aim_within_rad);
            if ahead {
                aim
            } else {
                (r, c)
            }
        } else {
            (r, c)
        };
        let to_stg =
            ((r as f32 + 0.5 - pose.y).atan2(c as f32 + 0.5 - pose.x)).rem_euclid(2.0 * PI);
        let target = self.committed.unwrap_or(to_stg);
        let rel = wrap(target - pose.heading);
        let band = if self.walking && self.committed.is_none() {
            p.walk_deadband_rad.max(p.deadband_rad)
        } else {
            p.deadband_rad
        };
        if rel > band {
            dec.action = Action::TurnLeft;
        } else if rel < -band {
            dec.action = Action::TurnRight;
        } else if self.forward_clear(trav, rows, cols, pose) {
            self.committed = None;
            dec.action = Action::MoveForward;
        } else {
            // Blocked inside the dead band: commit to the best reachable discrete heading.
            let best = self.best_heading(field, trav, pose);
            let uphill = best.is_none_or(|(_, v)| v >= d0);
            if uphill
                && footprint.is_some_and(|f| self.footprint_forward_clear(&f, rows, cols, pose))
            {
                self.committed = None;
                dec.action = Action::MoveForward;
                return dec;
            }
            dec.boxed_in = best.is_none();
            let h = best.map_or(pose.heading + p.turn_rad, |b| b.0);
            self.committed = Some(h.rem_euclid(2.0 * PI));
            dec.action = if wrap(h - pose.heading) >= 0.0 {
                Action::TurnLeft
            } else {
                Action::TurnRight
            };
        }
        dec
    }

    fn footprint_forward_clear(
        &self,
        footprint: &Footprint<'_>,
        rows: usize,
        cols: usize,
        pose: Pose2,
    ) -> bool {
        let (s, c) = pose.heading.sin_cos();
        let d = self.params.step_cells;
        footprint.segment_clear(
            rows,
            cols,
            (pose.x, pose.y),
            (pose.x + d * c, pose.y + d * s),
        )
    }

    fn forward_clear(&self, trav: &[u8], rows: usize, cols: usize, pose: Pose2) -> bool {
        let (s, c) = pose.heading.sin_cos();
        let d = self.params.step_cells;
        segment_clear(
            trav,
            rows,
            cols,
            pose.x,
            pose.y,
            pose.x + d * c,
            pose.y + d * s,
        )
    }

    /// Among the headings reachable by whole turns, the one whose clear forward step lands on
    /// the lowest field value (the current heading excluded: it is blocked), with that value.
    fn best_heading(&self, field: &FastMarcher, trav: &[u8], pose: Pose2) -> Option<(f32, f32)> {
        let p = self.params;
        let n = (2.0 * PI / p.turn_rad).round().max(1.0) as i32;
        let (rows, cols) = (field.rows(), field.cols());
        let mut best: Option<(f32, f32, f32)> = None;
        for k in 1..n {
            let h = pose.heading + k as f32 * p.turn_rad;
            let (s, c) = h.sin_cos();
            let (x1, y1) = (pose.x + p.step_cells * c, pose.y + p.step_cells * s);
            if !segment_clear(trav, rows, cols, pose.x, pose.y, x1, y1) {
                continue;
            }
            let v = field.distance(y1.floor() as isize, x1.floor() as isize);
            // Small turn cost so equal values prefer fewer turns.
            let turns = k.min(n - k) as f32;
            let cost = v + 0.01 * turns;
            if v.is_finite() && best.is_none_or(|b| cost < b.0) {
                best = Some((cost, h, v));
            }
        }
        best.map(|b| (b.1, b.2))
    }
}

/// Velocity limits, body frame (vx forward, vy left), m/s and rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VelocityLimits {
    pub vx_min: f32,
    pub vx_max: f32,
    pub vy_max: f32,
    pub yaw_rate_max: f32,
}

impl VelocityLimits {
    /// Go1 trot gait.
    pub const TROT: Self = Self {
        vx_min: -1.1,
        vx_max: 1.5,
        vy_max: 1.0,
        yaw_rate_max: 4.0,
    };
    /// Go1 stair gait.
    pub const STAIRS: Self = Self {
        vx_min: -0.2,
        vx_max: 0.25,
        vy_max: 0.15,
        yaw_rate_max: 0.7,
    };
}

/// Pure-pursuit tunables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PursuitParams {
    /// Arc length along the descent path to the lookahead point, cells.
    pub lookahead_cells: usize,
    /// Speed ramps down linearly inside this distance to the goal, metres.
    pub slow_radius_m: f32,
    pub stop_radius_cells: f32,
    /// Rotate in place above this heading error.
    pub rotate_in_place_rad: f32,
    /// Yaw rate per rad of heading error.
    pub k_yaw: f32,
    /// The command is rejected if holding it this long would enter a blocked cell.
    pub safety_horizon_s: f32,
    pub cell_size_m: f32,
}

impl Default for PursuitParams {
    fn default() -> Self {
        Self {
            lookahead_cells: 10,
            slow_radius_m: 1.0,
            stop_radius_cells: 5.0,
            rotate_in_place_rad: 45f32.to_radians(),
            k_yaw: 2.0,
            safety_horizon_s: 0.5,
            cell_size_m: crate::CELL_SIZE_M,
        }
    }
}

/// A continuous command with the reason flags.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VelocityCommand {
    pub vx: f32,
    pub vy: f32,
    pub yaw_rate: f32,
    pub reached: bool,
    /// Translation suppressed because it would enter a blocked cell (or no path).
    pub blocked: bool,
    /// Lookahead point (x, y) in cells.
    pub lookahead: Option<(f32, f32)>,
}

/// Pure pursuit toward a lookahead point on the descent path, within `limits`.
pub fn velocity_command(
    field: &FastMarcher,
    trav: &[u8],
    pose: Pose2,
    limits: &VelocityLimits,
    p: &PursuitParams,
) -> VelocityCommand {
    let (rows, cols) = (field.rows(), field.cols());
    let mut cmd = VelocityCommand::default();
    let cell = pose.cell();
    let d0 = field.distance(cell.0, cell.1);
    if trav.len() != rows * cols || !d0.is_finite() {
        cmd.blocked = true;
        return cmd;
    }
    if d0 <= p.stop_radius_cells {
        cmd.reached = true;
        return cmd;
    }
    let (lr, lc) =
        descent_path_point_seen_from(field, trav, cell, p.lookahead_cells, Some((pose.x, pose.y)));
    let (tx, ty) = (lc as f32 + 0.5, lr as f32 + 0.5);
    cmd.lookahead = Some((tx, ty));
    let err = wrap((ty - pose.y).atan2(tx - pose.x) - pose.heading);
    cmd.yaw_rate = (p.k_yaw * err).clamp(-limits.yaw_rate_max, limits.yaw_rate_max);
    if err.abs() <= p.rotate_in_place_rad {
        let dist_m = d0 * p.cell_size_m;
        let ramp = (dist_m / p.slow_radius_m.max(1e-3)).min(1.0);
        cmd.vx = (limits.vx_max * err.cos() * ramp).clamp(limits.vx_min.max(0.0), limits.vx_max);
    }
    // Safety: the straight motion held for the horizon must stay in free cells. Near a corner
    // a slower command may still pass where the full speed would not.
    let (s, c) = pose.heading.sin_cos();
    let k = p.safety_horizon_s / p.cell_size_m;
    if cmd.vx != 0.0 || cmd.vy != 0.0 {
        let clear = |f: f32| {
            let (dx, dy) = (
                (cmd.vx * c - cmd.vy * s) * k * f,
                (cmd.vx * s + cmd.vy * c) * k * f,
            );
            segment_clear(trav, rows, cols, pose.x, pose.y, pose.x + dx, pose.y + dy)
        };
        match [1.0, 0.5, 0.25].into_iter().find(|&f| clear(f)) {
            Some(f) => {
                cmd.vx *= f;
                cmd.vy *= f;
            }
            None => {
                cmd.vx = 0.0;
                cmd.vy = 0.0;
                cmd.blocked = true;
            }
        }
    }
    cmd.vy = cmd.vy.clamp(-limits.vy_max, limits.vy_max);
    cmd
}
