//! Upwind eikonal updates on a padded grid (unit speed, dx = 1 cell).
//!
//! One padded f32 array `d` holds the whole marching state, 4 bytes a cell so a 480x480 map
//! stays in L2:
//! - frozen (final) cell: its distance, >= 0 and finite;
//! - narrow band / far cell: the tentative distance negated (far = -inf, a source = -0.0);
//! - obstacle or pad: +inf.
//!
//! Pads are two cells wide (see `marcher`), so no stencil read needs a bounds check.
//! (A fully branch-free variant measured ~1.7x slower here: it always pays for the sqrt.)

pub const INF: f32 = f32::INFINITY;

/// The value a stencil sees: the distance if frozen, +inf otherwise (sign bit or inf/NaN).
#[inline(always)]
pub fn frozen_value(x: f32) -> f32 {
    // Integer min: every non-final encoding (sign bit set, +inf, NaN) has bits >= +inf's, so
    // this is one unsigned min with no branch to mispredict on the marching front.
    f32::from_bits(x.to_bits().min(INF_BITS))
}

const INF_BITS: u32 = 0x7f80_0000;

/// True when the cell is final.
#[inline(always)]
pub fn is_frozen(x: f32) -> bool {
    x.to_bits() < 0x7f80_0000
}

/// One axis of the stencil: the equation term is `alpha * (t - centre)^2`.
#[derive(Clone, Copy)]
struct Term {
    alpha: f32,
    centre: f32,
}

/// The upwind term along one axis with stride `s`. Second order (scikit-fmm's default) when
/// the next cell on the chosen side is frozen and not larger (monotone), else first order.
#[inline(always)]
fn axis_term(d: &[f32], p: usize, s: usize, second: bool) -> Term {
    let a = frozen_value(d[p - s]);
    let b = frozen_value(d[p + s]);
    let (v1, v2) = if a <= b {
        (a, d[p - 2 * s])
    } else {
        (b, d[p + 2 * s])
    };
    term(v1, v2, second)
}

/// The term through an upwind value `v1` with `beyond` (raw state) the next cell on that side.
#[inline(always)]
fn term(v1: f32, beyond: f32, second: bool) -> Term {
    let v2 = frozen_value(beyond);
    if second && v2 <= v1 && v1 < INF {
        // (4 v1 - v2) / 3 written as an offset from v1 so f32 rounding stays unbiased far
        // from the source.
        Term {
            alpha: 2.25,
            centre: v1 + (v1 - v2) * (1.0 / 3.0),
        }
    } else {
        Term {
            alpha: 1.0,
            centre: v1,
        }
    }
}

/// The answer with only `x` upwind: centre + 1 / sqrt(alpha).
#[inline(always)]
fn one_axis(x: Term) -> f32 {
    x.centre + if x.alpha == 1.0 { 1.0 } else { 2.0 / 3.0 }
}

/// Solve sum alpha_k (t - centre_k)^2 = 1 over the upwind axes.
#[inline(always)]
fn solve(x: Term, y: Term) -> f32 {
    let (lo, hi) = if x.centre <= y.centre { (x, y) } else { (y, x) };
    if lo.centre == INF {
        return INF;
    }
    let inv = if lo.alpha == 1.0 { 1.0 } else { 2.0 / 3.0 };
    let t1 = lo.centre + inv;
    let d = hi.centre - lo.centre;
    // The second axis is upwind only if the one-axis answer lies beyond its centre.
    if t1 <= hi.centre {
        return t1;
    }
    // Shifted by lo.centre so the coefficients stay small far from the source. A root in
    // [d, inv] exists because f(d) < 0 <= f(inv).
    let a = lo.alpha + hi.alpha;
    let b = -2.0 * hi.alpha * d;
    let c = hi.alpha * d * d - 1.0;
    let det = (b * b - 4.0 * a * c).max(0.0);
    let u = (det.sqrt() - b) / (2.0 * a);
    lo.centre + u.max(d)
}

/// Tentative distance of padded cell `n` whose only frozen neighbour is `p`, frozen at `v`:
/// what [`update`] gives with one axis upwind, from the same term, without reading the rest.
#[inline(always)]
pub fn first_reach(d: &[f32], p: usize, n: usize, v: f32, second: bool) -> f32 {
    // The cell on the far side of `p` from `n`; pads keep it in the array.
    one_axis(term(v, d[2 * p - n], second))
}

/// Tentative distance of padded cell `p` from its frozen neighbours (+inf if none).
#[inline(always)]
pub fn update(d: &[f32], p: usize, pw: usize, second: bool) -> f32 {
    solve(axis_term(d, p, 1, second), axis_term(d, p, pw, second))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[allow(non_snake_case)]
    fn T1(c: f32) -> Term {
        Term {
            alpha: 1.0,
            centre: c,
        }
    }

    #[test]
    fn diagonal_first_order() {
        let t = solve(T1(1.0), T1(1.0));
        assert!((t - (1.0 + std::f32::consts::FRAC_1_SQRT_2)).abs() < 1e-6);
    }

    #[test]
    fn non_upwind_axis_ignored() {
        assert_eq!(solve(T1(0.0), T1(1.2)), 1.0);
        assert_eq!(solve(T1(3.0), T1(INF)), 4.0);
        assert_eq!(solve(T1(INF), T1(INF)), INF);
        let t = solve(
            Term {
                alpha: 2.25,
                centre: 3.0,
            },
            T1(INF),
        );
        assert!((t - (3.0 + 2.0 / 3.0)).abs() < 1e-6);
    }

    /// A far cell's shortcut must give what the full stencil gives, bit for bit.
    #[test]
    fn first_reach_matches_the_full_stencil() {
        let pw = 7;
        // The cell beyond `p`: frozen below, above or tied with `v`, blocked (+inf), far
        // (-inf) or queued (a negated tentative value).
        for (v, beyond_value) in [
            (3.0f32, 2.1f32),
            (3.0, 3.5),
            (3.0, 3.0),
            (12.75, 12.0),
            (0.0, INF),
            (2.0, -INF),
            (2.0, -1.5),
        ] {
            let cases = [1usize, pw]
                .into_iter()
                .flat_map(|step| [(step, true), (step, false)])
                .flat_map(|(step, second)| [(step, second, true), (step, second, false)]);
            for (step, second, behind) in cases {
                // Far / open cells hold -inf, frozen ones their value.
                let mut d = vec![-INF; pw * pw];
                let n = 3 * pw + 3;
                let (p, beyond) = if behind {
                    (n - step, n - 2 * step)
                } else {
                    (n + step, n + 2 * step)
                };
                d[p] = v;
                d[beyond] = beyond_value;
                let full = update(&d, n, pw, second);
                let short = first_reach(&d, p, n, v, second);
                assert_eq!(
                    full.to_bits(),
                    short.to_bits(),
                    "v {v} beyond {beyond_value} step {step} second {second} behind {behind}"
                );
            }
        }
    }
}
