//! The stair search: when the stair decision wants another floor but no flight is mapped, the
//! policy ranks frontiers for stairs. A synthetic floor: explored free floor with an unexplored
//! strip west (near the agent, a sink beside it) and one east (farther, a few stair cells seen
//! beside it at one height: the edge of a flight, too little to be told apart as one). A
//! variant has the stair cells in the middle of the floor, away from both frontiers.

mod common;

use mfnp_decider::process::policy::{GoalOut, Policy, PolicyConfig, StepInput, StepOutput};
use mfnp_decider::Point2;
use mfnp_shared::category;
use mfnp_shared::config::Config;
use mfnp_shared::msg::{
    stair_height_code, MapSummary, CH_TAG_STAIR_HEIGHT, GOAL_EXPLORE, GOAL_NONE,
};

const ROWS: usize = 120;
const COLS: usize = 160;
const RES: f32 = 0.05;
const SINK: u8 = category::OBJECT_BASE + 7;
const BED: u8 = category::OBJECT_BASE + 1;

struct Floor {
    cells: Vec<u8>,
    ids: Vec<u8>,
}

/// Channels: obstacle, explored, two unused, sink, stairs, stair height.
fn floor() -> Floor {
    floor_with_stairs(55..65, 124..129)
}

/// [`floor`] with the stair cells (2 m above the floor) at the given rows and columns.
fn floor_with_stairs(rows: std::ops::Range<usize>, cols: std::ops::Range<usize>) -> Floor {
    let n = ROWS * COLS;
    let ids = vec![0, 0, 0, 0, SINK, category::STAIRS, CH_TAG_STAIR_HEIGHT];
    let mut cells = vec![0u8; ids.len() * n];
    for r in 0..ROWS {
        for c in 30..130 {
            cells[n + r * COLS + c] = 1;
        }
    }
    for r in 55..65 {
        for c in 35..40 {
            cells[4 * n + r * COLS + c] = 9;
        }
    }
    for r in rows {
        for c in cols.clone() {
            cells[5 * n + r * COLS + c] = 9;
            cells[6 * n + r * COLS + c] = stair_height_code(2.0);
        }
    }
    Floor { cells, ids }
}

/// One policy step on the synthetic floor, the agent at its centre with the given heading.
fn step_on(policy: &mut Policy, f: &Floor, step: u32, yaw: f32) -> GoalOut {
    step_for(policy, f, step, yaw, BED).goal
}

fn step_for(policy: &mut Policy, f: &Floor, step: u32, yaw: f32, target: u8) -> StepOutput {
    step_at(policy, f, step, yaw, target, CENTRE)
}

const CENTRE: Point2 = Point2::new(60.5 * RES, 60.5 * RES);

fn step_at(
    policy: &mut Policy,
    f: &Floor,
    step: u32,
    yaw: f32,
    target: u8,
    agent: Point2,
) -> StepOutput {
    let summary = MapSummary {
        explored_growth: 0.0,
        ..MapSummary::default()
    };
    policy.step(&StepInput {
        episode_id: 1,
        step,
        target,
        map: common::window_at_origin(&f.cells, &f.ids, ROWS, COLS, RES),
        summary: &summary,
        floor: 0,
        floor_z: 0.0,
        agent,
        agent_yaw: yaw,
        on_stairs: false,
    })
}

/// A policy that wants to leave from the start (threshold 0) and explores at once.
fn leaving_policy(seek_stairs: bool, stair_leads: bool) -> Policy {
    let mut cfg = Config::default();
    cfg.decider.seek_stairs = seek_stairs;
    cfg.decider.stair_leads = stair_leads;
    // The test is about the frontier ranking, not the turn on the spot at the start.
    cfg.decider.look_around_deg = 0.0;
    // Any N fires once the window is open: the test is about what happens without stairs.
    cfg.decider.stair.threshold = 0.0;
    Policy::new(PolicyConfig::from_config(&cfg, false))
}

/// Runs the policy to a step well inside the decision window and returns the exploration goal.
fn explore_goal(seek_stairs: bool) -> Point2 {
    let mut policy = leaving_policy(seek_stairs, true);
    let f = floor();
    let mut goal = None;
    for step in 290..300 {
        let out = step_on(&mut policy, &f, step, 0.0);
        assert_eq!(out.kind, GOAL_EXPLORE, "no flight: never a stair goal");
        goal = Some(out.point);
    }
    goal.unwrap()
}

#[test]
fn an_episode_starts_with_a_turn_on_the_spot_then_explores() {
    let mut cfg = Config::default();
    cfg.decider.look_around_deg = 300.0;
    let mut policy = Policy::new(PolicyConfig::from_config(&cfg, false));
    let f = floor();
    let turn = 30f32.to_radians();
    let kinds: Vec<u8> = (0..12)
        .map(|k| step_on(&mut policy, &f, k, k as f32 * turn).kind)
        .collect();
    assert_eq!(&kinds[..10], &[GOAL_NONE; 10], "ten 30-degree turns first");
    assert_eq!(kinds[10], GOAL_EXPLORE, "then a frontier: {kinds:?}");
    // Off: a frontier from the first step.
    cfg.decider.look_around_deg = 0.0;
    let mut policy = Policy::new(PolicyConfig::from_config(&cfg, false));
    assert_eq!(step_on(&mut policy, &f, 0, 0.0).kind, GOAL_EXPLORE);
}

#[test]
fn leaving_wanted_without_a_flight_sends_the_agent_towards_stair_evidence() {
    let west_edge = 30.0 * RES;
    let east_edge = 130.0 * RES;
    let off = explore_goal(false);
    assert!(
        (off.x - west_edge).abs() < 0.5,
        "ranked for the target, the nearer frontier wins: {off:?}"
    );
    let on = explore_goal(true);
    assert!(
        (on.x - east_edge).abs() < 0.5,
        "ranked for stairs, the frontier by the stair cells wins: {on:?}"
    );
}

#[test]
fn stair_cells_away_from_any_frontier_are_walked_to_then_left_for_the_frontiers() {
    // 2 m up, 2.25 m from either frontier: no candidate's surroundings hold them.
    let f = floor_with_stairs(100..104, 75..85);
    let lead = Point2::new(75.5 * RES, 100.5 * RES);
    let at_frontier = |p: Point2| (p.x - 30.0 * RES).abs() < 0.5 || (p.x - 130.0 * RES).abs() < 0.5;
    let mut off = leaving_policy(true, false);
    let mut on = leaving_policy(true, true);
    for step in 290..295 {
        let g = step_at(&mut off, &f, step, 0.0, BED, CENTRE).goal;
        assert!(at_frontier(g.point), "leads off: a frontier: {g:?}");
        let g = step_at(&mut on, &f, step, 0.0, BED, CENTRE).goal;
        assert_eq!(g.kind, GOAL_EXPLORE);
        assert!(
            g.point.dist(lead) < 0.1,
            "leads on: the stair cells nearest the agent: {g:?}"
        );
    }
    // Within a metre of them (still no flight told apart): spent, back to the frontiers.
    let near = Point2::new(lead.x, lead.y - 0.7);
    for step in 295..330 {
        let g = step_at(&mut on, &f, step, 0.0, BED, near).goal;
        assert!(
            at_frontier(g.point),
            "step {step}: the lead is not taken again: {g:?}"
        );
    }
}

#[test]
fn the_camera_tilts_down_while_the_way_wanted_is_down() {
    let mut cfg = Config::default();
    cfg.decider.look_around_deg = 0.0;
    cfg.decider.down_tilt_deg = -30.0;
    let f = floor();
    // A sofa's usual floor is the ground floor: on a floor not known to be it, the way is down.
    let mut policy = Policy::new(PolicyConfig::from_config(&cfg, false));
    assert_eq!(
        step_for(&mut policy, &f, 0, 0.0, category::SOFA).camera_tilt,
        -1
    );
    // A TV's is the ground floor too, but a tilted camera would not see one on a wall.
    let mut policy = Policy::new(PolicyConfig::from_config(&cfg, false));
    assert_eq!(
        step_for(&mut policy, &f, 0, 0.0, category::TV_MONITOR).camera_tilt,
        0
    );
    // A bed's is upstairs: level, to see a flight going up.
    let mut policy = Policy::new(PolicyConfig::from_config(&cfg, false));
    assert_eq!(step_for(&mut policy, &f, 0, 0.0, BED).camera_tilt, 0);
    cfg.decider.down_tilt_deg = 0.0;
    let mut policy = Policy::new(PolicyConfig::from_config(&cfg, false));
    assert_eq!(
        step_for(&mut policy, &f, 0, 0.0, category::SOFA).camera_tilt,
        0
    );
}

#[test]
fn a_tv_search_seeking_stairs_tilts_the_camera_only_when_configured_to() {
    // Seeking: the decision fires (threshold 0) and no flight is mapped; a TV's usual floor is
    // the ground floor, so the way is down. While seeking, the floor is still being explored,
    // and a tilted camera would not see the TV on it (val 00113).
    for (tilt_seeking, want) in [(false, 0), (true, -1)] {
        let mut cfg = Config::default();
        cfg.decider.look_around_deg = 0.0;
        cfg.decider.down_tilt_deg = -30.0;
        cfg.decider.stair.threshold = 0.0;
        cfg.decider.tilt_seeking_mounted_high = tilt_seeking;
        let mut policy = Policy::new(PolicyConfig::from_config(&cfg, false));
        let f = floor();
        let mut tilt = None;
        for step in 290..300 {
            tilt = Some(step_for(&mut policy, &f, step, 0.0, category::TV_MONITOR).camera_tilt);
        }
        assert_eq!(tilt, Some(want), "tilt while seeking: {tilt_seeking}");
    }
}

#[test]
fn a_tv_search_seeking_stairs_glances_level_on_schedule() {
    // Tilted while seeking, but level for 3 of every 10 steps.
    let mut cfg = Config::default();
    cfg.decider.look_around_deg = 0.0;
    cfg.decider.down_tilt_deg = -30.0;
    cfg.decider.stair.threshold = 0.0;
    cfg.decider.seek_glance_every_steps = 10;
    cfg.decider.seek_glance_steps = 3;
    let mut policy = Policy::new(PolicyConfig::from_config(&cfg, false));
    let f = floor();
    // (The decision window closes at step 300, `margin_end`.)
    let tilts: Vec<i8> = (280..300)
        .map(|step| step_for(&mut policy, &f, step, 0.0, category::TV_MONITOR).camera_tilt)
        .collect();
    // The first steps decide to seek; from then on the schedule holds.
    let want: Vec<i8> = (290..300)
        .map(|s| if s % 10 < 3 { 0 } else { -1 })
        .collect();
    assert_eq!(&tilts[10..], &want[..], "tilts {tilts:?}");
}
