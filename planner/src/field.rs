//! One goal's distance field and the traversible grid it was solved on, with every buffer that
//! building them needs. Built in place by the lockstep navigator, or on the real-time loop's
//! re-plan thread and handed to the control tick (`replan_thread`), so it carries the geometry
//! of the map it was built from: the tick converts poses with that, not with a newer window.

use std::collections::HashMap;

use crate::fmm::{FastMarcher, SolveOptions, Sources};
use crate::goal_cells::{disc, lay_goal, nearest_reached};
use crate::inflate::{build_traversible, Inflater};
use crate::local_policy::Pose2;
use crate::navigate::{GoalSpec, MapView, NavParams, ReplanTimes};
use crate::pocket::PocketProbe;
use crate::reach::{Flood, Reach};
use crate::sight::Sight;

/// A blocked entrance keeps this far from the agent: a forward step and a cell.
const BLOCK_CLEARANCE_M: f32 = 0.3;

/// Collision marks of one floor: a world-fixed grid with its own origin, so re-centring the
/// map window does not move them.
#[derive(Debug, Clone, PartialEq)]
pub struct Marks {
    pub origin: (f32, f32),
    pub res: f32,
    pub cells: HashMap<(i32, i32), ()>,
}

/// Where a field's cells lie in the world.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FieldGeometry {
    pub rows: usize,
    pub cols: usize,
    pub origin_x: f32,
    pub origin_y: f32,
    pub resolution_m: f32,
    pub floor: i32,
}

impl FieldGeometry {
    pub fn of(map: &MapView) -> Self {
        Self {
            rows: map.rows,
            cols: map.cols,
            origin_x: map.origin_x,
            origin_y: map.origin_y,
            resolution_m: map.resolution_m,
            floor: map.floor,
        }
    }

    /// The pose in this grid's cells.
    pub fn pose(&self, x: f32, y: f32, yaw: f32) -> Pose2 {
        Pose2 {
            x: (x - self.origin_x) / self.resolution_m,
            y: (y - self.origin_y) / self.resolution_m,
            heading: yaw,
        }
    }

    /// World centre of cell (r, c).
    pub fn world(&self, r: usize, c: usize) -> (f32, f32) {
        (
            self.origin_x + (c as f32 + 0.5) * self.resolution_m,
            self.origin_y + (r as f32 + 0.5) * self.resolution_m,
        )
    }
}

/// The goal distance field, its traversible grid, and the scratch to build them again.
#[derive(Debug, Default)]
pub struct PlannedField {
    pub(crate) geometry: FieldGeometry,
    inflater: Inflater,
    blocked: Vec<u8>,
    pub(crate) trav: Vec<u8>,
    goal_mask: Vec<u8>,
    pub(crate) window_marks: Vec<u8>,
    pocket: PocketProbe,
    pub(crate) fmm: FastMarcher,
    reach: Reach,
    pub(crate) replan_times: Option<ReplanTimes>,
    /// The goal was unreachable from the agent: the field leads to the reachable cell nearest
    /// to it instead, where the agent must not STOP unless that cell is near the goal. Holds
    /// how far that cell is from the goal point, cells.
    pub(crate) approaching: Option<f32>,
}

impl PlannedField {
    pub fn geometry(&self) -> FieldGeometry {
        self.geometry
    }

    /// Distance to the goal (cells) of cell (r, c) in the last field built; +inf where the
    /// field did not reach (unreachable, beyond the agent's cell, off the grid).
    pub fn distance(&self, r: isize, c: isize) -> f32 {
        self.fmm.distance(r, c)
    }

    /// Builds traversible + goal field for the agent at `agent` (cells of `map`), with this
    /// floor's collision `marks`. Returns false if the goal or agent is off the map.
    pub fn prepare(
        &mut self,
        params: &NavParams,
        marks: Option<&Marks>,
        map: &MapView,
        goal: &GoalSpec,
        agent: Pose2,
    ) -> bool {
        let start = std::time::Instant::now();
        // A build that fails early reports no timing, not the last one of this buffer.
        self.replan_times = None;
        self.geometry = FieldGeometry::of(map);
        self.approaching = None;
        let n = map.rows * map.cols;
        self.blocked.resize(n, 0);
        self.trav.resize(n, 0);
        self.goal_mask.clear();
        self.goal_mask.resize(n, 0);
        self.window_marks.clear();
        self.window_marks.resize(n, 0);
        if let Some(m) = marks {
            for &(ix, iy) in m.cells.keys() {
                let (x, y) = (
                    m.origin.0 + (ix as f32 + 0.5) * m.res,
                    m.origin.1 + (iy as f32 + 0.5) * m.res,
                );
                if let Some((r, c)) = map.cell_of(x, y) {
                    self.window_marks[r * map.cols + c] = 1;
                }
            }
        }
        let agent_cell = agent.cell();
        let agent_rc = (agent_cell.0 >= 0 && agent_cell.1 >= 0)
            .then_some((agent_cell.0 as usize, agent_cell.1 as usize));
        // Stairs are kept off so that a flight is not stepped onto from its side; a robot they
        // shut in (on a stair cell after a climb that timed out, on a landing the map did not
        // label as stairs) has to walk off along the flight (`pocket`).
        let threshold = params.traversible.obstacle_threshold;
        let avoid = map.avoid.filter(|a| {
            a.len() == n
                && !agent_rc.is_some_and(|rc| {
                    self.pocket
                        .shut_in(a, map.obstacle, threshold, (map.rows, map.cols), rc)
                })
        });
        if let Some(avoid) = avoid {
            for (m, &a) in self.window_marks.iter_mut().zip(avoid) {
                *m |= u8::from(a > 0);
            }
        }
        if let Some((bx, by, br)) = goal.block {
            // Never over the agent: it enters a flight wherever the estimate of its entrance
            // was off, and a disc round it boxes it in (val 00110: on the stairs 0.48 m from
            // the point, turning on the spot until the climb timed out).
            let (cx, cy) = map.to_cells(bx, by);
            let away_m = (agent.x - cx).hypot(agent.y - cy) * map.resolution_m;
            let r = br.min(away_m - BLOCK_CLEARANCE_M);
            if r > 0.0 {
                disc(&mut self.window_marks, map, bx, by, r);
            }
        }
        if build_traversible(
            &mut self.inflater,
            map.obstacle,
            Some(&self.window_marks),
            map.rows,
            map.cols,
            agent_rc,
            &params.traversible,
            &mut self.blocked,
            &mut self.trav,
        )
        .is_err()
        {
            return false;
        }
        let sight = Self::sight(params, map);
        if !lay_goal(&mut self.goal_mask, &self.trav, map, goal, sight.as_ref()) {
            return false;
        }
        // The local policies only read cells nearer the goal than the agent (the ring ahead and
        // the descent path): the front can stop once the agent's cell is final.
        let opts = SolveOptions {
            stop_at: agent_rc.filter(|&(r, c)| r < map.rows && c < map.cols),
            ..SolveOptions::default()
        };
        let fmm_start = std::time::Instant::now();
        let _span = tracing::debug_span!("fmm", rows = map.rows, cols = map.cols).entered();
        // A solve from a goal cut off from the agent marches the goal's whole side of the map
        // before it can tell, and the fallback needs the agent's side besides: a flood from
        // the agent answers both first, for a fraction of a solve (`reach`).
        let cut_off = match (goal.approach_if_cut_off, opts.stop_at) {
            (true, Some(rc)) => self.cut_off(map, rc),
            _ => false,
        };
        let ok = (cut_off && self.approach_nearest_reachable(params, map, goal, &opts))
            || self.solve_from_goal_mask(map, &opts);
        self.replan_times = Some(ReplanTimes {
            total_ns: start.elapsed().as_nanos() as u64,
            fmm_ns: fmm_start.elapsed().as_nanos() as u64,
        });
        ok
    }

    /// Whether a solve from the goal cells would leave the agent's cell `agent` unreached: no
    /// path of traversible cells joins them. Leaves the agent's side of the map in `reach`
    /// when it is cut off.
    fn cut_off(&mut self, map: &MapView, agent: (usize, usize)) -> bool {
        if self.goal_mask.iter().fold(0u8, |a, &g| a | g) == 0 {
            // No goal cell: the solve reports that itself.
            return false;
        }
        let flood = self
            .reach
            .flood(&self.trav, map.rows, map.cols, agent, Some(&self.goal_mask));
        // The buffers are the map's size by construction; on a mismatch the solve decides.
        flood == Ok(Flood::Exhausted)
    }

    /// The goal is cut off from the agent (an object behind furniture that closed the way, a
    /// mis-mapped wall): heads for the cell the agent can reach that is nearest to the goal, so
    /// it moves and looks again instead of turning on the spot until the episode ends. The
    /// agent's side of the map is in `reach` (`cut_off`). False when there is no such cell.
    fn approach_nearest_reachable(
        &mut self,
        params: &NavParams,
        map: &MapView,
        goal: &GoalSpec,
        opts: &SolveOptions,
    ) -> bool {
        let sight = Self::sight(params, map);
        let reach = &self.reach;
        let Some((d2, r, c)) =
            nearest_reached(|r, c| reach.reached(r, c), map, goal, sight.as_ref())
        else {
            return false;
        };
        self.goal_mask.fill(0);
        self.goal_mask[r * map.cols + c] = 1;
        self.approaching = Some(d2.sqrt());
        tracing::debug!(
            row = r,
            col = c,
            off_m = d2.sqrt() * map.resolution_m,
            "goal unreachable; heading for the nearest reachable cell"
        );
        self.solve_from_goal_mask(map, opts)
    }

    /// The field from the goal cells in `goal_mask` over the traversible grid.
    fn solve_from_goal_mask(&mut self, map: &MapView, opts: &SolveOptions) -> bool {
        self.fmm
            .solve(
                &self.trav,
                map.rows,
                map.cols,
                Sources::Mask(&self.goal_mask),
                opts,
            )
            .is_ok()
    }

    /// What hides an object goal on this map, if the sight test is on and the map can tell.
    pub(crate) fn sight<'m>(params: &NavParams, map: &MapView<'m>) -> Option<Sight<'m>> {
        params
            .stop_in_sight
            .then(|| Sight::of(map, params.traversible.obstacle_threshold))
            .flatten()
    }
}
