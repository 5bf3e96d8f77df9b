//! Analytic scenes for tests and benchmarks: axis-aligned boxes ray-cast with the shared camera
//! model, so expected cells follow from geometry alone.

use crate::mapper::Frame;
use mfnp_shared::camera::Intrinsics;
use mfnp_shared::category;
use mfnp_shared::pose::CameraPose;

/// An axis-aligned box in world coordinates with one category for all its faces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SynthBox {
    pub min: [f32; 3],
    pub max: [f32; 3],
    pub category: u8,
}

#[derive(Debug, Clone, Default)]
pub struct Scene {
    pub boxes: Vec<SynthBox>,
}

/// A rendered frame that owns its buffers.
#[derive(Debug, Clone)]
pub struct SynthFrame {
    pub depth_m: Vec<f32>,
    pub category: Vec<u8>,
    pub confidence: Vec<u8>,
    pub intrinsics: Intrinsics,
}

impl SynthFrame {
    pub fn frame(&self) -> Frame<'_> {
        Frame {
            depth_m: &self.depth_m,
            category: &self.category,
            confidence: &self.confidence,
            intrinsics: self.intrinsics,
        }
    }
}

const BIG: f32 = 1.0e4;

impl Scene {
    pub fn push(&mut self, min: [f32; 3], max: [f32; 3], category: u8) -> &mut Self {
        self.boxes.push(SynthBox { min, max, category });
        self
    }

    /// Infinite floor slab with its top at `z`.
    pub fn floor(&mut self, z: f32) -> &mut Self {
        self.push([-BIG, -BIG, z - 0.1], [BIG, BIG, z], category::FLOOR)
    }

    /// Infinite ceiling slab with its underside at `z`.
    pub fn ceiling(&mut self, z: f32) -> &mut Self {
        self.push([-BIG, -BIG, z], [BIG, BIG, z + 0.1], category::CEILING)
    }

    /// A room like the SemExp benchmark frame: floor, 2.6 m ceiling, three walls, a table and a
    /// chair, plus a short flight of stairs, seen from the origin facing +x.
    pub fn bench_room() -> Self {
        let mut s = Scene::default();
        s.floor(0.0).ceiling(2.6);
        s.push([4.2, -3.0, 0.0], [4.3, 3.0, 2.6], category::WALL);
        s.push([-1.0, 2.6, 0.0], [4.3, 2.7, 2.6], category::WALL);
        s.push([-1.0, -2.1, 0.0], [4.3, -2.0, 2.6], category::WALL);
        s.push([1.6, -0.6, 0.0], [2.4, 0.4, 0.75], category::TABLE);
        s.push([1.2, 1.0, 0.0], [1.7, 1.5, 0.9], category::CHAIR);
        for k in 0..5 {
            let x0 = 3.0 + 0.25 * k as f32;
            s.push(
                [x0, -1.9, 0.0],
                [4.2, -1.0, 0.18 * (k + 1) as f32],
                category::STAIRS,
            );
        }
        s
    }

    /// Nearest hit along the camera-frame ray `r` (z = 1) from `pose`: (z-depth, category).
    pub fn cast(&self, pose: &CameraPose, r: [f32; 3]) -> Option<(f32, u8)> {
        let d = pose.rotate_to_world(r);
        let o = [pose.x, pose.y, pose.z];
        let mut best: Option<(f32, u8)> = None;
        for b in &self.boxes {
            let (mut t0, mut t1) = (0.0f32, f32::INFINITY);
            for a in 0..3 {
                let inv = 1.0 / d[a];
                let (mut ta, mut tb) = ((b.min[a] - o[a]) * inv, (b.max[a] - o[a]) * inv);
                if ta > tb {
                    std::mem::swap(&mut ta, &mut tb);
                }
                // NaN (ray in the face plane) compares false and leaves the interval unchanged
                if ta > t0 {
                    t0 = ta;
                }
                if tb < t1 {
                    t1 = tb;
                }
            }
            if t0 <= t1 && t0 > 1e-4 && best.is_none_or(|(t, _)| t0 < t) {
                best = Some((t0, b.category));
            }
        }
        best
    }

    /// Renders depth (max-range pixels read `max_depth_m`), categories and full confidence.
    pub fn render(&self, k: &Intrinsics, pose: &CameraPose) -> SynthFrame {
        let n = k.pixels();
        let mut f = SynthFrame {
            depth_m: vec![k.max_depth_m; n],
            category: vec![category::VOID; n],
            confidence: vec![255; n],
            intrinsics: *k,
        };
        for v in 0..k.height {
            for u in 0..k.width {
                let i = (v * k.width + u) as usize;
                if let Some((t, c)) = self.cast(pose, k.ray(u, v)) {
                    if t < k.max_depth_m {
                        f.depth_m[i] = t;
                        f.category[i] = c;
                    }
                }
            }
        }
        f
    }
}
