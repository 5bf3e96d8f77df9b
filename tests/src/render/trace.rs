//! One 3-D ray against the span grid (2-D DDA, per-cell interval tests). Used for pixels the
//! plane renderer cannot do (near-vertical rays) and for view-point visibility.

use crate::consts::CELL;
use crate::scene::Scene;

/// Hit face: 0 = side with an x normal, 1 = side with a y normal, 2 = top, 3 = bottom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Ray parameter (distance when `dir` is unit length).
    pub t: f32,
    pub mat: u16,
    pub face: u8,
}

/// Parameter range in which a 2-D ray (origin and direction in cell units) is inside the grid.
pub(crate) fn clip_grid(o: [f32; 2], d: [f32; 2], nx: usize, ny: usize) -> Option<(f32, f32)> {
    let (mut t0, mut t1) = (0.0f32, f32::INFINITY);
    for (oi, di, n) in [(o[0], d[0], nx as f32), (o[1], d[1], ny as f32)] {
        if di.abs() < 1e-12 {
            if oi < 0.0 || oi >= n {
                return None;
            }
        } else {
            let (a, b) = ((0.0 - oi) / di, (n - oi) / di);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
    }
    (t0 < t1).then_some((t0, t1))
}

/// First hit of the ray `o + t d` with `t` in `[0, t_max]`.
pub fn trace(scene: &Scene, o: [f32; 3], d: [f32; 3], t_max: f32) -> Option<Hit> {
    let g = [o[0] / CELL, o[1] / CELL];
    let u = [d[0] / CELL, d[1] / CELL];
    let (t_in, t_out) = clip_grid(g, u, scene.nx, scene.ny)?;
    let t_end = t_out.min(t_max);
    let mut t0 = t_in;
    let p = [g[0] + u[0] * t0, g[1] + u[1] * t0];
    let mut ix = (p[0].floor() as i64).clamp(0, scene.nx as i64 - 1);
    let mut iy = (p[1].floor() as i64).clamp(0, scene.ny as i64 - 1);
    let sx: i64 = if u[0] > 0.0 { 1 } else { -1 };
    let sy: i64 = if u[1] > 0.0 { 1 } else { -1 };
    let dtx = if u[0].abs() > 1e-12 {
        1.0 / u[0].abs()
    } else {
        f32::INFINITY
    };
    let dty = if u[1].abs() > 1e-12 {
        1.0 / u[1].abs()
    } else {
        f32::INFINITY
    };
    let next = |i: i64, s: i64, gi: f32, ui: f32| -> f32 {
        if ui.abs() <= 1e-12 {
            f32::INFINITY
        } else {
            let b = if s > 0 { (i + 1) as f32 } else { i as f32 };
            (b - gi) / ui
        }
    };
    let mut tx = next(ix, sx, g[0], u[0]);
    let mut ty = next(iy, sy, g[1], u[1]);
    let mut face = 0u8;
    while t0 <= t_end {
        let t1 = tx.min(ty).min(t_end);
        let z0 = o[2] + d[2] * t0;
        let z1 = o[2] + d[2] * t1;
        let mut best: Option<Hit> = None;
        for s in scene.cell_spans(ix as usize, iy as usize) {
            let h = if z0 >= s.lo && z0 <= s.hi {
                Some(Hit {
                    t: t0,
                    mat: s.mat,
                    face,
                })
            } else if d[2] < 0.0 && z0 > s.hi && z1 <= s.hi {
                Some(Hit {
                    t: (s.hi - o[2]) / d[2],
                    mat: s.mat,
                    face: 2,
                })
            } else if d[2] > 0.0 && z0 < s.lo && z1 >= s.lo {
                Some(Hit {
                    t: (s.lo - o[2]) / d[2],
                    mat: s.mat,
                    face: 3,
                })
            } else {
                None
            };
            if let Some(h) = h {
                if best.is_none_or(|b| h.t < b.t) {
                    best = Some(h);
                }
            }
        }
        if best.is_some() {
            return best;
        }
        if t1 >= t_end {
            break;
        }
        if tx < ty {
            ix += sx;
            t0 = tx;
            tx += dtx;
            face = 0;
        } else {
            iy += sy;
            t0 = ty;
            ty += dty;
            face = 1;
        }
        if ix < 0 || iy < 0 || ix >= scene.nx as i64 || iy >= scene.ny as i64 {
            break;
        }
    }
    None
}
