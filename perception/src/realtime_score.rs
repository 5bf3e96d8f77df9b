//! Scoring a real-time simulated episode (`sim.realtime_scored`) as a lockstep one is scored:
//! the path is the emulated dog's displacement summed frame by frame, the STOP is the planner
//! standing at the target (`CMD_FLAG_AT_TARGET`), and the budget is the lockstep one, counted in
//! decision steps of `task.realtime_step_ms`.

use mfnp_sim::consts::MAX_STEPS;
use mfnp_sim::{score, AgentState, Episode, EpisodeResult, GoalEnv, Tally, World};

pub struct RealtimeScore {
    goals: GoalEnv,
    tally: Tally,
    last: AgentState,
    collisions_seen: u64,
}

impl RealtimeScore {
    /// `start`: the dog as the emulator placed it.
    pub fn new(world: &World, ep: &Episode, start: AgentState) -> Self {
        let goals = GoalEnv::new(world, ep.category_id);
        let tally = Tally {
            start_dtg: goals.dtg(world, &start),
            ..Tally::default()
        };
        Self {
            goals,
            tally,
            last: start,
            collisions_seen: 0,
        }
    }

    /// The dog when the frame of decision step `step` was taken; `collisions`: the emulator's
    /// running count of ticks in which a wall held it.
    pub fn observe(&mut self, s: AgentState, step: u32, collisions: u64) {
        let (dx, dy, dz) = (s.x - self.last.x, s.y - self.last.y, s.z - self.last.z);
        self.tally.path_length += (dx * dx + dy * dy + dz * dz).sqrt();
        self.tally.floor_changes += usize::from(s.floor != self.last.floor);
        // Lockstep counts the steps that collided; the nearest thing here is the frames in
        // which the dog was held.
        self.tally.collisions += usize::from(collisions > self.collisions_seen);
        self.collisions_seen = collisions;
        self.tally.steps = step as usize;
        self.last = s;
    }

    /// The planner stands at the target: the episode's STOP.
    pub fn stop(&mut self) {
        self.tally.stopped = true;
    }

    /// Stopped, or a step past the budget has begun.
    pub fn is_over(&self) -> bool {
        self.tally.stopped || self.tally.steps > MAX_STEPS
    }

    pub fn result(&self, world: &World, ep: &Episode) -> EpisodeResult {
        let t = Tally {
            steps: self.tally.steps.min(MAX_STEPS),
            ..self.tally
        };
        score(world, &self.goals, ep, &self.last, &t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn episode() -> (World, Episode) {
        let set = mfnp_sim::episode::named_set("val-mini").expect("val-mini exists");
        let ep = set.episodes[0].clone();
        (World::generate(ep.building_seed), ep)
    }

    #[test]
    fn the_path_is_the_summed_motion_and_the_budget_ends_it() {
        let (world, ep) = episode();
        let mut score = RealtimeScore::new(&world, &ep, ep.start);
        let mut s = ep.start;
        for step in 1..=MAX_STEPS as u32 {
            assert!(!score.is_over(), "over early, at step {step}");
            s.x += 0.003;
            score.observe(s, step, 0);
        }
        assert!(!score.is_over(), "the last step of the budget still runs");
        score.observe(s, MAX_STEPS as u32 + 1, 0);
        assert!(score.is_over());
        let r = score.result(&world, &ep);
        assert!((r.path_length - 1.5).abs() < 1e-3, "{}", r.path_length);
        assert_eq!(r.steps, MAX_STEPS);
        assert!(!r.stopped && !r.success, "no STOP, no success");
        assert_eq!(r.spl, 0.0);
        assert!(r.geodesic_distance > 0.0 && r.geodesic_distance.is_finite());
    }

    #[test]
    fn a_stop_far_from_the_target_fails_and_collisions_count_frames() {
        let (world, ep) = episode();
        let mut score = RealtimeScore::new(&world, &ep, ep.start);
        // The emulator's count grows by many ticks per frame while held; one frame counts once.
        score.observe(ep.start, 1, 40);
        score.observe(ep.start, 2, 40);
        score.observe(ep.start, 3, 95);
        score.stop();
        assert!(score.is_over());
        let r = score.result(&world, &ep);
        assert!(r.stopped);
        assert_eq!(r.collisions, 2);
        assert_eq!(r.steps, 3);
        // val-mini starts are at least 1 m (geodesic) from every view point.
        assert!(!r.success && r.dtg > 0.1, "dtg {}", r.dtg);
    }

    #[test]
    fn a_stop_at_a_view_point_succeeds() {
        let (world, ep) = episode();
        let mut score = RealtimeScore::new(&world, &ep, ep.start);
        let n = score.goals.view_points[0];
        let [x, y, z] = world.nav.center(n);
        let at = AgentState {
            x,
            y,
            z,
            floor: world.nav.coords(n).0,
            ..ep.start
        };
        score.observe(at, 120, 0);
        score.stop();
        let r = score.result(&world, &ep);
        assert!(r.success, "dtg {}", r.dtg);
        assert!(r.spl > 0.0 && r.spl <= 1.0, "spl {}", r.spl);
    }
}
