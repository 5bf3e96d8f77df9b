//! Small value types embedded in several messages.

use iceoryx2::prelude::ZeroCopySend;

use crate::pose::CameraPose;

/// A pose in the world frame (x east, y north, z up, metres; angles in radians).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("mfnp::Pose3.v1")]
pub struct Pose3 {
    pub x: f32,
    pub y: f32,
    pub z: f32,
    pub roll: f32,
    pub pitch: f32,
    pub yaw: f32,
}

/// Camera pose as sent on the wire (same fields as [`CameraPose`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("mfnp::CameraPoseMsg.v1")]
pub struct CameraPoseMsg {
    pub x: f32,
    pub y: f32,
    /// Absolute camera height in the world (floor height + mounting height).
    pub z: f32,
    pub yaw: f32,
    /// Positive looks up.
    pub pitch: f32,
}

impl From<CameraPose> for CameraPoseMsg {
    fn from(p: CameraPose) -> Self {
        Self {
            x: p.x,
            y: p.y,
            z: p.z,
            yaw: p.yaw,
            pitch: p.pitch,
        }
    }
}

impl From<CameraPoseMsg> for CameraPose {
    fn from(p: CameraPoseMsg) -> Self {
        Self {
            x: p.x,
            y: p.y,
            z: p.z,
            yaw: p.yaw,
            pitch: p.pitch,
        }
    }
}

/// Identifies which episode and step a message belongs to, so that lockstep evaluation can match
/// answers to the frame that caused them and every process can reset between episodes.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, ZeroCopySend)]
#[type_name("mfnp::EpisodeStep.v1")]
pub struct EpisodeStep {
    /// 0 when not running an episode (real robot).
    pub episode_id: u32,
    /// Step index within the episode: the action count in lockstep; in real time one step per
    /// `task.realtime_step_ms` of wall time since the first frame (frames share steps).
    pub step: u32,
    /// Sequence number of the camera frame this message derives from.
    pub frame_seq: u64,
    /// Category id the task asks for (0 = none given; the decider uses `task.target`).
    pub target_category: u8,
    pub _pad: [u8; 7],
}

/// A fixed-capacity UTF-8 text field (zero padded).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, ZeroCopySend)]
#[type_name("mfnp::Text64.v1")]
pub struct Text64 {
    pub len: u8,
    pub bytes: [u8; 63],
}

impl Default for Text64 {
    fn default() -> Self {
        Self {
            len: 0,
            bytes: [0; 63],
        }
    }
}

impl Text64 {
    /// Truncates at a character boundary if `s` is too long.
    pub fn new(s: &str) -> Self {
        let mut end = s.len().min(63);
        while !s.is_char_boundary(end) {
            end -= 1;
        }
        let mut t = Self::default();
        t.bytes[..end].copy_from_slice(&s.as_bytes()[..end]);
        t.len = end as u8;
        t
    }

    pub fn as_str(&self) -> &str {
        let n = (self.len as usize).min(63);
        std::str::from_utf8(&self.bytes[..n]).unwrap_or("")
    }
}
