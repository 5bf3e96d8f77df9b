//! `[perception]`: where frames come from and how they are labelled.

use serde::{Deserialize, Serialize};

use super::Problems;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrameSourceKind {
    /// The built-in simulator (lockstep or real time, per `graph.mode`).
    Simulator,
    /// A recorded session.
    Replay,
    /// A real RGB-D camera: not supported yet; the process says so at startup.
    Camera,
    /// A synthetic scene (floor, a wall, one object) at `sim.frame_rate_hz`, for wiring tests.
    TestPattern,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SegmentationKind {
    /// The simulator's labels, optionally with seeded noise.
    GroundTruth,
    /// An ONNX model run on the CPU.
    Onnx,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PerceptionConfig {
    pub source: FrameSourceKind,
    pub segmentation: SegmentationKind,
    /// Recording to replay when `source = "replay"`.
    pub replay_path: String,
    pub noise: SegmentationNoise,
    pub onnx: OnnxConfig,
}

impl Default for PerceptionConfig {
    fn default() -> Self {
        Self {
            source: FrameSourceKind::Simulator,
            segmentation: SegmentationKind::GroundTruth,
            replay_path: String::new(),
            noise: SegmentationNoise::default(),
            onnx: OnnxConfig::default(),
        }
    }
}

/// Seeded errors added to ground-truth labels, so that robustness can be measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SegmentationNoise {
    pub enabled: bool,
    pub seed: u64,
    /// Probability that an object instance is missed in a frame.
    pub miss_rate: f32,
    /// Probability per frame of a false "tv_monitor" on a picture or similar confusions.
    pub false_positive_rate: f32,
    /// Probability that an instance is labelled as a similar class.
    pub confusion_rate: f32,
}

impl Default for SegmentationNoise {
    fn default() -> Self {
        Self {
            enabled: false,
            seed: 7,
            miss_rate: 0.2,
            false_positive_rate: 0.1,
            confusion_rate: 0.1,
        }
    }
}

/// The ONNX segmentation backend (`segmentation = "onnx"`). The model takes one NCHW float input
/// `[1, 3, input_height, input_width]` (RGB, each channel `(value / 255 - mean) / std`) and gives
/// one NCHW float output `[1, K, h, w]` of per-class scores at any resolution; the per-pixel class
/// is the argmax, its confidence the softmax probability, and the result is upsampled (nearest)
/// to the frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OnnxConfig {
    pub model_path: String,
    /// The class map: model class index -> our category name (`category.rs`: "floor", "stairs",
    /// "chair", ...). Indices past the end of the list and entries "void" map to `void`.
    pub class_names: Vec<String>,
    pub input_width: u32,
    pub input_height: u32,
    /// Per-channel (R, G, B) normalisation of values scaled to 0..1: `(v - mean) / std`.
    pub mean: [f32; 3],
    pub std: [f32; 3],
    /// The output holds logits (softmax is applied for the confidence); `false` if the model
    /// already ends in a Softmax and outputs probabilities.
    pub apply_softmax: bool,
    /// Pixels whose best class probability is below this are labelled `void` (confidence 0).
    pub min_confidence: f32,
}

impl Default for OnnxConfig {
    fn default() -> Self {
        Self {
            model_path: String::new(),
            class_names: Vec::new(),
            input_width: 160,
            input_height: 120,
            // the usual ImageNet statistics most pretrained backbones expect
            mean: [0.485, 0.456, 0.406],
            std: [0.229, 0.224, 0.225],
            apply_softmax: true,
            min_confidence: 0.0,
        }
    }
}

/// Largest model input side accepted (a sanity bound, not a hardware limit).
pub const ONNX_MAX_INPUT_SIDE: u32 = 4096;

impl OnnxConfig {
    fn check(&self, p: &mut Problems, required: bool) {
        if required && self.model_path.is_empty() {
            p.add(
                "perception.onnx.model_path",
                "required when perception.segmentation = \"onnx\"",
            );
        }
        if required && self.class_names.is_empty() {
            p.add(
                "perception.onnx.class_names",
                "required when perception.segmentation = \"onnx\" (model class index -> category name)",
            );
        }
        for (i, name) in self.class_names.iter().enumerate() {
            if crate::category::id_of(name).is_none() {
                p.add(
                    &format!("perception.onnx.class_names[{i}]"),
                    format!("unknown category {name:?}"),
                );
            }
        }
        let side = ONNX_MAX_INPUT_SIDE as f64;
        p.range(
            "perception.onnx.input_width",
            self.input_width as f64,
            1.0,
            side,
        );
        p.range(
            "perception.onnx.input_height",
            self.input_height as f64,
            1.0,
            side,
        );
        for c in 0..3 {
            p.range(
                &format!("perception.onnx.mean[{c}]"),
                self.mean[c] as f64,
                -1e3,
                1e3,
            );
            p.range(
                &format!("perception.onnx.std[{c}]"),
                self.std[c] as f64,
                1e-6,
                1e3,
            );
        }
        p.range(
            "perception.onnx.min_confidence",
            self.min_confidence as f64,
            0.0,
            1.0,
        );
    }
}

impl PerceptionConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        let n = &self.noise;
        p.range("perception.noise.miss_rate", n.miss_rate as f64, 0.0, 1.0);
        p.range(
            "perception.noise.false_positive_rate",
            n.false_positive_rate as f64,
            0.0,
            1.0,
        );
        p.range(
            "perception.noise.confusion_rate",
            n.confusion_rate as f64,
            0.0,
            1.0,
        );
        if self.source == FrameSourceKind::Replay && self.replay_path.is_empty() {
            p.add(
                "perception.replay_path",
                "required when perception.source = \"replay\"",
            );
        }
        self.onnx
            .check(p, self.segmentation == SegmentationKind::Onnx);
    }
}
