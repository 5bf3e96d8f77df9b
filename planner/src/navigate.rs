//! Map + goal + pose -> the next motion, for both run modes. Owns every buffer it needs (reused
//! across calls) and the per-episode collision marks, which are kept per floor in world-fixed
//! coordinates so that re-centring the map window does not lose them.

use std::collections::HashMap;

use crate::collision::{mark_block, CollisionEvent, CollisionHandler, CollisionParams};
use crate::field::{FieldGeometry, Marks, PlannedField};
use crate::footprint::Footprint;
use crate::inflate::TraversibleParams;
use crate::local_policy::{
    segment_clear, velocity_command, Action, Decision, DiscreteParams, DiscretePolicy, Pose2,
    PursuitParams, VelocityCommand, VelocityLimits,
};
use crate::stuck::{StuckMonitor, StuckParams};

/// The planner's view of one map window (u8 channels, row-major, rows north, columns east).
#[derive(Debug, Clone, Copy)]
pub struct MapView<'a> {
    pub obstacle: &'a [u8],
    /// Stair cells to keep off (a flight can only be walked from its ends), or None while the
    /// goal is to climb or descend it.
    pub avoid: Option<&'a [u8]>,
    /// Explored cells (> 0), where known: an object goal is approached over known floor.
    pub explored: Option<&'a [u8]>,
    /// Frames that gave each cell any object label (the mapper's object frames channel), where
    /// known: an unlabelled obstacle is structure, which hides an object goal (`sight`).
    pub object_frames: Option<&'a [u8]>,
    pub rows: usize,
    pub cols: usize,
    pub origin_x: f32,
    pub origin_y: f32,
    pub resolution_m: f32,
    pub floor: i32,
}

impl MapView<'_> {
    /// Continuous (x = col, y = row) cell coordinates of a world point.
    pub fn to_cells(&self, x: f32, y: f32) -> (f32, f32) {
        (
            (x - self.origin_x) / self.resolution_m,
            (y - self.origin_y) / self.resolution_m,
        )
    }

    pub(crate) fn cell_of(&self, x: f32, y: f32) -> Option<(usize, usize)> {
        let (cx, cy) = self.to_cells(x, y);
        (cx >= 0.0 && cy >= 0.0 && (cx as usize) < self.cols && (cy as usize) < self.rows)
            .then_some((cy as usize, cx as usize))
    }
}

/// Where to go, in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalSpec {
    pub x: f32,
    pub y: f32,
    pub radius_m: f32,
    /// STOP on arrival (object goals) rather than only reporting `reached`.
    pub stop_at_goal: bool,
    /// When the goal is cut off from the agent, head for the reachable cell nearest to it (an
    /// object, a flight's entrance). Off for the walk along a flight: its far end is often cut
    /// off in the map of the floor being left, and walking on regardless is what gets it there.
    pub approach_if_cut_off: bool,
    /// A waypoint walked through, moved on before it is reached (the decider's point ahead
    /// along a flight): no slow-down near it. The real-time pursuit slowed for each one in
    /// turn and walked down a flight at half the stair gait's speed.
    pub pass_through: bool,
    /// A disc to treat as obstacle (the stair entrance behind the agent).
    pub block: Option<(f32, f32, f32)>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavParams {
    pub traversible: TraversibleParams,
    pub discrete: DiscreteParams,
    pub pursuit: PursuitParams,
    pub collision: CollisionParams,
    pub stuck: StuckParams,
    /// The robot's own radius, cells, for the lockstep step the inflated map refuses (see
    /// `DiscretePolicy::act_with`); 0 = the inflated map alone.
    pub footprint_radius: usize,
    /// An object goal is stopped at only where no structure hides it (`sight`; a map without
    /// the object frames channel has no sight test either way).
    pub stop_in_sight: bool,
}

impl Default for NavParams {
    fn default() -> Self {
        Self {
            traversible: TraversibleParams::default(),
            discrete: DiscreteParams::default(),
            pursuit: PursuitParams::default(),
            collision: CollisionParams::default(),
            stuck: StuckParams::default(),
            footprint_radius: 0,
            stop_in_sight: true,
        }
    }
}

/// Collision marks this close to the agent are dropped when they make the goal unreachable.
const FORGET_MARKS_RADIUS_M: f32 = 0.6;

/// How long the last re-plan took (for the profiler): building the traversible grid (inflation,
/// marks) plus the fast marching, and the fast marching alone (with, for a goal that may be
/// cut off, the flood that tells whether it is, and the fallback's solve).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ReplanTimes {
    pub total_ns: u64,
    pub fmm_ns: u64,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscreteOutcome {
    pub action: Action,
    pub decision: Decision,
    pub collided: bool,
    /// The collision handler gave up: bounded escapes did not free the agent.
    pub stuck: bool,
}

pub struct Navigator {
    pub params: NavParams,
    field: PlannedField,
    mark_scratch: Vec<u8>,
    policy: DiscretePolicy,
    collision: CollisionHandler,
    marks: HashMap<i32, Marks>,
    last: Option<(Action, f32, f32, i32)>,
    field_key: Option<u64>,
    stuck: StuckMonitor,
    forgotten_marks: u64,
    marks_version: u64,
}

impl Navigator {
    pub fn new(params: NavParams) -> Self {
        Self {
            params,
            field: PlannedField::default(),
            mark_scratch: Vec::new(),
            policy: DiscretePolicy::new(params.discrete),
            collision: CollisionHandler::new(params.collision),
            marks: HashMap::new(),
            last: None,
            field_key: None,
            stuck: StuckMonitor::new(params.stuck),
            forgotten_marks: 0,
            marks_version: 0,
        }
    }

    /// The timing of the re-plan since the last call, if there was one.
    pub fn take_replan_times(&mut self) -> Option<ReplanTimes> {
        self.field.replan_times.take()
    }

    /// Forget everything episode-specific.
    pub fn reset_episode(&mut self) {
        self.marks.clear();
        self.marks_version += 1;
        self.collision.reset_episode();
        self.policy.reset();
        self.last = None;
        self.field_key = None;
        self.stuck.reset();
    }

    /// New goal: the committed heading and any stuck give-up no longer apply.
    pub fn new_goal(&mut self) {
        self.policy.reset();
        self.stuck.new_goal();
    }

    /// Whether [`Self::plan_velocity`] with this key re-plans (a new map or goal), so that the
    /// control loop can cover the re-plan's time (`keepalive`).
    pub fn will_replan(&self, key: u64) -> bool {
        self.field_key != Some(key)
    }

    /// Whether arriving at the current goal is a STOP: not when the goal is cut off and the
    /// stand-in cell heading there is farther from it than `approach_stop_cells` (no object's
    /// success zone reaches that far). Both modes ask this.
    pub fn goal_is_stoppable(&self) -> bool {
        let near = self.params.discrete.approach_stop_cells;
        self.field.approaching.is_none_or(|off| off <= near)
    }

    /// Real-time stuck detections so far.
    pub fn stuck_detections(&self) -> u32 {
        self.stuck.detections
    }

    pub fn total_collisions(&self) -> u32 {
        self.collision.total_collisions
    }

    /// The traversible grid of the last plan (1 free), for tests and logs.
    pub fn traversible(&self) -> &[u8] {
        &self.field.trav
    }

    /// One lockstep step: the Habitat action for the agent at world (x, y, yaw).
    pub fn plan_discrete(
        &mut self,
        map: &MapView,
        goal: &GoalSpec,
        x: f32,
        y: f32,
        yaw: f32,
    ) -> DiscreteOutcome {
        let pose = FieldGeometry::of(map).pose(x, y, yaw);
        let mut collided = false;
        if let Some((Action::MoveForward, px, py, floor)) = self.last {
            if floor == map.floor {
                let prev = FieldGeometry::of(map).pose(px, py, yaw);
                let mut grid = std::mem::take(&mut self.mark_scratch);
                grid.clear();
                grid.resize(map.rows * map.cols, 0);
                if let Ok(CollisionEvent::Collided { .. }) = self
                    .collision
                    .after_forward(prev, pose, &mut grid, map.rows, map.cols)
                {
                    collided = true;
                    self.remember_marks(&FieldGeometry::of(map), &grid);
                }
                self.mark_scratch = grid;
            }
        }
        let mut decision = self.decide_discrete(map, goal, pose);
        // Repeated collisions can ring the agent with its own marks until the goal is
        // unreachable, and then it would only ever turn. The marks are guesses about unseen
        // obstacles, not map evidence: forget the nearby ones and plan again.
        // Ringed in by marks with the goal still reachable on the field (through gaps a step
        // cannot take) is the same trap: turning on the spot would last for good.
        let cut_off = self.field.approaching.is_some()
            || !decision.distance_cells.is_finite()
            || decision.boxed_in;
        if cut_off && self.forget_marks_near(map, x, y) > 0 {
            decision = self.decide_discrete(map, goal, pose);
        }
        let action = self.collision.override_action().unwrap_or(decision.action);
        self.policy.executed(action);
        self.last = Some((action, x, y, map.floor));
        DiscreteOutcome {
            action,
            decision,
            collided,
            stuck: self.collision.is_stuck(),
        }
    }

    /// One real-time tick: a velocity command within `limits`.
    /// `key` identifies the map and goal the field was built for (e.g. map sequence and goal
    /// epoch): while it is unchanged the distance field is reused and a tick costs only the
    /// pursuit step, so the real-time loop re-solves at the map rate, not at its own rate.
    /// `now_ns` and `walking` (the robot reports its walking mode) feed the stuck monitor:
    /// forward commands that do not move the robot for a while mark the cells ahead, re-plan
    /// and run an escape (see `stuck`).
    #[allow(clippy::too_many_arguments)]
    pub fn plan_velocity(
        &mut self,
        now_ns: u64,
        walking: bool,
        key: u64,
        map: &MapView,
        goal: &GoalSpec,
        x: f32,
        y: f32,
        yaw: f32,
        limits: &VelocityLimits,
    ) -> VelocityCommand {
        if self.field_key != Some(key) {
            self.field_key = None;
            let pose = FieldGeometry::of(map).pose(x, y, yaw);
            if !self.prepare(map, goal, pose) {
                return VelocityCommand {
                    blocked: true,
                    ..VelocityCommand::default()
                };
            }
            self.field_key = Some(key);
        }
        self.pursue(now_ns, walking, goal, x, y, yaw, limits)
    }

    /// The pursuit step of [`Self::plan_velocity`] on the field in hand, whether built by it
    /// or installed from the re-plan thread ([`Self::install_field`]), with poses read in
    /// that field's own grid. No field yet: a blocked (zero) command.
    #[allow(clippy::too_many_arguments)]
    pub fn pursue(
        &mut self,
        now_ns: u64,
        walking: bool,
        goal: &GoalSpec,
        x: f32,
        y: f32,
        yaw: f32,
        limits: &VelocityLimits,
    ) -> VelocityCommand {
        let geo = self.field.geometry;
        let pose = geo.pose(x, y, yaw);
        let pursuit = PursuitParams {
            slow_radius_m: if goal.pass_through {
                0.0
            } else {
                self.params.pursuit.slow_radius_m
            },
            ..self.params.pursuit
        };
        let wanted = velocity_command(&self.field.fmm, &self.field.trav, pose, limits, &pursuit);
        let sp = self.params.stuck;
        let trav = &self.field.trav;
        let rear_clear = || {
            let back = (sp.backup_speed * sp.backup_s + 0.15) / geo.resolution_m;
            let (s, c) = pose.heading.sin_cos();
            let (bx, by) = (pose.x - back * c, pose.y - back * s);
            segment_clear(trav, geo.rows, geo.cols, pose.x, pose.y, bx, by)
        };
        let out = self.stuck.step(now_ns, x, y, wanted, rear_clear, walking);
        if out.mark_ahead {
            let mut grid = std::mem::take(&mut self.mark_scratch);
            grid.clear();
            grid.resize(geo.rows * geo.cols, 0);
            let marked = mark_block(pose, 4.0, 3, 5, &mut grid, geo.rows, geo.cols);
            self.remember_marks(&geo, &grid);
            self.mark_scratch = grid;
            // The next tick re-solves around the marks.
            self.field_key = None;
            tracing::warn!(x, y, marked, phase = ?out.phase, "stuck: no progress under forward commands; marked ahead, escaping");
        }
        out.cmd
    }

    /// The key of the field in hand, None when it must be built again.
    pub fn field_key(&self) -> Option<u64> {
        self.field_key
    }

    /// Counts every change to the collision marks: a field built from older marks is stale.
    pub fn marks_version(&self) -> u64 {
        self.marks_version
    }

    /// A copy of one floor's collision marks, for a field built elsewhere.
    pub fn marks_of(&self, floor: i32) -> Option<Marks> {
        self.marks.get(&floor).cloned()
    }

    /// Put in a field built elsewhere for `key` from the marks of `marks_version`, and give
    /// back the one it replaces (its buffers, to build the next one in). A field from older
    /// marks is used but counts as stale, so the next one is built with the new marks.
    pub fn install_field(
        &mut self,
        field: PlannedField,
        key: u64,
        marks_version: u64,
    ) -> PlannedField {
        self.field_key = (marks_version == self.marks_version).then_some(key);
        std::mem::replace(&mut self.field, field)
    }

    fn prepare(&mut self, map: &MapView, goal: &GoalSpec, pose: Pose2) -> bool {
        let marks = self.marks.get(&map.floor);
        self.field.prepare(&self.params, marks, map, goal, pose)
    }

    fn decide_discrete(&mut self, map: &MapView, goal: &GoalSpec, pose: Pose2) -> Decision {
        if self.prepare(map, goal, pose) {
            let stop = goal.stop_at_goal && self.goal_is_stoppable();
            let footprint = (self.params.footprint_radius > 0).then_some(Footprint {
                obstacle: map.obstacle,
                threshold: self.params.traversible.obstacle_threshold,
                marks: &self.field.window_marks,
                radius: self.params.footprint_radius,
            });
            self.policy
                .act_with(&self.field.fmm, &self.field.trav, footprint, pose, stop)
        } else {
            Decision {
                action: Action::TurnLeft,
                stg: None,
                reached: false,
                replan: true,
                distance_cells: f32::INFINITY,
                boxed_in: false,
            }
        }
    }

    /// Drop this floor's collision marks within `FORGET_MARKS_RADIUS_M` of world (x, y);
    /// returns how many went.
    fn forget_marks_near(&mut self, map: &MapView, x: f32, y: f32) -> usize {
        let Some(m) = self.marks.get_mut(&map.floor) else {
            return 0;
        };
        let before = m.cells.len();
        let r2 = FORGET_MARKS_RADIUS_M * FORGET_MARKS_RADIUS_M;
        let (origin, res) = (m.origin, m.res);
        m.cells.retain(|&(ix, iy), _| {
            let dx = origin.0 + (ix as f32 + 0.5) * res - x;
            let dy = origin.1 + (iy as f32 + 0.5) * res - y;
            dx * dx + dy * dy > r2
        });
        let forgotten = before - m.cells.len();
        if forgotten > 0 {
            self.marks_version += 1;
            self.forgotten_marks += forgotten as u64;
            tracing::debug!(
                x,
                y,
                forgotten,
                "goal unreachable inside collision marks; forgot the nearby ones"
            );
        }
        forgotten
    }

    /// Collision marks dropped so far because they had closed the agent in.
    pub fn forgotten_marks(&self) -> u64 {
        self.forgotten_marks
    }

    fn remember_marks(&mut self, map: &FieldGeometry, grid: &[u8]) {
        self.marks_version += 1;
        let m = self.marks.entry(map.floor).or_insert_with(|| Marks {
            origin: (map.origin_x, map.origin_y),
            res: map.resolution_m,
            cells: HashMap::new(),
        });
        for (i, _) in grid.iter().enumerate().filter(|(_, &v)| v > 0) {
            let (r, c) = (i / map.cols, i % map.cols);
            let (wx, wy) = map.world(r, c);
            let key = (
                ((wx - m.origin.0) / m.res).floor() as i32,
                ((wy - m.origin.1) / m.res).floor() as i32,
            );
            m.cells.insert(key, ());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_field_built_from_older_marks_is_installed_as_stale() {
        let mut nav = Navigator::new(NavParams::default());
        let before = nav.marks_version();
        let _ = nav.install_field(PlannedField::default(), 7, before);
        assert_eq!(nav.field_key(), Some(7));
        // A mark made while a re-plan ran (as the stuck monitor and collisions make them).
        let geo = FieldGeometry {
            rows: 2,
            cols: 2,
            resolution_m: 0.05,
            ..FieldGeometry::default()
        };
        nav.remember_marks(&geo, &[0, 1, 0, 0]);
        assert_ne!(nav.marks_version(), before);
        let _ = nav.install_field(PlannedField::default(), 8, before);
        assert_eq!(
            nav.field_key(),
            None,
            "built before the mark: to be built again"
        );
        let _ = nav.install_field(PlannedField::default(), 9, nav.marks_version());
        assert_eq!(nav.field_key(), Some(9));
    }
}
