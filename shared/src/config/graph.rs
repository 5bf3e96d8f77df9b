//! `[graph]`, `[task]`, `[camera]`: what every process needs.

use serde::{Deserialize, Serialize};

use super::Problems;
use crate::camera;
use crate::category;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunMode {
    /// The simulator steps once per planner answer: deterministic, for evaluation.
    Lockstep,
    /// Everything on its own clock: the robot, soak tests.
    Realtime,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GraphConfig {
    /// iceoryx2 prefix of every shared-memory object: two graphs with different prefixes never
    /// see each other.
    pub prefix: String,
    /// iceoryx2 root path (node monitors, service configs, event sockets). Keep it short: socket
    /// paths must fit 108 bytes. On the robot: /run/mfnp/iox2/.
    pub root_path: String,
    pub mode: RunMode,
    /// Default log filter when RUST_LOG is not set.
    pub log: String,
}

impl Default for GraphConfig {
    fn default() -> Self {
        Self {
            prefix: "mfnp_".into(),
            root_path: "/tmp/mfnp-iox2/".into(),
            mode: RunMode::Lockstep,
            log: "info".into(),
        }
    }
}

impl GraphConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        if self.prefix.is_empty()
            || self.prefix.len() > 32
            || !self
                .prefix
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
        {
            p.add("graph.prefix", "must be 1-32 characters of [A-Za-z0-9_-]");
        }
        if !self.root_path.starts_with('/') || !self.root_path.ends_with('/') {
            p.add("graph.root_path", "must be an absolute path ending in '/'");
        }
        if self.root_path.len() > 48 {
            p.add(
                "graph.root_path",
                "longer than 48 bytes; event socket paths would not fit",
            );
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TaskConfig {
    /// Target category name (used when the frame source gives none, e.g. on the robot).
    pub target: String,
    /// Episode length T in steps.
    pub max_steps: u32,
    /// Real-time mode: the wall time one step stands for. Lockstep steps are Habitat actions
    /// (0.25 m or 30 degrees); at the Go1's trot speed one action takes about 400 ms. Counting
    /// real-time steps at that pace, not per camera frame, gives the step-counted windows
    /// (re-planning, free exploration, the stair window, T) the same meaning in both modes.
    pub realtime_step_ms: u32,
}

impl Default for TaskConfig {
    fn default() -> Self {
        Self {
            target: "bed".into(),
            max_steps: 500,
            realtime_step_ms: 400,
        }
    }
}

impl TaskConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        if category::id_of(&self.target).is_none_or(|id| category::object_index(id).is_none()) {
            p.add(
                "task.target",
                format!("unknown object category {:?}", self.target),
            );
        }
        if self.max_steps == 0 || self.max_steps > 100_000 {
            p.add("task.max_steps", "must be 1..=100000");
        }
        if !(10..=10_000).contains(&self.realtime_step_ms) {
            p.add("task.realtime_step_ms", "must be 10..=10000");
        }
    }

    pub fn target_id(&self) -> u8 {
        category::id_of(&self.target).unwrap_or(category::BED)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraConfig {
    pub width: u32,
    pub height: u32,
    pub hfov_deg: f32,
    pub min_depth_m: f32,
    pub max_depth_m: f32,
    /// Camera height above the floor the robot stands on.
    pub height_m: f32,
}

impl Default for CameraConfig {
    fn default() -> Self {
        Self {
            width: camera::DEFAULT_WIDTH,
            height: camera::DEFAULT_HEIGHT,
            hfov_deg: camera::DEFAULT_HFOV_DEG,
            min_depth_m: camera::DEFAULT_MIN_DEPTH_M,
            max_depth_m: camera::DEFAULT_MAX_DEPTH_M,
            height_m: camera::DEFAULT_CAMERA_HEIGHT_M,
        }
    }
}

impl CameraConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        if self.width == 0 || self.width > 640 || !self.width.is_multiple_of(2) {
            p.add(
                "camera.width",
                "must be even and 2..=640 (the frame message holds 640x480)",
            );
        }
        if self.height == 0 || self.height > 480 || !self.height.is_multiple_of(2) {
            p.add("camera.height", "must be even and 2..=480");
        }
        p.range("camera.hfov_deg", self.hfov_deg as f64, 10.0, 170.0);
        p.range("camera.min_depth_m", self.min_depth_m as f64, 0.0, 10.0);
        p.range("camera.max_depth_m", self.max_depth_m as f64, 0.5, 50.0);
        if self.min_depth_m >= self.max_depth_m {
            p.add("camera.min_depth_m", "must be below camera.max_depth_m");
        }
        p.range("camera.height_m", self.height_m as f64, 0.1, 3.0);
    }

    pub fn intrinsics(&self) -> camera::Intrinsics {
        camera::Intrinsics {
            min_depth_m: self.min_depth_m,
            max_depth_m: self.max_depth_m,
            ..camera::Intrinsics::new(self.width, self.height, self.hfov_deg)
        }
    }
}
