//! Lockstep evaluation: the simulator drives the graph. For each step of each episode it renders
//! the agent's view straight into a loaned `camera/frame` sample, publishes the agent's pose on
//! `robot/state`, and waits for the planner's discrete action for exactly that frame; then it
//! applies the action. The episode loop and the metrics are the simulator's own (`run_episode`),
//! the same code that scores the oracle, so the graph is measured exactly like the reference
//! policies. Results are per-episode JSON lines and a summary in `sim.out_dir`.
//!
//! This source drives rather than being pulled (`FrameSource`): the episode runner owns the world
//! and calls back once per step, which lets the renderer write into shared memory with no copy.

use std::io::Write;
use std::path::PathBuf;
use std::time::Duration;

use mfnp_shared::config::Config;
use mfnp_shared::msg::{
    CameraFrame, EpisodeStep, NavCmd, Pose3, RobotState, CMD_DISCRETE, FRAME_FLAG_EPISODE_START,
    LINK_OK,
};
use mfnp_shared::runtime::{create_node, ms_to_ns, now_ns, Inlet, Outlet, Shutdown, Systemd};
use mfnp_shared::services;
use mfnp_sim::{episode, metrics, run_episode, Action, Episode, EpisodeResult, GoalEnv, World};

use crate::segment::{self, Segmenter};
use crate::sim_camera::SimCamera;

/// The episodes a config selects: the named set or seed range, then offset / stride / limit.
pub fn select_episodes(cfg: &Config) -> Result<Vec<Episode>, String> {
    let set = episode::named_set(&cfg.sim.episodes)
        .ok_or(format!("unknown episode set {:?}", cfg.sim.episodes))?;
    let mut eps: Vec<Episode> = set
        .episodes
        .into_iter()
        .skip(cfg.sim.offset as usize)
        .step_by(cfg.sim.stride.max(1) as usize)
        .collect();
    if cfg.sim.limit > 0 {
        eps.truncate(cfg.sim.limit as usize);
    }
    Ok(eps)
}

/// Episode ids already in `results.jsonl` (so an interrupted evaluation resumes where it stopped).
fn finished_ids(path: &PathBuf) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap_or_default()
        .lines()
        .filter_map(|l| serde_json::from_str::<EpisodeResult>(l).ok())
        .map(|r| r.episode_id)
        .collect()
}

struct Ports {
    frames: Outlet<CameraFrame>,
    states: Outlet<RobotState>,
    cmds: Inlet<NavCmd>,
}

pub fn run(cfg: &Config, shutdown: Shutdown) -> Result<(), String> {
    let episodes = select_episodes(cfg)?;
    // The segmentation backend first: a bad model is an error before anything starts.
    let mut segmenter: Box<dyn Segmenter> = segment::from_config(&cfg.perception)?;
    let out_dir = PathBuf::from(&cfg.sim.out_dir);
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let results_path = out_dir.join("results.jsonl");
    let done = finished_ids(&results_path);
    let node = create_node(&cfg.graph, "perception").map_err(|e| e.to_string())?;
    let mut ports = Ports {
        frames: Outlet::open(&node, services::CAMERA_FRAME).map_err(|e| e.to_string())?,
        states: Outlet::open(&node, services::ROBOT_STATE).map_err(|e| e.to_string())?,
        cmds: Inlet::open(&node, services::NAV_CMD).map_err(|e| e.to_string())?,
    };
    let mut camera = SimCamera::new(cfg)?;
    let mut systemd = Systemd::from_env();
    systemd.ready();
    let mut out = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&results_path)
        .map_err(|e| format!("{}: {e}", results_path.display()))?;
    let mut world: Option<(u64, World, Vec<GoalEnv>)> = None;
    let mut seq = 0u64;
    let resend_ns = ms_to_ns(cfg.sim.lockstep_resend_ms);
    let trajectory_dir = std::env::var_os("MFNP_DEBUG_TRAJECTORY_DIR").map(PathBuf::from);
    let total = episodes.len();
    for (index, ep) in episodes.iter().enumerate() {
        if shutdown.requested() {
            break;
        }
        if done.contains(&ep.episode_id) {
            continue;
        }
        if world.as_ref().is_none_or(|w| w.0 != ep.building_seed) {
            world = Some((
                ep.building_seed,
                World::generate(ep.building_seed),
                Vec::new(),
            ));
        }
        let (_, w, envs) = world.as_mut().expect("set above");
        if !envs.iter().any(|g| g.category == ep.category_id) {
            envs.push(GoalEnv::new(w, ep.category_id));
        }
        let goals = envs
            .iter()
            .find(|g| g.category == ep.category_id)
            .expect("pushed above");
        let episode_id =
            (cfg.sim.offset as usize + index * cfg.sim.stride.max(1) as usize + 1) as u32;
        let mut aborted = false;
        let mut policy = |ctx: &mfnp_sim::StepCtx| -> Action {
            if aborted || shutdown.requested() {
                aborted = true;
                return Action::Stop;
            }
            seq += 1;
            let step = EpisodeStep {
                episode_id,
                step: ctx.step as u32,
                frame_seq: seq,
                target_category: ep.category_id,
                _pad: [0; 7],
            };
            let flags = if ctx.step == 0 {
                FRAME_FLAG_EPISODE_START
            } else {
                0
            };
            let pose = ctx.agent.camera_pose();
            let mut sent_at = 0;
            loop {
                if sent_at == 0 || now_ns() - sent_at > resend_ns {
                    if sent_at != 0 {
                        tracing::warn!(
                            seq,
                            "no answer; resending the frame (a process may have restarted)"
                        );
                    }
                    // The state goes first: the decider reads on_stairs when the frame's map
                    // arrives, and must not see the previous step's (a race under load).
                    let a = ctx.agent;
                    ports.states.publish(RobotState {
                        seq,
                        stamp_ns: now_ns(),
                        pose: Pose3 {
                            x: a.x,
                            y: a.y,
                            z: a.z,
                            roll: 0.0,
                            pitch: a.pitch,
                            yaw: a.yaw,
                        },
                        link: LINK_OK,
                        on_stairs: u8::from(ctx.world.nav.on_stairs(a)),
                        ..RobotState::default()
                    });
                    let ok = ports.frames.publish_in_place(|f| {
                        let done = camera
                            .capture(&ctx.world.scene, &pose, seq, now_ns(), step, flags, f)
                            .map_err(|e| format!("render: {e}"))
                            .and_then(|()| {
                                segmenter.segment(f, Some(&camera.truth())).map_err(|e| {
                                    format!("segmentation ({}): {e}", segmenter.name())
                                })
                            });
                        match done {
                            Ok(()) => true,
                            Err(e) => {
                                tracing::error!(error = %e, "frame failed");
                                false
                            }
                        }
                    });
                    if !ok {
                        aborted = true;
                        return Action::Stop;
                    }
                    sent_at = now_ns();
                }
                while let Some(cmd) = ports.cmds.next() {
                    if cmd.kind == CMD_DISCRETE && cmd.episode.frame_seq == seq {
                        return Action::from_id(cmd.action).unwrap_or(Action::Stop);
                    }
                }
                if shutdown.requested() {
                    aborted = true;
                    return Action::Stop;
                }
                ports.cmds.wait(Duration::from_millis(20));
            }
        };
        let mut trajectory = Vec::new();
        let wants_trajectory = trajectory_dir.is_some();
        let result = run_episode(
            w,
            goals,
            ep,
            &mut policy,
            wants_trajectory.then_some(&mut trajectory),
        );
        if let Some(dir) = &trajectory_dir {
            write_trajectory(dir, &ep.episode_id, &trajectory);
        }
        if aborted {
            tracing::info!(episode = %ep.episode_id, "episode interrupted; not recorded");
            break;
        }
        let line = serde_json::to_string(&result).map_err(|e| e.to_string())?;
        writeln!(out, "{line}").map_err(|e| format!("{}: {e}", results_path.display()))?;
        tracing::info!(
            progress = format!("{}/{total}", index + 1),
            episode = %result.episode_id,
            category = %result.category,
            split = ?result.split,
            success = result.success,
            spl = result.spl,
            dtg = result.dtg,
            steps = result.steps,
            "episode done"
        );
        systemd.pet(now_ns());
    }
    drop(out);
    write_summary(&results_path, &out_dir.join("summary.json"))?;
    Ok(())
}

/// Debug aid (`MFNP_DEBUG_TRAJECTORY_DIR`): the agent's states of one episode as JSON lines,
/// one per step, for `mfnp-sim render-map --trajectory`. A failed write is logged, not fatal.
fn write_trajectory(dir: &std::path::Path, episode_id: &str, states: &[mfnp_sim::AgentState]) {
    let path = dir.join(format!("{}.jsonl", episode_id.replace('/', "_")));
    let mut text = String::new();
    for s in states {
        if let Ok(line) = serde_json::to_string(s) {
            text.push_str(&line);
            text.push('\n');
        }
    }
    if let Err(e) = std::fs::create_dir_all(dir).and_then(|()| std::fs::write(&path, text)) {
        tracing::warn!(path = %path.display(), error = %e, "trajectory not written");
    }
}

/// Recomputes the summary from every recorded episode (including earlier, resumed runs).
pub fn write_summary(results: &PathBuf, summary: &PathBuf) -> Result<(), String> {
    let all: Vec<EpisodeResult> = std::fs::read_to_string(results)
        .unwrap_or_default()
        .lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .collect();
    let s = metrics::summarize(&all);
    let text = serde_json::to_string_pretty(&s).map_err(|e| e.to_string())?;
    std::fs::write(summary, text).map_err(|e| format!("{}: {e}", summary.display()))
}
