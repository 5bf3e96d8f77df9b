//! The one 2-D point type of the policy: world coordinates in metres on the current floor.

use serde::{Deserialize, Serialize};

/// A point on the floor plane, world frame, metres.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Point2 {
    pub x: f32,
    pub y: f32,
}

impl Point2 {
    pub const fn new(x: f32, y: f32) -> Self {
        Self { x, y }
    }

    /// Euclidean distance; NaN inputs give NaN, which every `<` comparison treats as "far".
    pub fn dist(self, o: Point2) -> f32 {
        (self.x - o.x).hypot(self.y - o.y)
    }

    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}
