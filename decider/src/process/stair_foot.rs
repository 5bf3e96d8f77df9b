//! Where a flight starts, guessed from its upper part alone.
//!
//! From a floor below, the part of a flight seen first is often its top: the stair cells next to
//! the landing, all well above the floor, with no level end that would make them a flight. The
//! lead walked to them and spent them there, and the foot, several metres along the flight, was
//! never seen (val 00028: the top 2.4 m up seen at step 89 and reached at step 160; the foot,
//! 4 m down the corridor, was only seen at step 454). The heights of those cells say which way
//! the flight falls, and a flight's slope says how far the foot is.

use super::flights::HeightFit;
use crate::Point2;

/// Rise per metre of run of a flight (17-18 cm risers on 28-30 cm treads).
const SLOPE: f32 = 0.6;
/// Cells all at least this high above the floor are the upper part of a flight: no foot among
/// them.
const HIGH_M: f32 = 0.5;
/// Less height gain than this per metre across the cells is no direction to go by.
const MIN_GRADIENT: f32 = 0.3;
/// The foot is guessed at most this far from the highest cells.
const MAX_RUN_M: f32 = 6.0;
/// The highest cells: within this of the greatest height.
const TOP_BAND_M: f32 = 0.1;

/// The foot of the flight whose upper part is `cells` (position, height above this floor, m):
/// from the middle of the highest cells, down the least-squares height gradient, its height / [`SLOPE`] away.
/// `None` when a cell is lower than [`HIGH_M`] (the foot may be among them), the cells do not
/// span two dimensions, or their heights hardly change across them.
pub(super) fn foot_estimate(cells: &[(Point2, f32)]) -> Option<Point2> {
    if cells.len() < 3
        || cells
            .iter()
            .any(|&(p, h)| !p.is_finite() || h.is_nan() || h < HIGH_M)
    {
        return None;
    }
    let n = cells.len() as f32;
    let (mx, my, mh) = cells.iter().fold((0.0, 0.0, 0.0), |(x, y, h), &(p, ph)| {
        (x + p.x / n, y + p.y / n, h + ph / n)
    });
    let fit = HeightFit::of(cells.iter().copied(), Point2::new(mx, my), mh);
    // Collinear cells (a line seen edge on) leave the gradient across them unknown.
    if fit.det <= 1e-6 * fit.spread().powi(2) || fit.det <= 0.0 {
        return None;
    }
    let (gx, gy) = fit.gradient();
    let g = gx.hypot(gy);
    if g.is_nan() || g < MIN_GRADIENT {
        return None;
    }
    // From the middle of the highest cells, not one corner of them.
    let h = cells.iter().map(|c| c.1).fold(f32::MIN, f32::max);
    let top: Vec<Point2> = cells
        .iter()
        .filter(|c| c.1 >= h - TOP_BAND_M)
        .map(|c| c.0)
        .collect();
    let k = top.len() as f32;
    let (tx, ty) = top
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p.x / k, y + p.y / k));
    let run = (h / SLOPE).min(MAX_RUN_M);
    Some(Point2::new(tx - gx / g * run, ty - gy / g * run))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A flight rising along +x at `SLOPE` from a foot at x = 1: its cells between x0 and x1
    /// (0.05 m grid), 1 m wide.
    fn upper_part(x0: f32, x1: f32) -> Vec<(Point2, f32)> {
        let mut v = Vec::new();
        let mut x = x0;
        while x <= x1 {
            for k in 0..20 {
                v.push((Point2::new(x, 3.0 + k as f32 * 0.05), (x - 1.0) * SLOPE));
            }
            x += 0.05;
        }
        v
    }

    #[test]
    fn the_foot_of_a_flight_seen_near_its_top_is_down_its_slope() {
        let foot = foot_estimate(&upper_part(4.0, 4.5)).expect("a foot");
        assert!((foot.x - 1.0).abs() < 0.1, "{foot:?}");
        assert!((foot.y - 3.475).abs() < 0.05, "{foot:?}");
    }

    #[test]
    fn no_foot_without_a_slope_or_when_low_cells_are_seen() {
        // Level cells (a landing's edge all at one height): no direction.
        let level: Vec<(Point2, f32)> = upper_part(4.0, 4.5)
            .into_iter()
            .map(|(p, _)| (p, 2.4))
            .collect();
        assert_eq!(foot_estimate(&level), None);
        // The foot's own cells are among those seen: the flight is no mystery.
        assert_eq!(foot_estimate(&upper_part(1.0, 4.5)), None);
        // One line of cells (no extent across): no gradient across it.
        let line: Vec<(Point2, f32)> = (0..20)
            .map(|k| (Point2::new(4.0, 3.0 + k as f32 * 0.05), 2.0))
            .collect();
        assert_eq!(foot_estimate(&line), None);
    }

    #[test]
    fn a_tall_flight_is_guessed_no_farther_than_the_cap() {
        let tall: Vec<(Point2, f32)> = upper_part(4.0, 4.5)
            .into_iter()
            .map(|(p, h)| (p, h * 3.0))
            .collect();
        let foot = foot_estimate(&tall).expect("a foot");
        let top = Point2::new(4.5, 3.475);
        assert!((foot.dist(top) - MAX_RUN_M).abs() < 0.1, "{foot:?}");
    }
}
