//! Which way to take a flight: the one under way, else towards floors not visited yet (only
//! that way when the floor prior points there too), else towards the target's usual floor (the
//! floor prior), else any.

use crate::inter_floor::Direction;

/// Which flights the policy will take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Way {
    Any,
    /// One going this way if mapped, else any.
    Rather(Direction),
    /// Only one going this way.
    Only(Direction),
}

impl Way {
    pub(super) fn allows(self, d: Direction) -> bool {
        !matches!(self, Way::Only(w) if w != d)
    }
}

/// The way to floors not visited yet, when only one way is new: down if every other floor
/// visited is above this one, up if every one is below.
pub(super) fn unvisited_direction(visited_z: &[f32], z: f32) -> Option<Direction> {
    let above = visited_z.iter().any(|&v| v > z + 1.0);
    let below = visited_z.iter().any(|&v| v < z - 1.0);
    match (above, below) {
        (true, false) => Some(Direction::Down),
        (false, true) => Some(Direction::Up),
        _ => None,
    }
}

/// `on_the_way`: the direction of the flight being walked to; `unvisited`: from
/// [`unvisited_direction`]; `usual`: the way to the target's usual floor, if the prior is on.
/// Only the prior's way refuses flights the other way: the target is probably not there. When
/// the unvisited way is the prior's too, going back is refused: a robot that came down from
/// the bedrooms for a sofa went back up the flight it had come down by, as the only one mapped
/// (val 00011, three floor changes and no sofa).
pub(super) fn choose(
    on_the_way: Option<Direction>,
    unvisited: Option<Direction>,
    usual: Option<Direction>,
) -> Way {
    match (on_the_way, unvisited, usual) {
        (Some(d), _, _) => Way::Only(d),
        (None, Some(d), Some(u)) if d == u => Way::Only(d),
        (None, Some(d), _) => Way::Rather(d),
        (None, None, Some(d)) => Way::Only(d),
        (None, None, None) => Way::Any,
    }
}

/// Targets usually mounted above the camera (0.88 m): a camera tilted 30 degrees down sees
/// nothing higher than itself nearer than about 10 m.
const MOUNTED_HIGH: [u8; 1] = [mfnp_shared::category::TV_MONITOR];

/// The camera tilt (whole tilts) for `way`: `down_tilt` while the way is down, for a flight down
/// seen from near its head; for a target mounted high only while a flight down is walked to or
/// (with `decider.tilt_seeking_mounted_high`, the default) looked for (`for_flight`), as a
/// tilted camera does not see it. Level otherwise.
pub(super) fn camera_tilt(way: Way, for_flight: bool, target: u8, down_tilt: i8) -> i8 {
    let down = matches!(
        way,
        Way::Only(Direction::Down) | Way::Rather(Direction::Down)
    );
    if down && (for_flight || !MOUNTED_HIGH.contains(&target)) {
        down_tilt
    } else {
        0
    }
}

/// Whether `step` falls in a level glance of the schedule (every, length); every 0 = never.
pub(super) fn glancing(step: u32, (every, length): (u32, u32)) -> bool {
    every > 0 && step % every < length
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_unvisited_way_is_preferred_only_when_there_is_one() {
        // Start floor only: no preference.
        assert_eq!(unvisited_direction(&[0.0], 0.0), None);
        // Came down from 2.9 m: prefer going further down.
        assert_eq!(unvisited_direction(&[2.9, 0.0], 0.0), Some(Direction::Down));
        // Came up from -2.9 m: prefer up.
        assert_eq!(unvisited_direction(&[-2.9, 0.0], 0.0), Some(Direction::Up));
        // Floors above and below seen: both ways are known.
        assert_eq!(unvisited_direction(&[-2.9, 0.0, 2.9], 0.0), None);
    }

    #[test]
    fn the_flight_under_way_then_unvisited_floors_then_the_prior_and_both_agreeing_is_only() {
        use Direction::{Down, Up};
        assert_eq!(choose(Some(Up), Some(Down), Some(Down)), Way::Only(Up));
        assert_eq!(choose(None, Some(Down), Some(Up)), Way::Rather(Down));
        assert_eq!(choose(None, Some(Down), None), Way::Rather(Down));
        assert_eq!(choose(None, Some(Down), Some(Down)), Way::Only(Down));
        assert_eq!(choose(None, None, Some(Up)), Way::Only(Up));
        assert_eq!(choose(None, None, None), Way::Any);
        assert!(Way::Only(Up).allows(Up) && !Way::Only(Up).allows(Down));
        assert!(Way::Rather(Up).allows(Down) && Way::Any.allows(Down));
    }

    #[test]
    fn the_camera_tilts_down_only_with_the_way_and_for_a_tv_only_for_a_flight() {
        use mfnp_shared::category::{SOFA, TV_MONITOR};
        use Direction::{Down, Up};
        assert_eq!(camera_tilt(Way::Rather(Down), false, SOFA, -1), -1);
        assert_eq!(camera_tilt(Way::Only(Up), true, SOFA, -1), 0);
        assert_eq!(camera_tilt(Way::Any, true, SOFA, -1), 0);
        assert_eq!(camera_tilt(Way::Only(Down), false, TV_MONITOR, -1), 0);
        assert_eq!(camera_tilt(Way::Only(Down), true, TV_MONITOR, -1), -1);
    }
}
