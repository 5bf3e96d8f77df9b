//! A target seen from a flight being climbed is gone to once the flight is finished, not from
//! the stairs: through the whole policy step, on a synthetic floor with a flight rising east
//! (foot at x = 1.5 m) and a bed that comes into view while the robot is on the flight.

mod common;

use mfnp_decider::process::policy::{GoalOut, Policy, PolicyConfig, StepInput, StepOutput};
use mfnp_decider::Point2;
use mfnp_shared::category;
use mfnp_shared::config::Config;
use mfnp_shared::msg::{
    stair_height_code, EventKind, MapSummary, CH_TAG_STAIR_HEIGHT, GOAL_OBJECT, GOAL_STAIRS_ENTRY,
    GOAL_STAIRS_TRAVERSE,
};

const N: usize = 80;
const RES: f32 = 0.05;
const BED: u8 = category::OBJECT_BASE + 1;
const CHANNELS: usize = 7;

/// Channels: obstacle, explored, two unused, bed, stairs, stair height. Explored free floor
/// with a flight rising 0.6 m per metre east over rows 20..48, columns 30..58.
fn floor() -> Vec<u8> {
    let n = N * N;
    let mut cells = vec![0u8; CHANNELS * n];
    cells[n..2 * n].fill(255);
    for r in 20..48 {
        for c in 30..58 {
            cells[5 * n + r * N + c] = 9;
            cells[6 * n + r * N + c] = stair_height_code(0.6 * (c as f32 - 30.0) * RES);
        }
    }
    cells
}

/// [`floor`] with a bed in view north-east of the flight's head.
fn with_bed(mut cells: Vec<u8>) -> Vec<u8> {
    let n = N * N;
    for r in 60..66 {
        for c in 66..74 {
            cells[4 * n + r * N + c] = 9;
        }
    }
    cells
}

struct Robot {
    at: Point2,
    floor: i32,
    on_stairs: bool,
}

fn step(policy: &mut Policy, cells: &[u8], step: u32, robot: &Robot) -> StepOutput {
    let ids = [0, 0, 0, 0, BED, category::STAIRS, CH_TAG_STAIR_HEIGHT];
    let summary = MapSummary::default();
    policy.step(&StepInput {
        episode_id: 1,
        step,
        target: BED,
        map: common::window_at_origin(cells, &ids, N, N, RES),
        summary: &summary,
        floor: robot.floor,
        floor_z: robot.floor as f32 * 3.0,
        agent: robot.at,
        agent_yaw: 0.0,
        on_stairs: robot.on_stairs,
    })
}

fn leaving_policy() -> Policy {
    let mut cfg = Config::default();
    cfg.decider.look_around_deg = 0.0;
    // Any N fires once the window is open: the test is about what follows the decision.
    cfg.decider.stair.threshold = 0.0;
    Policy::new(PolicyConfig::from_config(&cfg, false))
}

fn goal_kinds(goals: &[GoalOut]) -> Vec<u8> {
    goals.iter().map(|g| g.kind).collect()
}

#[test]
fn a_target_seen_from_the_flight_is_gone_to_after_the_climb() {
    let mut p = leaving_policy();
    let plain = floor();
    let mut robot = Robot {
        at: Point2::new(0.6, 1.7),
        floor: 0,
        on_stairs: false,
    };
    // The decision, then the walk to the foot.
    let out = step(&mut p, &plain, 200, &robot);
    assert_eq!(out.goal.kind, GOAL_STAIRS_ENTRY, "{:?}", out.goal);
    robot.at = Point2::new(1.45, 1.7);
    robot.on_stairs = true;
    let out = step(&mut p, &plain, 201, &robot);
    assert!(
        out.events
            .iter()
            .any(|e| e.text.starts_with("EnteredStairs")),
        "{:?}",
        out.events
    );
    // Half way up, a bed comes into view and is confirmed; the climb goes on.
    let seen = with_bed(floor());
    robot.at = Point2::new(2.2, 1.7);
    let mut confirmed = false;
    let mut goals = Vec::new();
    for s in 202..212 {
        let out = step(&mut p, &seen, s, &robot);
        confirmed |= out
            .events
            .iter()
            .any(|e| e.kind == EventKind::TargetConfirmed);
        goals.push(out.goal);
    }
    assert!(confirmed, "the bed is confirmed on the flight");
    assert!(
        goals.iter().all(|g| g.kind == GOAL_STAIRS_TRAVERSE),
        "on the flight: {:?}",
        goal_kinds(&goals)
    );
    // Off the flight on the floor above: the bed.
    robot.at = Point2::new(3.1, 1.7);
    robot.floor = 1;
    robot.on_stairs = false;
    let goals: Vec<GoalOut> = (212..215)
        .map(|s| step(&mut p, &seen, s, &robot).goal)
        .collect();
    let bed = goals
        .iter()
        .find(|g| g.kind == GOAL_OBJECT)
        .unwrap_or_else(|| panic!("after the climb: {:?}", goal_kinds(&goals)));
    assert!(bed.stop_at_goal);
    assert!(
        bed.point.x > 3.2 && bed.point.y > 2.9,
        "the bed's cells: {:?}",
        bed.point
    );
}
