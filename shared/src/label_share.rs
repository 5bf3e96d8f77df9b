//! When a map cell counts as an object: the rule the mapper's summary ("seen on this floor")
//! and the decider's target detection share, so that both mean the same thing by "seen".

use serde::{Deserialize, Serialize};

/// A cell counts as class `c` once the frames that labelled it `c` are at least `min` of the
/// frames that labelled it with any object class plus `prior_frames`. A detector that reads a
/// chair as a sofa now and then does not make it a sofa, and the prior keeps a cell's first
/// frame or two from deciding alone.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LabelShare {
    pub min: f32,
    pub prior_frames: f32,
}

impl LabelShare {
    /// Every labelled cell counts (maps without the object frames channel).
    pub const ANY: Self = Self {
        min: 0.0,
        prior_frames: 0.0,
    };

    /// The configuration's default (`decider.label_share`, `decider.label_prior_frames`): a
    /// cell labelled the target in each of its first 3 frames counts (3 / (3 + 2) = 0.6).
    pub const DEFAULT: Self = Self {
        min: 0.6,
        prior_frames: 2.0,
    };

    /// `frames` counts the cell's object frames, at least `labelled`.
    pub fn accepts(&self, labelled: u8, frames: u8) -> bool {
        labelled as f32 >= self.min * (frames as f32 + self.prior_frames)
    }
}

#[cfg(test)]
mod tests {
    use super::LabelShare;

    #[test]
    fn a_steady_label_counts_and_a_flicker_does_not() {
        let s = LabelShare::DEFAULT;
        assert!(!s.accepts(2, 2), "two frames are not yet enough");
        assert!(s.accepts(3, 3));
        assert!(s.accepts(8, 9));
        assert!(!s.accepts(1, 8), "one frame in eight is a flicker");
        assert!(!s.accepts(5, 10), "an even split is not a label");
        assert!(LabelShare::ANY.accepts(1, 200));
    }
}
