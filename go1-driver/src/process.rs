//! The go1-driver process: a 500 Hz send loop on an absolute monotonic schedule. Each tick takes
//! the newest `nav/cmd`, passes it through the safety supervisor (limits, ramp, deadman, startup,
//! shutdown), sends one HighCmd, reads every queued HighState, and publishes `robot/state`.
//! With no planner it keeps sending valid stand-still commands.

use std::net::SocketAddr;
use std::time::Duration;

use mfnp_shared::config::Config;
use mfnp_shared::msg::{
    EventKind, NavCmd, PolicyEvent, RobotState, Text64, CMD_STAND, CMD_VELOCITY, GAIT_STAIRS,
    LINK_LOST, LINK_OK, LINK_WAITING,
};
use mfnp_shared::runtime::{
    create_node, ms_to_ns, now_ns, Inlet, Outlet, Profiler, Shutdown, Systemd,
};
use mfnp_shared::services;

use crate::jitter::GapHistogram;
use crate::link::Link;
use crate::protocol::high_cmd::HighCmd;
use crate::protocol::high_state::HighState;
use crate::rt;
use crate::safety::{gait, mode, Event, Origin, Request, SafetyConfig, Supervisor};
use crate::state_out::to_robot_state;

pub struct Options {
    pub robot: SocketAddr,
    pub bind: SocketAddr,
    /// Write the final statistics (JSON) here.
    pub stats_path: Option<String>,
}

impl Options {
    /// Config values, overridden by `--robot HOST:PORT`, `--local-port N`, `--stats FILE`.
    pub fn from_args(cfg: &Config, rest: &[String]) -> Result<Self, String> {
        let mut robot = cfg.driver.robot.clone();
        let mut port = cfg.driver.local_port;
        let mut stats_path = None;
        let mut it = rest.iter();
        while let Some(a) = it.next() {
            let mut val = || it.next().cloned().ok_or(format!("{a} needs a value"));
            match a.as_str() {
                "--robot" => robot = val()?,
                "--local-port" => {
                    port = val()?.parse().map_err(|e| format!("--local-port: {e}"))?
                }
                "--stats" => stats_path = Some(val()?),
                other => return Err(format!("unknown argument {other:?}")),
            }
        }
        let robot = robot
            .parse()
            .map_err(|e| format!("robot address {robot:?}: {e}"))?;
        let ip: std::net::IpAddr = cfg
            .driver
            .bind_addr
            .parse()
            .map_err(|e| format!("driver.bind_addr: {e}"))?;
        Ok(Self {
            robot,
            bind: SocketAddr::new(ip, port),
            stats_path,
        })
    }
}

fn safety_config(cfg: &Config) -> SafetyConfig {
    SafetyConfig {
        level_flag: cfg.driver.level_flag,
        max_linear_accel: cfg.driver.max_accel,
        max_yaw_accel: cfg.driver.max_yaw_accel,
        shutdown_hold: Duration::from_millis(cfg.driver.stop_hold_ms),
        ..SafetyConfig::default()
    }
    .validated()
}

/// The planner's command as a request to the supervisor; discrete actions are for the lockstep
/// simulator, never for the dog.
fn to_request(cmd: &NavCmd, level_flag: u8) -> Option<Request> {
    let (vx, vy, yaw) = match cmd.kind {
        CMD_VELOCITY => (cmd.vx, cmd.vy, cmd.yaw_rate),
        CMD_STAND => (0.0, 0.0, 0.0),
        _ => return None,
    };
    let mut hc = HighCmd::with_level(level_flag);
    hc.mode = mode::WALK;
    hc.gait_type = if cmd.gait == GAIT_STAIRS {
        gait::CLIMB_STAIR
    } else {
        gait::TROT
    };
    hc.velocity = [vx, vy];
    hc.yaw_speed = yaw;
    Some(Request {
        cmd: hc,
        valid_until: Duration::from_nanos(cmd.valid_until_ns),
        origin: Origin::Planner,
    })
}

#[derive(serde::Serialize)]
struct FinalStats {
    link: crate::link::LinkStats,
    send_gaps: mfnp_shared::runtime::LatencySummary,
    overruns: u64,
    deadman_events: u64,
    commands_received: u64,
}

pub fn run(cfg: &Config, opts: Options, shutdown: Shutdown) -> Result<(), String> {
    let node = create_node(&cfg.graph, "go1-driver").map_err(|e| e.to_string())?;
    let cmds = Inlet::<NavCmd>::open(&node, services::NAV_CMD).map_err(|e| e.to_string())?;
    let mut states =
        Outlet::<RobotState>::open(&node, services::ROBOT_STATE).map_err(|e| e.to_string())?;
    let mut events =
        Outlet::<PolicyEvent>::open(&node, services::POLICY_EVENTS).map_err(|e| e.to_string())?;
    let mut link =
        Link::open(opts.bind, opts.robot).map_err(|e| format!("bind {}: {e}", opts.bind))?;
    if cfg.driver.cpu >= 0 {
        if let Err(e) = rt::pin_to_cpu(cfg.driver.cpu as usize) {
            tracing::warn!(error = %e, "cannot pin the send loop");
        }
    }
    if cfg.driver.realtime_priority > 0 {
        match rt::set_fifo(cfg.driver.realtime_priority) {
            Ok(()) => tracing::info!(priority = cfg.driver.realtime_priority, "SCHED_FIFO"),
            Err(e) => tracing::warn!(error = %e, "SCHED_FIFO refused; running at normal priority"),
        }
    }
    tracing::info!(robot = %opts.robot, local = %link.local_addr().map_or("?".into(), |a| a.to_string()), "go1-driver link open");
    // Ready once the robot answers (the first accepted HighState); until then the loop already
    // runs and sends stand-still commands, so a driver waiting for the robot is safe.
    let mut systemd = Systemd::from_env();
    systemd.status(&format!("waiting for the robot at {}", opts.robot));
    let mut ready = false;
    let period_ns = (1e9 / cfg.driver.rate_hz as f64) as u64;
    let state_period_ns = (1e9 / cfg.driver.state_rate_hz as f64) as u64;
    let link_timeout_ns = ms_to_ns(cfg.driver.link_timeout_ms);
    let start = now_ns();
    let mut sup = Supervisor::new(safety_config(cfg), Duration::from_nanos(start));
    let mut gaps = GapHistogram::default();
    let mut next = start + period_ns;
    let (mut last_state, mut last_state_ns): (Option<HighState>, u64) = (None, 0);
    let mut newest_cmd: Option<NavCmd> = None;
    let (mut link_status, mut state_seq, mut next_state_pub, mut event_seq) =
        (LINK_WAITING, 0u64, start, 0u64);
    let (mut overruns, mut deadman_events, mut next_log) = (0u64, 0u64, start + 10_000_000_000);
    let mut shutdown_started = false;
    let mut prof = Profiler::new("go1-driver", &cfg.profile);
    let sp_hop = prof.span(
        "cmd_hop",
        "nav/cmd publish stamp -> taken by the send loop (IPC + wait for a 500 Hz tick)",
    );
    let sp_late = prof.span("tick_late", "scheduled send time -> loop wake-up");
    let sp_gap = prof.span("send_gap", "HighCmd send -> the next one");
    let mut last_send = 0u64;
    loop {
        rt::sleep_until(next);
        let now = now_ns();
        prof.record(sp_late, now.saturating_sub(next));
        let now_d = Duration::from_nanos(now);
        if shutdown.requested() && !shutdown_started {
            tracing::info!("stop requested: standing still before exit");
            systemd.stopping();
            sup.begin_shutdown(now_d);
            shutdown_started = true;
        }
        while let Some(c) = cmds.next() {
            prof.record(sp_hop, now.saturating_sub(c.stamp_ns));
            if newest_cmd.is_none_or(|n| c.seq >= n.seq || c.stamp_ns > n.stamp_ns) {
                newest_cmd = Some(*c);
            }
        }
        if let Some(s) = link.receive_newest() {
            last_state = Some(s);
            last_state_ns = now;
            if !ready {
                systemd.ready();
                systemd.status(&format!("robot link up ({})", opts.robot));
                ready = true;
            }
        }
        let status = match last_state {
            None => LINK_WAITING,
            Some(_) if now - last_state_ns > link_timeout_ns => LINK_LOST,
            Some(_) => LINK_OK,
        };
        if status != link_status {
            let kind = if status == LINK_LOST {
                EventKind::LinkLost
            } else {
                EventKind::LinkRestored
            };
            tracing::warn!(from = link_status, to = status, "robot link status changed");
            event_seq += 1;
            events.publish(PolicyEvent {
                seq: event_seq,
                stamp_ns: now,
                kind: kind as u16,
                text: Text64::new("go1-driver"),
                ..Default::default()
            });
            link_status = status;
        }
        // A lost link means no motion is followed: the deadman stops the dog.
        let req = newest_cmd
            .filter(|_| status != LINK_LOST)
            .and_then(|c| to_request(&c, cfg.driver.level_flag));
        let out = sup.tick(now_d, req.as_ref());
        link.send(&out.cmd.encode());
        gaps.record_send(now);
        if last_send != 0 {
            prof.record(sp_gap, now - last_send);
        }
        last_send = now;
        prof.maybe_write(now);
        for ev in out.events.iter() {
            match ev {
                Event::DeadmanExpired { late_by } => {
                    deadman_events += 1;
                    tracing::info!(
                        late_by_us = late_by.as_micros() as u64,
                        "deadman: command expired, stopping"
                    );
                    event_seq += 1;
                    events.publish(PolicyEvent {
                        seq: event_seq,
                        stamp_ns: now,
                        kind: EventKind::Deadman as u16,
                        text: Text64::new("deadman"),
                        ..Default::default()
                    });
                }
                other => tracing::debug!(event = ?other, "supervisor"),
            }
        }
        if now >= next_state_pub {
            next_state_pub = now + state_period_ns;
            let fallback = HighState::default();
            let (st, age) = match &last_state {
                Some(s) => (s, now - last_state_ns),
                None => (&fallback, now - start),
            };
            state_seq += 1;
            states.publish(to_robot_state(st, state_seq, now, age, status));
        }
        if now >= next_log {
            next_log = now + 10_000_000_000;
            tracing::info!(gaps = ?gaps.summary(), link = ?link.stats, overruns, "driver");
        }
        systemd.pet(now);
        if sup.is_done() {
            break;
        }
        next += period_ns;
        if now > next + 10 * period_ns {
            // A stall (e.g. the machine was suspended): restart the grid instead of bursting.
            overruns += 1;
            next = now + period_ns;
        }
    }
    let stats = FinalStats {
        link: link.stats,
        send_gaps: gaps.summary(),
        overruns,
        deadman_events,
        commands_received: cmds.received(),
    };
    tracing::info!(stats = %serde_json::to_string(&stats).unwrap_or_default(), profile = %prof.log_line(), "go1-driver stopped");
    if let Some(p) = opts.stats_path {
        std::fs::write(&p, serde_json::to_string_pretty(&stats).unwrap_or_default())
            .map_err(|e| format!("{p}: {e}"))?;
    }
    Ok(())
}
