//! Real-time stuck handling: detection from commands vs displacement, the escape sequence,
//! bounded retries, and the Navigator marking cells ahead and re-planning around them.

mod common;

use mfnp_planner::local_policy::{VelocityCommand, VelocityLimits};
use mfnp_planner::navigate::{NavParams, Navigator};
use mfnp_planner::stuck::{Phase, StuckMonitor, StuckParams};

const MS: u64 = 1_000_000;

fn forward() -> VelocityCommand {
    VelocityCommand {
        vx: 0.5,
        ..VelocityCommand::default()
    }
}

/// Feed `ticks` ticks at 50 Hz from `t` with the robot pinned at (x, y); returns the outputs.
fn run_pinned(
    m: &mut StuckMonitor,
    t: &mut u64,
    ticks: usize,
    x: f32,
    y: f32,
) -> Vec<mfnp_planner::stuck::StuckOutput> {
    (0..ticks)
        .map(|_| {
            *t += 20 * MS;
            m.step(*t, x, y, forward(), || true, true)
        })
        .collect()
}

#[test]
fn a_robot_that_moves_is_never_stuck() {
    let mut m = StuckMonitor::default();
    let mut t = 0;
    for i in 0..1000 {
        t += 20 * MS;
        // 0.5 m/s commanded, 0.4 m/s achieved.
        let out = m.step(t, i as f32 * 0.008, 0.0, forward(), || true, true);
        assert!(!out.mark_ahead);
        assert_eq!(out.cmd, forward());
    }
    assert_eq!(m.detections, 0);
}

#[test]
fn turning_in_place_is_not_stuck() {
    let mut m = StuckMonitor::default();
    let mut t = 0;
    let spin = VelocityCommand {
        yaw_rate: 0.5,
        ..VelocityCommand::default()
    };
    for _ in 0..500 {
        t += 20 * MS;
        assert!(!m.step(t, 1.0, 1.0, spin, || true, true).mark_ahead);
    }
}

#[test]
fn pinned_robot_backs_off_turns_and_resumes() {
    let p = StuckParams::default();
    let mut m = StuckMonitor::new(p);
    let mut t = 0;
    let outs = run_pinned(&mut m, &mut t, 400, 2.0, 2.0);
    let first = outs
        .iter()
        .position(|o| o.mark_ahead)
        .expect("stuck detected");
    // Not before a whole window of forward commands.
    assert!(
        first as f32 * 0.02 >= p.window_s - 0.05,
        "detected after {first} ticks"
    );
    assert!(first as f32 * 0.02 <= p.window_s + 0.1);
    let after = &outs[first + 1..];
    let backing: Vec<_> = after.iter().take_while(|o| o.cmd.vx < 0.0).collect();
    assert!(!backing.is_empty(), "backs off first");
    assert!(backing
        .iter()
        .all(|o| (o.cmd.vx + p.backup_speed).abs() < 1e-6));
    let rest = &after[backing.len()..];
    let turning: Vec<_> = rest.iter().take_while(|o| o.cmd.yaw_rate != 0.0).collect();
    assert!(!turning.is_empty(), "then turns");
    assert!(turning.iter().all(|o| o.cmd.vx == 0.0));
    // Then the planner's command passes again.
    assert!(rest[turning.len()..].iter().any(|o| o.cmd == forward()));
}

/// Ticks from the start until the first detection, with the robot pinned and `cmd(tick)`
/// commanded; `goal_every` ticks a new goal arrives.
fn ticks_to_detection(cmd: impl Fn(usize) -> VelocityCommand, goal_every: usize) -> usize {
    let mut m = StuckMonitor::default();
    let mut t = 0;
    for i in 0..1000 {
        t += 20 * MS;
        if goal_every > 0 && i > 0 && i % goal_every == 0 {
            m.new_goal();
        }
        if m.step(t, 2.0, 2.0, cmd(i), || true, true).mark_ahead {
            return i;
        }
    }
    panic!("never detected");
}

#[test]
fn new_goals_do_not_restart_the_window() {
    // The decider re-decides every 1.5 s while the dog pushes against a glass door: still
    // detected one window after the push began, not never.
    let window_ticks = (StuckParams::default().window_s / 0.02).round() as usize;
    let n = ticks_to_detection(|_| forward(), 75);
    assert!(
        n >= window_ticks - 2 && n <= window_ticks + 5,
        "detected after {n} ticks"
    );
}

#[test]
fn a_slow_tick_now_and_then_does_not_restart_the_window() {
    // One tick in ten below the monitor's speed (the pursuit re-planning): detected as if
    // every tick had pushed. A push that is mostly slow is not a push.
    let window_ticks = (StuckParams::default().window_s / 0.02).round() as usize;
    let dip = |i: usize| VelocityCommand {
        vx: if i % 10 == 9 { 0.05 } else { 0.5 },
        ..VelocityCommand::default()
    };
    let n = ticks_to_detection(dip, 0);
    assert!(
        n >= window_ticks - 2 && n <= window_ticks + 5,
        "detected after {n} ticks"
    );
    let mut m = StuckMonitor::default();
    let mut t = 0;
    for i in 0..1000 {
        t += 20 * MS;
        let slow = VelocityCommand {
            vx: if i % 2 == 0 { 0.05 } else { 0.5 },
            ..VelocityCommand::default()
        };
        assert!(!m.step(t, 2.0, 2.0, slow, || true, true).mark_ahead);
    }
}

#[test]
fn a_new_goal_lifts_a_give_up() {
    let mut m = StuckMonitor::default();
    let mut t = 0;
    while m.phase() != Phase::GaveUp {
        run_pinned(&mut m, &mut t, 50, 2.0, 2.0);
        assert!(t < 60_000 * MS, "never gave up");
    }
    m.new_goal();
    assert_eq!(m.phase(), Phase::Tracking);
    assert_eq!(run_pinned(&mut m, &mut t, 1, 2.0, 2.0)[0].cmd, forward());
}

#[test]
fn held_blocked_for_a_window_escapes_too() {
    let p = StuckParams::default();
    let mut m = StuckMonitor::new(p);
    let blocked = VelocityCommand {
        blocked: true,
        lookahead: Some((45.0, 40.0)),
        ..VelocityCommand::default()
    };
    let mut t = 0;
    let outs: Vec<_> = (0..200)
        .map(|_| {
            t += 20 * MS;
            m.step(t, 2.0, 2.0, blocked, || true, true)
        })
        .collect();
    let first = outs
        .iter()
        .position(|o| o.mark_ahead)
        .expect("stuck detected");
    assert!(first as f32 * 0.02 >= p.window_s - 0.05);
    assert!(outs[first + 1].cmd.vx < 0.0, "backs off");
    // Blocked without a path (no lookahead) is not stuck: there is nothing ahead to mark.
    let mut m = StuckMonitor::new(p);
    let no_path = VelocityCommand {
        blocked: true,
        ..VelocityCommand::default()
    };
    for _ in 0..200 {
        t += 20 * MS;
        assert!(!m.step(t, 2.0, 2.0, no_path, || true, true).mark_ahead);
    }
}

#[test]
fn escapes_alternate_sides_and_give_up_after_the_bound() {
    let p = StuckParams::default();
    let mut m = StuckMonitor::new(p);
    let mut t = 0;
    let outs = run_pinned(&mut m, &mut t, 3000, 5.0, 5.0);
    let marks = outs.iter().filter(|o| o.mark_ahead).count() as u32;
    assert_eq!(
        marks,
        p.max_escapes + 1,
        "bounded retries, then one give-up"
    );
    let turns: Vec<f32> = outs
        .windows(2)
        .filter(|w| w[0].cmd.yaw_rate == 0.0 && w[1].cmd.yaw_rate != 0.0)
        .map(|w| w[1].cmd.yaw_rate.signum())
        .collect();
    assert!(turns.len() >= 2);
    assert!(
        turns.windows(2).all(|w| w[0] != w[1]),
        "sides alternate: {turns:?}"
    );
    assert_eq!(m.phase(), Phase::GaveUp);
    let last = outs.last().unwrap();
    assert!(last.cmd.blocked && last.cmd.vx == 0.0 && last.cmd.yaw_rate == 0.0);
    // A new goal lifts the give-up.
    m.reset();
    t += 20 * MS;
    assert_eq!(m.step(t, 5.0, 5.0, forward(), || true, true).cmd, forward());
}

#[test]
fn no_backing_into_blocked_cells() {
    let mut m = StuckMonitor::default();
    let mut t = 0;
    let mut backed = false;
    for _ in 0..400 {
        t += 20 * MS;
        backed |= m.step(t, 1.0, 1.0, forward(), || false, true).cmd.vx < 0.0;
    }
    assert!(m.detections > 0);
    assert!(!backed, "rear not clear: turn without reversing");
}

#[test]
fn standing_up_is_not_stuck() {
    let mut m = StuckMonitor::default();
    let mut t = 0;
    for _ in 0..500 {
        t += 20 * MS;
        assert!(!m.step(t, 1.0, 1.0, forward(), || true, false).mark_ahead);
    }
    assert_eq!(m.detections, 0);
}

#[test]
fn nan_pose_passes_through_without_panicking() {
    let mut m = StuckMonitor::default();
    for i in 0..300u64 {
        let out = m.step(i * 20 * MS, f32::NAN, 0.0, forward(), || true, true);
        assert_eq!(out.cmd, forward());
    }
    assert_eq!(m.detections, 0);
}

/// The navigator on an open map with a goal ahead; the pose never changes (an obstacle the
/// map does not show). It must mark cells ahead and re-plan so the field goes around them.
#[test]
fn navigator_marks_ahead_and_replans_when_pinned() {
    let (rows, cols) = (80, 80);
    let obstacle = vec![0u8; rows * cols];
    let map = common::open_map(&obstacle, rows, cols);
    let goal = common::goal_at(3.5, 2.0, 0.2);
    let mut nav = Navigator::new(NavParams::default());
    let (x, y, yaw) = (1.0, 2.0, 0.0);
    let free_before = {
        let _ = nav.plan_velocity(0, true, 1, &map, &goal, x, y, yaw, &VelocityLimits::TROT);
        nav.traversible().iter().filter(|&&v| v > 0).count()
    };
    let mut t = 0;
    let mut saw_forward = false;
    for _ in 0..200 {
        t += 20 * MS;
        let v = nav.plan_velocity(t, true, 1, &map, &goal, x, y, yaw, &VelocityLimits::TROT);
        saw_forward |= v.vx > 0.0;
    }
    assert!(saw_forward);
    assert_eq!(nav.stuck_detections(), 1);
    let free_after = nav.traversible().iter().filter(|&&v| v > 0).count();
    assert!(
        free_after < free_before,
        "the re-planned grid holds the marks ({free_before} -> {free_after} free cells)"
    );
    // Cells just ahead of the robot are no longer traversible.
    let (r, c) = ((y / 0.05) as usize, (x / 0.05) as usize + 5);
    assert_eq!(nav.traversible()[r * cols + c], 0);
}

/// The decider's point ahead along a flight is moved on before it is reached: the pursuit does
/// not slow for it (it did, for each one in turn, and walked down flights at half speed).
#[test]
fn a_pass_through_goal_is_walked_at_full_speed_and_a_goal_is_slowed_for() {
    let (rows, cols) = (80, 80);
    let obstacle = vec![0u8; rows * cols];
    let map = common::open_map(&obstacle, rows, cols);
    let lim = VelocityLimits::STAIRS;
    let speed = |pass_through: bool| {
        let goal = mfnp_planner::navigate::GoalSpec {
            pass_through,
            ..common::goal_at(2.8, 2.0, 0.2)
        };
        let mut nav = Navigator::new(NavParams::default());
        nav.plan_velocity(0, true, 1, &map, &goal, 2.0, 2.0, 0.0, &lim)
            .vx
    };
    let (through, to) = (speed(true), speed(false));
    assert!(
        (through - lim.vx_max).abs() < 1e-3,
        "{through} m/s past a waypoint"
    );
    assert!(to < 0.9 * lim.vx_max, "{to} m/s 0.8 m before a goal");
}
