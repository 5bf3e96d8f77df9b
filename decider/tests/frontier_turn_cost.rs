//! `decider.frontier_turn_m_per_rad`: a frontier's score counts the turn to face the way to it.
//! A synthetic floor: explored free floor between two unexplored strips, the agent 1.5 m from
//! the west one and 3.5 m from the east one, both as long.

mod common;

use mfnp_decider::process::policy::{Policy, PolicyConfig, StepInput};
use mfnp_decider::Point2;
use mfnp_shared::category;
use mfnp_shared::config::Config;
use mfnp_shared::msg::{MapSummary, GOAL_EXPLORE};
use std::f32::consts::PI;

const ROWS: usize = 120;
const COLS: usize = 160;
const RES: f32 = 0.05;
const WEST_EDGE: f32 = 30.0 * RES;
const EAST_EDGE: f32 = 130.0 * RES;

/// Channels: obstacle, explored, two unused; columns 30..130 explored and free.
fn floor() -> (Vec<u8>, Vec<u8>) {
    let n = ROWS * COLS;
    let ids = vec![0u8; 4];
    let mut cells = vec![0u8; ids.len() * n];
    for r in 0..ROWS {
        for c in 30..130 {
            cells[n + r * COLS + c] = 1;
        }
    }
    (cells, ids)
}

/// The first exploration goal of a policy with `m_per_rad`, the agent at column 60 facing `yaw`.
fn first_goal(m_per_rad: f32, yaw: f32) -> Point2 {
    let mut cfg = Config::default();
    cfg.decider.look_around_deg = 0.0;
    cfg.decider.frontier_turn_m_per_rad = m_per_rad;
    let mut policy = Policy::new(PolicyConfig::from_config(&cfg, false));
    let (cells, ids) = floor();
    let summary = MapSummary::default();
    let out = policy.step(&StepInput {
        episode_id: 1,
        step: 0,
        target: category::OBJECT_BASE + 1,
        map: common::window_at_origin(&cells, &ids, ROWS, COLS, RES),
        summary: &summary,
        floor: 0,
        floor_z: 0.0,
        agent: Point2::new(60.5 * RES, 60.5 * RES),
        agent_yaw: yaw,
        on_stairs: false,
    });
    assert_eq!(out.goal.kind, GOAL_EXPLORE);
    out.goal.point
}

fn near(p: Point2, x: f32) -> bool {
    (p.x - x).abs() < 0.5
}

#[test]
fn without_the_turn_cost_the_nearer_frontier_wins_whichever_way_the_agent_faces() {
    for yaw in [0.0, PI] {
        let g = first_goal(0.0, yaw);
        assert!(near(g, WEST_EDGE), "yaw {yaw}: {g:?}");
    }
}

#[test]
fn a_turn_round_costs_more_than_the_farther_frontier_ahead() {
    // Facing east: turning round to the west frontier (pi rad at 1 m/rad, 3.1 m) costs more
    // than the 2 m farther east frontier straight ahead.
    let g = first_goal(1.0, 0.0);
    assert!(near(g, EAST_EDGE), "facing east: {g:?}");
    // Facing west, the nearer frontier is also ahead.
    let g = first_goal(1.0, PI);
    assert!(near(g, WEST_EDGE), "facing west: {g:?}");
    // At a lockstep turn's worth (0.477 m/rad, 1.5 m for the half turn) the 2 m still count more.
    let g = first_goal(0.477, 0.0);
    assert!(near(g, WEST_EDGE), "0.477 m/rad: {g:?}");
}
