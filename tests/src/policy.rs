//! Reference policies for validating the simulator: a geodesic ORACLE and a RANDOM agent.

use crate::agent::{Action, AgentState};
use crate::consts::SUCCESS_DISTANCE;
use crate::eval::StepCtx;
use crate::rng::Rng;

/// Headings tried by the oracle: k * 30 deg left of the current yaw (k = 0..12).
const TURNS: usize = 12;

fn after_turn_and_move(ctx: &StepCtx, k: usize, from: &AgentState) -> (AgentState, f32) {
    let mut s = *from;
    s.yaw += k as f32 * 30f32.to_radians();
    let r = ctx.world.nav.step(&mut s, Action::MoveForward);
    let moved = r.displacement > 0.02;
    let d = if moved {
        ctx.goals.dtg(ctx.world, &s)
    } else {
        f32::INFINITY
    };
    (s, d)
}

fn turn_towards(k: usize) -> Action {
    match k {
        0 => Action::MoveForward,
        1..=6 => Action::TurnLeft,
        _ => Action::TurnRight,
    }
}

/// Greedy on the geodesic field with discrete actions: STOP inside the success zone; else face
/// the 30-deg heading whose forward step lowers the distance most (two-step lookahead when no
/// single step helps, e.g. at a door or stair entry) and step.
pub fn oracle(ctx: &StepCtx) -> Action {
    let s = ctx.agent;
    let now = ctx.goals.dtg(ctx.world, s);
    if now < SUCCESS_DISTANCE {
        return Action::Stop;
    }
    // Prefer fewer turns on ties: 0, 1, 11, 2, 10, ...
    let order: Vec<usize> = (0..TURNS)
        .map(|i| {
            if i % 2 == 1 {
                i.div_ceil(2)
            } else {
                (TURNS - i / 2) % TURNS
            }
        })
        .collect();
    let mut best = (f32::INFINITY, 0usize);
    for &k in &order {
        let (_, d) = after_turn_and_move(ctx, k, s);
        if d < best.0 - 1e-4 {
            best = (d, k);
        }
    }
    if best.0 < now - 1e-3 {
        return turn_towards(best.1);
    }
    let mut best2 = (f32::INFINITY, 0usize);
    for &k in &order {
        let (s1, d1) = after_turn_and_move(ctx, k, s);
        if !d1.is_finite() {
            continue;
        }
        for k2 in 0..TURNS {
            let (_, d2) = after_turn_and_move(ctx, k2, &s1);
            if d2 < best2.0 - 1e-4 {
                best2 = (d2, k);
            }
        }
    }
    if best2.0 < now - 1e-3 {
        return turn_towards(best2.1);
    }
    Action::TurnLeft
}

/// Uniform over forward/left/right with a small chance to STOP each step; seeded.
pub fn random(seed: u64) -> impl FnMut(&StepCtx) -> Action {
    let mut rng = Rng::new(seed).fork(0x5EED);
    move |_ctx: &StepCtx| {
        if rng.chance(0.01) {
            return Action::Stop;
        }
        match rng.index(3) {
            0 => Action::MoveForward,
            1 => Action::TurnLeft,
            _ => Action::TurnRight,
        }
    }
}

/// A stable per-episode seed for stochastic policies.
pub fn episode_seed(episode_id: &str) -> u64 {
    episode_id.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::episode::named_set;
    use crate::eval::run_episodes;

    #[test]
    fn oracle_and_random_on_val_mini() {
        let set = named_set("val-mini").unwrap();
        let o = run_episodes(&set.episodes, |_| oracle, false);
        assert!(o.summary.sr >= 0.95, "oracle SR {:?}", o.summary);
        assert!(o.summary.other_floor.sr >= 0.95);
        assert!(o
            .results
            .iter()
            .filter(|r| r.split == crate::Split::OtherFloor)
            .all(|r| r.floor_changes >= 1));
        let r = run_episodes(
            &set.episodes,
            |e| random(episode_seed(&e.episode_id)),
            false,
        );
        assert!(r.summary.sr <= 0.1, "random SR {:?}", r.summary);
        // Bit-for-bit determinism.
        let again = run_episodes(
            &set.episodes,
            |e| random(episode_seed(&e.episode_id)),
            false,
        );
        assert_eq!(
            serde_json::to_string(&r).unwrap(),
            serde_json::to_string(&again).unwrap()
        );
        let o2 = run_episodes(&set.episodes, |_| oracle, false);
        assert_eq!(
            serde_json::to_string(&o).unwrap(),
            serde_json::to_string(&o2).unwrap()
        );
    }
}
