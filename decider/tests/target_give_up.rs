//! Giving up a confirmed target through the whole policy step: a synthetic explored floor with
//! two beds, one 1.5 m from the agent and one 4 m away. The agent never gets nearer the first
//! (it stands still, as beside an object with nowhere to stand); after `target_give_up_steps`
//! the policy's object goal moves to the other bed, and the first is not taken up again.

mod window_step;

use mfnp_decider::process::policy::{Policy, PolicyConfig, StepOutput};
use mfnp_decider::Point2;
use mfnp_shared::category;
use mfnp_shared::config::Config;
use mfnp_shared::msg::{EventKind, GOAL_OBJECT};
use window_step::Window;

const ROWS: usize = 100;
const COLS: usize = 160;
const BED: u8 = category::OBJECT_BASE + 1;
const AGENT: Point2 = Point2::new(2.0, 2.5);

/// Channels: obstacle, explored, two unused (objects start at the fifth), bed. Free explored
/// floor; beds at x 3.5 m and 6 m.
fn floor() -> (Vec<u8>, Vec<u8>) {
    let ids = vec![0, 0, 0, 0, BED];
    let n = ROWS * COLS;
    let mut cells = vec![0u8; ids.len() * n];
    cells[n..2 * n].fill(1);
    for r in 45..55 {
        for c in (70..80).chain(120..130) {
            cells[4 * n + r * COLS + c] = 9;
        }
    }
    (cells, ids)
}

fn step(policy: &mut Policy, cells: &[u8], ids: &[u8], step: u32) -> StepOutput {
    let w = Window {
        cells,
        ids,
        rows: ROWS,
        cols: COLS,
    };
    window_step::step(policy, &w, BED, AGENT, step)
}

fn policy(give_up_steps: u32) -> Policy {
    let mut cfg = Config::default();
    cfg.decider.look_around_deg = 0.0;
    cfg.decider.target_give_up_steps = give_up_steps;
    Policy::new(PolicyConfig::from_config(&cfg, false))
}

#[test]
fn a_target_not_got_nearer_to_is_given_up_for_the_next_one() {
    let (cells, ids) = floor();
    let mut p = policy(100);
    let mut abandoned = Vec::new();
    let mut goals = Vec::new();
    for s in 0..200 {
        let out = step(&mut p, &cells, &ids, s);
        if out
            .events
            .iter()
            .any(|e| e.kind == EventKind::TargetAbandoned)
        {
            abandoned.push(s as usize);
        }
        goals.push((out.goal.kind == GOAL_OBJECT).then_some(out.goal.point.x));
    }
    // Detected at step 0, confirmed at 1, watched from 2: given up 100 steps on.
    assert_eq!(abandoned, vec![102]);
    assert!(
        goals[1..102].iter().all(|g| g.is_some_and(|x| x < 4.0)),
        "the near bed first: {goals:?}"
    );
    // Then the far bed (detected, confirmed a step later), never the near one again.
    assert!(
        goals[104..].iter().all(|g| g.is_some_and(|x| x > 5.5)),
        "then the far bed: {:?}",
        &goals[100..110]
    );
}

#[test]
fn with_giving_up_off_the_first_target_is_kept() {
    let (cells, ids) = floor();
    let mut p = policy(0);
    step(&mut p, &cells, &ids, 0); // detected; confirmed at the next step
    for s in 1..300 {
        let out = step(&mut p, &cells, &ids, s);
        assert_eq!(out.goal.kind, GOAL_OBJECT, "step {s}: {:?}", out.goal);
        assert!(out.goal.point.x < 4.0, "step {s}");
    }
}
