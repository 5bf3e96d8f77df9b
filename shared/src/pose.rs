//! Poses in the world frame: x east, y north, z up, metres; yaw counter-clockwise from +x, radians.

use serde::{Deserialize, Serialize};

/// Where the camera is and where it looks. `z` is the camera's absolute height (floor height plus
/// camera height); `pitch` is positive when looking up; the camera has no roll.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct CameraPose {
    pub x: f32,
    pub y: f32,
    pub z: f32,
    pub yaw: f32,
    pub pitch: f32,
}

impl CameraPose {
    pub fn is_finite(&self) -> bool {
        [self.x, self.y, self.z, self.yaw, self.pitch]
            .iter()
            .all(|v| v.is_finite())
    }

    /// World direction of a camera-frame vector (x right, y down, z forward).
    pub fn rotate_to_world(&self, c: [f32; 3]) -> [f32; 3] {
        let (sp, cp) = self.pitch.sin_cos();
        let (sy, cy) = self.yaw.sin_cos();
        // Camera frame -> body frame (x forward, y left, z up), with pitch about the left axis.
        // The optical axis points along (cos p, sin p) in (forward, up); the image's down axis
        // along (sin p, -cos p).
        let fwd = c[2] * cp + c[1] * sp;
        let up = c[2] * sp - c[1] * cp;
        let left = -c[0];
        [fwd * cy - left * sy, fwd * sy + left * cy, up]
    }

    /// World point of a camera-frame point.
    pub fn to_world(&self, c: [f32; 3]) -> [f32; 3] {
        let d = self.rotate_to_world(c);
        [self.x + d[0], self.y + d[1], self.z + d[2]]
    }
}

/// Wrap an angle to (-pi, pi].
pub fn wrap_angle(a: f32) -> f32 {
    let t = std::f32::consts::TAU;
    let mut r = a % t;
    if r <= -std::f32::consts::PI {
        r += t;
    } else if r > std::f32::consts::PI {
        r -= t;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forward_and_pitch() {
        let p = CameraPose {
            x: 1.0,
            y: 2.0,
            z: 0.88,
            yaw: std::f32::consts::FRAC_PI_2,
            pitch: 0.0,
        };
        let w = p.to_world([0.0, 0.0, 2.0]);
        assert!(
            (w[0] - 1.0).abs() < 1e-5 && (w[1] - 4.0).abs() < 1e-5 && (w[2] - 0.88).abs() < 1e-5
        );
        // Pixel right of centre lands to the right of the heading (east when facing north).
        let r = p.rotate_to_world([1.0, 0.0, 0.0]);
        assert!(r[0] > 0.99);
        // Looking down 30 deg: the forward ray drops.
        let d = CameraPose {
            pitch: -30f32.to_radians(),
            ..p
        }
        .rotate_to_world([0.0, 0.0, 1.0]);
        assert!((d[2] + 0.5).abs() < 1e-5);
        // The image's down axis points down when level, and forward-down when looking down.
        let down = p.rotate_to_world([0.0, 1.0, 0.0]);
        assert!((down[2] + 1.0).abs() < 1e-5, "{down:?}");
        let down_pitched = CameraPose {
            pitch: -30f32.to_radians(),
            ..p
        }
        .rotate_to_world([0.0, 1.0, 0.0]);
        assert!(
            down_pitched[2] < -0.8 && down_pitched[1] < -0.4,
            "{down_pitched:?}"
        );
        assert!((wrap_angle(3.0 * std::f32::consts::PI) - std::f32::consts::PI).abs() < 1e-5);
    }
}
