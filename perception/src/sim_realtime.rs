//! Real-time simulation: the simulated camera renders what the emulated Go1 sees at a fixed
//! frame rate, while the dog moves on its own clock under the go1-driver's UDP commands. Runs the
//! first episode of the configured set (its building, start and target) with no end: this is the
//! soak and latency mode, not an evaluation.

use std::sync::Arc;

use mfnp_shared::config::Config;
use mfnp_shared::msg::{CameraFrame, EpisodeStep, FRAME_FLAG_EPISODE_START};
use mfnp_sim::go1_emulator::{EmulatorConfig, Go1Emulator};
use mfnp_sim::World;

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
        tracing::info!(emulator = %emulator.local_addr(), episode = %ep.episode_id, target = %ep.object_category, "real-time simulation");
        Ok(Self {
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
        self.seq += 1;
        let start = *self.start_ns.get_or_insert(now_ns);
        let episode = EpisodeStep {
            episode_id: 1,
            step: realtime_step(now_ns.saturating_sub(start), self.step_ns),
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

    fn ground_truth(&self) -> Option<GroundTruth<'_>> {
        Some(self.camera.truth())
    }

    fn name(&self) -> &'static str {
        "simulator (real time)"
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
