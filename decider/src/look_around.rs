//! One turn on the spot before exploring a floor. The camera sees about 79 degrees ahead, so a
//! robot that sets off at once picks its first frontiers from a wedge of the room and can walk
//! away from what stood behind it: a flight's head two metres back, the target itself (val
//! 00088: the flight down beside the start was first mapped at step 235). Pure: the yaw comes in,
//! "still looking" goes out; the policy asks the planner to turn in place meanwhile.

use std::f32::consts::PI;

/// A look ends when no turning was seen for this many updates (the robot does not turn: a lost
/// link, a stalled emulator), so it can never hold the policy.
const STALL_UPDATES: u32 = 20;
/// Less than this change of yaw between two updates is not turning.
const STILL_RAD: f32 = 0.01;

#[derive(Debug, Clone)]
pub struct LookAround {
    /// Total turn that makes a look complete; 0 turns looks off.
    full_rad: f32,
    turned_rad: f32,
    last_yaw: Option<f32>,
    still_updates: u32,
    active: bool,
}

fn wrap(a: f32) -> f32 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

impl LookAround {
    /// `degrees`: how far to turn (360 minus the field of view sees all around).
    pub fn new(degrees: f32) -> Self {
        Self {
            full_rad: degrees.max(0.0).to_radians(),
            turned_rad: 0.0,
            last_yaw: None,
            still_updates: 0,
            active: false,
        }
    }

    /// Begin a look (a new episode, a new floor); a no-op when looks are off.
    pub fn start(&mut self) {
        self.active = self.full_rad > 0.0;
        self.turned_rad = 0.0;
        self.last_yaw = None;
        self.still_updates = 0;
    }

    /// Stop looking (the target is seen, the floor is being left).
    pub fn cancel(&mut self) {
        self.active = false;
    }

    /// Feed the current yaw; true while the look goes on. A NaN yaw ends it (nothing to count).
    pub fn update(&mut self, yaw: f32) -> bool {
        if !self.active {
            return false;
        }
        if !yaw.is_finite() {
            self.active = false;
            return false;
        }
        if let Some(last) = self.last_yaw {
            let d = wrap(yaw - last).abs();
            self.turned_rad += d;
            self.still_updates = if d < STILL_RAD {
                self.still_updates + 1
            } else {
                0
            };
        }
        self.last_yaw = Some(yaw);
        if self.turned_rad >= self.full_rad - 1e-3 || self.still_updates >= STALL_UPDATES {
            self.active = false;
        }
        self.active
    }

    pub fn active(&self) -> bool {
        self.active
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Habitat turns of 30 degrees: count the updates that ask for another turn.
    fn turns_asked(degrees: f32, start_yaw: f32) -> u32 {
        let mut look = LookAround::new(degrees);
        look.start();
        let (mut yaw, mut turns) = (start_yaw, 0);
        while look.update(yaw) {
            turns += 1;
            yaw = wrap(yaw + 30f32.to_radians());
            assert!(turns < 100, "the look never ended");
        }
        turns
    }

    #[test]
    fn a_look_of_300_degrees_is_ten_habitat_turns_across_the_wrap() {
        assert_eq!(turns_asked(300.0, 0.0), 10);
        assert_eq!(turns_asked(300.0, 3.0), 10);
        assert_eq!(turns_asked(360.0, -3.1), 12);
    }

    #[test]
    fn zero_degrees_is_off() {
        let mut look = LookAround::new(0.0);
        look.start();
        assert!(!look.update(0.0));
    }

    #[test]
    fn a_robot_that_does_not_turn_ends_the_look() {
        let mut look = LookAround::new(300.0);
        look.start();
        let mut n = 0;
        while look.update(1.0) {
            n += 1;
            assert!(n < 100);
        }
        assert_eq!(n, STALL_UPDATES);
    }

    #[test]
    fn a_nan_yaw_ends_the_look_and_a_cancel_does() {
        let mut look = LookAround::new(300.0);
        look.start();
        assert!(look.update(0.0));
        assert!(!look.update(f32::NAN));
        look.start();
        assert!(look.update(0.0));
        look.cancel();
        assert!(!look.update(0.5));
    }
}
