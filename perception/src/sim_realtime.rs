//! Real-time simulation: the simulated camera renders what the emulated Go1 sees at a fixed
//! frame rate, while the dog moves on its own clock under the go1-driver's UDP commands. Runs the
//! first episode of the configured set (its building, start and target) with no end: this is the
//! soak and latency mode, not an evaluation.

use std::sync::Arc;

use mfnp_shared::camera::Intrinsics;
use mfnp_shared::config::Config;
use mfnp_shared::msg::{CameraFrame, FrameHeader, FRAME_FLAG_EPISODE_START};
use mfnp_sim::go1_emulator::{EmulatorConfig, Go1Emulator};
use mfnp_sim::{FrameMut, Renderer, World};

use crate::noise::NoiseModel;
use crate::source::{FrameSource, Poll};

pub struct SimRealtime {
    world: Arc<World>,
    emulator: Go1Emulator,
    renderer: Renderer,
    intr: Intrinsics,
    instance: Vec<u16>,
    noise: NoiseModel,
    target: u8,
    period_ns: u64,
    next_ns: u64,
    seq: u64,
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
        let intr = cfg.camera.intrinsics();
        tracing::info!(emulator = %emulator.local_addr(), episode = %ep.episode_id, target = %ep.object_category, "real-time simulation");
        Ok(Self {
            renderer: Renderer::new(intr).map_err(|e| format!("renderer: {e:?}"))?,
            instance: vec![0; intr.pixels()],
            noise: NoiseModel::new(&cfg.perception.noise),
            target: ep.category_id,
            period_ns: (1e9 / cfg.sim.frame_rate_hz as f64) as u64,
            next_ns: 0,
            seq: 0,
            world,
            emulator,
            intr,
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
        let intr = self.intr;
        frame.header = FrameHeader {
            seq: self.seq,
            stamp_ns: now_ns,
            width: intr.width,
            height: intr.height,
            hfov_rad: intr.hfov_rad,
            min_depth_m: intr.min_depth_m,
            max_depth_m: intr.max_depth_m,
            pose: pose.into(),
            flags: if self.seq == 1 {
                FRAME_FLAG_EPISODE_START
            } else {
                0
            },
            ..FrameHeader::default()
        };
        frame.header.episode.episode_id = 1;
        frame.header.episode.step = self.seq as u32;
        frame.header.episode.frame_seq = self.seq;
        frame.header.episode.target_category = self.target;
        let n = intr.pixels();
        let mut fm = FrameMut {
            rgb: &mut frame.rgb[..3 * n],
            depth: &mut frame.depth[..n],
            category: &mut frame.category[..n],
            instance: &mut self.instance[..n],
        };
        self.renderer
            .render(&self.world.scene, &pose, &mut fm)
            .map_err(|e| format!("render: {e:?}"))?;
        frame.confidence[..n].fill(255);
        self.noise.apply(
            self.seq,
            &self.instance[..n],
            &mut frame.category[..n],
            &mut frame.confidence[..n],
        );
        Ok(Poll::Frame)
    }

    fn name(&self) -> &'static str {
        "simulator (real time)"
    }
}

impl Drop for SimRealtime {
    fn drop(&mut self) {
        tracing::info!(stats = ?self.emulator.stats(), "Go1 emulator");
    }
}
