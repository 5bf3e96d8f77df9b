//! Real-time simulation: the simulated camera renders what the emulated Go1 sees at a fixed
//! frame rate, while the dog moves on its own clock under the go1-driver's UDP commands. Runs the
//! first episode of the configured set (its building, start and target); with no end (the soak
//! and latency mode), or with `sim.realtime_scored` until the planner stands at the target or
//! the step budget is spent, scored into `sim.out_dir` (`mfnp eval --realtime`).

use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;

use mfnp_shared::config::Config;
use mfnp_shared::msg::{
    CameraFrame, EpisodeStep, NavCmd, CMD_FLAG_AT_TARGET, CMD_STAND, FRAME_FLAG_EPISODE_START,
};
use mfnp_sim::go1_emulator::{EmulatorConfig, Go1Emulator};
use mfnp_sim::{Episode, World};

use crate::realtime_score::RealtimeScore;
use crate::segment::GroundTruth;
use crate::sim_camera::SimCamera;
use crate::source::{FrameSource, Poll};

pub struct SimRealtime {
    world: Arc<World>,
    emulator: Go1Emulator,
    camera: SimCamera,
    target: u8,
    period_ns: u64,
    next_ns: u64,
    seq: u64,
    step_ns: u64,
    /// When the first frame went out: steps count from there.
    start_ns: Option<u64>,
    scored: Option<Scored>,
}

/// A scored episode (`sim.realtime_scored`): what it is, its tally, where the result goes.
struct Scored {
    episode: Episode,
    score: RealtimeScore,
    results: PathBuf,
}

impl SimRealtime {
    pub fn new(cfg: &Config) -> Result<Self, String> {
        let eps = crate::sim_lockstep::select_episodes(cfg)?;
        let ep = eps.first().ok_or("the episode set is empty")?;
        let world = Arc::new(World::generate(ep.building_seed));
        let bind = cfg
            .sim
            .go1_emulator_addr
            .parse()
            .map_err(|e| format!("sim.go1_emulator_addr: {e}"))?;
        let emulator = Go1Emulator::start(EmulatorConfig::new(bind), world.clone(), ep.start)
            .map_err(|e| format!("Go1 emulator on {bind}: {e}"))?;
        tracing::info!(emulator = %emulator.local_addr(), episode = %ep.episode_id, target = %ep.object_category, scored = cfg.sim.realtime_scored, "real-time simulation");
        let scored = if cfg.sim.realtime_scored {
            let dir = PathBuf::from(&cfg.sim.out_dir);
            std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            let start = emulator.agent().ok_or("the Go1 emulator stopped")?;
            Some(Scored {
                score: RealtimeScore::new(&world, ep, start),
                episode: ep.clone(),
                results: dir.join("results.jsonl"),
            })
        } else {
            None
        };
        Ok(Self {
            scored,
            camera: SimCamera::new(cfg)?,
            target: ep.category_id,
            period_ns: (1e9 / cfg.sim.frame_rate_hz as f64) as u64,
            next_ns: 0,
            seq: 0,
            step_ns: u64::from(cfg.task.realtime_step_ms) * 1_000_000,
            start_ns: None,
            world,
            emulator,
        })
    }
}

impl FrameSource for SimRealtime {
    fn next_frame(&mut self, now_ns: u64, frame: &mut CameraFrame) -> Result<Poll, String> {
        if now_ns < self.next_ns {
            return Ok(Poll::NotYet);
        }
        self.next_ns = now_ns.max(self.next_ns) + self.period_ns;
        let agent = self.emulator.agent().ok_or("the Go1 emulator stopped")?;
        let pose = agent.camera_pose();
        let start = *self.start_ns.get_or_insert(now_ns);
        let step = realtime_step(now_ns.saturating_sub(start), self.step_ns);
        if let Some(s) = self.scored.as_mut() {
            s.score
                .observe(agent, step, self.emulator.stats().collisions);
            if s.score.is_over() {
                return self.finish().map(|()| Poll::EndOfStream);
            }
        }
        self.seq += 1;
        let episode = EpisodeStep {
            episode_id: 1,
            step,
            frame_seq: self.seq,
            target_category: self.target,
            _pad: [0; 7],
        };
        let flags = if self.seq == 1 {
            FRAME_FLAG_EPISODE_START
        } else {
            0
        };
        self.camera.capture(
            &self.world.scene,
            &pose,
            self.seq,
            now_ns,
            episode,
            flags,
            frame,
        )?;
        Ok(Poll::Frame)
    }

    fn on_command(&mut self, cmd: &NavCmd) {
        if let Some(s) = self.scored.as_mut() {
            if cmd.kind == CMD_STAND && cmd.flags & CMD_FLAG_AT_TARGET != 0 {
                s.score.stop();
            }
        }
    }

    fn ground_truth(&self) -> Option<GroundTruth<'_>> {
        Some(self.camera.truth())
    }

    fn name(&self) -> &'static str {
        "simulator (real time)"
    }
}

impl SimRealtime {
    /// Appends the scored episode's result; an error if it cannot be written (the run must not
    /// end as if it had been scored).
    fn finish(&mut self) -> Result<(), String> {
        let Some(s) = self.scored.take() else {
            return Ok(());
        };
        let r = s.score.result(&self.world, &s.episode);
        let line = serde_json::to_string(&r).map_err(|e| e.to_string())?;
        std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(&s.results)
            .and_then(|mut f| writeln!(f, "{line}"))
            .map_err(|e| format!("{}: {e}", s.results.display()))?;
        tracing::info!(episode = %r.episode_id, success = r.success, spl = r.spl, dtg = r.dtg, steps = r.steps, stopped = r.stopped, "real-time episode done");
        Ok(())
    }
}

/// The step a frame `elapsed_ns` after the first belongs to: 1, 2, ... one per `step_ns`.
fn realtime_step(elapsed_ns: u64, step_ns: u64) -> u32 {
    (elapsed_ns / step_ns.max(1))
        .saturating_add(1)
        .min(u32::MAX as u64) as u32
}

impl Drop for SimRealtime {
    fn drop(&mut self) {
        tracing::info!(stats = ?self.emulator.stats(), "Go1 emulator");
    }
}

#[cfg(test)]
mod tests {
    use super::realtime_step;

    #[test]
    fn steps_follow_wall_time_not_frames() {
        let ms = 1_000_000;
        assert_eq!(realtime_step(0, 400 * ms), 1);
        // Four frames at 10 Hz share the first step.
        assert_eq!(realtime_step(399 * ms, 400 * ms), 1);
        assert_eq!(realtime_step(400 * ms, 400 * ms), 2);
        assert_eq!(realtime_step(200_000 * ms, 400 * ms), 501);
        assert_eq!(realtime_step(u64::MAX, 1), u32::MAX);
    }
}
