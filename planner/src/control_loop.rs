//! The planner process. Real time: a fixed-rate loop that reads the newest map, goal and robot
//! state without waiting for any of them, always publishes a command (stand still without a
//! valid goal, map or robot link), stamps valid-until for the driver's deadman, and keeps a
//! latency histogram and a deadline-miss count. With `planner.wake_on_map` a new local map also
//! starts a tick at once (the wait for the next tick listens on map/semantic), so a map is
//! answered within its planning time rather than up to a period later; the next fixed-rate tick
//! then follows one period after that, so commands never go out less often than `rate_hz`.
//! Re-plans run on their own thread (`background`, `planner.replan_in_thread`): the tick hands
//! one over and answers at once with the field in hand, and the loop ticks again as soon as
//! the new field is done. Planning inside the tick instead, it
//! sends its last motion command again, re-stamped, before a re-plan (`keepalive`), so a
//! re-plan longer than a period does not leave the driver without a valid command.
//! Lockstep: one discrete action per camera frame,
//! computed once the map and the decider's goal for that frame are in (evaluation only; the
//! real-time loop never waits for the decider).

use std::time::Duration;

use mfnp_shared::config::{Config, RunMode};
use mfnp_shared::msg::{
    LocalMap, NavCmd, NavGoal, RobotState, CH_EXPLORED, CH_OBSTACLE, CH_TAG_OBJECT_FRAMES,
    CMD_DISCRETE, CMD_FLAG_AT_TARGET, CMD_STAND, CMD_VELOCITY, GAIT_STAIRS, GAIT_TROT, GOAL_NONE,
    GOAL_STAIRS_ENTRY, GOAL_STAIRS_TRAVERSE, GOAL_STOP, LINK_OK, MODE_WALK,
};
use mfnp_shared::runtime::{
    create_node, ms_to_ns, now_ns, Inlet, LatencyHistogram, Outlet, Profiler, Shutdown, Systemd,
    Waker,
};
use mfnp_shared::services;

use crate::background::{BackgroundPlanner, FieldFor};
use crate::keepalive;
use crate::local_policy::{Action, VelocityCommand, VelocityLimits};
use crate::navigate::{GoalSpec, MapView, NavParams, Navigator};
use crate::replan_thread::JobTag;

pub fn nav_params(cfg: &Config) -> NavParams {
    let mut p = NavParams::default();
    let res = cfg.mapper.resolution_m;
    p.traversible.inflate_radius =
        ((cfg.planner.robot_radius_m + cfg.planner.clearance_m) / res).round() as usize;
    if cfg.planner.body_step {
        p.footprint_radius = (cfg.planner.robot_radius_m / res).ceil() as usize;
    }
    p.discrete.stop_radius_cells = cfg.planner.stop_radius_m / res;
    p.discrete.clearance_band_cells = (cfg.planner.clearance_cost_band_m / res).round() as usize;
    p.discrete.clearance_weight = cfg.planner.clearance_cost_weight;
    p.discrete.aim_cells = (cfg.planner.aim_m / res).round() as usize;
    p.discrete.aim_within_rad = cfg.planner.aim_within_deg.to_radians();
    p.discrete.walk_deadband_rad = cfg.planner.walk_deadband_deg.to_radians();
    p.discrete.stall_stop_cells = cfg.planner.stall_stop_m / res;
    p.discrete.approach_stop_cells = cfg.planner.approach_stop_m / res;
    p.pursuit.stop_radius_cells = cfg.planner.stop_radius_m / res;
    p.pursuit.cell_size_m = res;
    p.stuck.window_s = cfg.planner.stuck_window_s;
    p.stuck.min_progress_m = cfg.planner.stuck_min_progress_m;
    p.stop_in_sight = cfg.planner.stop_in_sight;
    p
}

/// Turn toward (gx, gy) with a 15 degree dead band, else step forward.
pub fn direct_action(x: f32, y: f32, yaw: f32, gx: f32, gy: f32) -> Action {
    let err = crate::local_policy::wrap((gy - y).atan2(gx - x) - yaw);
    if err > 15f32.to_radians() {
        Action::TurnLeft
    } else if err < -15f32.to_radians() {
        Action::TurnRight
    } else {
        Action::MoveForward
    }
}

/// Whether a command from map `seq` is the first from it: maps are answered in order, and a
/// field can be older than the newest map already answered by a stand or a look-around (its
/// map is not timed twice). A sequence far below the last means the mapper restarted.
fn newer_map(seq: u64, answered: u64) -> bool {
    seq > answered || seq + 100 < answered
}

/// Yaw rate of the real-time look-around turn when the decider has no goal (rad/s).
const LOOK_AROUND_YAW_RATE: f32 = 0.5;
/// Habitat's camera tilts at most two LOOK_DOWN / LOOK_UP (60 degrees) either way.
const MAX_TILTS: i32 = 2;

pub fn goal_spec(g: &NavGoal) -> Option<GoalSpec> {
    if matches!(g.kind, GOAL_NONE | GOAL_STOP)
        || !(g.x.is_finite() && g.y.is_finite() && g.radius_m.is_finite())
    {
        return None;
    }
    Some(GoalSpec {
        x: g.x,
        y: g.y,
        radius_m: g.radius_m,
        stop_at_goal: g.stop_at_goal != 0,
        // A flight's entrance cut off by the map (tuning episode 00038: placed where the flight's
        // level end is walled in) was turned at on the spot until the walk to it timed out.
        approach_if_cut_off: g.stop_at_goal != 0 || g.kind == GOAL_STAIRS_ENTRY,
        pass_through: g.kind == GOAL_STAIRS_TRAVERSE,
        block: (g.block_radius_m > 0.0).then_some((g.block_x, g.block_y, g.block_radius_m)),
    })
}

/// The planner's view of a map; stairs are kept off unless the goal is to traverse them.
fn view(map: &LocalMap, goal_kind: u8) -> MapView<'_> {
    let h = &map.header;
    let stairs =
        (0..h.channels as usize).find(|&c| h.channel_ids[c] == mfnp_shared::category::STAIRS);
    MapView {
        obstacle: map.channel(CH_OBSTACLE),
        avoid: stairs
            .filter(|_| goal_kind != GOAL_STAIRS_TRAVERSE)
            .map(|c| map.channel(c)),
        explored: Some(map.channel(CH_EXPLORED)),
        object_frames: (0..h.channels as usize)
            .find(|&c| h.channel_ids[c] == CH_TAG_OBJECT_FRAMES)
            .map(|c| map.channel(c)),
        rows: h.rows as usize,
        cols: h.cols as usize,
        origin_x: h.origin_x,
        origin_y: h.origin_y,
        resolution_m: h.resolution_m,
        floor: h.floor,
    }
}

pub fn run(cfg: &Config, shutdown: Shutdown) -> Result<(), String> {
    let node = create_node(&cfg.graph, "planner").map_err(|e| e.to_string())?;
    let maps = Inlet::<LocalMap>::open(&node, services::MAP_SEMANTIC).map_err(|e| e.to_string())?;
    let goals = Inlet::<NavGoal>::open(&node, services::NAV_GOAL).map_err(|e| e.to_string())?;
    let states =
        Inlet::<RobotState>::open(&node, services::ROBOT_STATE).map_err(|e| e.to_string())?;
    let mut cmds = Outlet::<NavCmd>::open(&node, services::NAV_CMD).map_err(|e| e.to_string())?;
    let mut nav = Navigator::new(nav_params(cfg));
    // Ready when the first input arrives (real time: robot/state, lockstep: a map), not before;
    // the loops publish commands (stand still) from the start either way.
    let mut systemd = Systemd::from_env();
    let result = match cfg.graph.mode {
        RunMode::Lockstep => lockstep(
            cfg,
            &shutdown,
            &maps,
            &goals,
            &mut cmds,
            &mut nav,
            &mut systemd,
        ),
        RunMode::Realtime => realtime(
            cfg,
            &shutdown,
            &maps,
            &goals,
            &states,
            &mut cmds,
            &mut nav,
            &mut systemd,
        ),
    };
    systemd.stopping();
    result
}

fn lockstep(
    cfg: &Config,
    shutdown: &Shutdown,
    maps: &Inlet<LocalMap>,
    goals: &Inlet<NavGoal>,
    cmds: &mut Outlet<NavCmd>,
    nav: &mut Navigator,
    systemd: &mut Systemd,
) -> Result<(), String> {
    let mut map: Option<mfnp_shared::runtime::Received<LocalMap>> = None;
    let mut goal: Option<NavGoal> = None;
    let (mut answered, mut episode, mut seq) = (0u64, u32::MAX, 0u64);
    let mut hist = LatencyHistogram::default();
    let mut prof = Profiler::new("planner", &cfg.profile);
    // Camera tilt in whole Habitat tilts (30 degrees) as commanded this episode.
    let mut tilts = 0i32;
    let sp_plan = prof.span(
        "tick",
        "one lockstep answer: plan the discrete action and publish",
    );
    let sp_replan = prof.span("replan", "traversible grid (inflation, marks) + FMM solve");
    let sp_fmm = prof.span("fmm", "fast marching solve of the goal distance field");
    systemd.status("waiting for the first map/semantic");
    let mut ready = false;
    while !shutdown.requested() {
        systemd.pet(now_ns());
        prof.maybe_write(now_ns());
        maps.refresh(&mut map);
        if !ready && map.is_some() {
            systemd.ready();
            systemd.status("planning (lockstep)");
            ready = true;
        }
        while let Some(g) = goals.next() {
            goal = Some(*g);
        }
        let (Some(m), Some(g)) = (map.as_ref(), goal) else {
            maps.wait(Duration::from_millis(20));
            continue;
        };
        let frame = m.header.episode.frame_seq;
        // Wait until the decider has answered this very frame (determinism), once per frame.
        if frame == answered || g.episode.frame_seq != frame {
            goals.wait(Duration::from_millis(5));
            continue;
        }
        let t0 = now_ns();
        if m.header.episode.episode_id != episode {
            nav.reset_episode();
            episode = m.header.episode.episode_id;
            tilts = 0;
        }
        let tilts_wanted = i32::from(g.camera_tilt).clamp(-MAX_TILTS, MAX_TILTS);
        let action = match (g.kind, goal_spec(&g)) {
            (GOAL_STOP, _) => Action::Stop,
            _ if tilts != tilts_wanted => {
                let down = tilts > tilts_wanted;
                tilts += if down { -1 } else { 1 };
                if down {
                    Action::LookDown
                } else {
                    Action::LookUp
                }
            }
            (_, Some(spec)) => {
                let out = nav.plan_discrete(
                    &view(m, g.kind),
                    &spec,
                    m.header.agent_x,
                    m.header.agent_y,
                    m.header.agent_yaw,
                );
                tracing::debug!(
                    frame,
                    step = m.header.episode.step,
                    floor = m.header.floor,
                    agent = ?(m.header.agent_x, m.header.agent_y),
                    goal_kind = g.kind,
                    goal = ?(g.x, g.y),
                    action = ?out.action,
                    dist_cells = out.decision.distance_cells,
                    replan = out.decision.replan,
                    collided = out.collided,
                    "plan"
                );
                if out.stuck {
                    tracing::warn!(frame, "stuck after bounded escapes");
                }
                if out.decision.replan && g.kind == GOAL_STAIRS_TRAVERSE {
                    // On a flight the new floor's map is still thin: walk along the flight.
                    direct_action(
                        m.header.agent_x,
                        m.header.agent_y,
                        m.header.agent_yaw,
                        g.x,
                        g.y,
                    )
                } else {
                    out.action
                }
            }
            _ => Action::TurnLeft,
        };
        seq += 1;
        let now = now_ns();
        cmds.publish(NavCmd {
            seq,
            stamp_ns: now,
            valid_until_ns: now + ms_to_ns(1000),
            episode: m.header.episode,
            kind: CMD_DISCRETE,
            action: action as u8,
            gait: GAIT_TROT,
            ..NavCmd::default()
        });
        hist.record(now - t0);
        prof.record(sp_plan, now - t0);
        if let Some(t) = nav.take_replan_times() {
            prof.record(sp_replan, t.total_ns);
            prof.record(sp_fmm, t.fmm_ns);
        }
        answered = frame;
    }
    tracing::info!(answers = seq, plan = ?hist.summary(), "planner (lockstep) stopping");
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn realtime(
    cfg: &Config,
    shutdown: &Shutdown,
    maps: &Inlet<LocalMap>,
    goals: &Inlet<NavGoal>,
    states: &Inlet<RobotState>,
    cmds: &mut Outlet<NavCmd>,
    nav: &mut Navigator,
    systemd: &mut Systemd,
) -> Result<(), String> {
    let period_ns = (1e9 / cfg.planner.rate_hz as f64) as u64;
    let stale_ns = ms_to_ns(cfg.planner.stale_ms);
    let valid_ns = ms_to_ns(cfg.planner.cmd_valid_ms);
    let trot = VelocityLimits {
        vx_min: 0.0,
        vx_max: cfg.planner.max_vx,
        vy_max: cfg.planner.max_vy,
        yaw_rate_max: cfg.planner.max_yaw_rate,
    };
    let mut map: Option<mfnp_shared::runtime::Received<LocalMap>> = None;
    let (mut goal, mut state): (Option<NavGoal>, Option<RobotState>) = (None, None);
    let (mut seq, mut misses, mut next) = (0u64, 0u64, now_ns() + period_ns);
    let mut last_goal: Option<(u32, u8)> = None;
    let mut hist = LatencyHistogram::default();
    let mut next_log = now_ns() + 10_000_000_000;
    // Ticks that stood still for want of [a fresh map, a goal, the robot link].
    let mut why_stand = [0u64; 3];
    let mut looked_around = 0u64;
    // The last command published, and how often it was sent again to cover a re-plan.
    let (mut last_cmd, mut renewed): (Option<NavCmd>, u64) = (None, 0);
    // Re-plans off the tick (`background`); None plans inside it.
    let mut background = cfg
        .planner
        .replan_in_thread
        .then(|| {
            BackgroundPlanner::spawn(nav.params)
                .map_err(|e| tracing::warn!(error = %e, "no re-plan thread: re-planning inside the tick"))
                .ok()
        })
        .flatten();
    // Ticks that stood still because the first field for a new goal was still being built.
    let mut held = 0u64;
    let mut prof = Profiler::new("planner", &cfg.profile);
    let sp_tick = prof.span(
        "tick",
        "one control tick: read inputs, pursue (re-plans inside it only without the re-plan thread), publish nav/cmd",
    );
    let sp_replan = prof.span(
        "replan",
        "traversible grid (inflation, marks) + FMM solve, once per new map or goal (on the re-plan thread by default)",
    );
    let sp_fmm = prof.span("fmm", "fast marching solve of the goal distance field");
    let sp_late = prof.span(
        "tick_late",
        "scheduled time of a fixed-rate tick -> its start (timer wake-up jitter)",
    );
    let sp_map_hop = prof.span(
        "map_hop",
        "map/semantic publish stamp -> taken by the planner (IPC + wait for a tick)",
    );
    let sp_f2c = prof.span(
        "frame_to_cmd",
        "camera frame capture stamp -> first nav/cmd computed from a map holding it",
    );
    let sp_r2c = prof.span(
        "received_to_cmd",
        "frame taken by the mapper -> first nav/cmd from its map (map update, map IPC, planning)",
    );
    let sp_gap = prof.span("cmd_gap", "nav/cmd publication -> the next one");
    let (mut answered_map, mut last_sent, mut map_wakeups) = (0u64, 0u64, 0u64);
    let mut field_wakeups = 0u64;
    let waker = cfg.planner.wake_on_map.then(Waker::new).and_then(|w| {
        w.map_err(|e| tracing::warn!(error = %e, "no map wake-ups: fixed rate only"))
            .ok()
    });
    let map_waker = waker.as_ref().and_then(|w| {
        w.attach(maps)
            .map_err(|e| tracing::warn!(error = %e, "no map wake-ups: fixed rate only"))
            .ok()
    });
    systemd.status("waiting for the first robot/state");
    let mut ready = false;
    while !shutdown.requested() {
        // Sleep until the next tick; with wake_on_map a new map ends the sleep early.
        let (mut new_map, mut field_done) = (false, false);
        loop {
            let now = now_ns();
            if now >= next {
                break;
            }
            // A re-plan in flight: no newer map can be handed over until it is done, so sleep
            // on it instead and answer with its field at once.
            if let Some(b) = background.as_mut().filter(|b| b.busy()) {
                match b.wait_finished(Duration::from_nanos(next - now)) {
                    Ok(true) => {
                        field_done = true;
                        break;
                    }
                    Ok(false) => continue,
                    Err(e) => {
                        tracing::error!(error = %e, "re-planning inside the tick from now on");
                        background = None;
                        continue;
                    }
                }
            }
            let Some(w) = &map_waker else {
                std::thread::sleep(Duration::from_nanos(next - now));
                continue;
            };
            w.wait(Duration::from_nanos(next - now));
            if maps.refresh(&mut map) {
                new_map = true;
                break;
            }
        }
        let t0 = now_ns();
        let _tick = tracing::debug_span!("planner_tick").entered();
        let early = t0 < next;
        if early && field_done {
            field_wakeups += 1;
        } else if early {
            map_wakeups += 1;
        } else {
            prof.record(sp_late, t0 - next);
        }
        new_map |= maps.refresh(&mut map);
        if let Some(m) = map.as_ref().filter(|_| new_map) {
            prof.record(sp_map_hop, t0.saturating_sub(m.header.stamp_ns));
        }
        if let Some(g) = goals.latest() {
            goal = Some(*g);
        }
        if let Some(s) = states.latest() {
            state = Some(*s);
            if !ready {
                systemd.ready();
                systemd.status("planning (real time)");
                ready = true;
            }
        }
        let fresh_map = map
            .as_ref()
            .filter(|m| t0.saturating_sub(m.header.stamp_ns) < stale_ns);
        let link_ok =
            state.is_some_and(|s| s.link == LINK_OK && t0.saturating_sub(s.stamp_ns) < stale_ns);
        let mut cmd = NavCmd {
            kind: CMD_STAND,
            gait: GAIT_TROT,
            ..NavCmd::default()
        };
        // The map this tick's command comes from: the newest, or the one the field in hand
        // was built from when a re-plan is still running.
        let mut cmd_map = fresh_map.map(|m| JobTag {
            map_seq: m.header.seq,
            frame_stamp_ns: m.header.frame_stamp_ns,
            frame_received_ns: m.header.frame_received_ns,
            ..JobTag::default()
        });
        if fresh_map.is_none() {
            why_stand[0] += 1;
        } else if goal.is_none_or(|g| goal_spec(&g).is_none() && g.kind != GOAL_NONE) {
            why_stand[1] += 1;
        } else if !link_ok {
            why_stand[2] += 1;
        }
        if let (Some(m), Some(g), true) = (fresh_map, goal, link_ok) {
            if let Some(spec) = goal_spec(&g) {
                let stairs =
                    g.kind == GOAL_STAIRS_TRAVERSE || state.is_some_and(|s| s.on_stairs != 0);
                let limits = if stairs { VelocityLimits::STAIRS } else { trot };
                if last_goal != Some((g.epoch, g.kind)) {
                    last_goal = Some((g.epoch, g.kind));
                    nav.new_goal();
                }
                let walking = state.is_some_and(|s| s.mode == MODE_WALK);
                let agent = (m.header.agent_x, m.header.agent_y, m.header.agent_yaw);
                let tag = JobTag {
                    goal: JobTag::goal_of(g.epoch, g.kind),
                    episode: m.header.episode.episode_id,
                    floor: m.header.floor,
                    marks_version: nav.marks_version(),
                    map_seq: m.header.seq,
                    frame_stamp_ns: m.header.frame_stamp_ns,
                    frame_received_ns: m.header.frame_received_ns,
                };
                let key = tag.key();
                let field_for = match background
                    .as_mut()
                    .map(|b| b.step(nav, tag, &view(m, g.kind), &spec, agent))
                {
                    Some(Ok(f)) => Some(f),
                    Some(Err(e)) => {
                        tracing::error!(error = %e, "re-planning inside the tick from now on");
                        background = None;
                        None
                    }
                    None => None,
                };
                let v = match field_for {
                    Some(FieldFor::Nothing) => {
                        // The first field for this goal is still being built: stand still.
                        // That answers no map, so the field's first command is timed instead.
                        held += 1;
                        cmd_map = None;
                        VelocityCommand::default()
                    }
                    Some(_) => {
                        cmd_map = background.as_ref().and_then(|b| b.front());
                        nav.pursue(t0, walking, &spec, agent.0, agent.1, agent.2, &limits)
                    }
                    None => {
                        if nav.will_replan(key) {
                            let now = now_ns();
                            if let Some(c) =
                                keepalive::renewed(last_cmd.as_ref(), seq + 1, now, valid_ns)
                            {
                                seq += 1;
                                cmds.publish(c);
                                renewed += 1;
                                if last_sent != 0 {
                                    prof.record(sp_gap, now - last_sent);
                                }
                                last_sent = now;
                            }
                        }
                        nav.plan_velocity(
                            t0,
                            walking,
                            key,
                            &view(m, g.kind),
                            &spec,
                            agent.0,
                            agent.1,
                            agent.2,
                            &limits,
                        )
                    }
                };
                if let Some(t) = nav.take_replan_times() {
                    prof.record(sp_replan, t.total_ns);
                    prof.record(sp_fmm, t.fmm_ns);
                }
                if seq % 20 == 0 {
                    tracing::debug!(
                        agent = ?(m.header.agent_x, m.header.agent_y, m.header.agent_yaw),
                        goal = ?(g.x, g.y),
                        vx = v.vx,
                        yaw_rate = v.yaw_rate,
                        reached = v.reached,
                        blocked = v.blocked,
                        "velocity"
                    );
                }
                if v.reached && spec.stop_at_goal && nav.goal_is_stoppable() {
                    // Standing at the target is this mode's STOP: say so, for a scored run.
                    cmd.flags = CMD_FLAG_AT_TARGET;
                    cmd.episode = m.header.episode;
                } else if !v.reached {
                    cmd = NavCmd {
                        kind: CMD_VELOCITY,
                        gait: if stairs { GAIT_STAIRS } else { GAIT_TROT },
                        vx: v.vx,
                        vy: v.vy,
                        yaw_rate: v.yaw_rate,
                        episode: m.header.episode,
                        ..NavCmd::default()
                    };
                }
            } else if g.kind == GOAL_NONE {
                // The decider has nothing to go to (no frontier yet): turn in place and look, as
                // the lockstep policy does, instead of standing before an unchanging map.
                looked_around += 1;
                cmd = NavCmd {
                    kind: CMD_VELOCITY,
                    gait: GAIT_TROT,
                    yaw_rate: LOOK_AROUND_YAW_RATE.min(trot.yaw_rate_max),
                    episode: m.header.episode,
                    ..NavCmd::default()
                };
            }
        }
        seq += 1;
        let stamp = now_ns();
        cmd.seq = seq;
        cmd.stamp_ns = stamp;
        cmd.valid_until_ns = stamp + valid_ns;
        cmds.publish(cmd);
        last_cmd = Some(cmd);
        let sent = now_ns();
        let took = sent - t0;
        hist.record(took);
        prof.record(sp_tick, took);
        if last_sent != 0 {
            prof.record(sp_gap, sent - last_sent);
        }
        last_sent = sent;
        if let Some(m) = cmd_map.filter(|m| newer_map(m.map_seq, answered_map)) {
            answered_map = m.map_seq;
            if m.frame_stamp_ns != 0 {
                prof.record(sp_f2c, sent.saturating_sub(m.frame_stamp_ns));
            }
            if m.frame_received_ns != 0 {
                prof.record(sp_r2c, sent.saturating_sub(m.frame_received_ns));
            }
        }
        if took > period_ns {
            misses += 1;
        }
        if early {
            // A map-driven tick: the fixed-rate schedule restarts from it.
            next = t0 + period_ns;
        } else {
            next += period_ns;
        }
        if now_ns() > next + period_ns {
            next = now_ns() + period_ns;
        }
        prof.maybe_write(sent);
        systemd.pet(stamp);
        if stamp > next_log {
            next_log = stamp + 10_000_000_000;
            tracing::info!(ticks = seq, deadline_misses = misses, latency = ?hist.summary(), "planner");
        }
    }
    tracing::info!(ticks = seq, deadline_misses = misses, map_wakeups, field_wakeups, stand_no_map = why_stand[0], stand_no_goal = why_stand[1], stand_no_link = why_stand[2], looked_around, renewed, held, replans_in_thread = background.as_ref().map_or(0, |b| b.submitted), stuck = nav.stuck_detections(), latency = ?hist.summary(), profile = %prof.log_line(), "planner stopping");
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::local_policy::DiscreteParams;

    /// The library's lockstep defaults (what the tests drive) are the service's defaults (what
    /// the config gives): each stop distance is written in both places.
    #[test]
    fn the_discrete_defaults_are_the_config_defaults_in_cells() {
        let from_config = nav_params(&Config::default()).discrete;
        let lib = DiscreteParams::default();
        for (name, a, b) in [
            (
                "stop radius",
                from_config.stop_radius_cells,
                lib.stop_radius_cells,
            ),
            (
                "stall stop",
                from_config.stall_stop_cells,
                lib.stall_stop_cells,
            ),
            (
                "approach stop",
                from_config.approach_stop_cells,
                lib.approach_stop_cells,
            ),
        ] {
            assert!(
                (a - b).abs() < 1e-3,
                "{name}: config {a} cells, library {b}"
            );
        }
        assert_eq!(
            nav_params(&Config::default()).stop_in_sight,
            NavParams::default().stop_in_sight
        );
    }
}
