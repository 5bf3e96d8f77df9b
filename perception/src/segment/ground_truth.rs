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
            noise_key(&frame.header),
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

/// What the noise of a frame is drawn from. In an episode: the episode and step, so an episode
/// meets the same noise whichever policy runs it and however a set is split over graphs (the
/// frame sequence runs on across the episodes of one graph). Otherwise the frame sequence.
fn noise_key(h: &mfnp_shared::msg::FrameHeader) -> u64 {
    let e = h.episode;
    if e.episode_id != 0 {
        (1 << 63) | ((e.episode_id as u64) << 32) | e.step as u64
    } else {
        h.seq
    }
}

#[cfg(test)]
mod tests {
    use super::noise_key;
    use mfnp_shared::msg::FrameHeader;

    #[test]
    fn episode_frames_draw_noise_by_episode_and_step_not_by_sequence() {
        let mut a = FrameHeader::default();
        a.episode.episode_id = 7;
        a.episode.step = 12;
        a.seq = 100;
        let mut b = a;
        b.seq = 5_000;
        assert_eq!(
            noise_key(&a),
            noise_key(&b),
            "same episode step, another graph"
        );
        let mut c = a;
        c.episode.step = 13;
        assert_ne!(noise_key(&a), noise_key(&c));
        let mut d = a;
        d.episode.episode_id = 8;
        assert_ne!(noise_key(&a), noise_key(&d));
        let mut live = a;
        live.episode.episode_id = 0;
        assert_eq!(
            noise_key(&live),
            100,
            "outside episodes: the frame sequence"
        );
    }
}
