//! The pinhole camera model shared by the simulator's renderer and the mapper's projection.
//!
//! Pixel `(u, v)`: column `u` left to right, row `v` top to bottom, sampled at the pixel centre.
//! Camera frame: x right, y down, z forward (optical axis). Depth is z-depth in metres.
//! The ray through pixel `(u, v)` is `((u + 0.5 - w/2) / f, (v + 0.5 - h/2) / f, 1)`.

use serde::{Deserialize, Serialize};

/// Habitat ObjectNav defaults: 640x480, HFOV 79 deg, depth 0.5..5.0 m.
pub const DEFAULT_WIDTH: u32 = 640;
pub const DEFAULT_HEIGHT: u32 = 480;
pub const DEFAULT_HFOV_DEG: f32 = 79.0;
pub const DEFAULT_MIN_DEPTH_M: f32 = 0.5;
pub const DEFAULT_MAX_DEPTH_M: f32 = 5.0;
/// Camera height above the floor the agent stands on.
pub const DEFAULT_CAMERA_HEIGHT_M: f32 = 0.88;

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Intrinsics {
    pub width: u32,
    pub height: u32,
    pub hfov_rad: f32,
    pub min_depth_m: f32,
    pub max_depth_m: f32,
}

impl Default for Intrinsics {
    fn default() -> Self {
        Self::new(DEFAULT_WIDTH, DEFAULT_HEIGHT, DEFAULT_HFOV_DEG)
    }
}

impl Intrinsics {
    pub fn new(width: u32, height: u32, hfov_deg: f32) -> Self {
        Self {
            width,
            height,
            hfov_rad: hfov_deg.to_radians(),
            min_depth_m: DEFAULT_MIN_DEPTH_M,
            max_depth_m: DEFAULT_MAX_DEPTH_M,
        }
    }

    /// Focal length in pixels (square pixels, so fx = fy).
    pub fn focal_px(&self) -> f32 {
        (self.width as f32 * 0.5) / (self.hfov_rad * 0.5).tan()
    }

    /// Principal point in the continuous pixel frame (pixel centres at `u + 0.5`).
    pub fn principal_point(&self) -> (f32, f32) {
        (self.width as f32 * 0.5, self.height as f32 * 0.5)
    }

    /// Unnormalised ray direction in the camera frame for pixel `(u, v)`; its z component is 1,
    /// so `depth * ray` is the camera-frame point.
    pub fn ray(&self, u: u32, v: u32) -> [f32; 3] {
        let f = self.focal_px();
        let (cx, cy) = self.principal_point();
        [(u as f32 + 0.5 - cx) / f, (v as f32 + 0.5 - cy) / f, 1.0]
    }

    pub fn pixels(&self) -> usize {
        self.width as usize * self.height as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn habitat_focal_length() {
        let k = Intrinsics::default();
        assert!((k.focal_px() - 388.19).abs() < 0.05, "{}", k.focal_px());
        let r = k.ray(319, 239);
        assert!(r[0].abs() < 0.01 && r[1].abs() < 0.01);
    }
}
