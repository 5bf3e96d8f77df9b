//! The space over a flight just climbed, kept off on the floor it leads to.
//!
//! Seen from the landing, a flight falls away below the camera's view while the rays to the far
//! wall of the stairwell carve the space over it as explored floor. The first goal beyond it led
//! the robot two steps back down onto the flight, behind the band of the top step's stair cells
//! (kept off once it is not on them), where every goal was cut off until the end of the episode
//! (val 00036 and 00052). The disc keeps the upper part of the flight off the new floor's plans.

use crate::Point2;

/// Longest stretch of the flight kept off, metres: a disc this wide spans a stair lane (about
/// 1 m) and no more, for the way out of a landing can run beside the flight (a corridor along
/// the stairwell). The top metre is what the robot stepped back onto; val gave the same results
/// with 2 m.
const REACH_M: f32 = 1.0;
/// Shorter flights than this give no direction to go by.
const MIN_LEN_M: f32 = 0.5;

/// The disc (centre, radius) over the upper part of the flight from `foot` to `head`, its edge
/// at the head; `None` for a flight too short to tell a direction.
pub(super) fn void_behind(foot: Point2, head: Point2) -> Option<(Point2, f32)> {
    let len = foot.dist(head);
    if !len.is_finite() || len < MIN_LEN_M {
        return None;
    }
    let r = len.min(REACH_M) / 2.0;
    let t = r / len;
    Some((
        Point2::new(
            head.x + (foot.x - head.x) * t,
            head.y + (foot.y - head.y) * t,
        ),
        r,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_disc_ends_at_the_head_and_covers_the_flight_below_it() {
        // A 4 m flight rising along +x: the disc spans the top metre, up to the head.
        let (c, r) = void_behind(Point2::new(1.0, 0.8), Point2::new(5.0, 0.8)).unwrap();
        assert!(
            (c.x - 4.5).abs() < 1e-5 && (c.y - 0.8).abs() < 1e-5,
            "{c:?}"
        );
        assert!((r - 0.5).abs() < 1e-5);
        // Not beyond the head, where the landing is, nor wider than a stair lane.
        assert!(c.x + r <= 5.0 + 1e-5);
        // A short flight: all of it, no further.
        let (c, r) = void_behind(Point2::new(0.0, 0.0), Point2::new(0.0, -0.8)).unwrap();
        assert!(
            (c.y + 0.4).abs() < 1e-5 && (r - 0.4).abs() < 1e-5,
            "{c:?} {r}"
        );
    }

    #[test]
    fn no_disc_without_a_direction() {
        let p = Point2::new(3.0, 3.0);
        assert_eq!(void_behind(p, p), None);
        assert_eq!(void_behind(p, Point2::new(3.2, 3.0)), None);
        assert_eq!(void_behind(Point2::new(f32::NAN, 0.0), p), None);
    }
}
