//! A goal whose every cell is blocked (a stair entrance placed on the flight the planner keeps
//! off, a point in an inflated wall) is approached at the nearest free cells, not turned at.

mod common;

use mfnp_planner::local_policy::Action;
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
