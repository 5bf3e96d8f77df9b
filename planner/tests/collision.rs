//! Collision marks, escape manoeuvre, bounded retries and "stuck".

mod common;

use mfnp_planner::collision::{CollisionEvent, CollisionHandler, CollisionParams};
use mfnp_planner::local_policy::{Action, Pose2};

const N: usize = 40;

#[test]
fn blocked_forward_marks_cells_ahead_and_widens() {
    let mut h = CollisionHandler::new(CollisionParams::default());
    let mut map = vec![0u8; N * N];
    let p = Pose2 {
        x: 20.5,
        y: 20.5,
        heading: 0.0,
    };
    let ev = h.after_forward(p, p, &mut map, N, N).unwrap();
    let CollisionEvent::Collided { marked } = ev else {
        panic!("expected a collision")
    };
    assert!(marked >= 2);
    // Marked cells are ahead (+x) of the agent, 4..6 cells out.
    for r in 0..N {
        for c in 0..N {
            if map[r * N + c] > 0 {
                assert!((24..=26).contains(&c), "mark at col {c}");
            }
        }
    }
    let before = map.iter().filter(|&&v| v > 0).count();
    h.after_forward(p, p, &mut map, N, N).unwrap();
    let after = map.iter().filter(|&&v| v > 0).count();
    assert!(after > before, "second hit widens the block");
    // A real move is not a collision and marks stay (never wiped).
    let moved = Pose2 {
        x: 20.5,
        y: 25.5,
        heading: 0.0,
    };
    assert_eq!(
        h.after_forward(p, moved, &mut map, N, N).unwrap(),
        CollisionEvent::Moved
    );
    assert_eq!(map.iter().filter(|&&v| v > 0).count(), after);
}

#[test]
fn escape_then_stuck_after_bounded_retries() {
    let params = CollisionParams {
        escape_after: 3,
        max_escapes: 2,
        escape_turns: 2,
        ..Default::default()
    };
    let mut h = CollisionHandler::new(params);
    let mut map = vec![0u8; N * N];
    let p = Pose2 {
        x: 10.5,
        y: 10.5,
        heading: 1.0,
    };
    let mut first_turns = Vec::new();
    for escape in 0..3 {
        for _ in 0..3 {
            h.after_forward(p, p, &mut map, N, N).unwrap();
        }
        if escape < 2 {
            let plan: Vec<Action> = std::iter::from_fn(|| h.override_action()).collect();
            assert_eq!(plan.len(), 3);
            assert_eq!(plan[2], Action::MoveForward);
            assert_eq!(plan[0], plan[1]);
            first_turns.push(plan[0]);
            assert!(!h.is_stuck());
        }
    }
    assert_ne!(
        first_turns[0], first_turns[1],
        "escapes alternate direction"
    );
    assert!(h.is_stuck());
    assert_eq!(h.override_action(), None);
    assert!(map.iter().any(|&v| v > 0));
    assert!(h.after_forward(p, p, &mut map[..5], N, N).is_err());
}

/// An agent pinned in open space (an obstacle the map never shows) keeps colliding in every
/// direction it tries. Its marks must never close it in for good: the goal stays reachable
/// and the nearby marks are forgotten when they would cut it off. Without the clearance cost
/// (the marks alone) and with it (short-term goals then shun the marks, so it tries fewer
/// forwards in the same steps).
#[test]
fn pinned_agent_is_never_walled_in_by_its_own_marks() {
    use mfnp_planner::navigate::{NavParams, Navigator};
    for (weight, min_collisions) in [(0.0, 20), (1.0, 10)] {
        let (rows, cols) = (120, 120);
        let obstacle = vec![0u8; rows * cols];
        let map = common::open_map(&obstacle, rows, cols);
        let goal = common::goal_at(5.0, 3.0, 0.3);
        let mut params = NavParams::default();
        params.discrete.clearance_weight = weight;
        let mut nav = Navigator::new(params);
        let (x, y) = (2.0, 3.0);
        let mut yaw = 0.0f32;
        let mut forwards = 0;
        for step in 0..400 {
            let out = nav.plan_discrete(&map, &goal, x, y, yaw);
            assert!(
                out.decision.distance_cells.is_finite(),
                "weight {weight}, step {step}: goal cut off by collision marks"
            );
            match out.action {
                Action::TurnLeft => yaw += std::f32::consts::FRAC_PI_6,
                Action::TurnRight => yaw -= std::f32::consts::FRAC_PI_6,
                Action::MoveForward => forwards += 1, // the pose does not change: a collision
                _ => {}
            }
        }
        assert!(
            nav.total_collisions() > min_collisions,
            "weight {weight}: collisions {}",
            nav.total_collisions()
        );
        assert!(
            forwards > min_collisions,
            "weight {weight}: forwards {forwards}"
        );
        assert!(
            nav.forgotten_marks() > 0,
            "weight {weight}: the marks did ring the agent"
        );
    }
}
