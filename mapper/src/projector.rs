//! Per-intrinsics ray tables and the per-frame factors derived from them.
//!
//! A camera-frame point is `d * (xu[u], yv[v], 1)` (camera.rs). The camera has no roll, so its
//! rotation (pose.rs, taken from `CameraPose::rotate_to_world` itself so the conventions cannot
//! drift apart) splits per unit depth into a row part, forward-horizontal `a[v]` and up `b[v]`
//! from `(0, yv, 1)`, and a column part, left `l[u]` from `(xu, 0, 0)`. A world offset is then
//! `d * (a cos y - l sin y, a sin y + l cos y, b)`: one row factor plus one column factor,
//! multiplied by the depth. Everything per frame is O(W + H).

use mfnp_shared::camera::Intrinsics;
use mfnp_shared::pose::CameraPose;

/// Number of bearing bins for free-space carving (uniform in tan(bearing)).
pub const BEARING_BINS: usize = 1024;
/// Rows whose rays are this close to vertical do not feed the bearing bins (tan blows up).
const MIN_FORWARD_PER_DEPTH: f32 = 0.1;

#[derive(Debug, Clone)]
pub struct Projector {
    pub intrinsics: Intrinsics,
    xu: Vec<f32>,
    yv: Vec<f32>,
}

/// Per-frame factors, in cell units where they feed cell indices. Reused across frames.
#[derive(Debug, Clone, Default)]
pub(crate) struct FrameFactors {
    /// Per column: cell-unit world x/y offset per metre of depth (lateral part).
    pub col_x: Vec<f32>,
    pub col_y: Vec<f32>,
    /// Per column: `l^2` (for the horizontal range test) and `l * bin_scale` (bin = tan(bearing)).
    pub col_xu2: Vec<f32>,
    pub col_bin: Vec<f32>,
    /// Per row: forward part of the cell offsets, forward/up per depth, `1/a` (0 if the row does
    /// not feed bins) and `a^2`.
    pub row_x: Vec<f32>,
    pub row_y: Vec<f32>,
    pub row_a: Vec<f32>,
    pub row_b: Vec<f32>,
    pub row_inv_a: Vec<f32>,
    pub row_a2: Vec<f32>,
    /// Bins cover tan(bearing) in `[-t_max, t_max]`; bin = `t * bin_scale + bin_offset`.
    pub t_max: f32,
    pub bin_scale: f32,
    pub bin_offset: f32,
    /// `max |col_bin|`, to bound how much the bins move between rows.
    pub col_bin_max: f32,
}

impl Projector {
    pub fn new(intrinsics: Intrinsics) -> Self {
        let xu = (0..intrinsics.width)
            .map(|u| intrinsics.ray(u, 0)[0])
            .collect();
        let yv = (0..intrinsics.height)
            .map(|v| intrinsics.ray(0, v)[1])
            .collect();
        Self { intrinsics, xu, yv }
    }

    pub fn width(&self) -> usize {
        self.xu.len()
    }

    pub fn height(&self) -> usize {
        self.yv.len()
    }

    /// Fills `f` for a camera orientation; `inv_res` converts metres to cells.
    pub(crate) fn factors(&self, yaw: f32, pitch: f32, inv_res: f32, f: &mut FrameFactors) {
        let (sy, cy) = yaw.sin_cos();
        let fill = |v: &mut Vec<f32>, n: usize| {
            v.clear();
            v.resize(n, 0.0);
        };
        let (w, h) = (self.width(), self.height());
        for v in [
            &mut f.row_x,
            &mut f.row_y,
            &mut f.row_a,
            &mut f.row_b,
            &mut f.row_inv_a,
            &mut f.row_a2,
        ] {
            fill(v, h);
        }
        for v in [&mut f.col_x, &mut f.col_y, &mut f.col_xu2, &mut f.col_bin] {
            fill(v, w);
        }
        // body frame (forward, left, up) = world frame of a camera at yaw 0
        let body = CameraPose {
            pitch,
            ..CameraPose::default()
        };
        let mut a_min = f32::INFINITY;
        for (v, &yv) in self.yv.iter().enumerate() {
            let [a, _, b] = body.rotate_to_world([0.0, yv, 1.0]);
            f.row_a[v] = a;
            f.row_b[v] = b;
            f.row_a2[v] = a * a;
            f.row_x[v] = a * cy * inv_res;
            f.row_y[v] = a * sy * inv_res;
            if a >= MIN_FORWARD_PER_DEPTH {
                f.row_inv_a[v] = 1.0 / a;
                a_min = a_min.min(a);
            }
        }
        let left = |xu: f32| body.rotate_to_world([xu, 0.0, 0.0])[1];
        let l_max = self.xu.iter().fold(0.0f32, |m, &x| m.max(left(x).abs()));
        // tiny margin so the extreme pixel centres stay inside the last bin
        f.t_max = if a_min.is_finite() {
            l_max / a_min * 1.001 + 1e-6
        } else {
            1.0
        };
        f.bin_scale = BEARING_BINS as f32 / (2.0 * f.t_max);
        f.bin_offset = f.t_max * f.bin_scale;
        f.col_bin_max = l_max * f.bin_scale;
        for (u, &xu) in self.xu.iter().enumerate() {
            let l = left(xu);
            f.col_x[u] = -l * sy * inv_res;
            f.col_y[u] = l * cy * inv_res;
            f.col_xu2[u] = l * l;
            f.col_bin[u] = l * f.bin_scale;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The split factors reproduce `CameraPose::to_world` for any pixel, pitch and yaw.
    #[test]
    fn factors_match_the_pose_model() {
        let k = Intrinsics::new(64, 48, 79.0);
        let p = Projector::new(k);
        let mut f = FrameFactors::default();
        for (yaw, pitch) in [(0.0f32, 0.0f32), (1.0, -0.5), (-2.5, 0.5), (3.0, -1.0)] {
            p.factors(yaw, pitch, 1.0, &mut f);
            let pose = CameraPose {
                x: 0.0,
                y: 0.0,
                z: 0.0,
                yaw,
                pitch,
            };
            for (u, v) in [(0u32, 0u32), (63, 47), (10, 40), (50, 5)] {
                let d = 2.5;
                let r = k.ray(u, v);
                let w = pose.to_world([r[0] * d, r[1] * d, d]);
                let (u, v) = (u as usize, v as usize);
                let x = d * (f.row_x[v] + f.col_x[u]);
                let y = d * (f.row_y[v] + f.col_y[u]);
                let z = d * f.row_b[v];
                assert!(
                    (x - w[0]).abs() < 1e-4 && (y - w[1]).abs() < 1e-4 && (z - w[2]).abs() < 1e-4
                );
            }
        }
    }
}
