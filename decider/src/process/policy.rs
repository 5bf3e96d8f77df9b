//! One decision per map update: the MFNP policy put together. Pure: the map, the summary, the
//! pose and the step come in; the goal for the planner and the policy events go out. LLM/VLM
//! answers come in through [`Policy::set_llm_floor_p`], [`Policy::set_llm_pick`] and
//! [`Policy::vlm_answer`] whenever they arrive; the policy never waits for them.

use mfnp_planner::frontier::{frontier_candidates_in, FrontierGrid, FrontierScratch};
use mfnp_shared::category;
use mfnp_shared::msg::{
    EventKind, MapSummary, GOAL_EXPLORE, GOAL_NONE, GOAL_OBJECT, GOAL_STAIRS_ENTRY,
};

use super::map_features::{mapped_flights, region_among, surroundings, target_cells, MapWindow};
pub use super::policy_config::PolicyConfig;
use super::policy_config::ENTRANCE_RADIUS_M;
use super::stair_lead::StairLeads;
use super::way;
use crate::candidates::{Candidate, CandidateSelector, LlmPick, Selection};
use crate::inter_floor::{Direction, FloorObservation, FloorState, InterFloor};
use crate::look_around::LookAround;
use crate::spent::SpentGoals;
use crate::stair_policy::{CategorySet, Gate, PSource, StairInputs};
use crate::target::{TargetDetector, TargetEvent, TargetEvidence, TargetState};
use crate::turn_cost::TurnCost;
use crate::Point2;

mod floor_change;

pub struct StepInput<'a> {
    pub episode_id: u32,
    pub step: u32,
    pub target: u8,
    pub map: MapWindow<'a>,
    pub summary: &'a MapSummary,
    pub floor: i32,
    /// Height of this floor's walking surface (the map header's `floor_z`).
    pub floor_z: f32,
    pub agent: Point2,
    /// Heading, radians (the map header's `agent_yaw`).
    pub agent_yaw: f32,
    pub on_stairs: bool,
}

/// The goal as the planner gets it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GoalOut {
    pub kind: u8,
    pub point: Point2,
    pub radius_m: f32,
    pub stop_at_goal: bool,
    pub block: Option<(Point2, f32)>,
    pub epoch: u32,
}

impl GoalOut {
    /// No place to go: the planner turns in place and looks.
    fn turn_in_place(agent: Point2) -> Self {
        GoalOut {
            kind: GOAL_NONE,
            point: agent,
            radius_m: 0.0,
            stop_at_goal: false,
            block: None,
            epoch: 0,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct EventOut {
    pub kind: EventKind,
    pub values: [f32; 8],
    pub text: String,
}

pub struct StepOutput {
    pub goal: GoalOut,
    pub events: Vec<EventOut>,
    /// The target detector wants the VLM to look at the current frame.
    pub vlm_check: Option<u64>,
    /// Candidates eligible for an LLM ranking, with the set id to tag the answer.
    pub llm_candidates: Option<(u64, Vec<Candidate>)>,
    /// Camera tilt wanted, whole 30-degree tilts (negative down).
    pub camera_tilt: i8,
}

pub struct Policy {
    cfg: PolicyConfig,
    detector: TargetDetector,
    inter: InterFloor,
    selector: CandidateSelector,
    /// Exploration goals that going there did not clear.
    spent: SpentGoals,
    /// The stair decision wants another floor and no flight is mapped here: frontiers are ranked
    /// for finding stairs, not the target.
    seek_stairs: bool,
    /// Stair cells seen but not a flight, walked to while seeking stairs.
    leads: StairLeads,
    scratch: FrontierScratch,
    episode: u32,
    explore_goal: Option<Point2>,
    goal_step: u32,
    epoch: u32,
    last_goal: Option<(u8, Point2)>,
    set_id: u64,
    llm_pick: Option<LlmPick>,
    llm_floor_p: Option<f32>,
    /// The entrance just taken, kept off while on the flight: (floor, point, radius).
    block: Option<(i32, Point2, f32)>,
    at_entrance: bool,
    traverse_goal: Option<Point2>,
    flight: Option<(Point2, Point2)>,
    /// The flight being climbed, (foot, head), from the moment the robot is on it.
    climbing: Option<(Point2, Point2)>,
    /// Over the flight just climbed, kept off on the floor it leads to: (floor, point, radius).
    void: Option<(i32, Point2, f32)>,
    /// Walking-surface heights of the floors visited this episode.
    visited_z: Vec<f32>,
    /// How long the last frontier candidate extraction took (for the profiler).
    frontier_ns: Option<u64>,
    /// The turn on the spot at the start and on each new floor.
    look: LookAround,
    /// Camera tilt for the goals, whole tilts: down while the way wanted is down.
    tilt: i8,
}

/// The object categories the mapper has seen on the current floor.
pub fn seen_on_floor(summary: &MapSummary) -> CategorySet {
    CategorySet::from_ids(
        (0..category::NUM_OBJECTS as u8)
            .map(|k| category::OBJECT_BASE + k)
            .filter(|&id| {
                summary
                    .category_cells
                    .get(id as usize)
                    .is_some_and(|&n| n > 0)
            }),
    )
}

fn event(kind: EventKind, values: &[f32], text: impl Into<String>) -> EventOut {
    let mut v = [0.0; 8];
    for (d, s) in v.iter_mut().zip(values) {
        *d = *s;
    }
    EventOut {
        kind,
        values: v,
        text: text.into(),
    }
}

impl Policy {
    pub fn new(cfg: PolicyConfig) -> Self {
        let look = LookAround::new(cfg.look_around_deg);
        Self {
            detector: TargetDetector::new(cfg.target.clone()),
            inter: InterFloor::new(cfg.inter.clone()),
            selector: CandidateSelector::new(cfg.selector.clone()),
            spent: SpentGoals::new(cfg.spent),
            seek_stairs: false,
            leads: StairLeads::new(cfg.stair_foot_leads),
            scratch: FrontierScratch::default(),
            cfg,
            episode: u32::MAX,
            explore_goal: None,
            goal_step: 0,
            epoch: 0,
            last_goal: None,
            set_id: 0,
            llm_pick: None,
            llm_floor_p: None,
            block: None,
            at_entrance: false,
            traverse_goal: None,
            flight: None,
            climbing: None,
            void: None,
            visited_z: Vec::new(),
            frontier_ns: None,
            look,
            tilt: 0,
        }
    }

    /// The duration of the frontier extraction since the last call, if one ran.
    pub fn take_frontier_ns(&mut self) -> Option<u64> {
        self.frontier_ns.take()
    }

    fn reset(&mut self, episode: u32) {
        let cfg = self.cfg.clone();
        *self = Self::new(cfg);
        self.episode = episode;
        self.look.start();
    }

    pub fn set_llm_pick(&mut self, pick: LlmPick) {
        self.llm_pick = Some(pick);
    }

    pub fn set_llm_floor_p(&mut self, p: f32) {
        self.llm_floor_p = Some(p.clamp(0.0, 1.0));
    }

    pub fn vlm_answer(&mut self, step: u32, check_id: u64, p_vlm: f32) -> bool {
        self.detector.vlm_answer(step, check_id, p_vlm)
    }

    pub fn step(&mut self, inp: &StepInput) -> StepOutput {
        if inp.episode_id != self.episode {
            self.reset(inp.episode_id);
        }
        let mut events = Vec::new();
        let mut vlm_check = None;
        let mut llm_candidates = None;
        let step = inp.step;

        // 1. The target, confirmed by the VLM where one is configured.
        let detector = &self.detector;
        let evidence = target_cells(
            &inp.map,
            inp.target,
            self.cfg.min_points,
            self.cfg.label_share,
            inp.agent,
            |p| detector.is_suppressed(p),
        )
        .map(|t| TargetEvidence {
            cells: t.cells,
            point: t.nearest,
            p_seg: t.share,
        });
        self.detector.watch_progress(step, inp.agent);
        self.detector.update(step, evidence);
        for ev in self.detector.drain_events() {
            match ev {
                TargetEvent::RequestVlmCheck {
                    check_id, point, ..
                } => {
                    vlm_check = Some(check_id);
                    events.push(event(
                        EventKind::TargetDetected,
                        &[point.x, point.y],
                        category::name(inp.target),
                    ));
                }
                TargetEvent::Confirmed {
                    point, c, p_vlm, ..
                } => events.push(event(
                    EventKind::TargetConfirmed,
                    &[point.x, point.y, c, p_vlm.unwrap_or(-1.0)],
                    category::name(inp.target),
                )),
                TargetEvent::Rejected {
                    point, c, p_vlm, ..
                } => events.push(event(
                    EventKind::TargetRejected,
                    &[point.x, point.y, c, p_vlm.unwrap_or(-1.0)],
                    category::name(inp.target),
                )),
                TargetEvent::Abandoned {
                    point, distance_m, ..
                } => events.push(event(
                    EventKind::TargetAbandoned,
                    &[point.x, point.y, distance_m],
                    category::name(inp.target),
                )),
            }
        }
        // On a flight, the flight is finished first: off the stairs the planner keeps off them,
        // and the new floor's map barely starts at the flight's end (val 00162: a sofa seen from
        // the flight down, 150 steps turning on it until the descent timed out).
        let on_flight = matches!(
            self.inter.state(),
            FloorState::Climbing { .. } | FloorState::Descending { .. }
        );
        if let (TargetState::Confirmed { point, .. }, false) = (self.detector.state(), on_flight) {
            let goal = GoalOut {
                kind: GOAL_OBJECT,
                point,
                radius_m: self.cfg.object_radius_m,
                stop_at_goal: true,
                block: self.void_on(inp.floor),
                epoch: 0,
            };
            return self.finish(goal, events, vlm_check, llm_candidates);
        }

        // 2. Between floors: the inter-floor state machine owns the goal.
        let floor_goal = self.inter.update(FloorObservation {
            step,
            floor: inp.floor,
            on_stairs: inp.on_stairs,
            agent: inp.agent,
        });
        self.drain_floor_events(&mut events);
        if inp.floor_z.is_finite() && !self.visited_z.iter().any(|z| (z - inp.floor_z).abs() < 1.0)
        {
            self.visited_z.push(inp.floor_z);
        }
        let seen = seen_on_floor(inp.summary);
        let found = mapped_flights(&inp.map, self.cfg.min_points);
        let has = |d: Direction| found.iter().flatten().any(|f| f.direction == d);
        let top_floor = has(Direction::Down) && !has(Direction::Up);
        let on_the_way = match self.inter.state() {
            FloorState::GoingToStairs { region, .. } => Some(region.direction),
            _ => None,
        };
        // The floor prior is part of the LLM term (off in the `mfnp-no-llm` ablation).
        let usual = self
            .cfg
            .stair
            .terms
            .llm
            .then(|| {
                self.cfg
                    .usual_floors
                    .way_to_usual_floor(inp.target, seen, top_floor)
            })
            .flatten();
        let way = way::choose(
            on_the_way,
            way::unvisited_direction(&self.visited_z, inp.floor_z),
            usual,
        );
        let glance = way::glancing(step, self.cfg.seek_glance);
        let for_flight = (self.seek_stairs && self.cfg.tilt_seeking_mounted_high && !glance)
            || on_the_way == Some(Direction::Down);
        self.tilt = way::camera_tilt(way, for_flight, inp.target, self.cfg.down_tilt);
        let region = region_among(
            &inp.map,
            found.as_deref(),
            self.cfg.min_points,
            inp.agent,
            inp.floor,
            way,
        );
        if let Some(goal) = self.floor_change_goal(floor_goal, region, inp) {
            return self.finish(goal, events, vlm_check, llm_candidates);
        }

        // 3. A turn on the spot first, so the first frontiers are picked from all around.
        if self.look.update(inp.agent_yaw) {
            // Turning on the spot by choice: the goal held before is not judged by this window.
            self.spent.hold(inp.floor, None, inp.agent);
            let goal = GoalOut::turn_in_place(inp.agent);
            return self.finish(goal, events, vlm_check, llm_candidates);
        }

        // 4. The stair decision (MFNP's N), only with stairs mapped on this floor.
        let seeking = self.seek_stairs;
        self.seek_stairs = false;
        if self.cfg.stair_policy && self.inter.stair_policy_enabled(step) {
            let (p_llm, p_source) = match self.llm_floor_p {
                Some(p) => (p, PSource::Llm),
                None => (
                    self.cfg
                        .usual_floors
                        .floor_change_p(inp.target, seen, top_floor),
                    PSource::Prior,
                ),
            };
            let inputs = StairInputs {
                step,
                stairs_mapped: region.is_some(),
                enabled: true,
                seen_on_floor: seen,
                explored_growth: Some(inp.summary.explored_growth.clamp(0.0, 1.0)),
                p_llm,
                p_source,
            };
            let decision = self.cfg.stair.evaluate(&inputs);
            // Would the decision fire if there were stairs? Then finding them is the job now.
            self.seek_stairs = self.cfg.seek_stairs
                && decision.gate == Gate::NoStairs
                && self
                    .cfg
                    .stair
                    .evaluate(&StairInputs {
                        stairs_mapped: true,
                        ..inputs
                    })
                    .change_floor;
            if self.seek_stairs != seeking {
                tracing::debug!(
                    step,
                    floor = inp.floor,
                    seek = self.seek_stairs,
                    n = decision.terms.n,
                    "stair search"
                );
            }
            if step.is_multiple_of(10) {
                let t = &decision.terms;
                tracing::debug!(step, gate = ?decision.gate, n = t.n, f_t = t.f_t, objects = t.objects_seen, e_t = t.e_t, p = t.p_llm, "stair check");
            }
            if decision.change_floor {
                let t = &decision.terms;
                let c = t.contributions;
                events.push(event(
                    EventKind::StairDecision,
                    &[t.n, c[0], c[1], c[2], c[3], t.threshold, t.f_t, t.e_t],
                    format!(
                        "N={:.3} objects {}/{} P={:.2} {:?}",
                        t.n, t.objects_seen, t.objects_total, t.p_llm, t.p_source
                    ),
                ));
                if let Some(r) = region {
                    if self.inter.request_floor_change(step, inp.floor, r) {
                        self.drain_floor_events(&mut events);
                        let goal = GoalOut {
                            kind: GOAL_STAIRS_ENTRY,
                            point: r.entrance,
                            radius_m: ENTRANCE_RADIUS_M,
                            stop_at_goal: false,
                            block: None,
                            epoch: 0,
                        };
                        return self.finish(goal, events, vlm_check, llm_candidates);
                    }
                    self.drain_floor_events(&mut events);
                }
            }
        }

        // 5. Exploration: frontier candidates, > 90 % explored excluded, LLM or prior ranking.
        let due = self.explore_goal.is_none_or(|g| g.dist(inp.agent) < 0.6)
            || step.saturating_sub(self.goal_step) >= self.cfg.replan_every
            || (self.seek_stairs && !seeking)
            || self.leads.reached(inp.floor, inp.agent);
        if due {
            if let Some(lead) = self.leads.review(inp.floor, inp.agent) {
                tracing::debug!(step, floor = inp.floor, ?lead, "stair lead spent");
            }
            if self.spent.review(inp.floor, inp.agent) {
                tracing::debug!(step, floor = inp.floor, goal = ?self.explore_goal, "exploration goal spent");
            }
            let lead = if self.seek_stairs && self.cfg.stair_leads {
                self.leads.pick(
                    &inp.map,
                    found.as_deref().unwrap_or(&[]),
                    self.cfg.min_points,
                    inp.floor,
                    inp.agent,
                )
            } else {
                None
            };
            if let Some(p) = lead {
                tracing::debug!(step, floor = inp.floor, lead = ?p, "walking to stairs seen");
                self.explore_goal = Some(p);
                // The lead is judged by its own rules, not as a frontier.
                self.spent.hold(inp.floor, None, inp.agent);
            } else {
                self.explore_goal = self.pick_frontier(inp, &mut llm_candidates);
                self.spent.hold(inp.floor, self.explore_goal, inp.agent);
            }
            self.goal_step = step;
        }
        let goal = match self.explore_goal {
            Some(p) => GoalOut {
                kind: GOAL_EXPLORE,
                point: p,
                radius_m: self.cfg.explore_radius_m,
                stop_at_goal: false,
                block: self.void_on(inp.floor),
                epoch: 0,
            },
            None => GoalOut::turn_in_place(inp.agent),
        };
        self.finish(goal, events, vlm_check, llm_candidates)
    }

    fn pick_frontier(
        &mut self,
        inp: &StepInput,
        llm_out: &mut Option<(u64, Vec<Candidate>)>,
    ) -> Option<Point2> {
        let w = &inp.map;
        let agent = w.cell(inp.agent)?;
        let started = std::time::Instant::now();
        let span = tracing::debug_span!("frontier_candidates", step = inp.step).entered();
        // The planner keeps off the stairs; a frontier only reached over them is out of reach.
        // Not while stairs are sought: the way onto a flight is found by the frontiers beside it.
        let grid = FrontierGrid {
            obstacle: w.plane(0),
            explored: w.plane(1),
            avoid: w
                .channel_of(category::STAIRS)
                .filter(|_| !self.seek_stairs)
                .map(|ch| w.plane(ch)),
            rows: w.rows,
            cols: w.cols,
        };
        let res = frontier_candidates_in(&grid, agent, &self.cfg.frontier, &mut self.scratch);
        drop(span);
        self.frontier_ns = Some(started.elapsed().as_nanos() as u64);
        let res = match res {
            Ok(r) => r,
            Err(e) => {
                tracing::debug!(step = inp.step, error = %e, "no frontier extraction");
                return None;
            }
        };
        tracing::debug!(
            step = inp.step,
            floor = inp.floor,
            candidates = res.candidates.len(),
            frontier_cells = res.frontier_cells,
            components = res.components,
            dropped_small = res.dropped_small,
            dropped_unreachable = res.dropped_unreachable,
            "frontiers"
        );
        super::frontier_dump::write(inp, agent, &self.scratch.frontier, &res);
        let keep = self.spent.keep(
            inp.floor,
            res.candidates.iter().map(|c| w.world(c.row, c.col)),
        );
        // A frontier over the flight just climbed is no place to go (the planner keeps off it).
        let void = self.void_on(inp.floor);
        let turn_cost = TurnCost {
            m_per_rad: self.cfg.frontier_turn_m_per_rad,
            alpha: self.cfg.frontier.alpha,
            lead_cells: 1.0 / inp.map.resolution_m,
            yaw: inp.agent_yaw,
            agent,
        };
        let mut cands: Vec<Candidate> = keep
            .into_iter()
            .map(|i| (i, &res.candidates[i]))
            .filter(|(_, c)| void.is_none_or(|(p, r)| w.world(c.row, c.col).dist(p) >= r))
            .map(|(i, c)| {
                let (objects, explored_fraction) = surroundings(
                    w,
                    c.row,
                    c.col,
                    self.cfg.surroundings_half,
                    self.cfg.min_points,
                    self.seek_stairs,
                );
                Candidate {
                    id: i as u32,
                    point: w.world(c.row, c.col),
                    score: c.score - turn_cost.score_loss((c.row, c.col), &self.scratch.fmm),
                    objects,
                    explored_fraction,
                }
            })
            .collect();
        // Best first, as the extraction ranked them before the turns were counted.
        cands.sort_by(|a, b| b.score.total_cmp(&a.score));
        self.set_id += 1;
        // The LLM is asked where the target is; while seeking stairs its answer is beside the point.
        let pick = self.llm_pick.take().filter(|_| !self.seek_stairs);
        let wanted = if self.seek_stairs {
            category::STAIRS
        } else {
            inp.target
        };
        let triggers = self.selector.free_explore_triggers;
        let sel = self
            .selector
            .select(inp.step, inp.agent, wanted, self.set_id, &cands, pick);
        if self.selector.free_explore_triggers > triggers {
            if let Some(p) = self.selector.stuck_at() {
                self.spent.spend(inp.floor, p);
            }
        }
        let best_by_score = cands.first().map(|c| c.point);
        if !cands.is_empty() && !self.seek_stairs {
            *llm_out = Some((self.set_id, cands));
        }
        match sel {
            Selection::Candidate { point, .. } => Some(point),
            Selection::FreeExplore { point, .. } => point,
            // Every candidate's surroundings are mostly explored: the exclusion is meant to pick
            // the next best, not to stop exploring, so take the best by score.
            Selection::None => best_by_score,
        }
    }

    fn finish(
        &mut self,
        mut goal: GoalOut,
        events: Vec<EventOut>,
        vlm_check: Option<u64>,
        llm_candidates: Option<(u64, Vec<Candidate>)>,
    ) -> StepOutput {
        let key = (goal.kind, goal.point);
        let mut events = events;
        if self
            .last_goal
            .is_none_or(|(k, p)| k != key.0 || p.dist(key.1) > 0.3)
        {
            self.epoch += 1;
            self.last_goal = Some(key);
            events.push(event(
                EventKind::GoalChanged,
                &[goal.kind as f32, goal.point.x, goal.point.y],
                "",
            ));
        }
        goal.epoch = self.epoch;
        StepOutput {
            goal,
            events,
            vlm_check,
            llm_candidates,
            camera_tilt: self.tilt,
        }
    }
}
