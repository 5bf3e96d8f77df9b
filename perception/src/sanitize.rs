//! Bad input from a source is counted and repaired or dropped, never passed on and never a panic:
//! NaN/inf/negative depth becomes 0 ("no reading"), a frame of the wrong size or a time stamp that
//! goes backwards is dropped.

use mfnp_shared::msg::{CameraFrame, FRAME_MAX_HEIGHT, FRAME_MAX_WIDTH};

#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct SanitizeStats {
    pub frames_ok: u64,
    pub dropped_bad_size: u64,
    pub dropped_time_backwards: u64,
    pub dropped_bad_pose: u64,
    pub depth_pixels_fixed: u64,
}

#[derive(Debug, Default)]
pub struct Sanitizer {
    pub stats: SanitizeStats,
    last_stamp_ns: u64,
}

/// Why a frame was dropped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Drop {
    BadSize,
    TimeBackwards,
    BadPose,
}

impl Sanitizer {
    /// Checks and repairs `frame` in place. `expected` is the configured (width, height).
    pub fn check(&mut self, frame: &mut CameraFrame, expected: (u32, u32)) -> Result<(), Drop> {
        let h = &frame.header;
        if (h.width, h.height) != expected
            || h.width as usize > FRAME_MAX_WIDTH
            || h.height as usize > FRAME_MAX_HEIGHT
        {
            self.stats.dropped_bad_size += 1;
            return Err(Drop::BadSize);
        }
        if h.stamp_ns < self.last_stamp_ns {
            self.stats.dropped_time_backwards += 1;
            return Err(Drop::TimeBackwards);
        }
        let p = h.pose;
        if ![p.x, p.y, p.z, p.yaw, p.pitch]
            .iter()
            .all(|v| v.is_finite())
        {
            self.stats.dropped_bad_pose += 1;
            return Err(Drop::BadPose);
        }
        self.last_stamp_ns = h.stamp_ns;
        let n = frame.pixels();
        let (lo, hi) = (0.0f32, f32::MAX);
        // Branch-free so that it vectorises: a 640x480 frame in well under 0.1 ms.
        let mut fixed = 0u32;
        for d in &mut frame.depth[..n] {
            // false for NaN too
            let ok = *d >= lo && *d <= hi;
            fixed += u32::from(!ok);
            *d = if ok { *d } else { 0.0 };
        }
        self.stats.depth_pixels_fixed += u64::from(fixed);
        self.stats.frames_ok += 1;
        Ok(())
    }

    /// A new episode or a restarted source may start its clock again.
    pub fn reset_clock(&mut self) {
        self.last_stamp_ns = 0;
    }
}
