//! The ground-truth backend: the source's own labels (the simulator's), at full confidence, with
//! the seeded noise model (`crate::noise`) on top when the source gives instance ids.

use mfnp_shared::config::SegmentationNoise;
use mfnp_shared::msg::CameraFrame;

use super::{GroundTruth, Segmenter};
use crate::noise::NoiseModel;

pub struct GroundTruthSegmenter {
    noise: NoiseModel,
}

impl GroundTruthSegmenter {
    pub fn new(noise: &SegmentationNoise) -> Self {
        Self {
            noise: NoiseModel::new(noise),
        }
    }
}

impl Segmenter for GroundTruthSegmenter {
    /// With `truth`: confidence 255 everywhere, then the noise for frame `header.seq`. Without it
    /// (a test pattern, a recording) the labels and confidences the source wrote stay as they are.
    fn segment(
        &mut self,
        frame: &mut CameraFrame,
        truth: Option<&GroundTruth>,
    ) -> Result<(), String> {
        let Some(truth) = truth else {
            return Ok(());
        };
        let n = frame.pixels();
        if truth.instance.len() < n {
            return Err(format!(
                "ground truth has {} instance ids for a {n}-pixel frame",
                truth.instance.len()
            ));
        }
        frame.confidence[..n].fill(255);
        self.noise.apply(
            frame.header.seq,
            &truth.instance[..n],
            &mut frame.category[..n],
            &mut frame.confidence[..n],
        );
        Ok(())
    }

    fn name(&self) -> &'static str {
        "ground_truth"
    }
}
