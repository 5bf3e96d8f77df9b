//! The perception process: asks its source for frames, sanitises them in the loaned sample and
//! publishes `camera/frame`. In lockstep it waits for the planner's answer to each frame.

use std::time::Duration;

use mfnp_shared::config::{Config, FrameSourceKind, RunMode};
use mfnp_shared::msg::{CameraFrame, NavCmd, RobotState, CMD_DISCRETE};
use mfnp_shared::runtime::{
    create_node, ms_to_ns, now_ns, Inlet, Outlet, Profiler, Shutdown, Systemd,
};
use mfnp_shared::services;

use crate::sanitize::Sanitizer;
use crate::source::{FrameSource, Poll};
use crate::test_pattern::TestPattern;

pub fn make_source(cfg: &Config) -> Result<Box<dyn FrameSource>, String> {
    match cfg.perception.source {
        FrameSourceKind::TestPattern => Ok(Box::new(TestPattern::new(
            cfg.camera.intrinsics(),
            cfg.camera.height_m,
            cfg.sim.frame_rate_hz,
            cfg.task.target_id(),
        ))),
        FrameSourceKind::Camera => Err(
            "perception.source = \"camera\": a real RGB-D camera is not supported yet \
             (the extension point is the FrameSource trait in perception/src/source.rs)"
                .into(),
        ),
        FrameSourceKind::Simulator => Ok(Box::new(crate::sim_realtime::SimRealtime::new(cfg)?)),
        FrameSourceKind::Replay => Ok(Box::new(crate::replay::Replay::new(cfg)?)),
    }
}

pub fn run(cfg: &Config, shutdown: Shutdown) -> Result<(), String> {
    if cfg.perception.source == FrameSourceKind::Simulator && cfg.graph.mode == RunMode::Lockstep {
        return crate::sim_lockstep::run(cfg, shutdown);
    }
    let mut source = make_source(cfg)?;
    let mut segmenter = crate::segment::from_config(&cfg.perception)?;
    let node = create_node(&cfg.graph, "perception").map_err(|e| e.to_string())?;
    let mut frames =
        Outlet::<CameraFrame>::open(&node, services::CAMERA_FRAME).map_err(|e| e.to_string())?;
    let mut states =
        Outlet::<RobotState>::open(&node, services::ROBOT_STATE).map_err(|e| e.to_string())?;
    let cmds = Inlet::<NavCmd>::open(&node, services::NAV_CMD).map_err(|e| e.to_string())?;
    let mut systemd = Systemd::from_env();
    let mut sanitizer = Sanitizer::default();
    let expected = (cfg.camera.width, cfg.camera.height);
    let resend_ns = ms_to_ns(cfg.sim.lockstep_resend_ms);
    let lockstep = source.is_lockstep();
    let mut ready = false;
    // Lockstep: the sequence number we wait for an answer to, and when the frame went out.
    let mut awaiting: Option<(u64, u64)> = None;
    let mut prof = Profiler::new("perception", &cfg.profile);
    let sp_publish = prof.span(
        "capture_to_publish",
        "frame capture stamp -> camera/frame sent (render or segmentation, sanitise, send)",
    );
    let sp_period = prof.span("frame_gap", "camera/frame publication -> the next one");
    let mut last_published = 0u64;
    tracing::info!(
        source = source.name(),
        segmentation = segmenter.name(),
        lockstep,
        "perception running"
    );
    while !shutdown.requested() {
        let now = now_ns();
        systemd.pet(now);
        if let Some((seq, sent_at)) = awaiting {
            let mut answered = false;
            while let Some(cmd) = cmds.next() {
                if cmd.kind == CMD_DISCRETE && cmd.episode.frame_seq == seq {
                    source.on_command(&cmd);
                    answered = true;
                }
            }
            if !answered {
                if now.saturating_sub(sent_at) > resend_ns {
                    tracing::warn!(
                        seq,
                        "no answer for this frame; waiting on (a process may be restarting)"
                    );
                    awaiting = Some((seq, now));
                }
                cmds.wait(Duration::from_millis(20));
                continue;
            }
            awaiting = None;
        } else if !lockstep {
            // A real-time source may watch the planner (a scored episode ends on its STOP).
            while let Some(cmd) = cmds.next() {
                source.on_command(&cmd);
            }
        }
        let mut produced = Ok(Poll::NotYet);
        let (mut seq, mut stamp) = (0, 0);
        let span = tracing::debug_span!("frame_publish").entered();
        let sent = frames.publish_in_place(|frame| {
            produced = source.next_frame(now, frame);
            seq = frame.header.seq;
            stamp = frame.header.stamp_ns;
            if produced != Ok(Poll::Frame) {
                return false;
            }
            if let Err(why) = sanitizer.check(frame, expected) {
                tracing::warn!(?why, seq, "frame dropped");
                return false;
            }
            match segmenter.segment(frame, source.ground_truth().as_ref()) {
                Ok(()) => true,
                Err(e) => {
                    tracing::warn!(error = %e, seq, backend = segmenter.name(), "segmentation failed; frame dropped");
                    false
                }
            }
        });
        drop(span);
        match produced {
            Err(e) => return Err(format!("frame source {}: {e}", source.name())),
            Ok(Poll::EndOfStream) => {
                tracing::info!("frame source finished");
                break;
            }
            Ok(Poll::NotYet) => {
                std::thread::sleep(Duration::from_millis(2));
                continue;
            }
            Ok(Poll::Frame) if !sent => continue,
            Ok(Poll::Frame) => {}
        }
        let published = now_ns();
        prof.record(sp_publish, published.saturating_sub(stamp));
        if last_published != 0 {
            prof.record(sp_period, published - last_published);
        }
        last_published = published;
        prof.maybe_write(published);
        if let Some(state) = source.robot_state(now) {
            states.publish(state);
        }
        if sent && !ready {
            systemd.ready();
            ready = true;
        }
        if lockstep {
            awaiting = Some((seq, now));
        }
    }
    systemd.stopping();
    tracing::info!(frames = frames.sent, stats = ?sanitizer.stats, profile = %prof.log_line(), "perception stopping");
    Ok(())
}
