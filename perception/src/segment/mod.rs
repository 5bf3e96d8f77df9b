//! Semantic segmentation backends behind one trait.
//!
//! A backend reads a frame's RGB (and depth, if it wants it) and writes the per-pixel category id
//! (`mfnp_shared::category`) and confidence (0..=255 for 0..=1) in place into the frame's planes,
//! for the first `width * height` pixels. Two backends exist:
//!
//! - [`GroundTruthSegmenter`] (`perception.segmentation = "ground_truth"`): the labels the source
//!   wrote (the simulator's ground truth), with the seeded noise of `perception.noise` when the
//!   source also gives instance ids ([`GroundTruth`]);
//! - [`OnnxSegmenter`] (`"onnx"`): a semantic-segmentation model in ONNX format run on the CPU by
//!   tract (pure Rust), its classes mapped to ours through `perception.onnx.class_names`.
//!
//! [`from_config`] picks the backend; every problem with the model (missing or corrupt file,
//! unknown class names, wrong input/output shape) is an `Err` at startup that names the key.

mod ground_truth;
mod onnx;
pub mod tiny_model;

pub use ground_truth::GroundTruthSegmenter;
pub use onnx::{OnnxSegmenter, StageTimes};

use mfnp_shared::config::{PerceptionConfig, SegmentationKind};
use mfnp_shared::msg::CameraFrame;

/// What a simulated source knows beyond the image. Its labels are already in the frame's
/// category plane; the instance ids let the noise model miss or confuse whole objects.
#[derive(Debug, Clone, Copy)]
pub struct GroundTruth<'a> {
    /// Instance id per pixel (0 = no instance), `width * height` entries.
    pub instance: &'a [u16],
}

pub trait Segmenter {
    /// Labels `frame` in place: reads its header, RGB (and depth), writes `category` and
    /// `confidence` for the first `frame.pixels()` pixels. `truth` is what a simulated source
    /// knows (ground-truth backends use it; model backends ignore it). An `Err` means this frame
    /// could not be labelled; the caller drops it.
    fn segment(
        &mut self,
        frame: &mut CameraFrame,
        truth: Option<&GroundTruth>,
    ) -> Result<(), String>;

    fn name(&self) -> &'static str;
}

/// The backend `perception.segmentation` selects, loaded and checked (a model is loaded, run
/// once on a blank input and its output shape checked here, so a bad model fails at startup).
pub fn from_config(cfg: &PerceptionConfig) -> Result<Box<dyn Segmenter>, String> {
    Ok(match cfg.segmentation {
        SegmentationKind::GroundTruth => Box::new(GroundTruthSegmenter::new(&cfg.noise)),
        SegmentationKind::Onnx => {
            let s = OnnxSegmenter::load(&cfg.onnx)?;
            tracing::info!(
                model = %cfg.onnx.model_path,
                classes = s.num_classes(),
                input = ?s.input_size(),
                output = ?s.output_size(),
                "ONNX segmentation model loaded"
            );
            Box::new(s)
        }
    })
}
