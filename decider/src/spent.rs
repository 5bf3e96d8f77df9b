//! Exploration goals that exploring them did not clear, kept out of later picks on their floor.
//!
//! Three ways a frontier stays a frontier however often the robot goes there:
//! * it cannot be seen into from where the robot can stand (the tall end of a flight seen from
//!   below: the cells behind it are a floor up). The robot reaches it, leaves for another
//!   frontier, and the nearer one wins again: it walks to and fro between the two for the rest of
//!   the episode. Such a goal is spent the second time it is reached.
//! * the planner cannot get to it (a doorway its inflation closes that the decider's coarser
//!   reachability keeps open): the robot turns on the spot while the decider keeps picking it.
//!   Such a goal is spent after a whole re-plan window held without a forward step.
//! * the candidate selector saw it picked again and again with the robot next to it and
//!   switched to free exploration for a while; after that while, the same spot won again.
//!   Such a goal is spent when the selector switches.
//!
//! Candidates within `radius_m` of a spent goal on the same floor are dropped; if that would drop
//! them all, none are (the floor is then as explored as this robot can make it).

use crate::geom::Point2;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpentConfig {
    /// A goal counts as reached within this distance (the decider's re-pick distance).
    pub reached_m: f32,
    /// Times a goal is reached before it is spent.
    pub reaches: u32,
    /// Less movement than this over a re-plan window, holding the same goal, spends it
    /// (less than one forward step).
    pub min_move_m: f32,
    /// Candidates this near a spent goal are dropped; reaches this near count as the same goal.
    pub radius_m: f32,
}

impl Default for SpentConfig {
    fn default() -> Self {
        Self {
            reached_m: 0.6,
            reaches: 2,
            min_move_m: 0.15,
            radius_m: 1.0,
        }
    }
}

#[derive(Debug, Clone, Default)]
pub struct SpentGoals {
    /// `None`: nothing is ever spent (the switch for A/B runs).
    cfg: Option<SpentConfig>,
    /// (floor, goal, times reached).
    reached: Vec<(i32, Point2, u32)>,
    spent: Vec<(i32, Point2)>,
    /// The goal in force and where the agent was when it was (re)picked.
    held: Option<(i32, Point2, Point2)>,
}

impl SpentGoals {
    pub fn new(cfg: Option<SpentConfig>) -> Self {
        Self {
            cfg,
            ..Self::default()
        }
    }

    /// Before a re-pick: judge the goal in force by where the agent is now. Returns true when
    /// this spent it.
    pub fn review(&mut self, floor: i32, agent: Point2) -> bool {
        let (Some(cfg), Some((f, goal, at_pick))) = (self.cfg, self.held.take()) else {
            return false;
        };
        if f != floor || !goal.is_finite() || !agent.is_finite() {
            return false;
        }
        let r = cfg.radius_m;
        let spend = if goal.dist(agent) < cfg.reached_m {
            let n = match self
                .reached
                .iter_mut()
                .find(|(fl, p, _)| *fl == floor && p.dist(goal) < r)
            {
                Some(e) => {
                    e.2 += 1;
                    e.2
                }
                None => {
                    self.reached.push((floor, goal, 1));
                    1
                }
            };
            n >= cfg.reaches.max(1)
        } else {
            agent.dist(at_pick) < cfg.min_move_m
        };
        if spend && !self.is_spent(floor, goal) {
            self.spent.push((floor, goal));
        }
        spend
    }

    /// Spend `p` outright (the candidate selector found it picked again and again with the robot
    /// next to it).
    pub fn spend(&mut self, floor: i32, p: Point2) {
        if self.cfg.is_some() && p.is_finite() && !self.is_spent(floor, p) {
            self.spent.push((floor, p));
        }
    }

    /// After a re-pick: the goal now in force (`None`: no goal) and the agent's position.
    pub fn hold(&mut self, floor: i32, goal: Option<Point2>, agent: Point2) {
        self.held = goal.map(|g| (floor, g, agent));
    }

    pub fn is_spent(&self, floor: i32, p: Point2) -> bool {
        let r = self.cfg.map_or(0.0, |c| c.radius_m);
        self.spent.iter().any(|&(f, s)| f == floor && s.dist(p) < r)
    }

    /// Indices of `points` not spent on `floor`; all of them when every one is.
    pub fn keep(&self, floor: i32, points: impl Iterator<Item = Point2> + Clone) -> Vec<usize> {
        let fresh: Vec<usize> = points
            .clone()
            .enumerate()
            .filter(|(_, p)| !self.is_spent(floor, *p))
            .map(|(i, _)| i)
            .collect();
        if fresh.is_empty() {
            (0..points.count()).collect()
        } else {
            fresh
        }
    }

    pub fn spent_count(&self) -> usize {
        self.spent.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WEST: Point2 = Point2::new(1.5, 0.7);
    const EAST: Point2 = Point2::new(8.2, 1.2);

    #[test]
    fn a_goal_reached_twice_is_spent_on_its_floor_only() {
        let mut s = SpentGoals::new(Some(SpentConfig::default()));
        s.hold(0, Some(WEST), Point2::new(0.5, 1.9));
        assert!(
            !s.review(0, Point2::new(1.4, 0.9)),
            "first reach only looks"
        );
        s.hold(0, Some(EAST), Point2::new(1.4, 0.9));
        assert!(!s.review(0, Point2::new(3.3, 1.8)), "on its way east");
        // Back west, a few cells off the first goal: the same frontier.
        s.hold(0, Some(Point2::new(1.6, 0.8)), Point2::new(3.3, 1.8));
        assert!(s.review(0, Point2::new(1.5, 1.0)));
        assert!(s.is_spent(0, WEST) && !s.is_spent(1, WEST) && !s.is_spent(0, EAST));
        assert_eq!(s.keep(0, [WEST, EAST].into_iter()), vec![1]);
        assert_eq!(s.keep(1, [WEST, EAST].into_iter()), vec![0, 1]);
    }

    #[test]
    fn a_goal_held_without_a_forward_step_is_spent() {
        let mut s = SpentGoals::new(Some(SpentConfig::default()));
        let agent = Point2::new(4.27, 7.6);
        s.hold(0, Some(Point2::new(0.65, 8.15)), agent);
        // Ten steps of turning on the spot.
        assert!(s.review(0, Point2::new(4.28, 7.6)));
        // Moving towards it is progress, however slow.
        s.hold(0, Some(EAST), agent);
        assert!(!s.review(0, Point2::new(4.5, 7.5)));
        // No goal held, or another floor now: nothing to judge.
        s.hold(0, None, agent);
        assert!(!s.review(0, agent));
        s.hold(0, Some(EAST), agent);
        assert!(!s.review(1, agent));
        assert_eq!(s.spent_count(), 1);
    }

    #[test]
    fn when_every_candidate_is_spent_none_is_dropped() {
        let mut s = SpentGoals::new(Some(SpentConfig::default()));
        s.hold(0, Some(WEST), WEST);
        s.review(0, WEST);
        s.hold(0, Some(WEST), WEST);
        assert!(s.review(0, WEST));
        assert_eq!(s.keep(0, [WEST, WEST].into_iter()), vec![0, 1]);
    }

    #[test]
    fn switched_off_nothing_is_spent() {
        let mut s = SpentGoals::new(None);
        for _ in 0..3 {
            s.hold(0, Some(WEST), WEST);
            assert!(!s.review(0, WEST));
        }
        assert_eq!(s.keep(0, [WEST].into_iter()), vec![0]);
    }

    #[test]
    fn nan_positions_judge_nothing() {
        let mut s = SpentGoals::new(Some(SpentConfig::default()));
        s.hold(0, Some(WEST), Point2::new(f32::NAN, 0.0));
        assert!(!s.review(0, Point2::new(f32::NAN, 0.0)));
        assert_eq!(s.spent_count(), 0);
    }
}
