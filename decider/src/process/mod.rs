//! The decider process: one policy decision per map update, published as `nav/goal`, with the
//! reasons on `policy/events`. In lockstep the goal answers that very frame; in real time the
//! planner uses whatever goal is newest.

mod flights;
mod frontier_dump;
mod llm_glue;
pub mod map_features;
pub mod policy;
mod policy_config;
mod stair_foot;
mod stair_lead;
mod stair_void;
pub mod way;

use std::time::Duration;

use mfnp_shared::config::Config;
use mfnp_shared::msg::{
    CameraFrame, LocalMap, MapSummary, NavGoal, PolicyEvent, RobotState, Text64,
};
use mfnp_shared::runtime::{
    create_node, now_ns, Inlet, Outlet, Profiler, Received, Shutdown, Systemd,
};
use mfnp_shared::services;

use crate::candidates::LlmPick;
use crate::llm::{prompts, Answer, ImageData};
use crate::Point2;
use map_features::MapWindow;
use policy::{Policy, PolicyConfig, StepInput};

/// Ask the LLM about the floor every this many steps.
const FLOOR_QUERY_EVERY: u32 = 25;

pub fn run(cfg: &Config, shutdown: Shutdown) -> Result<(), String> {
    // Two workers on the LLM server: replies are matched to the state they were asked for, and
    // frontier rankings and floor questions have different states.
    let llm = llm_glue::spawn("llm-frontier", &cfg.decider.llm, false)?;
    let llm_floor = llm_glue::spawn("llm-floor", &cfg.decider.llm, false)?;
    let vlm = llm_glue::spawn("vlm", &cfg.decider.vlm, true)?;
    if llm.is_none() {
        tracing::info!(
            "no LLM configured: candidates and P_LLM come from the embedded co-occurrence prior"
        );
    }
    let mut policy = Policy::new(PolicyConfig::from_config(cfg, vlm.is_some()));
    let node = create_node(&cfg.graph, "decider").map_err(|e| e.to_string())?;
    let maps = Inlet::<LocalMap>::open(&node, services::MAP_SEMANTIC).map_err(|e| e.to_string())?;
    let summaries =
        Inlet::<MapSummary>::open(&node, services::MAP_SUMMARY).map_err(|e| e.to_string())?;
    let states =
        Inlet::<RobotState>::open(&node, services::ROBOT_STATE).map_err(|e| e.to_string())?;
    let frames =
        Inlet::<CameraFrame>::open(&node, services::CAMERA_FRAME).map_err(|e| e.to_string())?;
    let mut goals =
        Outlet::<NavGoal>::open(&node, services::NAV_GOAL).map_err(|e| e.to_string())?;
    let mut events =
        Outlet::<PolicyEvent>::open(&node, services::POLICY_EVENTS).map_err(|e| e.to_string())?;
    let mut systemd = Systemd::from_env();
    let default_target = cfg.task.target_id();
    let mut map: Option<Received<LocalMap>> = None;
    let mut summary: Option<MapSummary> = None;
    let mut state: Option<RobotState> = None;
    let (mut decided, mut seq, mut event_seq, mut ready) = (0u64, 0u64, 0u64, false);
    let mut pending_floor_query = 0u64;
    let mut pending_vlm: Option<u64> = None;
    let mut prof = Profiler::new("decider", &cfg.profile);
    let sp_hop = prof.span(
        "map_hop",
        "map/semantic publish stamp -> the decider starts its step (IPC, wake-up, summary wait)",
    );
    let sp_step = prof.span(
        "policy_step",
        "the policy's decision for one map (pure part)",
    );
    let sp_frontier = prof.span(
        "frontier",
        "frontier candidate extraction (planner library: frontiers, components, FMM scores)",
    );
    let sp_decide = prof.span(
        "decide",
        "whole step: LLM/VLM bookkeeping, policy, requests queued, nav/goal published",
    );
    let sp_f2g = prof.span(
        "frame_to_goal",
        "camera frame capture stamp -> its nav/goal published",
    );
    systemd.status("waiting for the first map/semantic and map/summary");
    while !shutdown.requested() {
        systemd.pet(now_ns());
        prof.maybe_write(now_ns());
        maps.refresh(&mut map);
        while let Some(s) = summaries.next() {
            summary = Some(*s);
        }
        if let Some(s) = states.latest() {
            state = Some(*s);
        }
        let (Some(m), Some(s)) = (map.as_ref(), summary) else {
            maps.wait(Duration::from_millis(20));
            continue;
        };
        let h = &m.header;
        if h.seq == decided || s.seq != h.seq {
            maps.wait(Duration::from_millis(5));
            continue;
        }
        let step_start = now_ns();
        prof.record(sp_hop, step_start.saturating_sub(h.stamp_ns));
        let target = if h.episode.target_category != 0 {
            h.episode.target_category
        } else {
            default_target
        };
        let window = MapWindow {
            cells: &m.cells[..h.channels as usize * h.plane()],
            rows: h.rows as usize,
            cols: h.cols as usize,
            channel_ids: &h.channel_ids,
            channels: h.channels as usize,
            origin_x: h.origin_x,
            origin_y: h.origin_y,
            resolution_m: h.resolution_m,
        };
        let step = h.episode.step;
        let epoch_state = (h.episode.episode_id as u64) << 32 | step as u64;
        // Answers that arrived since the last step.
        if let Some(w) = &llm_floor {
            if let Some(r) = w.try_recv(pending_floor_query) {
                if let Ok(Answer::Probability { p_yes, .. }) = r.result {
                    policy.set_llm_floor_p(p_yes);
                }
            }
        }
        let policy_start = now_ns();
        let out = policy.step(&StepInput {
            episode_id: h.episode.episode_id,
            step,
            target,
            map: window,
            summary: &s,
            floor: h.floor,
            floor_z: h.floor_z,
            agent: Point2::new(h.agent_x, h.agent_y),
            agent_yaw: h.agent_yaw,
            on_stairs: state.is_some_and(|st| st.on_stairs != 0),
        });
        prof.record_since(sp_step, policy_start);
        if let Some(ns) = policy.take_frontier_ns() {
            prof.record(sp_frontier, ns);
        }
        if let (Some(w), Some((set_id, cands))) = (&llm, &out.llm_candidates) {
            let elig =
                crate::candidates::eligible(&crate::candidates::SelectorConfig::default(), cands);
            if !elig.is_empty() {
                let _ = w.try_submit(*set_id, prompts::frontier_query(target, &elig));
            }
            if let Some(r) = w.try_recv(*set_id) {
                if let Ok(Answer::Choice(i)) = r.result {
                    if let Some(c) = elig.get(i as usize) {
                        policy.set_llm_pick(LlmPick {
                            set_id: *set_id,
                            candidate_id: c.id,
                        });
                    }
                }
            }
        }
        if let Some(w) = &llm_floor {
            // In real time several frames share a step: ask once per step.
            if step % FLOOR_QUERY_EVERY == 0
                && s.stairs_cells > 0
                && pending_floor_query != epoch_state
            {
                pending_floor_query = epoch_state;
                let seen = policy::seen_on_floor(&s);
                let ctx = prompts::FloorContext {
                    target,
                    step,
                    episode_steps: cfg.task.max_steps,
                    objects_seen: seen.len(),
                    seen,
                    objects_total: mfnp_shared::category::NUM_OBJECTS as u32,
                    explored_growth: s.explored_growth,
                    dt: s.growth_window,
                };
                let _ = w.try_submit(epoch_state, prompts::floor_query(&ctx));
            }
        }
        if let (Some(w), Some(check)) = (&vlm, out.vlm_check) {
            pending_vlm = Some(check);
            // Copy the RGB out of shared memory before the (slow) encoding and the request.
            if let Some(f) = frames.latest() {
                let n = f.pixels();
                let png =
                    crate::llm::png::encode_rgb(f.header.width, f.header.height, &f.rgb[..3 * n]);
                if let Some(img) = png.and_then(ImageData::from_encoded) {
                    let _ = w.try_submit(check, prompts::target_check_query(target, img));
                }
            }
        }
        if let (Some(w), Some(check)) = (&vlm, pending_vlm) {
            // VLM answers are tagged with the detection's check id; they apply at a later step.
            if let Some(r) = w.try_recv(check) {
                pending_vlm = None;
                match r.result {
                    Ok(Answer::Probability { p_yes, .. }) => {
                        policy.vlm_answer(step, check, p_yes);
                    }
                    other => {
                        tracing::warn!(result = ?other, "VLM check without a probability; the detector decides on its own")
                    }
                }
            }
        }
        seq += 1;
        let g = out.goal;
        let now = now_ns();
        goals.publish(NavGoal {
            seq,
            stamp_ns: now,
            episode: h.episode,
            kind: g.kind,
            stop_at_goal: u8::from(g.stop_at_goal),
            floor: h.floor,
            x: g.point.x,
            y: g.point.y,
            radius_m: g.radius_m,
            block_x: g.block.map_or(0.0, |b| b.0.x),
            block_y: g.block.map_or(0.0, |b| b.0.y),
            block_radius_m: g.block.map_or(0.0, |b| b.1),
            epoch: g.epoch,
            camera_tilt: out.camera_tilt,
            ..NavGoal::default()
        });
        let sent = prof.record_since(sp_decide, step_start);
        if h.frame_stamp_ns != 0 {
            prof.record(sp_f2g, sent.saturating_sub(h.frame_stamp_ns));
        }
        for e in out.events {
            event_seq += 1;
            if e.kind == mfnp_shared::msg::EventKind::GoalChanged {
                tracing::debug!(episode = h.episode.episode_id, step, values = ?&e.values[..3], "goal changed");
            } else {
                tracing::info!(episode = h.episode.episode_id, step, kind = ?e.kind, values = ?&e.values[..], text = %e.text, "policy event");
            }
            events.publish(PolicyEvent {
                seq: event_seq,
                stamp_ns: now,
                episode: h.episode,
                kind: e.kind as u16,
                floor: h.floor,
                values: e.values,
                text: Text64::new(&e.text),
                ..PolicyEvent::default()
            });
        }
        decided = h.seq;
        if !ready {
            systemd.ready();
            systemd.status("deciding");
            ready = true;
        }
    }
    if let Some(w) = &llm {
        tracing::info!(counters = ?w.counters(), "llm");
    }
    if let Some(w) = &vlm {
        tracing::info!(counters = ?w.counters(), "vlm");
    }
    tracing::info!(decisions = seq, profile = %prof.log_line(), "decider stopping");
    Ok(())
}
