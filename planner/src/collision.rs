//! Collision and stuck handling for the discrete agent: a forward that barely moved marks a
//! block of cells ahead as blocked (permanent for the episode), repeated blocked forwards
//! trigger an escape manoeuvre (alternate turns + forward), and after a bounded number of
//! escapes the handler reports "stuck". It only ever adds marks; it never wipes the map.

use crate::grid::{check_len, SizeError};
use crate::local_policy::{Action, Pose2};
use std::collections::VecDeque;

/// Tunables in cells (SemExp/L3MVN values at 5 cm as defaults).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionParams {
    /// A forward that moved less than this is a collision (L3MVN 0.10 m).
    pub threshold_cells: f32,
    /// Below this displacement the block widens (5 cm).
    pub widen_below_cells: f32,
    /// The block starts this far ahead of the agent centre and is this long.
    pub buf_cells: f32,
    pub length_cells: usize,
    /// Width grows 1 -> 3 -> ... up to this on repeated hits.
    pub max_width: usize,
    /// Consecutive blocked forwards before an escape manoeuvre (TriHelper 6).
    pub escape_after: u32,
    /// Turns per escape before its forward.
    pub escape_turns: usize,
    /// Escapes without a successful forward before reporting stuck.
    pub max_escapes: u32,
}

impl Default for CollisionParams {
    fn default() -> Self {
        Self {
            threshold_cells: 2.0,
            widen_below_cells: 1.0,
            buf_cells: 4.0,
            length_cells: 2,
            max_width: 5,
            escape_after: 6,
            escape_turns: 2,
            max_escapes: 4,
        }
    }
}

/// Result of checking one forward.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CollisionEvent {
    Moved,
    /// Collision; `marked` new cells set in the collision map.
    Collided {
        marked: usize,
    },
}

/// Per-episode collision state.
#[derive(Debug, Clone, Default)]
pub struct CollisionHandler {
    pub params: CollisionParams,
    consecutive: u32,
    width: usize,
    escapes: u32,
    plan: VecDeque<Action>,
    stuck: bool,
    pub total_collisions: u32,
}

impl CollisionHandler {
    pub fn new(params: CollisionParams) -> Self {
        Self {
            params,
            width: 1,
            ..Default::default()
        }
    }

    /// New episode: clear counters (the caller clears its own collision map).
    pub fn reset_episode(&mut self) {
        *self = Self::new(self.params);
    }

    pub fn is_stuck(&self) -> bool {
        self.stuck
    }

    /// Consecutive blocked forwards so far.
    pub fn consecutive(&self) -> u32 {
        self.consecutive
    }

    /// Call after every MOVE_FORWARD with the poses before and after it. Marks
    /// `collision_map` (rows x cols, 1 = blocked) and schedules escapes.
    pub fn after_forward(
        &mut self,
        prev: Pose2,
        cur: Pose2,
        collision_map: &mut [u8],
        rows: usize,
        cols: usize,
    ) -> Result<CollisionEvent, SizeError> {
        check_len(rows, cols, &[collision_map.len()])?;
        let p = self.params;
        let (dx, dy) = (cur.x - prev.x, cur.y - prev.y);
        let moved = (dx * dx + dy * dy).sqrt();
        if dx.abs() < p.widen_below_cells && dy.abs() < p.widen_below_cells {
            self.width = (self.width + 2).min(p.max_width.max(1));
        } else {
            self.width = 1;
        }
        if moved >= p.threshold_cells {
            self.consecutive = 0;
            self.escapes = 0;
            self.width = 1;
            return Ok(CollisionEvent::Moved);
        }
        self.total_collisions += 1;
        self.consecutive += 1;
        let marked = self.mark(prev, collision_map, rows, cols);
        if self.consecutive >= p.escape_after && self.plan.is_empty() {
            self.consecutive = 0;
            self.escapes += 1;
            if self.escapes > p.max_escapes {
                self.stuck = true;
            } else {
                let turn = if self.escapes % 2 == 1 {
                    Action::TurnLeft
                } else {
                    Action::TurnRight
                };
                self.plan.extend(std::iter::repeat_n(turn, p.escape_turns));
                self.plan.push_back(Action::MoveForward);
            }
        }
        Ok(CollisionEvent::Collided { marked })
    }

    /// The next step of a pending escape manoeuvre; it overrides the planner's action.
    pub fn override_action(&mut self) -> Option<Action> {
        if self.stuck {
            return None;
        }
        self.plan.pop_front()
    }

    /// Mark a length x width block ahead of `pose` along its heading.
    fn mark(&self, pose: Pose2, map: &mut [u8], rows: usize, cols: usize) -> usize {
        let p = self.params;
        mark_block(
            pose,
            p.buf_cells,
            p.length_cells,
            self.width,
            map,
            rows,
            cols,
        )
    }
}

/// Set a `length` x `width` block of cells starting `buf` cells ahead of `pose` along its
/// heading (centred across it); returns how many cells were newly set.
pub(crate) fn mark_block(
    pose: Pose2,
    buf: f32,
    length: usize,
    width: usize,
    map: &mut [u8],
    rows: usize,
    cols: usize,
) -> usize {
    let (s, c) = pose.heading.sin_cos();
    let mut marked = 0;
    let half = (width as f32 - 1.0) / 2.0;
    for i in 0..length {
        for j in 0..width {
            let a = buf + i as f32;
            let b = j as f32 - half;
            // Forward a along the heading, b to the left (heading + 90 deg).
            let x = pose.x + a * c - b * s;
            let y = pose.y + a * s + b * c;
            let (r, cc) = (y.floor() as isize, x.floor() as isize);
            if r >= 0 && cc >= 0 && (r as usize) < rows && (cc as usize) < cols {
                let k = r as usize * cols + cc as usize;
                if map[k] == 0 {
                    map[k] = 1;
                    marked += 1;
                }
            }
        }
    }
    marked
}
