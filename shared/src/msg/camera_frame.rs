//! `camera/frame`: one RGB-D frame with per-pixel semantics, about 2.7 MB.

use iceoryx2::prelude::ZeroCopySend;

use super::{CameraPoseMsg, EpisodeStep};

pub const FRAME_MAX_WIDTH: usize = 640;
pub const FRAME_MAX_HEIGHT: usize = 480;
pub const FRAME_MAX_PIXELS: usize = FRAME_MAX_WIDTH * FRAME_MAX_HEIGHT;

/// Frame flags.
pub const FRAME_FLAG_EPISODE_START: u32 = 1;
/// The source has finished (end of a recording or of an episode set).
pub const FRAME_FLAG_END_OF_STREAM: u32 = 2;

#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("mfnp::FrameHeader.v1")]
pub struct FrameHeader {
    pub seq: u64,
    /// CLOCK_MONOTONIC nanoseconds when the image was taken.
    pub stamp_ns: u64,
    pub episode: EpisodeStep,
    pub width: u32,
    pub height: u32,
    pub hfov_rad: f32,
    pub min_depth_m: f32,
    pub max_depth_m: f32,
    pub pose: CameraPoseMsg,
    pub flags: u32,
    pub _pad: u32,
}

/// Planes are row-major, `width * height` valid entries from the start of each array; frames
/// smaller than 640x480 leave the tail unused.
#[repr(C)]
#[derive(Debug, ZeroCopySend)]
#[type_name("mfnp::CameraFrame.v1")]
pub struct CameraFrame {
    pub header: FrameHeader,
    /// RGB, 3 bytes per pixel.
    pub rgb: [u8; FRAME_MAX_PIXELS * 3],
    /// z-depth in metres; 0 = no valid reading.
    pub depth: [f32; FRAME_MAX_PIXELS],
    /// Semantic category id per pixel (`crate::category`).
    pub category: [u8; FRAME_MAX_PIXELS],
    /// Segmentation confidence per pixel, 0..=255 for 0..=1.
    pub confidence: [u8; FRAME_MAX_PIXELS],
}

impl CameraFrame {
    pub fn pixels(&self) -> usize {
        (self.header.width as usize * self.header.height as usize).min(FRAME_MAX_PIXELS)
    }
}
