//! Local policy in simulation: the discrete Habitat-style agent reaches goals in generated
//! maps, and neither policy commands motion into an inflated obstacle.

mod common;

use common::{random_boxes, Lcg};
use mfnp_planner::collision::{CollisionHandler, CollisionParams};
use mfnp_planner::fmm::{FastMarcher, SolveOptions, Sources};
use mfnp_planner::inflate::{build_traversible, Inflater, TraversibleParams};
use mfnp_planner::local_policy::{
    segment_clear, velocity_command, wrap, Action, DiscreteParams, DiscretePolicy, Pose2,
    PursuitParams, VelocityLimits,
};

const ROWS: usize = 100;
const COLS: usize = 100;

/// Raw-obstacle collision: move in 0.25-cell sub-steps, stop before the first obstacle cell.
fn sim_forward(free: &[u8], pose: Pose2, step: f32) -> Pose2 {
    let (s, c) = pose.heading.sin_cos();
    let mut p = pose;
    for k in 1..=(step / 0.25) as usize {
        let (x, y) = (pose.x + 0.25 * k as f32 * c, pose.y + 0.25 * k as f32 * s);
        let (r, cc) = (y.floor() as isize, x.floor() as isize);
        if r < 0
            || cc < 0
            || r as usize >= ROWS
            || cc as usize >= COLS
            || free[r as usize * COLS + cc as usize] == 0
        {
            break;
        }
        p.x = x;
        p.y = y;
    }
    p
}

struct World {
    free: Vec<u8>,
    obstacle: Vec<u8>,
}

fn world(seed: u64) -> World {
    let mut rng = Lcg(seed);
    let free = random_boxes(ROWS, COLS, 18, 4, 16, &mut rng);
    let obstacle = free.iter().map(|&f| (f == 0) as u8).collect();
    World { free, obstacle }
}

/// Free cells with clearance (not in the inflated map) reachable from each other.
fn pick_pair(w: &World, trav: &[u8], rng: &mut Lcg) -> Option<((usize, usize), (usize, usize))> {
    let mut fm = FastMarcher::new();
    for _ in 0..200 {
        let a = rng.range(0, ROWS * COLS);
        let b = rng.range(0, ROWS * COLS);
        if trav[a] == 0 || trav[b] == 0 || w.free[a] == 0 {
            continue;
        }
        let (ar, ac, br, bc) = (a / COLS, a % COLS, b / COLS, b % COLS);
        let d2 = (ar as f32 - br as f32).powi(2) + (ac as f32 - bc as f32).powi(2);
        if d2 < 30.0 * 30.0 {
            continue;
        }
        fm.solve(
            trav,
            ROWS,
            COLS,
            Sources::Cells(&[(br, bc)]),
            &SolveOptions::default(),
        )
        .ok()?;
        if fm.distance(ar as isize, ac as isize).is_finite() {
            return Some(((ar, ac), (br, bc)));
        }
    }
    None
}

#[test]
fn discrete_agent_reaches_goals_in_generated_maps() {
    let tp = TraversibleParams {
        inflate_radius: 2,
        ..Default::default()
    };
    let goal_radius = 2usize;
    let (mut episodes, mut successes) = (0, 0);
    let mut inflater = Inflater::new();
    let mut fm = FastMarcher::new();
    for seed in 0..30u64 {
        let w = world(seed + 100);
        let mut rng = Lcg(seed);
        let mut blocked = vec![0u8; ROWS * COLS];
        let mut trav = vec![0u8; ROWS * COLS];
        build_traversible(
            &mut inflater,
            &w.obstacle,
            None,
            ROWS,
            COLS,
            None,
            &tp,
            &mut blocked,
            &mut trav,
        )
        .unwrap();
        let Some((start, goal)) = pick_pair(&w, &trav, &mut rng) else {
            continue;
        };
        episodes += 1;
        let mut goal_mask = vec![0u8; ROWS * COLS];
        goal_mask[goal.0 * COLS + goal.1] = 1;
        let mut goal_big = vec![0u8; ROWS * COLS];
        inflater
            .dilate(&goal_mask, ROWS, COLS, goal_radius, 0, &mut goal_big)
            .unwrap();
        let mut collision = vec![0u8; ROWS * COLS];
        let mut handler = CollisionHandler::new(CollisionParams::default());
        let mut policy = DiscretePolicy::new(DiscreteParams::default());
        let heading = (rng.range(0, 12) as f32 * 30f32).to_radians();
        let mut pose = Pose2 {
            x: start.1 as f32 + 0.5,
            y: start.0 as f32 + 0.5,
            heading,
        };
        for _step in 0..500 {
            let cell = pose.cell();
            let agent = Some((cell.0 as usize, cell.1 as usize));
            build_traversible(
                &mut inflater,
                &w.obstacle,
                Some(&collision),
                ROWS,
                COLS,
                agent,
                &tp,
                &mut blocked,
                &mut trav,
            )
            .unwrap();
            fm.solve(
                &trav,
                ROWS,
                COLS,
                Sources::Mask(&goal_big),
                &SolveOptions::default(),
            )
            .unwrap();
            let dec = policy.act(&fm, &trav, pose, true);
            let action = handler.override_action().unwrap_or(dec.action);
            if action == Action::MoveForward
                && handler.consecutive() == 0
                && dec.action == Action::MoveForward
            {
                // The policy itself never sends the agent into an inflated cell.
                let (s, c) = pose.heading.sin_cos();
                assert!(segment_clear(
                    &trav,
                    ROWS,
                    COLS,
                    pose.x,
                    pose.y,
                    pose.x + 5.0 * c,
                    pose.y + 5.0 * s
                ));
            }
            match action {
                Action::Stop => {
                    let d = ((pose.y - goal.0 as f32 - 0.5).powi(2)
                        + (pose.x - goal.1 as f32 - 0.5).powi(2))
                    .sqrt();
                    if d <= 5.0 + goal_radius as f32 + 1.5 {
                        successes += 1;
                    }
                    break;
                }
                Action::MoveForward => {
                    let next = sim_forward(&w.free, pose, 5.0);
                    handler
                        .after_forward(pose, next, &mut collision, ROWS, COLS)
                        .unwrap();
                    pose = next;
                }
                Action::TurnLeft => pose.heading = wrap(pose.heading + 30f32.to_radians()),
                Action::TurnRight => pose.heading = wrap(pose.heading - 30f32.to_radians()),
                Action::LookUp | Action::LookDown => unreachable!("planner keeps the camera level"),
            }
            if handler.is_stuck() {
                break;
            }
        }
    }
    eprintln!("discrete agent: {successes}/{episodes} episodes reached the goal");
    assert!(episodes >= 20, "only {episodes} episodes generated");
    let rate = successes as f32 / episodes as f32;
    assert!(rate >= 0.85, "success {successes}/{episodes}");
}

#[test]
fn no_motion_into_inflated_obstacles() {
    let tp = TraversibleParams {
        inflate_radius: 3,
        ..Default::default()
    };
    let mut inflater = Inflater::new();
    let mut fm = FastMarcher::new();
    let mut rng = Lcg(99);
    let (mut forwards, mut moves) = (0, 0);
    for seed in 0..10u64 {
        let w = world(seed + 500);
        let mut blocked = vec![0u8; ROWS * COLS];
        let mut trav = vec![0u8; ROWS * COLS];
        build_traversible(
            &mut inflater,
            &w.obstacle,
            None,
            ROWS,
            COLS,
            None,
            &tp,
            &mut blocked,
            &mut trav,
        )
        .unwrap();
        let Some((_, goal)) = pick_pair(&w, &trav, &mut rng) else {
            continue;
        };
        fm.solve(
            &trav,
            ROWS,
            COLS,
            Sources::Cells(&[goal]),
            &SolveOptions::default(),
        )
        .unwrap();
        for _ in 0..300 {
            let i = rng.range(0, ROWS * COLS);
            if w.free[i] == 0 {
                continue;
            }
            let pose = Pose2 {
                x: (i % COLS) as f32 + rng.range(0, 100) as f32 / 100.0,
                y: (i / COLS) as f32 + rng.range(0, 100) as f32 / 100.0,
                heading: rng.range(0, 360) as f32 * std::f32::consts::PI / 180.0,
            };
            let mut policy = DiscretePolicy::default();
            if policy.act(&fm, &trav, pose, true).action == Action::MoveForward {
                forwards += 1;
                let (s, c) = pose.heading.sin_cos();
                assert!(segment_clear(
                    &trav,
                    ROWS,
                    COLS,
                    pose.x,
                    pose.y,
                    pose.x + 5.0 * c,
                    pose.y + 5.0 * s
                ));
            }
            for limits in [VelocityLimits::TROT, VelocityLimits::STAIRS] {
                let p = PursuitParams::default();
                let cmd = velocity_command(&fm, &trav, pose, &limits, &p);
                assert!(cmd.vx >= limits.vx_min && cmd.vx <= limits.vx_max);
                assert!(cmd.vy.abs() <= limits.vy_max && cmd.yaw_rate.abs() <= limits.yaw_rate_max);
                if cmd.vx != 0.0 || cmd.vy != 0.0 {
                    moves += 1;
                    let (s, c) = pose.heading.sin_cos();
                    let k = p.safety_horizon_s / p.cell_size_m;
                    let (dx, dy) = ((cmd.vx * c - cmd.vy * s) * k, (cmd.vx * s + cmd.vy * c) * k);
                    assert!(segment_clear(
                        &trav,
                        ROWS,
                        COLS,
                        pose.x,
                        pose.y,
                        pose.x + dx,
                        pose.y + dy
                    ));
                }
            }
        }
    }
    assert!(
        forwards > 50 && moves > 50,
        "forwards {forwards}, moves {moves}"
    );
}

#[test]
fn wall_ahead_means_no_translation() {
    // Agent at x = 50 facing +x, wall at column 53, goal behind the wall (gap far away).
    let mut obstacle = vec![0u8; ROWS * COLS];
    for r in 0..90 {
        obstacle[r * COLS + 53] = 1;
    }
    let tp = TraversibleParams {
        inflate_radius: 2,
        agent_clear_radius: 0,
        ..Default::default()
    };
    let mut inflater = Inflater::new();
    let (mut blocked, mut trav) = (vec![0u8; ROWS * COLS], vec![0u8; ROWS * COLS]);
    build_traversible(
        &mut inflater,
        &obstacle,
        None,
        ROWS,
        COLS,
        None,
        &tp,
        &mut blocked,
        &mut trav,
    )
    .unwrap();
    let fm = field_to(&trav, ROWS, COLS, (50, 60));
    let pose = Pose2 {
        x: 50.5,
        y: 50.5,
        heading: 0.0,
    };
    let dec = DiscretePolicy::default().act(&fm, &trav, pose, true);
    assert_ne!(dec.action, Action::MoveForward);
    let cmd = velocity_command(
        &fm,
        &trav,
        pose,
        &VelocityLimits::TROT,
        &PursuitParams::default(),
    );
    assert_eq!((cmd.vx, cmd.vy), (0.0, 0.0));
}

#[test]
fn continuous_command_slows_and_stops_near_goal() {
    let trav = vec![1u8; ROWS * COLS];
    let fm = field_to(&trav, ROWS, COLS, (50, 80));
    let p = PursuitParams::default();
    let far = velocity_command(
        &fm,
        &trav,
        Pose2 {
            x: 20.5,
            y: 50.5,
            heading: 0.0,
        },
        &VelocityLimits::TROT,
        &p,
    );
    let near = velocity_command(
        &fm,
        &trav,
        Pose2 {
            x: 72.5,
            y: 50.5,
            heading: 0.0,
        },
        &VelocityLimits::TROT,
        &p,
    );
    let at = velocity_command(
        &fm,
        &trav,
        Pose2 {
            x: 78.5,
            y: 50.5,
            heading: 0.0,
        },
        &VelocityLimits::TROT,
        &p,
    );
    assert!(
        (far.vx - 1.5).abs() < 1e-3,
        "full trot speed far away: {}",
        far.vx
    );
    assert!(near.vx > 0.0 && near.vx < far.vx);
    assert!(at.reached && at.vx == 0.0);
    // Facing away: rotate in place.
    let back = velocity_command(
        &fm,
        &trav,
        Pose2 {
            x: 20.5,
            y: 50.5,
            heading: 3.0,
        },
        &VelocityLimits::STAIRS,
        &p,
    );
    assert_eq!(back.vx, 0.0);
    assert!(back.yaw_rate.abs() > 0.0 && back.yaw_rate.abs() <= 0.7);
}

/// The distance field to one goal cell over `trav`.
fn field_to(trav: &[u8], rows: usize, cols: usize, goal: (usize, usize)) -> FastMarcher {
    let mut fm = FastMarcher::new();
    fm.solve(
        trav,
        rows,
        cols,
        Sources::Cells(&[goal]),
        &SolveOptions::default(),
    )
    .unwrap();
    fm
}

/// A wall along the bottom rows, the goal far east in the agent's row: the short-term goal
/// keeps to the agent's row without the clearance cost, and steers away from the wall with it.
#[test]
fn clearance_cost_steers_short_term_goals_off_walls() {
    let (rows, cols) = (60usize, 100usize);
    let trav: Vec<u8> = (0..rows * cols).map(|i| u8::from(i / cols > 20)).collect();
    let fm = field_to(&trav, rows, cols, (22, 95));
    let pose = Pose2 {
        x: 10.5,
        y: 22.5,
        heading: 0.0,
    };
    let stg_row = |weight: f32| {
        let mut p = DiscretePolicy::new(DiscreteParams {
            clearance_weight: weight,
            ..DiscreteParams::default()
        });
        p.act(&fm, &trav, pose, false)
            .stg
            .expect("a short-term goal")
            .0
    };
    assert_eq!(stg_row(0.0), 22, "straight at the goal without the cost");
    assert!(
        stg_row(1.0) >= 24,
        "away from the wall with it: row {}",
        stg_row(1.0)
    );
}

/// Integrates velocity commands at 50 Hz on `trav` from `pose` until the goal is reached or
/// `secs` pass; returns the final command's `reached` and the pose.
fn pursue(trav: &[u8], goal: (usize, usize), mut pose: Pose2, secs: f32) -> (bool, Pose2) {
    let mut fm = FastMarcher::new();
    fm.solve(
        trav,
        ROWS,
        COLS,
        Sources::Cells(&[goal]),
        &SolveOptions::default(),
    )
    .unwrap();
    let p = PursuitParams::default();
    let dt = 0.02;
    for _ in 0..(secs / dt) as usize {
        let cmd = velocity_command(&fm, trav, pose, &VelocityLimits::TROT, &p);
        if cmd.reached {
            return (true, pose);
        }
        let (s, c) = pose.heading.sin_cos();
        let k = dt / p.cell_size_m;
        pose.x += (cmd.vx * c - cmd.vy * s) * k;
        pose.y += (cmd.vx * s + cmd.vy * c) * k;
        pose.heading = wrap(pose.heading + cmd.yaw_rate * dt);
        let cell = pose.cell();
        assert!(
            trav[cell.0 as usize * COLS + cell.1 as usize] > 0,
            "entered a blocked cell at {pose:?}"
        );
    }
    (false, pose)
}

#[test]
fn the_pursuit_rounds_a_corner_it_stands_next_to() {
    // An L-shaped corridor 8 cells wide: along row 20..28 to column 48, then down column
    // 40..48. The robot stands one cell from the inner corner (row 27, column 39) facing the
    // lookahead beyond it; the straight line there cuts the corner.
    let mut trav = vec![0u8; ROWS * COLS];
    for r in 0..ROWS {
        for c in 0..COLS {
            let across = (20..28).contains(&r) && (5..48).contains(&c);
            let down = (40..48).contains(&c) && (20..90).contains(&r);
            trav[r * COLS + c] = u8::from(across || down);
        }
    }
    for (x, y, heading) in [(38.5, 26.5, 0.6), (38.0, 27.5, 0.9), (30.0, 24.0, 0.0)] {
        let start = Pose2 { x, y, heading };
        let (reached, end) = pursue(&trav, (80, 44), start, 60.0);
        assert!(reached, "from {start:?} stopped at {end:?}");
    }
}

/// A room (columns 20..=49) and, from its east edge, a one-cell channel that bends north to
/// the goal: the channel's cells on the short-term-goal ring are out of sight, and the room's
/// are all farther from the goal than the agent. With the goal a target 9 cells away, the agent
/// STOPs there; without the stall stop it would head back into the room (and, in the episode
/// this came from, walk back and forth beside the target until the time ran out).
#[test]
fn a_target_the_agent_cannot_get_nearer_to_is_stopped_at() {
    let mut trav = vec![0u8; ROWS * COLS];
    for r in 40..60 {
        for c in 20..50 {
            trav[r * COLS + c] = 1;
        }
    }
    for (r, c) in [
        (50, 50),
        (50, 51),
        (49, 51),
        (48, 51),
        (47, 51),
        (46, 51),
        (46, 52),
        (46, 53),
    ] {
        trav[r * COLS + c] = 1;
    }
    let fm = field_to(&trav, ROWS, COLS, (46, 53));
    let pose = Pose2 {
        x: 48.5,
        y: 50.5,
        heading: 0.0,
    };
    let act = |stall_stop_cells: f32| {
        DiscretePolicy::new(DiscreteParams {
            stall_stop_cells,
            ..DiscreteParams::default()
        })
        .act(&fm, &trav, pose, true)
    };
    let stalled = act(10.0);
    assert!(stalled.distance_cells > 5.0 && stalled.distance_cells <= 10.0);
    assert_eq!(stalled.action, Action::Stop, "{stalled:?}");
    let walks_on = act(0.0);
    assert_ne!(walks_on.action, Action::Stop, "{walks_on:?}");
    assert!(walks_on.replan, "no ring cell is nearer: {walks_on:?}");
}

/// Walks the discrete agent (exact 0.25 m steps and 30 degree turns) across an open field to a
/// goal 20 degrees off its heading; returns (turns, forward steps, reached).
/// Without the walking dead band, which hides the ring's swings as well (the aim on its own).
fn walk_open_field(aim_cells: usize) -> (usize, usize, bool) {
    walk_open_field_with(
        DiscreteParams {
            aim_cells,
            walk_deadband_rad: 15f32.to_radians(),
            ..DiscreteParams::default()
        },
        (80, 90),
    )
}

fn walk_open_field_with(params: DiscreteParams, goal: (usize, usize)) -> (usize, usize, bool) {
    let trav = vec![1u8; ROWS * COLS];
    let fm = field_to(&trav, ROWS, COLS, goal);
    let mut policy = DiscretePolicy::new(params);
    let mut pose = Pose2 {
        x: 10.5,
        y: 50.5,
        heading: 0.0,
    };
    let (mut turns, mut forward) = (0, 0);
    for _ in 0..200 {
        let d = policy.act(&fm, &trav, pose, false);
        if d.reached {
            return (turns, forward, true);
        }
        match d.action {
            Action::MoveForward => {
                pose.x += 5.0 * pose.heading.cos();
                pose.y += 5.0 * pose.heading.sin();
                forward += 1;
            }
            Action::TurnLeft => {
                pose.heading += std::f32::consts::FRAC_PI_6;
                turns += 1;
            }
            Action::TurnRight => {
                pose.heading -= std::f32::consts::FRAC_PI_6;
                turns += 1;
            }
            _ => {}
        }
    }
    (turns, forward, false)
}

/// A way 15 degrees off the turn lattice, between two headings: with the walking dead band the
/// agent steps on along one heading and corrects now and then, instead of turning left and
/// right by turns (left, forward, right, forward).
#[test]
fn a_walking_dead_band_costs_fewer_turns_between_two_headings() {
    let walk = |deg: f32| {
        walk_open_field_with(
            DiscreteParams {
                walk_deadband_rad: deg.to_radians(),
                ..DiscreteParams::default()
            },
            // 79 columns east and 21 rows south of the start: 15 degrees.
            (72, 90),
        )
    };
    let (turns_off, fwd_off, reached_off) = walk(15.0);
    let (turns_on, fwd_on, reached_on) = walk(25.0);
    eprintln!("walking band 25: {turns_on} turns / {fwd_on} steps; 15: {turns_off} / {fwd_off}");
    assert!(reached_off && reached_on);
    assert!(
        turns_on < turns_off,
        "walking band 25: {turns_on} turns / {fwd_on} steps; 15: {turns_off} / {fwd_off}"
    );
}

/// Steering at a point 1 m along the way instead of at the ring cell one step ahead: the same
/// field, fewer turns (the ring cell swings across the dead band with the field's cell-scale
/// noise).
#[test]
fn aiming_further_along_the_way_costs_fewer_turns() {
    let (turns_ring, fwd_ring, reached_ring) = walk_open_field(0);
    let (turns_aim, fwd_aim, reached_aim) = walk_open_field(20);
    eprintln!("aim: {turns_aim} turns / {fwd_aim} steps; ring: {turns_ring} / {fwd_ring}");
    assert!(reached_ring && reached_aim);
    assert!(
        turns_aim < turns_ring,
        "aim: {turns_aim} turns / {fwd_aim} steps; ring: {turns_ring} / {fwd_ring}"
    );
}
