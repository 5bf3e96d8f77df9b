//! Inter-floor navigation: go to the stair entrance, climb or descend, arrive, explore again.
//!
//! Exploring -> GoingToStairs -> Climbing | Descending -> ArrivedNewFloor -> Exploring.
//! On entering the flight it asks the mapper to dilate the entrance behind the robot and mark it
//! as obstacle (so the new floor's frontier search does not send it straight back) and heads for
//! the far end. If reaching the flight takes longer than `timeout_steps` (longer while the
//! robot still gets nearer the entrance, see `progress_steps`), or the flight itself longer than
//! `climb_timeout_steps` once on it, it gives up, goes back to exploring and switches the stair
//! policy off for `cooldown_steps`. (MFNP counts one budget for both; the head of a
//! flight down is often on the far side of its well, and a long way round then used the budget
//! up with the robot on the stairs.)
//! Pure: the step index comes in with every update; every transition is an [`InterFloorEvent`].

use serde::{Deserialize, Serialize};

use crate::geom::Point2;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Direction {
    Up,
    Down,
}

/// One mapped flight of stairs, world coordinates of the current floor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StairRegion {
    pub direction: Direction,
    pub centroid: Point2,
    /// Where the flight starts on this floor.
    pub entrance: Point2,
    /// Where it ends on the other floor (as far as it was seen).
    pub far_end: Point2,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct InterFloorConfig {
    /// Give up a floor change not on the flight after this many steps (MFNP: 200) ...
    pub timeout_steps: u32,
    /// ... unless the robot came [`PROGRESS_M`] nearer the entrance within the last this many
    /// steps (0: a fixed budget); at twice `timeout_steps` it gives up all the same. A fixed
    /// budget ended walks round a stairwell to the head of its flight a few cells short (val
    /// 00092).
    pub progress_steps: u32,
    /// ... or this many steps after stepping onto it.
    pub climb_timeout_steps: u32,
    /// Stair policy disabled for this many steps after a timeout.
    pub cooldown_steps: u32,
    /// Stair policy disabled for this many steps after arriving, so the robot explores the new
    /// floor before it may leave again. PROVISIONAL.
    pub settle_steps: u32,
    /// Radius of the entrance blob to mark as obstacle, metres. PROVISIONAL.
    pub block_radius_m: f32,
}

impl Default for InterFloorConfig {
    fn default() -> Self {
        Self {
            timeout_steps: 200,
            progress_steps: 50,
            climb_timeout_steps: 100,
            cooldown_steps: 100,
            settle_steps: 50,
            block_radius_m: 0.6,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum FloorState {
    Exploring,
    GoingToStairs {
        since: u32,
        from_floor: i32,
        region: StairRegion,
    },
    Climbing {
        since: u32,
        from_floor: i32,
        region: StairRegion,
    },
    Descending {
        since: u32,
        from_floor: i32,
        region: StairRegion,
    },
    ArrivedNewFloor {
        floor: i32,
    },
}

/// What the planner should head for.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum FloorGoal {
    /// No inter-floor goal: use the exploration / target goal.
    Explore,
    StairEntrance(Point2),
    StairFarEnd(Point2),
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum EventKind {
    Started {
        direction: Direction,
        entrance: Point2,
    },
    /// Request to the mapper: dilate this spot by `radius_m` and mark it as obstacle.
    BlockEntrance {
        floor: i32,
        point: Point2,
        radius_m: f32,
    },
    EnteredStairs {
        direction: Direction,
    },
    ArrivedNewFloor {
        from: i32,
        to: i32,
    },
    ResumedExploring,
    TimedOut {
        elapsed: u32,
        cooldown_until: u32,
    },
    /// The floor changed without a planned floor change (slipped onto stairs, floor estimate).
    UnplannedFloorChange {
        from: i32,
        to: i32,
    },
    /// `request_floor_change` refused (already changing floor, or cool-down).
    Refused,
    /// The entrance chosen was reached with no way onto the flight there; the flight as mapped
    /// now is walked to at its own entrance instead.
    Redirected {
        entrance: Point2,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct InterFloorEvent {
    pub step: u32,
    pub kind: EventKind,
}

/// Getting this much nearer the entrance counts as progress (see `progress_steps`).
pub const PROGRESS_M: f32 = 0.3;

/// Per-step observation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloorObservation {
    pub step: u32,
    /// Floor index from the mapper / height estimate.
    pub floor: i32,
    pub on_stairs: bool,
    /// Where the robot is (world, this floor); progress towards the entrance is read off it.
    pub agent: Point2,
}

/// The nearest the robot has come to the entrance on the walk under way, and when it last got
/// [`PROGRESS_M`] nearer.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Approach {
    nearest_m: f32,
    since: u32,
}

#[derive(Debug, Clone)]
pub struct InterFloor {
    cfg: InterFloorConfig,
    state: FloorState,
    last_floor: Option<i32>,
    disabled_until: u32,
    events: Vec<InterFloorEvent>,
    /// The entrance of the floor change under way as first chosen.
    chosen_entrance: Option<Point2>,
    approach: Option<Approach>,
    /// The floor change under way was redirected once (never again: two flights could trade).
    redirected: bool,
}

impl InterFloor {
    pub fn new(cfg: InterFloorConfig) -> Self {
        Self {
            cfg,
            state: FloorState::Exploring,
            last_floor: None,
            disabled_until: 0,
            events: Vec::new(),
            chosen_entrance: None,
            approach: None,
            redirected: false,
        }
    }

    pub fn state(&self) -> FloorState {
        self.state
    }

    /// The stair policy may run (not during a floor change, a cool-down or settling).
    pub fn stair_policy_enabled(&self, step: u32) -> bool {
        matches!(self.state, FloorState::Exploring) && step >= self.disabled_until
    }

    /// Events since the last call, oldest first.
    pub fn drain_events(&mut self) -> Vec<InterFloorEvent> {
        std::mem::take(&mut self.events)
    }

    fn emit(&mut self, step: u32, kind: EventKind) {
        self.events.push(InterFloorEvent { step, kind });
    }

    /// The flight being walked to, as mapped now: replaces the region of the floor change under
    /// way when it is the same flight (same direction, entrance within `same_within_m` of the
    /// one chosen, so that small moves cannot add up to another flight) and the robot has not
    /// entered it yet. The flight was chosen when part of it was seen; the closer
    /// the robot gets, the better the map knows where its entry end is. Returns whether it did.
    pub fn refine_region(&mut self, region: StairRegion, same_within_m: f32) -> bool {
        let near_chosen = self
            .chosen_entrance
            .is_some_and(|e| region.entrance.dist(e) <= same_within_m);
        match self.walked_region(&region) {
            Some(current) if near_chosen => {
                *current = region;
                true
            }
            _ => false,
        }
    }

    /// The region of the walk to a flight under way, if `region` (finite) could replace it:
    /// the same direction, the robot not on the flight yet.
    fn walked_region(&mut self, region: &StairRegion) -> Option<&mut StairRegion> {
        let FloorState::GoingToStairs {
            region: ref mut current,
            ..
        } = self.state
        else {
            return None;
        };
        let finite = region.entrance.is_finite() && region.far_end.is_finite();
        (finite && region.direction == current.direction).then_some(current)
    }

    /// The flight as mapped now, when the entrance chosen was reached and a refinement was
    /// refused: a flight first seen as a few cells at its far end is read as entered there, and
    /// once more of it is seen its entrance is at the other end, metres away (val 00298: 170
    /// steps turning beside the stairwell's deep end until the walk timed out). Same direction,
    /// not on the flight yet, once per floor change. Returns whether it did.
    pub fn redirect_region(&mut self, step: u32, region: StairRegion) -> bool {
        if self.redirected {
            return false;
        }
        let Some(current) = self.walked_region(&region) else {
            return false;
        };
        *current = region;
        self.chosen_entrance = Some(region.entrance);
        self.approach = None;
        self.redirected = true;
        self.emit(
            step,
            EventKind::Redirected {
                entrance: region.entrance,
            },
        );
        true
    }

    /// Give up the walk to a flight now (the policy found it leads nowhere): as a timeout, with
    /// its cool-down. Only before the robot is on the flight. Returns whether it did.
    pub fn abandon(&mut self, step: u32) -> bool {
        let FloorState::GoingToStairs { since, .. } = self.state else {
            return false;
        };
        self.timed_out(step, since, 0)
    }

    /// The stair policy decided to change floor using `region`. Returns false (and emits
    /// `Refused`) when not exploring, in a cool-down, or the region is not finite.
    pub fn request_floor_change(&mut self, step: u32, floor: i32, region: StairRegion) -> bool {
        let finite = region.entrance.is_finite() && region.far_end.is_finite();
        if !self.stair_policy_enabled(step) || !finite {
            self.emit(step, EventKind::Refused);
            return false;
        }
        self.state = FloorState::GoingToStairs {
            since: step,
            from_floor: floor,
            region,
        };
        self.chosen_entrance = Some(region.entrance);
        self.approach = None;
        self.redirected = false;
        self.emit(
            step,
            EventKind::Started {
                direction: region.direction,
                entrance: region.entrance,
            },
        );
        true
    }

    /// Advance one step; returns the goal for the planner.
    pub fn update(&mut self, obs: FloorObservation) -> FloorGoal {
        let step = obs.step;
        let prev_floor = self.last_floor.replace(obs.floor);
        match self.state {
            FloorState::Exploring => {
                if let Some(pf) = prev_floor.filter(|&pf| pf != obs.floor) {
                    self.emit(
                        step,
                        EventKind::UnplannedFloorChange {
                            from: pf,
                            to: obs.floor,
                        },
                    );
                }
                FloorGoal::Explore
            }
            FloorState::ArrivedNewFloor { .. } => {
                self.state = FloorState::Exploring;
                self.emit(step, EventKind::ResumedExploring);
                FloorGoal::Explore
            }
            FloorState::GoingToStairs {
                since,
                from_floor,
                region,
            } => {
                let progressing = self.progressing(step, since, obs.agent.dist(region.entrance));
                let budget = if progressing {
                    self.cfg.timeout_steps.saturating_mul(2)
                } else {
                    self.cfg.timeout_steps
                };
                if self.timed_out(step, since, budget) {
                    return FloorGoal::Explore;
                }
                if obs.on_stairs {
                    // The flight gets a budget of its own from here.
                    let since = step;
                    self.state = match region.direction {
                        Direction::Up => FloorState::Climbing {
                            since,
                            from_floor,
                            region,
                        },
                        Direction::Down => FloorState::Descending {
                            since,
                            from_floor,
                            region,
                        },
                    };
                    self.emit(
                        step,
                        EventKind::EnteredStairs {
                            direction: region.direction,
                        },
                    );
                    self.emit(
                        step,
                        EventKind::BlockEntrance {
                            floor: from_floor,
                            point: region.entrance,
                            radius_m: self.cfg.block_radius_m,
                        },
                    );
                    return FloorGoal::StairFarEnd(region.far_end);
                }
                FloorGoal::StairEntrance(region.entrance)
            }
            FloorState::Climbing {
                since,
                from_floor,
                region,
            }
            | FloorState::Descending {
                since,
                from_floor,
                region,
            } => {
                if self.timed_out(step, since, self.cfg.climb_timeout_steps) {
                    return FloorGoal::Explore;
                }
                if obs.floor != from_floor && !obs.on_stairs {
                    self.state = FloorState::ArrivedNewFloor { floor: obs.floor };
                    self.disabled_until = step.saturating_add(self.cfg.settle_steps);
                    self.emit(
                        step,
                        EventKind::ArrivedNewFloor {
                            from: from_floor,
                            to: obs.floor,
                        },
                    );
                    return FloorGoal::Explore;
                }
                FloorGoal::StairFarEnd(region.far_end)
            }
        }
    }

    /// Whether the walk to the entrance, started at `start`, got [`PROGRESS_M`] nearer within
    /// the last `progress_steps` steps (a NaN distance is no progress).
    fn progressing(&mut self, step: u32, start: u32, dist_m: f32) -> bool {
        if self.cfg.progress_steps == 0 || !dist_m.is_finite() {
            return false;
        }
        let a = self.approach.get_or_insert(Approach {
            nearest_m: dist_m,
            since: start,
        });
        if dist_m <= a.nearest_m - PROGRESS_M {
            *a = Approach {
                nearest_m: dist_m,
                since: step,
            };
        }
        step.saturating_sub(a.since) < self.cfg.progress_steps
    }

    fn timed_out(&mut self, step: u32, since: u32, budget: u32) -> bool {
        let elapsed = step.saturating_sub(since);
        if elapsed < budget {
            return false;
        }
        let cooldown_until = step.saturating_add(self.cfg.cooldown_steps);
        self.disabled_until = cooldown_until;
        self.state = FloorState::Exploring;
        self.emit(
            step,
            EventKind::TimedOut {
                elapsed,
                cooldown_until,
            },
        );
        true
    }
}
