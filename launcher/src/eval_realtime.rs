//! `mfnp eval --realtime`: the episodes in real time, one graph at a time (its clock is the
//! wall's, so graphs side by side would slow each other's control loops): the simulated camera
//! at its frame rate, the Go1 emulator on loopback under the go1-driver's UDP commands, the
//! planner's velocity pursuit instead of the lockstep actions. A fresh graph per episode, as a
//! robot put down in a new building would start. Each episode ends when the planner stands at
//! the target (its STOP) or after the lockstep budget of decision steps
//! (`task.realtime_step_ms` each): up to 200 s of wall time at the defaults.

use std::path::Path;
use std::time::Instant;

use mfnp_shared::config::{Config, FrameSourceKind, RunMode};
use mfnp_shared::runtime::Shutdown;
use mfnp_sim::{Episode, EpisodeResult};

use crate::eval::read_results;
use crate::soak::free_udp_addr;
use crate::supervisor::run_graph;

/// Runs the episodes of `episodes` not yet in `out/realtime/results.jsonl`, appending to it;
/// returns every result there. An error names the first episode whose graph failed.
pub fn run_realtime(
    cfg: &Config,
    episodes: &[Episode],
    set: &str,
    out: &Path,
    shutdown: Shutdown,
) -> Result<Vec<EpisodeResult>, String> {
    let dir = out.join("realtime");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let results = dir.join("results.jsonl");
    let t0 = Instant::now();
    for (index, ep) in episodes.iter().enumerate() {
        if shutdown.requested() {
            break;
        }
        let done = read_results(&results);
        if done.iter().any(|r| r.episode_id == ep.episode_id) {
            continue;
        }
        eprintln!(
            "mfnp eval (real time): episode {}/{} {} ({}), {:.0} s elapsed",
            index + 1,
            episodes.len(),
            ep.episode_id,
            ep.object_category,
            t0.elapsed().as_secs_f64()
        );
        let c = episode_config(cfg, set, index, &dir)?;
        let status = run_graph(&c, shutdown)?;
        if status.source_failed {
            return Err(format!("{}: the simulator source failed", ep.episode_id));
        }
        let scored = read_results(&results)
            .iter()
            .any(|r| r.episode_id == ep.episode_id);
        if !scored && !shutdown.requested() {
            return Err(format!(
                "{}: the graph ended without a result (see the log above)",
                ep.episode_id
            ));
        }
    }
    Ok(read_results(&results))
}

/// One episode's graph: real time against the simulator, scored, under a prefix and root of
/// its own (a crashed earlier run cannot disturb it), every socket on loopback.
fn episode_config(base: &Config, set: &str, index: usize, dir: &Path) -> Result<Config, String> {
    let mut c = base.clone();
    let id = std::process::id();
    c.graph.mode = RunMode::Realtime;
    c.graph.prefix = format!("rt{id}x{index}_");
    c.graph.root_path = format!("/tmp/mfnp-rt{id}x{index}/");
    c.perception.source = FrameSourceKind::Simulator;
    c.sim.episodes = set.to_string();
    c.sim.offset = u32::try_from(index).map_err(|e| e.to_string())?;
    c.sim.stride = 1;
    c.sim.limit = 1;
    c.sim.realtime_scored = true;
    c.sim.out_dir = dir.display().to_string();
    c.sim.go1_emulator_addr = free_udp_addr()?.to_string();
    c.sim.robot_proxy_addr.clear();
    c.driver.bind_addr = "127.0.0.1".into();
    c.driver.local_port = 0;
    c.mapper.persist_dir.clear();
    Ok(c)
}
