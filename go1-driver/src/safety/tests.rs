//! Unit tests of the safety logic. Time is simulated in 2 ms ticks.

use super::*;

const TICK: Duration = Duration::from_millis(2);

fn ms(n: u64) -> Duration {
    Duration::from_millis(n)
}

fn walk(gait_type: u8, vx: f32, vy: f32, yaw: f32) -> HighCmd {
    HighCmd {
        mode: mode::WALK,
        gait_type,
        velocity: [vx, vy],
        yaw_speed: yaw,
        ..HighCmd::default()
    }
}

fn with_mode(m: u8) -> HighCmd {
    HighCmd {
        mode: m,
        ..HighCmd::default()
    }
}

fn req(cmd: HighCmd, valid_until: Duration) -> Request {
    Request {
        cmd,
        valid_until,
        origin: Origin::Planner,
    }
}

/// A supervisor past startup (no stand-up/settle time), ticked once at t = 0.
fn ready(cfg: SafetyConfig) -> Supervisor {
    let cfg = SafetyConfig {
        stand_up: Duration::ZERO,
        settle: Duration::ZERO,
        ..cfg
    };
    let mut s = Supervisor::new(cfg, Duration::ZERO);
    s.tick(Duration::ZERO, None);
    assert_eq!(s.phase(), Phase::Holding);
    s
}

/// Ticks every 2 ms from `from` (exclusive) to `to` (inclusive) with a fixed request,
/// returning the last output.
fn run_until(
    s: &mut Supervisor,
    from: Duration,
    to: Duration,
    r: Option<&Request>,
    mut each: impl FnMut(Duration, &TickOutput),
) -> TickOutput {
    let mut t = from;
    let mut last = None;
    while t < to {
        t += TICK;
        let o = s.tick(t, r);
        each(t, &o);
        last = Some(o);
    }
    last.expect("at least one tick")
}

fn has(o: &TickOutput, e: Event) -> bool {
    o.events.iter().any(|x| *x == e)
}

#[test]
fn gait_table_matches_reference() {
    let t = gait_limits(gait::TROT).unwrap();
    assert_eq!(
        (t.vx.min, t.vx.max, t.vy.max, t.yaw_speed.max),
        (-1.1, 1.5, 1.0, 4.0)
    );
    let r = gait_limits(gait::TROT_RUNNING).unwrap();
    assert_eq!(
        (r.vx.min, r.vx.max, r.vy.min, r.yaw_speed.min),
        (-2.5, 3.5, -1.0, -4.0)
    );
    let c = gait_limits(gait::CLIMB_STAIR).unwrap();
    assert_eq!(
        (c.vx.min, c.vx.max, c.vy.max, c.yaw_speed.max),
        (-0.2, 0.25, 0.15, 0.7)
    );
    assert_eq!(gait_limits(gait::TROT_OBSTACLE), Some(c));
    assert_eq!(gait_limits(gait::IDLE).unwrap().vx.max, 0.0);
    assert_eq!(gait_limits(5), None);
    assert_eq!(gait_limits(255), None);
}

#[test]
fn clamps_velocity_per_gait() {
    let cases = [
        (gait::TROT, [2.0, -3.0, 9.0], [1.5, -1.0, 4.0]),
        (gait::TROT, [-2.0, 0.5, -0.5], [-1.1, 0.5, -0.5]),
        (gait::TROT_RUNNING, [4.0, 0.0, 0.0], [3.5, 0.0, 0.0]),
        (gait::TROT_RUNNING, [-3.0, 0.0, 0.0], [-2.5, 0.0, 0.0]),
        (gait::CLIMB_STAIR, [0.3, 0.2, -1.0], [0.25, 0.15, -0.7]),
        (gait::CLIMB_STAIR, [-0.3, -0.2, 1.0], [-0.2, -0.15, 0.7]),
    ];
    for (g, v, want) in cases {
        let s = sanitize(&walk(g, v[0], v[1], v[2]), Origin::Planner).unwrap();
        assert_eq!(
            [s.cmd.velocity[0], s.cmd.velocity[1], s.cmd.yaw_speed],
            want,
            "gait {g}"
        );
        assert!(s.violations.contains(Violations::CLAMPED));
    }
    let ok = sanitize(&walk(gait::TROT, 1.0, 0.2, 1.0), Origin::Planner).unwrap();
    assert!(ok.violations.is_empty());
    assert_eq!(ok.cmd.velocity, [1.0, 0.2]);
}

#[test]
fn clamps_pose_fields() {
    let mut c = HighCmd {
        mode: mode::FORCE_STAND,
        body_height: -0.5,
        foot_raise_height: 0.1,
        euler: [1.0, -1.0, 1.0],
        ..HighCmd::default()
    };
    let s = sanitize(&c, Origin::Planner).unwrap();
    assert_eq!(s.cmd.body_height, -0.13);
    assert_eq!(s.cmd.foot_raise_height, 0.03);
    assert_eq!(s.cmd.euler, [0.75, -0.75, 0.6]);
    assert!(s.violations.contains(Violations::CLAMPED));
    c.body_height = 0.2;
    c.foot_raise_height = -0.2;
    c.euler = [-1.0, 1.0, -1.0];
    let s = sanitize(&c, Origin::Planner).unwrap();
    assert_eq!((s.cmd.body_height, s.cmd.foot_raise_height), (0.03, -0.06));
    assert_eq!(s.cmd.euler, [-0.75, 0.75, -0.6]);
}

#[test]
fn non_finite_becomes_zero() {
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let mut c = walk(gait::TROT, bad, bad, bad);
        c.body_height = bad;
        c.foot_raise_height = bad;
        c.euler = [bad; 3];
        let s = sanitize(&c, Origin::Planner).unwrap();
        assert_eq!(s.cmd.velocity, [0.0, 0.0]);
        assert_eq!(s.cmd.yaw_speed, 0.0);
        assert_eq!(s.cmd.body_height, 0.0);
        assert_eq!(s.cmd.foot_raise_height, 0.0);
        assert_eq!(s.cmd.euler, [0.0; 3]);
        assert!(s.violations.contains(Violations::NON_FINITE));
    }
}

#[test]
fn mode_allow_list() {
    for m in [0, 1, 2, 5, 6, 8] {
        assert!(mode_allowed(m, Origin::Planner), "mode {m}");
        assert!(mode_allowed(m, Origin::Operator), "mode {m}");
    }
    assert!(!mode_allowed(7, Origin::Planner));
    assert!(mode_allowed(7, Origin::Operator));
    for m in [3, 4, 9, 10, 11, 12, 13, 14, 15, 100, 255] {
        assert!(!mode_allowed(m, Origin::Planner), "mode {m}");
        assert!(!mode_allowed(m, Origin::Operator), "mode {m}");
    }
    let c = with_mode(10);
    assert_eq!(sanitize(&c, Origin::Operator), Err(RefusedMode(10)));
}

#[test]
fn unknown_gait_refused_and_still() {
    let s = sanitize(&walk(9, 1.0, 0.0, 0.0), Origin::Planner).unwrap();
    assert!(s.violations.contains(Violations::GAIT_REFUSED));
    assert_eq!(s.cmd.gait_type, gait::IDLE);
    assert_eq!(s.cmd.velocity, [0.0, 0.0]);
}

#[test]
fn sanitize_zeroes_reserved_bytes_and_non_walk_velocity() {
    let mut c = walk(gait::TROT, 0.5, 0.0, 0.0);
    c.mode = mode::FORCE_STAND;
    c.speed_level = 2;
    c.position = [1.0, 2.0];
    c.led = [7; 12];
    c.wireless_remote = [9; 40];
    c.bms_reserve = [1, 2, 3];
    c.reserve = 0xDEAD;
    c.header.sn = [1, 2];
    let s = sanitize(&c, Origin::Planner).unwrap().cmd;
    let want = HighCmd {
        mode: mode::FORCE_STAND,
        gait_type: gait::TROT,
        ..HighCmd::default()
    };
    assert_eq!(s, want);
    // bms.off is structurally 0 on the wire.
    assert_eq!(s.encode()[65], 0);
}

#[test]
fn startup_stands_up_then_settles_and_holds_walk_requests() {
    let cfg = SafetyConfig::default();
    let mut s = Supervisor::new(cfg, Duration::ZERO);
    let r = req(walk(gait::TROT, 1.0, 0.0, 0.0), ms(100_000));
    let o = s.tick(Duration::ZERO, Some(&r));
    assert_eq!(o.cmd.mode, mode::STAND_UP);
    assert_eq!(o.cmd.velocity, [0.0, 0.0]);
    assert!(o.violations.contains(Violations::HELD_IN_STARTUP));
    assert!(has(&o, Event::Violations(Violations::HELD_IN_STARTUP)));
    assert!(!s.accepts_motion());

    let mut saw = Vec::new();
    let end = cfg.stand_up + cfg.settle;
    run_until(&mut s, Duration::ZERO, end - TICK, Some(&r), |t, o| {
        assert_eq!(o.cmd.velocity, [0.0, 0.0], "at {t:?}");
        let want = if t < cfg.stand_up {
            mode::STAND_UP
        } else {
            mode::FORCE_STAND
        };
        assert_eq!(o.cmd.mode, want, "at {t:?}");
        saw.extend(o.events.iter().copied());
    });
    assert!(saw.contains(&Event::Phase {
        from: Phase::StandingUp,
        to: Phase::Settling
    }));
    let o = s.tick(end, Some(&r));
    assert!(has(
        &o,
        Event::Phase {
            from: Phase::Settling,
            to: Phase::Holding
        }
    ));
    assert!(has(
        &o,
        Event::Phase {
            from: Phase::Holding,
            to: Phase::Following
        }
    ));
    assert_eq!(o.cmd.mode, mode::WALK);
    // Walking starts from zero on the ramp, not at the requested speed.
    assert!(o.cmd.velocity[0] > 0.0 && o.cmd.velocity[0] <= 0.0021);
}

#[test]
fn ramp_limits_acceleration() {
    let mut s = ready(SafetyConfig::default());
    let r = req(walk(gait::TROT, 1.0, 0.0, 2.0), ms(10_000));
    let mut prev = [0.0f32; 3];
    run_until(&mut s, Duration::ZERO, ms(1000), Some(&r), |_, o| {
        let v = [o.cmd.velocity[0], o.cmd.velocity[1], o.cmd.yaw_speed];
        assert!(v[0] - prev[0] <= 1.0 * 0.002 + 1e-6);
        assert!(v[2] - prev[2] <= 2.0 * 0.002 + 1e-6);
        prev = v;
    });
    // 1 m/s at 1 m/s² and 2 rad/s at 2 rad/s² both take one second.
    assert!((prev[0] - 1.0).abs() < 1e-3, "{prev:?}");
    assert!((prev[2] - 2.0).abs() < 2e-3, "{prev:?}");
    let o = run_until(&mut s, ms(1000), ms(1010), Some(&r), |_, _| {});
    assert_eq!(o.cmd.velocity[0], 1.0);
    assert_eq!(o.cmd.yaw_speed, 2.0);
}

#[test]
fn ramp_is_vector_limited_and_configurable() {
    let cfg = SafetyConfig {
        max_linear_accel: 0.5,
        ..SafetyConfig::default()
    };
    let mut s = ready(cfg);
    let r = req(walk(gait::TROT, 1.0, 1.0, 0.0), ms(10_000));
    let o = run_until(&mut s, Duration::ZERO, ms(100), Some(&r), |_, _| {});
    let speed = o.cmd.velocity[0].hypot(o.cmd.velocity[1]);
    assert!((speed - 0.05).abs() < 1e-4, "{speed}");
}

#[test]
fn stalled_loop_cannot_jump() {
    let mut s = ready(SafetyConfig::default());
    let r = req(walk(gait::TROT, 1.0, 0.0, 0.0), ms(10_000));
    s.tick(ms(2), Some(&r));
    let o = s.tick(ms(2002), Some(&r)); // two seconds without a tick
    assert!(
        o.cmd.velocity[0] <= 0.002 + 0.010 + 1e-6,
        "{:?}",
        o.cmd.velocity
    );
}

fn assert_deadman_stops(tick_every: Duration) {
    let mut s = ready(SafetyConfig::default());
    let expiry = ms(5000);
    let r = req(walk(gait::TROT_RUNNING, 3.5, 1.0, 4.0), expiry);
    run_until(&mut s, Duration::ZERO, ms(4990), Some(&r), |_, _| {});
    assert_eq!(s.output().velocity[0], 3.5);
    let mut t = ms(4990);
    let mut prev = 3.5f32;
    let mut events = Vec::new();
    while t < ms(5400) {
        t += tick_every;
        let o = s.tick(t, Some(&r)); // the same, now stale, request keeps coming
        events.extend(o.events.iter().copied());
        assert_eq!(o.cmd.mode, mode::WALK);
        assert!(o.cmd.velocity[0] <= prev, "non-monotone at {t:?}");
        prev = o.cmd.velocity[0];
        if t >= expiry + DEADMAN_STOP_MAX {
            assert_eq!(o.cmd.velocity, [0.0, 0.0], "at {t:?}");
            assert_eq!(o.cmd.yaw_speed, 0.0, "at {t:?}");
        }
    }
    assert!(events
        .iter()
        .any(|e| matches!(e, Event::DeadmanExpired { .. })));
    assert!(events.contains(&Event::Phase {
        from: Phase::Following,
        to: Phase::Stopping
    }));
    assert!(events.contains(&Event::StoppedMoving));
    assert!(events.contains(&Event::Phase {
        from: Phase::Stopping,
        to: Phase::Holding
    }));
    assert_eq!(s.phase(), Phase::Holding);
}

#[test]
fn deadman_reaches_zero_within_100ms_regular_ticks() {
    assert_deadman_stops(TICK);
}

#[test]
fn deadman_reaches_zero_within_100ms_with_late_ticks() {
    assert_deadman_stops(ms(30));
    assert_deadman_stops(ms(7));
}

#[test]
fn deadman_reports_lateness_and_trips_without_request() {
    let mut s = ready(SafetyConfig::default());
    let r = req(walk(gait::TROT, 1.0, 0.0, 0.0), ms(1000));
    run_until(&mut s, Duration::ZERO, ms(998), Some(&r), |_, _| {});
    // The process may also stop passing the request at all.
    let o = s.tick(ms(1020), None);
    assert!(has(&o, Event::DeadmanExpired { late_by: ms(20) }));
    // 20 ms late with a 50 ms stop: zero by 1050 ms.
    let o = s.tick(ms(1050), None);
    assert_eq!(o.cmd.velocity, [0.0, 0.0]);
}

#[test]
fn deadman_stop_is_capped_at_100ms() {
    let cfg = SafetyConfig {
        deadman_stop: ms(5000),
        max_linear_accel: f32::NAN,
        ..SafetyConfig::default()
    }
    .validated();
    assert_eq!(cfg.deadman_stop, DEADMAN_STOP_MAX);
    assert_eq!(cfg.max_linear_accel, 1.0);
}

#[test]
fn fresh_command_resumes_after_deadman() {
    let mut s = ready(SafetyConfig::default());
    let r = req(walk(gait::TROT, 0.5, 0.0, 0.0), ms(1000));
    run_until(&mut s, Duration::ZERO, ms(1200), Some(&r), |_, _| {});
    assert_eq!(s.phase(), Phase::Holding);
    assert_eq!(s.output().velocity, [0.0, 0.0]);
    let r2 = req(walk(gait::TROT, 0.5, 0.0, 0.0), ms(5000));
    let o = s.tick(ms(1202), Some(&r2));
    assert!(has(
        &o,
        Event::Phase {
            from: Phase::Holding,
            to: Phase::Following
        }
    ));
    assert!(o.cmd.velocity[0] > 0.0 && o.cmd.velocity[0] < 0.01);
}

#[test]
fn refused_mode_stops_the_robot() {
    let mut s = ready(SafetyConfig::default());
    let r = req(walk(gait::TROT, 1.0, 0.0, 0.0), ms(10_000));
    run_until(&mut s, Duration::ZERO, ms(1000), Some(&r), |_, _| {});
    let mut flip = r;
    flip.cmd.mode = 9; // backflip
    let o = s.tick(ms(1002), Some(&flip));
    assert!(o.violations.contains(Violations::MODE_REFUSED));
    assert!(has(&o, Event::Violations(Violations::MODE_REFUSED)));
    assert_eq!(o.cmd.mode, mode::WALK);
    let o = run_until(&mut s, ms(1002), ms(1060), Some(&flip), |_, o| {
        assert_ne!(o.cmd.mode, 9);
    });
    assert_eq!(o.cmd.velocity, [0.0, 0.0]);
    // Violation events are edge-triggered: none while the set stays the same.
    assert!(!o.events.iter().any(|e| matches!(e, Event::Violations(_))));
}

#[test]
fn damping_only_from_operator() {
    let mut s = ready(SafetyConfig::default());
    let c = with_mode(mode::DAMPING);
    let o = s.tick(ms(2), Some(&req(c, ms(1000))));
    assert_ne!(o.cmd.mode, mode::DAMPING);
    assert!(o.violations.contains(Violations::MODE_REFUSED));
    let op = Request {
        origin: Origin::Operator,
        ..req(c, ms(1000))
    };
    let o = s.tick(ms(4), Some(&op));
    assert_eq!(o.cmd.mode, mode::DAMPING);
}

#[test]
fn leaving_walk_waits_for_zero_velocity_unless_operator() {
    let mut s = ready(SafetyConfig::default());
    let r = req(walk(gait::TROT, 0.5, 0.0, 0.0), ms(10_000));
    run_until(&mut s, Duration::ZERO, ms(600), Some(&r), |_, _| {});
    let stand = with_mode(mode::FORCE_STAND);
    let rs = req(stand, ms(10_000));
    let o = s.tick(ms(602), Some(&rs));
    assert_eq!(o.cmd.mode, mode::WALK);
    assert!(o.cmd.velocity[0] < 0.5);
    // 0.5 m/s at 1 m/s² is 0.5 s to rest, then the mode switches.
    let o = run_until(&mut s, ms(602), ms(1120), Some(&rs), |_, _| {});
    assert_eq!(o.cmd.mode, mode::FORCE_STAND);
    assert_eq!(o.cmd.velocity, [0.0, 0.0]);

    let mut s = ready(SafetyConfig::default());
    run_until(&mut s, Duration::ZERO, ms(600), Some(&r), |_, _| {});
    let damp = with_mode(mode::DAMPING);
    let op = Request {
        origin: Origin::Operator,
        ..req(damp, ms(10_000))
    };
    let o = s.tick(ms(602), Some(&op));
    assert_eq!(o.cmd.mode, mode::DAMPING);
    assert_eq!(o.cmd.velocity, [0.0, 0.0]);
}

#[test]
fn gait_change_waits_until_velocity_fits() {
    let mut s = ready(SafetyConfig::default());
    let fast = req(walk(gait::TROT_RUNNING, 1.0, 0.0, 0.0), ms(10_000));
    run_until(&mut s, Duration::ZERO, ms(1100), Some(&fast), |_, _| {});
    let stairs = req(walk(gait::CLIMB_STAIR, 0.25, 0.0, 0.0), ms(10_000));
    let o = s.tick(ms(1102), Some(&stairs));
    assert_eq!(o.cmd.gait_type, gait::TROT_RUNNING);
    let mut switched_at = None;
    run_until(&mut s, ms(1102), ms(2000), Some(&stairs), |t, o| {
        if o.cmd.gait_type == gait::CLIMB_STAIR {
            switched_at.get_or_insert(t);
            assert!(o.cmd.velocity[0] <= 0.25);
        }
    });
    // From 1.0 to 0.25 m/s at 1 m/s²: about 0.75 s.
    let t = switched_at.expect("gait switched");
    assert!(t >= ms(1800) && t <= ms(1900), "{t:?}");
}

#[test]
fn shutdown_stands_still_then_done() {
    let cfg = SafetyConfig::default();
    let mut s = ready(cfg);
    let r = req(walk(gait::TROT, 1.0, 0.0, 0.0), ms(100_000));
    run_until(&mut s, Duration::ZERO, ms(1000), Some(&r), |_, _| {});
    s.begin_shutdown(ms(1000));
    let o = s.tick(ms(1002), Some(&r));
    assert!(has(
        &o,
        Event::Phase {
            from: Phase::Following,
            to: Phase::ShuttingDown
        }
    ));
    let mut done_at = None;
    run_until(&mut s, ms(1002), ms(1600), Some(&r), |t, o| {
        if t >= ms(1100) {
            assert_eq!(o.cmd.velocity, [0.0, 0.0], "at {t:?}");
        }
        if has(
            o,
            Event::Phase {
                from: Phase::ShuttingDown,
                to: Phase::Done,
            },
        ) {
            done_at = Some(t);
        }
    });
    assert_eq!(done_at, Some(ms(1000) + cfg.shutdown_hold));
    assert!(s.is_done());
    assert_eq!(s.output().velocity, [0.0, 0.0]);
}

#[test]
fn level_flag_comes_from_config() {
    let mut s = ready(SafetyConfig {
        level_flag: 0x00,
        ..SafetyConfig::default()
    });
    let o = s.tick(ms(2), Some(&req(walk(gait::TROT, 0.1, 0.0, 0.0), ms(100))));
    assert_eq!(o.cmd.header.level_flag, 0x00);
    assert_eq!(o.cmd.encode()[2], 0x00);
}
