//! An object goal against a wall is stopped at from the side it can be seen from, not from the
//! far side of the wall its goal disc reaches through (val 00175, 00192: a TV on a stand against
//! a wall, the agent in the next room, 0.5 m from the TV and out of sight of it).

mod common;

use mfnp_planner::local_policy::Action;
use mfnp_planner::navigate::{MapView, NavParams, Navigator};

const N: usize = 100;

/// A wall along rows 50..52 with a doorway at columns 88..98; south of it a TV (rows 47..50) on a
/// stand (rows 40..47), both labelled by the detector; everything explored. Returns the obstacle,
/// explored and object frames planes.
fn tv_against_a_wall() -> (Vec<u8>, Vec<u8>, Vec<u8>) {
    let mut obstacle = vec![0u8; N * N];
    let mut labelled = vec![0u8; N * N];
    for r in 50..52 {
        for c in (0..88).chain(98..N) {
            obstacle[r * N + c] = 5;
        }
    }
    for r in 40..50 {
        for c in 38..62 {
            obstacle[r * N + c] = 5;
            labelled[r * N + c] = 4;
        }
    }
    (obstacle, vec![1u8; N * N], labelled)
}

/// Drives the discrete agent from behind the wall (row 70, column 50) towards the TV cell nearest
/// to it; returns where it STOPped (x, y in metres), if it did within 300 steps. With
/// `tv_room_explored` false, only the agent's side of the wall (rows 50 and up) is explored:
/// the TV was seen through the doorway.
fn stop_position(stop_in_sight: bool, tv_room_explored: bool) -> Option<(f32, f32)> {
    let (obstacle, mut explored, labelled) = tv_against_a_wall();
    if !tv_room_explored {
        explored[..50 * N].fill(0);
    }
    let map = MapView {
        explored: Some(&explored),
        object_frames: Some(&labelled),
        ..common::open_map(&obstacle, N, N)
    };
    let mut goal = common::goal_at(50.5 * 0.05, 49.5 * 0.05, 0.5);
    goal.stop_at_goal = true;
    goal.approach_if_cut_off = true;
    let params = NavParams {
        stop_in_sight,
        ..NavParams::default()
    };
    let mut nav = Navigator::new(params);
    let (mut x, mut y, mut yaw) = (50.5 * 0.05, 70.5 * 0.05, -std::f32::consts::FRAC_PI_2);
    for _ in 0..300 {
        match nav.plan_discrete(&map, &goal, x, y, yaw).action {
            Action::Stop => return Some((x, y)),
            Action::MoveForward => {
                let (nx, ny) = (x + 0.25 * yaw.cos(), y + 0.25 * yaw.sin());
                let cell = (ny / 0.05) as usize * N + (nx / 0.05) as usize;
                // The test's own collision: walls and furniture stop the step.
                if obstacle[cell] == 0 {
                    (x, y) = (nx, ny);
                }
            }
            Action::TurnLeft => yaw += std::f32::consts::FRAC_PI_6,
            Action::TurnRight => yaw -= std::f32::consts::FRAC_PI_6,
            _ => {}
        }
    }
    None
}

#[test]
fn without_the_sight_test_the_agent_stops_behind_the_wall() {
    let (x, y) = stop_position(false, true).expect("stops");
    assert!(y > 52.0 * 0.05, "stopped at ({x}, {y}), north of the wall");
}

#[test]
fn an_object_against_a_wall_is_stopped_at_from_its_own_side() {
    assert_stopped_in_front_of_the_tv(stop_position(true, true).expect("stops"));
}

/// South of the stand, within the 1 m the view points of the object reach.
fn assert_stopped_in_front_of_the_tv((x, y): (f32, f32)) {
    assert!(y < 40.0 * 0.05, "stopped at ({x}, {y})");
    let off = (x - 50.5 * 0.05).hypot(y - 49.5 * 0.05);
    assert!(off <= 1.05, "stopped {off} m from the goal point");
}

#[test]
fn an_object_seen_through_a_door_is_approached_through_it() {
    // Every explored cell near the TV is behind the wall: the unexplored ones in sight of it,
    // through the doorway, stand in (tuning episodes 00033, 00205: the agent had stopped behind
    // the wall).
    assert_stopped_in_front_of_the_tv(stop_position(true, false).expect("stops"));
}
