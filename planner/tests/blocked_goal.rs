//! A goal whose every cell is blocked (a stair entrance placed on the flight the planner keeps
//! off, a point in an inflated wall) is approached at the nearest free cells, not turned at.

mod common;

use mfnp_planner::local_policy::{Action, VelocityLimits};
use mfnp_planner::navigate::{MapView, NavParams, Navigator};

const N: usize = 100;

/// Drives the discrete agent on an open map whose stair cells (columns 60..80) are kept off,
/// towards a goal at column 64 (on the stairs, 0.2 m in). Returns the final x and the
/// distances seen.
fn drive(avoid: Option<&[u8]>) -> (f32, Vec<f32>) {
    let obstacle = vec![0u8; N * N];
    let map = MapView {
        avoid,
        ..common::open_map(&obstacle, N, N)
    };
    let goal = common::goal_at(64.5 * 0.05, 2.5, 0.15);
    let mut nav = Navigator::new(NavParams::default());
    let (mut x, y, mut yaw) = (1.0f32, 2.5f32, 0.0f32);
    let mut dists = Vec::new();
    for _ in 0..60 {
        let out = nav.plan_discrete(&map, &goal, x, y, yaw);
        dists.push(out.decision.distance_cells);
        match out.action {
            Action::MoveForward => x += 0.25 * yaw.cos(),
            Action::TurnLeft => yaw += std::f32::consts::FRAC_PI_6,
            Action::TurnRight => yaw -= std::f32::consts::FRAC_PI_6,
            _ => {}
        }
        if out.decision.reached {
            break;
        }
    }
    (x, dists)
}

#[test]
fn a_goal_on_avoided_stairs_is_approached_at_their_edge() {
    let mut stairs = vec![0u8; N * N];
    for r in 0..N {
        for c in 60..80 {
            stairs[r * N + c] = 3;
        }
    }
    let (x, dists) = drive(Some(&stairs));
    assert!(dists.iter().all(|d| d.is_finite()), "{dists:?}");
    // Stopped short of the stairs (kept off them, with the inflation), near their edge.
    assert!(x < 60.0 * 0.05, "x = {x}");
    assert!(x > 60.0 * 0.05 - 0.6, "x = {x}");
    // The same goal with nothing avoided is reached up to the stop radius from it, further on.
    let (x_free, _) = drive(None);
    assert!(x_free > x, "x = {x_free} vs {x}");
}

/// A deep object (rows 47..60, columns 35..65) against a wall (row 60, open only at
/// columns 95..) whose far side is unexplored. The object goal's disc reaches through the wall,
/// where unknown cells are free to the planner.
#[test]
fn an_object_goal_against_a_wall_is_approached_over_known_floor() {
    let mut obstacle = vec![0u8; N * N];
    let mut explored = vec![0u8; N * N];
    for c in 0..95 {
        obstacle[60 * N + c] = 1;
    }
    for r in 47..60 {
        for c in 35..65 {
            obstacle[r * N + c] = 1;
        }
    }
    for r in 0..60 {
        for c in 0..N {
            explored[r * N + c] = 1;
        }
    }
    let mut goal = common::goal_at(50.5 * 0.05, 57.5 * 0.05, 0.5);
    goal.stop_at_goal = true;
    let first_distance = |explored: Option<&[u8]>| {
        let map = MapView {
            explored,
            ..common::open_map(&obstacle, N, N)
        };
        let mut nav = Navigator::new(NavParams::default());
        nav.plan_discrete(
            &map,
            &goal,
            50.5 * 0.05,
            20.5 * 0.05,
            std::f32::consts::FRAC_PI_2,
        )
        .decision
        .distance_cells
    };
    let known = first_distance(Some(&explored));
    let unknown = first_distance(None);
    // Straight up to the object's inflated face (~24 cells), not round through the gap (> 100).
    assert!(known < 35.0, "with the explored plane: {known}");
    assert!(unknown > 100.0, "without it the far side wins: {unknown}");
}

/// A closed box with walls `half` cells from its centre at (row 50, column 80).
fn closed_box(half: usize) -> Vec<u8> {
    let mut obstacle = vec![0u8; N * N];
    let (lo, hi) = (80 - half, 80 + half);
    for i in lo..=hi {
        obstacle[(50 - half) * N + i] = 1;
        obstacle[(50 + half) * N + i] = 1;
    }
    for r in 50 - half..=50 + half {
        obstacle[r * N + lo] = 1;
        obstacle[r * N + hi] = 1;
    }
    obstacle
}

/// Drives the discrete agent east from column 20 towards a goal at the centre of a closed box
/// (`closed_box`): unreachable, so the agent heads for the reachable cell nearest to it. An
/// object goal (`stop_at_goal`) or a flight's entrance. Returns the step it stopped at, if any,
/// and its final x (metres).
fn approach_closed_box(half: usize, params: NavParams, stop_at_goal: bool) -> (Option<usize>, f32) {
    let obstacle = closed_box(half);
    let map = common::open_map(&obstacle, N, N);
    let mut goal = common::goal_at(80.5 * 0.05, 50.5 * 0.05, 0.3);
    goal.stop_at_goal = stop_at_goal;
    goal.approach_if_cut_off = true;
    let mut nav = Navigator::new(params);
    let (mut x, y, mut yaw) = (20.5 * 0.05, 50.5 * 0.05, 0.0f32);
    for step in 0..80 {
        let out = nav.plan_discrete(&map, &goal, x, y, yaw);
        assert!(out.decision.distance_cells.is_finite(), "step {step}");
        match out.action {
            Action::Stop => return (Some(step), x),
            Action::MoveForward => x += 0.25 * yaw.cos(),
            Action::TurnLeft => yaw += std::f32::consts::FRAC_PI_6,
            Action::TurnRight => yaw -= std::f32::consts::FRAC_PI_6,
            _ => {}
        }
    }
    (None, x)
}

/// The box is 2.4 m wide: its nearest reachable cell is over 1.2 m from the goal, beyond the
/// success zone of any object there. The agent goes up to the west wall and does not STOP there.
#[test]
fn an_unreachable_goal_far_from_any_free_cell_is_approached_and_not_stopped_at() {
    let (stopped, x) = approach_closed_box(24, NavParams::default(), true);
    assert_eq!(stopped, None, "x = {x}");
    // Up to the box's west wall (column 56 = 2.8 m, less the inflation and the stop radius).
    assert!(x > 2.8 - 0.6, "x = {x}");
    assert!(x < 2.8, "x = {x}");
}

/// A flight's entrance cut off in the map (tuning 00038: placed where the flight's level end is
/// walled in): the agent heads for the nearest reachable cell as it does for an object, and
/// never STOPs there; without `approach_if_cut_off` it has no distance to follow and turns on
/// the spot (there, for 200 steps, until the walk to the flight timed out).
#[test]
fn a_cut_off_stair_entrance_is_approached_not_turned_at() {
    let (stopped, x) = approach_closed_box(24, NavParams::default(), false);
    assert_eq!(stopped, None, "x = {x}");
    assert!(x > 2.8 - 0.6 && x < 2.8, "x = {x}");
    let obstacle = closed_box(24);
    let map = common::open_map(&obstacle, N, N);
    let goal = common::goal_at(80.5 * 0.05, 50.5 * 0.05, 0.3);
    let out = Navigator::new(NavParams::default()).plan_discrete(
        &map,
        &goal,
        20.5 * 0.05,
        50.5 * 0.05,
        0.0,
    );
    assert!(!out.decision.distance_cells.is_finite());
    assert_ne!(out.action, Action::MoveForward);
}

/// Drives into a box `half` cells from the goal: with the defaults the agent STOPs at the west
/// wall (x = `wall_x` m, less the inflation and the stop radius); with `short` (a smaller
/// approach stop distance) it never does.
fn stopped_at_the_west_wall_by_default_only(half: usize, wall_x: f32, short: f32) {
    let (stopped, x) = approach_closed_box(half, NavParams::default(), true);
    assert!(stopped.is_some(), "x = {x}");
    assert!(x > wall_x - 0.6 && x < wall_x, "x = {x}");
    let mut params = NavParams::default();
    params.discrete.approach_stop_cells = short;
    let (stopped, x) = approach_closed_box(half, params, true);
    assert_eq!(stopped, None, "x = {x}");
}

/// The box is 1 m wide (an object on a stand, mapped as one block with it): the nearest
/// reachable cell is within `approach_stop_cells` of the goal, so the agent STOPs there, at the
/// west wall; with that distance at 0 it never does.
#[test]
fn an_unreachable_goal_beside_a_free_cell_is_stopped_at_there() {
    stopped_at_the_west_wall_by_default_only(10, 3.5, 0.0);
}

/// The box is 1.8 m wide (a TV on a stand behind a plant, val 00171): the nearest reachable cell
/// is about 1 m from the goal, inside the success zone, which reaches 1 m from the object's
/// surface. The agent STOPs there; with the old 0.8 m (16 cells) it turned on the spot until the
/// time ran out.
#[test]
fn an_unreachable_goal_a_metre_from_the_nearest_free_cell_is_stopped_at_there() {
    stopped_at_the_west_wall_by_default_only(18, 3.1, 16.0);
}

/// The real-time pursuit into the box of [`closed_box`] (`half` cells), the dog's motion
/// integrated from the commands at 50 Hz: whether standing where it arrives is a STOP.
fn velocity_stand_in_is_stoppable(half: usize) -> bool {
    const MS: u64 = 1_000_000;
    let obstacle = closed_box(half);
    let map = common::open_map(&obstacle, N, N);
    let mut goal = common::goal_at(80.5 * 0.05, 50.5 * 0.05, 0.3);
    goal.stop_at_goal = true;
    goal.approach_if_cut_off = true;
    let mut nav = Navigator::new(NavParams::default());
    let (mut x, mut y, mut yaw) = (20.5 * 0.05, 50.5 * 0.05, 0.0f32);
    let dt = 0.02;
    for tick in 0..3000u64 {
        let v = nav.plan_velocity(
            tick * 20 * MS,
            true,
            1,
            &map,
            &goal,
            x,
            y,
            yaw,
            &VelocityLimits::TROT,
        );
        if v.reached {
            return nav.goal_is_stoppable();
        }
        let (s, c) = yaw.sin_cos();
        x += (v.vx * c - v.vy * s) * dt;
        y += (v.vx * s + v.vy * c) * dt;
        yaw += v.yaw_rate * dt;
    }
    panic!("the pursuit never arrived; at ({x}, {y})");
}

/// The real-time counterpart of the two box tests above: arriving at the cell nearest a goal
/// 1.2 m inside a wall is no STOP (the planner would flag an unreachable object as found), at the
/// cell beside a 1 m box it is.
#[test]
fn the_pursuit_stops_at_a_stand_in_only_within_the_approach_stop_distance() {
    assert!(!velocity_stand_in_is_stoppable(24));
    assert!(velocity_stand_in_is_stoppable(10));
}

/// Drives the discrete agent from column 70.5, row `row` (inside the stair band, columns
/// 60..80) east to a goal at column 92.5 on a map that keeps `stairs` off; true once reached.
fn walks_off_the_band(stairs: &[u8], row: f32) -> bool {
    let obstacle = vec![0u8; N * N];
    let map = MapView {
        avoid: Some(stairs),
        ..common::open_map(&obstacle, N, N)
    };
    let y = row * 0.05;
    let goal = common::goal_at(92.5 * 0.05, y, 0.3);
    let mut nav = Navigator::new(NavParams::default());
    let (mut x, mut yaw) = (70.5f32 * 0.05, 0.0f32);
    for step in 0..40 {
        let out = nav.plan_discrete(&map, &goal, x, y, yaw);
        assert!(
            out.decision.distance_cells.is_finite(),
            "step {step} at x = {x}"
        );
        if out.decision.reached {
            return x > 80.0 * 0.05;
        }
        match out.action {
            Action::MoveForward => x += 0.25 * yaw.cos(),
            Action::TurnLeft => yaw += std::f32::consts::FRAC_PI_6,
            Action::TurnRight => yaw -= std::f32::consts::FRAC_PI_6,
            _ => {}
        }
    }
    false
}

/// A robot standing on the stairs it keeps off (a climb that timed out at the head of a flight)
/// walks off them to a goal beyond, instead of turning on the spot on an island of three cells.
#[test]
fn a_robot_on_avoided_stairs_walks_off_them() {
    let mut stairs = vec![0u8; N * N];
    for r in 0..N {
        for c in 60..80 {
            stairs[r * N + c] = 3;
        }
    }
    assert!(walks_off_the_band(&stairs, 2.5 / 0.05));
    // So does one on a gap in the band the map did not label as stairs (a landing, a tread:
    // val 00083), 0.25 x 0.6 m, which the stairs shut it in.
    for r in 40..52 {
        for c in 68..73 {
            stairs[r * N + c] = 0;
        }
    }
    assert!(walks_off_the_band(&stairs, 46.5));
}

/// The stair entrance behind the agent is blocked with a disc of 0.6 m; the agent entered the
/// flight 0.48 m from the disc's centre, so the disc would cover it (val 00110, the same offsets).
#[test]
fn a_blocked_entrance_that_would_cover_the_agent_keeps_clear_of_it() {
    let obstacle = vec![0u8; N * N];
    let map = common::open_map(&obstacle, N, N);
    let mut goal = common::goal_at(0.8, 2.5, 0.15);
    goal.block = Some((3.36, 2.18, 0.6));
    let mut nav = Navigator::new(NavParams::default());
    let (mut x, mut y, mut yaw) = (3.0f32, 2.5f32, std::f32::consts::PI);
    for step in 0..30 {
        let out = nav.plan_discrete(&map, &goal, x, y, yaw);
        if step == 0 {
            // Still blocked where the agent is not: at the entrance.
            assert_eq!(
                nav.traversible()[43 * N + 67],
                0,
                "the entrance is not blocked"
            );
        }
        match out.action {
            Action::MoveForward => {
                x += 0.25 * yaw.cos();
                y += 0.25 * yaw.sin();
            }
            Action::TurnLeft => yaw += std::f32::consts::FRAC_PI_6,
            Action::TurnRight => yaw -= std::f32::consts::FRAC_PI_6,
            _ => {}
        }
        if out.decision.reached {
            break;
        }
    }
    assert!(x < 1.3, "the agent stayed at ({x}, {y})");
}
