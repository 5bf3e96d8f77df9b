//! The camera: ray-cast RGB, z-depth, category and instance images into caller buffers.
//!
//! Method: every pixel ray lies in a vertical plane through the camera. Pixels are grouped
//! into a fan of such planes (for pitch 0 exactly one plane per image column); each plane is
//! marched once with a 2-D DDA, and each cell's spans are turned into intervals of vertical
//! slope (front to back, with occlusion), so each pixel then only looks up its slope. Planes
//! are spaced at most one pixel apart, so the approximation error is below half a pixel.
//! Near-vertical rays (only with steep pitch) fall back to a per-pixel 3-D trace.

pub mod trace;

use crate::consts::CELL;
use crate::scene::Scene;
use mfnp_shared::camera::Intrinsics;
use mfnp_shared::category as cat;
use mfnp_shared::pose::CameraPose;
use trace::clip_grid;

/// Rays whose horizontal component (per unit forward) is below this use the 3-D fallback.
const D_MIN: f32 = 0.15;
/// Planes are not marched beyond this parameter (the buildings are much smaller).
const LAMBDA_MAX: f32 = 60.0;

/// Output buffers, all `width * height` pixels, row-major; `rgb` is 3 bytes per pixel.
pub struct FrameMut<'a> {
    pub rgb: &'a mut [u8],
    /// z-depth in metres, clipped to [min, max]; no hit -> max.
    pub depth: &'a mut [f32],
    pub category: &'a mut [u8],
    pub instance: &'a mut [u16],
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RenderError {
    BufferSize,
    NonFinitePose,
    BadIntrinsics,
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{self:?}")
    }
}
impl std::error::Error for RenderError {}

#[derive(Clone, Copy, Debug)]
struct Seg {
    m0: f32,
    m1: f32,
    /// Side: the plane parameter of the face; top/bottom: face height relative to the camera.
    val: f32,
    mat: u16,
    face: u8,
}

/// `x.round().max(0.0) as usize` without the libm call (baseline x86-64 has no round
/// instruction; the call cost 7 % of the render). Exact: `x - trunc(x)` has no rounding error.
#[inline(always)]
fn round_index(x: f32) -> usize {
    if x.is_nan() || x < 0.5 {
        return 0;
    }
    let i = x as usize;
    i + usize::from(x - i as f32 >= 0.5)
}

/// `x.floor() as i32` without the libm call, exact for |x| < 2^31.
#[inline(always)]
fn floor_i32(x: f32) -> i32 {
    let t = x as i32;
    t - i32::from((t as f32) > x)
}

/// `segs.partition_point(|s| s.m1 <= m)`, started from the column's previous answer when it
/// was on the same plane: the walk back gives the same index whenever the predicate is
/// monotone, and anything unexpected falls back to the binary search.
#[inline(always)]
fn seg_index(
    segs: &[Seg],
    m: f32,
    last_plane: &mut u32,
    last_seg: &mut u32,
    plane: usize,
) -> usize {
    let mut i = *last_seg as usize;
    let warm =
        *last_plane == plane as u32 && i <= segs.len() && (i == segs.len() || segs[i].m1 > m);
    if warm {
        while i > 0 && segs[i - 1].m1 > m {
            i -= 1;
        }
    } else {
        i = segs.partition_point(|s| s.m1 <= m);
    }
    *last_plane = plane as u32;
    *last_seg = i as u32;
    i
}

/// Reusable renderer: owns scratch buffers sized for its intrinsics.
pub struct Renderer {
    intr: Intrinsics,
    f: f32,
    segs: Vec<Seg>,
    plane_start: Vec<u32>,
    open: Vec<(f32, f32)>,
    open2: Vec<(f32, f32)>,
    row_d: Vec<f32>,
    row_m: Vec<f32>,
    col_x: Vec<f32>,
    /// Per column: the plane and segment index the previous row's pixel landed on. Rows go
    /// down the image, so the ray slope only falls and the index only moves back, by a cell
    /// or two: walking from it replaces most binary searches (half the render's time).
    last_plane: Vec<u32>,
    last_seg: Vec<u32>,
}

impl Renderer {
    pub fn new(intr: Intrinsics) -> Result<Renderer, RenderError> {
        let ok = intr.width >= 2
            && intr.height >= 2
            && intr.width <= 8192
            && intr.height <= 8192
            && intr.hfov_rad.is_finite()
            && intr.hfov_rad > 0.01
            && intr.hfov_rad < 3.1;
        if !ok {
            return Err(RenderError::BadIntrinsics);
        }
        let (w, h) = (intr.width as usize, intr.height as usize);
        let f = intr.focal_px();
        let col_x = (0..w)
            .map(|u| (u as f32 + 0.5 - w as f32 * 0.5) / f)
            .collect();
        Ok(Renderer {
            intr,
            f,
            segs: Vec::with_capacity(w * 48),
            plane_start: Vec::with_capacity(4 * w + 2),
            open: Vec::with_capacity(64),
            open2: Vec::with_capacity(64),
            row_d: vec![0.0; h],
            row_m: vec![0.0; h],
            col_x,
            last_plane: vec![u32::MAX; w],
            last_seg: vec![0; w],
        })
    }

    pub fn intrinsics(&self) -> &Intrinsics {
        &self.intr
    }

    /// Render one frame. `pose.z` is the absolute camera height.
    pub fn render(
        &mut self,
        scene: &Scene,
        pose: &CameraPose,
        out: &mut FrameMut<'_>,
    ) -> Result<(), RenderError> {
        self.render_impl(scene, pose, out, false)
    }

    fn render_impl(
        &mut self,
        scene: &Scene,
        pose: &CameraPose,
        out: &mut FrameMut<'_>,
        reference: bool,
    ) -> Result<(), RenderError> {
        let (w, h) = (self.intr.width as usize, self.intr.height as usize);
        let n = w * h;
        if out.rgb.len() != 3 * n
            || out.depth.len() != n
            || out.category.len() != n
            || out.instance.len() != n
        {
            return Err(RenderError::BufferSize);
        }
        if !pose.is_finite() {
            return Err(RenderError::NonFinitePose);
        }
        let (sp, cp) = pose.pitch.sin_cos();
        let (sy, cy) = pose.yaw.sin_cos();
        let fwd = [cy, sy];
        let right = [sy, -cy];
        // Per row: horizontal extent d and vertical slope m of the ray (camera y is down).
        let (mut dmax, mut dmin_valid) = (0.0f32, f32::INFINITY);
        let (mut m_hi, mut m_lo) = (f32::NEG_INFINITY, f32::INFINITY);
        for v in 0..h {
            let yc = (v as f32 + 0.5 - h as f32 * 0.5) / self.f;
            let d = if reference { 0.0 } else { cp + yc * sp };
            self.row_d[v] = d;
            if d >= D_MIN {
                let m = (sp - yc * cp) / d;
                self.row_m[v] = m;
                dmax = dmax.max(d);
                dmin_valid = dmin_valid.min(d);
                m_hi = m_hi.max(m);
                m_lo = m_lo.min(m);
            }
        }
        self.segs.clear();
        self.plane_start.clear();
        let (mut kmin, mut dk, mut nplanes) = (0.0, 1.0, 0usize);
        if dmax > 0.0 {
            let xmax = self.col_x[w - 1];
            let kmax = xmax / dmin_valid;
            kmin = -kmax;
            dk = 1.0 / (self.f * dmax);
            nplanes = ((kmax - kmin) / dk).round() as usize + 1;
            let pad = 1e-4 * (1.0 + m_hi.abs().max(m_lo.abs()));
            for j in 0..nplanes {
                let k = kmin + j as f32 * dk;
                let hx = fwd[0] + k * right[0];
                let hy = fwd[1] + k * right[1];
                self.plane_start.push(self.segs.len() as u32);
                self.march(
                    scene,
                    [pose.x, pose.y, pose.z],
                    [hx, hy],
                    m_lo - pad,
                    m_hi + pad,
                );
                let s = self.plane_start[j] as usize;
                self.segs[s..].sort_unstable_by(|a, b| a.m0.total_cmp(&b.m0));
            }
            self.plane_start.push(self.segs.len() as u32);
        }
        let (dmin, dmaxc) = (self.intr.min_depth_m, self.intr.max_depth_m);
        self.last_plane.fill(u32::MAX);
        for v in 0..h {
            let d = self.row_d[v];
            let m = self.row_m[v];
            let yc = (v as f32 + 0.5 - h as f32 * 0.5) / self.f;
            for u in 0..w {
                let xc = self.col_x[u];
                let hit = if d >= D_MIN {
                    let j = round_index((xc / d - kmin) / dk).min(nplanes - 1);
                    let segs =
                        &self.segs[self.plane_start[j] as usize..self.plane_start[j + 1] as usize];
                    let i = seg_index(segs, m, &mut self.last_plane[u], &mut self.last_seg[u], j);
                    segs.get(i).filter(|s| s.m0 <= m).map(|s| {
                        let lambda = if s.face < 2 { s.val } else { s.val / m };
                        (lambda / d, s.mat, s.face)
                    })
                } else {
                    // Direction of this pixel's ray in the world; t along it is z-depth.
                    let fw = cp + yc * sp;
                    let up = sp - yc * cp;
                    let dir = [fw * fwd[0] + xc * right[0], fw * fwd[1] + xc * right[1], up];
                    trace::trace(scene, [pose.x, pose.y, pose.z], dir, LAMBDA_MAX)
                        .map(|t| (t.t, t.mat, t.face))
                };
                let px = v * w + u;
                match hit {
                    Some((z, mat, face)) => {
                        let mt = &scene.mats[mat as usize];
                        let c = match face {
                            2 => mt.cat_top,
                            3 => mt.cat_bottom,
                            _ => mt.cat_side,
                        };
                        out.depth[px] = z.clamp(dmin, dmaxc);
                        out.category[px] = c;
                        out.instance[px] = mt.instance;
                        let shade = [0.85f32, 0.7, 1.0, 0.62][face as usize] / (1.0 + 0.06 * z);
                        let mut s = shade;
                        if c == cat::FLOOR {
                            // A 0.5 m checker gives the floor some texture.
                            let wx = pose.x + z * (d * fwd[0] + xc * right[0]);
                            let wy = pose.y + z * (d * fwd[1] + xc * right[1]);
                            if (floor_i32(wx * 2.0) + floor_i32(wy * 2.0)) & 1 == 0 {
                                s *= 0.9;
                            }
                        }
                        for ch in 0..3 {
                            out.rgb[3 * px + ch] = (mt.rgb[ch] as f32 * s).min(255.0) as u8;
                        }
                    }
                    None => {
                        out.depth[px] = dmaxc;
                        out.category[px] = cat::VOID;
                        out.instance[px] = 0;
                        out.rgb[3 * px..3 * px + 3].copy_from_slice(&[0, 0, 0]);
                    }
                }
            }
        }
        Ok(())
    }

    /// Reference renderer: one exact 3-D trace per pixel (slow; for tests and cross-checks).
    pub fn render_reference(
        &mut self,
        scene: &Scene,
        pose: &CameraPose,
        out: &mut FrameMut<'_>,
    ) -> Result<(), RenderError> {
        let saved = self.intr;
        // Force the per-pixel path by pretending every row is near-vertical.
        let r = self.render_impl(scene, pose, out, true);
        self.intr = saved;
        r
    }

    /// March one vertical plane (horizontal direction `hd`, not normalised: parameter lambda
    /// advances the forward camera component by lambda), emitting slope segments.
    fn march(&mut self, scene: &Scene, o: [f32; 3], hd: [f32; 2], m_lo: f32, m_hi: f32) {
        self.open.clear();
        self.open.push((m_lo, m_hi));
        let g = [o[0] / CELL, o[1] / CELL];
        let u = [hd[0] / CELL, hd[1] / CELL];
        let Some((t_in, t_out)) = clip_grid(g, u, scene.nx, scene.ny) else {
            return;
        };
        let t_end = t_out.min(LAMBDA_MAX);
        let mut l0 = t_in;
        let p = [g[0] + u[0] * l0, g[1] + u[1] * l0];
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
                ((if s > 0 { i + 1 } else { i }) as f32 - gi) / ui
            }
        };
        let mut tx = next(ix, sx, g[0], u[0]);
        let mut ty = next(iy, sy, g[1], u[1]);
        let mut face = 0u8;
        let cz = o[2];
        loop {
            let l1 = tx.min(ty).min(t_end);
            // Zero-length visits (the ray starting on a cell boundary) would divide by zero.
            let spans = if l1 > l0 {
                scene.cell_spans(ix as usize, iy as usize)
            } else {
                &[]
            };
            let (omin, omax) = (self.open[0].0, self.open[self.open.len() - 1].1);
            let near = l0 > 1e-4;
            if near {
                for s in spans {
                    let (p, q) = ((s.lo - cz) / l0, (s.hi - cz) / l0);
                    if q > omin && p < omax {
                        self.cover(p, q, l0, s.mat, face);
                        if self.open.is_empty() {
                            return;
                        }
                    }
                }
            }
            for s in spans.iter().rev() {
                let b = s.hi - cz;
                if b < 0.0 {
                    let p = if near { b / l0 } else { f32::NEG_INFINITY };
                    let q = b / l1;
                    if q > self.open[0].0 && p < self.open[self.open.len() - 1].1 {
                        self.cover(p, q, b, s.mat, 2);
                        if self.open.is_empty() {
                            return;
                        }
                    }
                }
            }
            for s in spans {
                let a = s.lo - cz;
                if a > 0.0 {
                    let p = a / l1;
                    let q = if near { a / l0 } else { f32::INFINITY };
                    if q > self.open[0].0 && p < self.open[self.open.len() - 1].1 {
                        self.cover(p, q, a, s.mat, 3);
                        if self.open.is_empty() {
                            return;
                        }
                    }
                }
            }
            if l1 >= t_end {
                return;
            }
            if tx < ty {
                ix += sx;
                l0 = tx;
                tx += dtx;
                face = 0;
            } else {
                iy += sy;
                l0 = ty;
                ty += dty;
                face = 1;
            }
            if ix < 0 || iy < 0 || ix >= scene.nx as i64 || iy >= scene.ny as i64 {
                return;
            }
        }
    }

    /// Fill the still-open part of slope interval [p, q] with one hit.
    fn cover(&mut self, p: f32, q: f32, val: f32, mat: u16, face: u8) {
        self.open2.clear();
        for &(o0, o1) in &self.open {
            if q <= o0 || p >= o1 {
                self.open2.push((o0, o1));
                continue;
            }
            let (x0, x1) = (p.max(o0), q.min(o1));
            self.segs.push(Seg {
                m0: x0,
                m1: x1,
                val,
                mat,
                face,
            });
            if x0 > o0 {
                self.open2.push((o0, x0));
            }
            if x1 < o1 {
                self.open2.push((x1, o1));
            }
        }
        std::mem::swap(&mut self.open, &mut self.open2);
    }
}

/// Owned frame buffers, for tools and tests (processes render into shared memory instead).
pub struct FrameBuf {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<u8>,
    pub depth: Vec<f32>,
    pub category: Vec<u8>,
    pub instance: Vec<u16>,
}

impl FrameBuf {
    pub fn new(intr: &Intrinsics) -> FrameBuf {
        let n = intr.pixels();
        FrameBuf {
            width: intr.width as usize,
            height: intr.height as usize,
            rgb: vec![0; 3 * n],
            depth: vec![0.0; n],
            category: vec![0; n],
            instance: vec![0; n],
        }
    }
    pub fn as_mut(&mut self) -> FrameMut<'_> {
        FrameMut {
            rgb: &mut self.rgb,
            depth: &mut self.depth,
            category: &mut self.category,
            instance: &mut self.instance,
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn warm_segment_lookup_matches_binary_search() {
        let mut rng = crate::rng::Rng::new(7);
        for _ in 0..200 {
            // Disjoint intervals sorted by m0, as `march` leaves them.
            let mut segs = Vec::new();
            let mut m = -3.0f32;
            for _ in 0..(rng.range_i32(0, 12) as usize) {
                let m0 = m + rng.f32();
                let m1 = m0 + 0.01 + rng.f32();
                segs.push(super::Seg {
                    m0,
                    m1,
                    val: 0.0,
                    mat: 0,
                    face: 0,
                });
                m = m1;
            }
            let (mut lp, mut ls) = (u32::MAX, 0u32);
            let mut m = 4.0f32;
            for _ in 0..60 {
                m -= rng.f32() * 0.3;
                let plane = rng.range_i32(0, 3) as usize; // plane changes force the cold path
                let want = segs.partition_point(|s| s.m1 <= m);
                assert_eq!(super::seg_index(&segs, m, &mut lp, &mut ls, plane), want);
            }
        }
    }

    #[test]
    fn rounding_helpers_match_std() {
        let xs = [
            -3.5f32,
            -0.5,
            -0.49,
            0.0,
            0.49999997,
            0.5,
            1.5,
            2.5,
            2.4999998,
            7.75,
            1e6 + 0.5,
        ];
        for x in xs {
            assert_eq!(super::round_index(x), x.round().max(0.0) as usize, "{x}");
            assert_eq!(super::floor_i32(x), x.floor() as i32, "{x}");
        }
    }

    use super::*;
    use crate::world::World;

    /// The fast plane renderer agrees with exact per-pixel tracing.
    #[test]
    fn matches_reference() {
        let world = World::generate(200_000);
        let intr = Intrinsics::new(160, 120, 79.0);
        let mut r = Renderer::new(intr).unwrap();
        let (mut a, mut b) = (FrameBuf::new(&intr), FrameBuf::new(&intr));
        let nav = &world.nav;
        let mut rng = crate::rng::Rng::new(3);
        let mut checked = 0;
        while checked < 12 {
            let n = rng.index(nav.nav.len());
            if !nav.nav[n] {
                continue;
            }
            let mut c = nav.center(n);
            if checked % 2 == 0 {
                // Cameras exactly on cell boundaries once hit a divide-by-zero.
                c[0] = (c[0] * 20.0).round() / 20.0;
                c[1] = (c[1] * 20.0).round() / 20.0;
            }
            for pitch in [0.0f32, -30.0, 30.0, 60.0] {
                let pose = CameraPose {
                    x: c[0],
                    y: c[1],
                    z: c[2] + 0.88,
                    yaw: rng.range_f32(-3.1, 3.1),
                    pitch: pitch.to_radians(),
                };
                r.render(&world.scene, &pose, &mut a.as_mut()).unwrap();
                r.render_reference(&world.scene, &pose, &mut b.as_mut())
                    .unwrap();
                let same = a
                    .instance
                    .iter()
                    .zip(&b.instance)
                    .filter(|(x, y)| x == y)
                    .count();
                let same_c = a
                    .category
                    .iter()
                    .zip(&b.category)
                    .filter(|(x, y)| x == y)
                    .count();
                let depth_ok = a
                    .depth
                    .iter()
                    .zip(&b.depth)
                    .filter(|(x, y)| (**x - **y).abs() < 0.05 + 0.02 * **y)
                    .count();
                let n = a.instance.len() as f32;
                assert!(
                    same_c as f32 > 0.97 * n,
                    "category agreement {} at pitch {pitch}",
                    same_c as f32 / n
                );
                assert!(
                    same as f32 > 0.97 * n,
                    "instance agreement {}",
                    same as f32 / n
                );
                assert!(
                    depth_ok as f32 > 0.95 * n,
                    "depth agreement {} at pitch {pitch}",
                    depth_ok as f32 / n
                );
            }
            checked += 1;
        }
    }
}
