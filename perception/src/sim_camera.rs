//! The simulated camera as both simulator sources use it: render the scene into a loaned frame
//! and fill its header. The category plane holds the ground truth; the segmentation backend
//! (`crate::segment`) runs afterwards, given [`SimCamera::truth`] for the noise model.

use mfnp_shared::camera::Intrinsics;
use mfnp_shared::config::Config;
use mfnp_shared::msg::{CameraFrame, EpisodeStep, FrameHeader};
use mfnp_shared::pose::CameraPose;
use mfnp_sim::scene::Scene;
use mfnp_sim::{FrameMut, Renderer};

use crate::segment::GroundTruth;

pub struct SimCamera {
    renderer: Renderer,
    intr: Intrinsics,
    instance: Vec<u16>,
}

impl SimCamera {
    pub fn new(cfg: &Config) -> Result<Self, String> {
        let intr = cfg.camera.intrinsics();
        Ok(Self {
            renderer: Renderer::new(intr).map_err(|e| format!("renderer: {e:?}"))?,
            intr,
            instance: vec![0; intr.pixels()],
        })
    }

    /// Writes a whole frame in place: header, RGB, depth, ground-truth labels at confidence 255.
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
        Ok(())
    }

    /// The instance ids of the frame last captured.
    pub fn truth(&self) -> GroundTruth<'_> {
        GroundTruth {
            instance: &self.instance,
        }
    }
}
