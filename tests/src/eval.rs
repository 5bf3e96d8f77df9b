//! Running episodes with a policy closure and scoring them exactly as Habitat does.

use crate::agent::{Action, AgentState};
use crate::consts::{MAX_STEPS, SUCCESS_DISTANCE};
use crate::episode::{Episode, GoalEnv};
use crate::metrics::{self, EpisodeResult, SplitSummary};
use crate::world::World;
use serde::{Deserialize, Serialize};

/// What a policy sees each step. Privileged fields (`goals`) exist for the oracle only.
pub struct StepCtx<'a> {
    pub world: &'a World,
    pub episode: &'a Episode,
    pub goals: &'a GoalEnv,
    pub agent: &'a AgentState,
    pub step: usize,
    pub last_collided: bool,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalReport {
    pub results: Vec<EpisodeResult>,
    pub summary: SplitSummary,
    /// Agent positions per episode (x, y, z, floor), only when requested.
    #[serde(skip)]
    pub trajectories: Vec<Vec<AgentState>>,
}

/// Run one episode in a prepared world and goal environment.
pub fn run_episode(
    world: &World,
    goals: &GoalEnv,
    ep: &Episode,
    policy: &mut dyn FnMut(&StepCtx) -> Action,
    trajectory: Option<&mut Vec<AgentState>>,
) -> EpisodeResult {
    let nav = &world.nav;
    let mut s = nav
        .place(ep.start.x, ep.start.y, ep.start.z, ep.start.yaw)
        .unwrap_or(ep.start);
    s.yaw = ep.start.yaw;
    let mut traj = trajectory;
    if let Some(t) = traj.as_deref_mut() {
        t.push(s);
    }
    let mut tally = Tally {
        start_dtg: goals.dtg(world, &s),
        ..Tally::default()
    };
    let mut last_collided = false;
    while tally.steps < MAX_STEPS {
        let ctx = StepCtx {
            world,
            episode: ep,
            goals,
            agent: &s,
            step: tally.steps,
            last_collided,
        };
        let a = policy(&ctx);
        tally.steps += 1;
        if a == Action::Stop {
            tally.stopped = true;
            break;
        }
        let r = nav.step(&mut s, a);
        tally.path_length += r.displacement;
        tally.collisions += r.collided as usize;
        tally.floor_changes += r.floor_changed as usize;
        last_collided = r.collided;
        if let Some(t) = traj.as_deref_mut() {
            t.push(s);
        }
    }
    score(world, goals, ep, &s, &tally)
}

/// What an episode did, counted as it ran (by the lockstep loop above, or by the real-time
/// simulator from the emulated dog's motion).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Tally {
    /// Geodesic distance to the nearest view point at the start (l).
    pub start_dtg: f32,
    /// Summed 3-D displacement (p).
    pub path_length: f32,
    pub steps: usize,
    /// The agent called STOP (in real time: the planner stood still at the target).
    pub stopped: bool,
    pub floor_changes: usize,
    pub collisions: usize,
}

/// Scores an episode that ended with the agent at `end`, as Habitat does: success is a STOP
/// within [`SUCCESS_DISTANCE`] of a view point.
pub fn score(
    world: &World,
    goals: &GoalEnv,
    ep: &Episode,
    end: &AgentState,
    t: &Tally,
) -> EpisodeResult {
    let dtg = goals.dtg(world, end);
    let success = t.stopped && dtg < SUCCESS_DISTANCE;
    let (l, p) = (t.start_dtg, t.path_length);
    EpisodeResult {
        episode_id: ep.episode_id.clone(),
        seed: ep.building_seed,
        category: ep.object_category.clone(),
        split: ep.split,
        start_floor: ep.start_floor,
        final_floor: end.floor,
        success,
        spl: metrics::spl(success, l, p),
        softspl: metrics::softspl(dtg, l, p),
        dtg,
        geodesic_distance: l,
        steps: t.steps,
        stopped: t.stopped,
        path_length: p,
        floor_changes: t.floor_changes,
        collisions: t.collisions,
    }
}

/// Run every episode (worlds and goal fields are built once per building and category).
/// `make_policy` is called once per episode so policies start fresh.
pub fn run_episodes<P, F>(
    episodes: &[Episode],
    mut make_policy: F,
    keep_trajectories: bool,
) -> EvalReport
where
    F: FnMut(&Episode) -> P,
    P: FnMut(&StepCtx) -> Action,
{
    let mut results = Vec::with_capacity(episodes.len());
    let mut trajectories = Vec::new();
    let mut cache: Option<(u64, World, Vec<GoalEnv>)> = None;
    for ep in episodes {
        if cache.as_ref().is_none_or(|c| c.0 != ep.building_seed) {
            cache = Some((
                ep.building_seed,
                World::generate(ep.building_seed),
                Vec::new(),
            ));
        }
        let (_, world, envs) = cache.as_mut().expect("cache set above");
        if !envs.iter().any(|g| g.category == ep.category_id) {
            envs.push(GoalEnv::new(world, ep.category_id));
        }
        let goals = envs
            .iter()
            .find(|g| g.category == ep.category_id)
            .expect("pushed above");
        let mut policy = make_policy(ep);
        let mut traj = Vec::new();
        let r = run_episode(
            world,
            goals,
            ep,
            &mut policy,
            keep_trajectories.then_some(&mut traj),
        );
        results.push(r);
        if keep_trajectories {
            trajectories.push(traj);
        }
    }
    let summary = metrics::summarize(&results);
    EvalReport {
        results,
        summary,
        trajectories,
    }
}
