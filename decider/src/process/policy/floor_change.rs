//! The policy between floors: the goal while the inter-floor state machine owns it (a flight's
//! entrance, then along the flight), the state machine's events, and what a climb leaves behind
//! (the void over the flight just climbed).

use mfnp_shared::msg::{EventKind, GOAL_STAIRS_ENTRY, GOAL_STAIRS_TRAVERSE};

use super::{event, EventOut, GoalOut, Policy, StepInput};
use crate::inter_floor::{FloorGoal, FloorState, StairRegion};
use crate::process::policy_config::ENTRANCE_RADIUS_M;
use crate::process::stair_void::void_behind;
use crate::Point2;

/// A flight mapped now is the one being walked to if its entrance moved less than this.
const REFINE_WITHIN_M: f32 = 1.5;

impl Policy {
    /// The goal while a floor change is under way; `None` once exploring (the change's state is
    /// then cleared). `region` is the flight as mapped now, for the way chosen.
    pub(super) fn floor_change_goal(
        &mut self,
        floor_goal: FloorGoal,
        region: Option<StairRegion>,
        inp: &StepInput,
    ) -> Option<GoalOut> {
        match floor_goal {
            FloorGoal::StairEntrance(mut p) => {
                let reach = self.cfg.entrance_reached_m;
                // The entrance as mapped now (it was chosen with part of the flight seen).
                if let Some(r) = region.filter(|_| !self.at_entrance) {
                    if self.inter.refine_region(r, REFINE_WITHIN_M)
                        || (p.dist(inp.agent) < reach
                            && r.entrance.dist(inp.agent) >= reach
                            && self.inter.redirect_region(inp.step, r))
                    {
                        p = r.entrance;
                    }
                }
                // At the flight's entrance (its foot going up, its head going down): walk along
                // it (the state machine follows once the robot reports being on the stairs).
                if p.dist(inp.agent) < reach {
                    self.at_entrance = true;
                }
                if self.at_entrance && region.is_some() {
                    // At the entrance the map shows the most of the flight: keep its axis.
                    self.flight = region.map(|r| (r.entrance, r.far_end));
                }
                let (kind, point) = match (self.at_entrance, region) {
                    (true, Some(r)) => (GOAL_STAIRS_TRAVERSE, r.far_end),
                    _ => (GOAL_STAIRS_ENTRY, p),
                };
                // The far end as mapped now within reach, and still not on the stairs: this
                // reading of the flight leads nowhere (val 00196: 140 steps turning beside it
                // until the walk timed out). Give the change up now, as a timeout would.
                if kind == GOAL_STAIRS_TRAVERSE
                    && !inp.on_stairs
                    && point.dist(inp.agent) < reach
                    && self.inter.abandon(inp.step)
                {
                    tracing::debug!(step = inp.step, far_end = ?point, "flight's far end reached off the stairs");
                    self.clear_floor_change();
                    return None;
                }
                let goal = GoalOut {
                    kind,
                    point,
                    radius_m: ENTRANCE_RADIUS_M,
                    stop_at_goal: false,
                    block: None,
                    epoch: 0,
                };
                return Some(goal);
            }
            FloorGoal::StairFarEnd(p) => {
                // Keep to the flight's axis as first mapped (the new floor's map knows little of
                // it yet); past the far end while still on the stairs, keep walking along it.
                let (e, f) = self.walked_flight().unwrap_or((inp.agent, p));
                let len = e.dist(f).max(1e-3);
                let (ux, uy) = ((f.x - e.x) / len, (f.y - e.y) / len);
                let mut goal_point = self.traverse_goal.unwrap_or(f);
                if inp.on_stairs && goal_point.dist(inp.agent) < 0.6 {
                    goal_point = Point2::new(goal_point.x + ux * 0.5, goal_point.y + uy * 0.5);
                }
                self.traverse_goal = Some(goal_point);
                let goal = GoalOut {
                    kind: GOAL_STAIRS_TRAVERSE,
                    point: goal_point,
                    radius_m: 0.3,
                    stop_at_goal: false,
                    // Only in the map of the floor it is on: where a flight ends on the floor
                    // above can be right over the entrance below (an entry end told wrong).
                    block: self
                        .block
                        .filter(|b| b.0 == inp.floor)
                        .map(|(_, p, r)| (p, r)),
                    epoch: 0,
                };
                return Some(goal);
            }
            FloorGoal::Explore => self.clear_floor_change(),
        }
        None
    }

    /// Forget the floor change's walk (exploring again).
    fn clear_floor_change(&mut self) {
        self.block = None;
        self.at_entrance = false;
        self.traverse_goal = None;
        self.flight = None;
    }

    pub(super) fn drain_floor_events(&mut self, events: &mut Vec<EventOut>) {
        use crate::inter_floor::EventKind as K;
        for ev in self.inter.drain_events() {
            match ev.kind {
                // Only the flight of this climb: a timed-out climb or a descent leaves none.
                K::EnteredStairs { .. } | K::TimedOut { .. } => {
                    self.climbing = matches!(self.inter.state(), FloorState::Climbing { .. })
                        .then(|| self.walked_flight())
                        .flatten();
                }
                K::ArrivedNewFloor { to, .. } => {
                    self.void = self
                        .climbing
                        .take()
                        .and_then(|(foot, head)| void_behind(foot, head))
                        .map(|(p, r)| (to, p, r));
                    let void = self.void;
                    tracing::debug!(step = ev.step, ?void, "kept off over the flight climbed");
                }
                K::BlockEntrance {
                    floor,
                    point,
                    radius_m,
                } => self.block = Some((floor, point, radius_m)),
                K::ResumedExploring if self.cfg.look_on_new_floor => self.look.start(),
                _ => {}
            }
            events.push(event(
                EventKind::InterFloorTransition,
                &[ev.step as f32],
                format!("{:?}", ev.kind),
            ));
        }
    }

    /// The flight being walked, (entrance, far end): its axis as mapped at the entrance, else
    /// the one the floor change was started with.
    pub(super) fn walked_flight(&self) -> Option<(Point2, Point2)> {
        self.flight.or(match self.inter.state() {
            FloorState::Climbing { region, .. } | FloorState::Descending { region, .. } => {
                Some((region.entrance, region.far_end))
            }
            _ => None,
        })
    }

    /// The void over the flight climbed to `floor`, as a goal's block.
    pub(super) fn void_on(&self, floor: i32) -> Option<(Point2, f32)> {
        self.void.filter(|v| v.0 == floor).map(|(_, p, r)| (p, r))
    }
}
