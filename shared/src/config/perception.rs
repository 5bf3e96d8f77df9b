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

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OnnxConfig {
    pub model_path: String,
    /// Model class index -> our category name; indices not listed map to "void".
    pub class_names: Vec<String>,
    pub input_width: u32,
    pub input_height: u32,
}

impl Default for OnnxConfig {
    fn default() -> Self {
        Self {
            model_path: String::new(),
            class_names: Vec::new(),
            input_width: 160,
            input_height: 120,
        }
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
        if self.segmentation == SegmentationKind::Onnx && self.onnx.model_path.is_empty() {
            p.add(
                "perception.onnx.model_path",
                "required when perception.segmentation = \"onnx\"",
            );
        }
        for (i, name) in self.onnx.class_names.iter().enumerate() {
            if crate::category::id_of(name).is_none() {
                p.add(
                    &format!("perception.onnx.class_names[{i}]"),
                    format!("unknown category {name:?}"),
                );
            }
        }
    }
}
