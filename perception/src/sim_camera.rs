//! The simulated camera as both simulator sources use it: render the scene into a loaned frame,
//! fill its header, and apply the segmentation noise.

use mfnp_shared::camera::Intrinsics;
use mfnp_shared::config::Config;
use mfnp_shared::msg::{CameraFrame, EpisodeStep, FrameHeader};
use mfnp_shared::pose::CameraPose;
use mfnp_sim::scene::Scene;
use mfnp_sim::{FrameMut, Renderer};

use crate::noise::NoiseModel;

pub struct SimCamera {
    renderer: Renderer,
    intr: Intrinsics,
    instance: Vec<u16>,
    noise: NoiseModel,
}

impl SimCamera {
    pub fn new(cfg: &Config) -> Result<Self, String> {
        let intr = cfg.camera.intrinsics();
        Ok(Self {
            renderer: Renderer::new(intr).map_err(|e| format!("renderer: {e:?}"))?,
            intr,
            instance: vec![0; intr.pixels()],
            noise: NoiseModel::new(&cfg.perception.noise),
        })
    }

    /// Writes a whole frame in place: header, RGB, depth, labels, confidence.
    #[allow(clippy::too_many_arguments)]
    pub fn capture(
        &mut self,
        scene: &Scene,
        pose: &CameraPose,
        seq: u64,
        stamp_ns: u64,
        episode: EpisodeStep,
        flags: u32,
        frame: &mut CameraFrame,
    ) -> Result<(), String> {
        let intr = self.intr;
        frame.header = FrameHeader {
            seq,
            stamp_ns,
            episode,
            width: intr.width,
            height: intr.height,
            hfov_rad: intr.hfov_rad,
            min_depth_m: intr.min_depth_m,
            max_depth_m: intr.max_depth_m,
            pose: (*pose).into(),
            flags,
            _pad: 0,
        };
        let n = intr.pixels();
        let mut fm = FrameMut {
            rgb: &mut frame.rgb[..3 * n],
            depth: &mut frame.depth[..n],
            category: &mut frame.category[..n],
            instance: &mut self.instance[..n],
        };
        self.renderer
            .render(scene, pose, &mut fm)
            .map_err(|e| format!("render: {e:?}"))?;
        frame.confidence[..n].fill(255);
        self.noise.apply(
            seq,
            &self.instance[..n],
            &mut frame.category[..n],
            &mut frame.confidence[..n],
        );
        Ok(())
    }
}
