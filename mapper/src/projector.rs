//! Per-intrinsics ray tables and the per-frame factors derived from them.
//!
//! A camera-frame point is `d * (xu[u], yv[v], 1)` (camera.rs). With pitch `p` and yaw `y`
//! (pose.rs), per unit depth: forward-horizontal `a[v] = cos p - yv sin p`,
//! up `b[v] = sin p + yv cos p`, left `-xu[u]`. So a world offset is
//! `d * (a[v] cos y + xu[u] sin y, a[v] sin y - xu[u] cos y, b[v])`: one row factor plus one
//! column factor, multiplied by the depth. Everything per frame is O(W + H).

use mfnp_shared::camera::Intrinsics;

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
    /// Per column: `xu^2` (for the horizontal range test) and `-xu * bin_scale`.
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
        let (sp, cp) = pitch.sin_cos();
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
        let mut a_min = f32::INFINITY;
        for (v, &yv) in self.yv.iter().enumerate() {
            let a = cp - yv * sp;
            f.row_a[v] = a;
            f.row_b[v] = sp + yv * cp;
            f.row_a2[v] = a * a;
            f.row_x[v] = a * cy * inv_res;
            f.row_y[v] = a * sy * inv_res;
            if a >= MIN_FORWARD_PER_DEPTH {
                f.row_inv_a[v] = 1.0 / a;
                a_min = a_min.min(a);
            }
        }
        let xu_max = self.xu.iter().fold(0.0f32, |m, x| m.max(x.abs()));
        // tiny margin so the extreme pixel centres stay inside the last bin
        f.t_max = if a_min.is_finite() {
            xu_max / a_min * 1.001 + 1e-6
        } else {
            1.0
        };
        f.bin_scale = BEARING_BINS as f32 / (2.0 * f.t_max);
        f.bin_offset = f.t_max * f.bin_scale;
        f.col_bin_max = xu_max * f.bin_scale;
        for (u, &xu) in self.xu.iter().enumerate() {
            f.col_x[u] = xu * sy * inv_res;
            f.col_y[u] = -xu * cy * inv_res;
            f.col_xu2[u] = xu * xu;
            f.col_bin[u] = -xu * f.bin_scale;
        }
    }
}
