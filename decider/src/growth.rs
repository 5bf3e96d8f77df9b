//! E_t of the stair policy: proportional growth of the explored area over the last `dt` steps.
//!
//! The mapper reports the explored area of the current floor; this keeps the last `dt + 1`
//! samples so the decider does not have to. E_t = (A_t - A_{t-dt}) / A_{t-dt}, clamped to [0, 1]
//! (a floor whose explored area doubled in dt steps counts as "still growing fast").

use std::collections::VecDeque;

/// Ring of (step, explored area in m^2) samples for one floor.
#[derive(Debug, Clone)]
pub struct GrowthTracker {
    dt: u32,
    samples: VecDeque<(u32, f32)>,
}

impl GrowthTracker {
    /// `dt` in steps; 0 is treated as 1.
    pub fn new(dt: u32) -> Self {
        Self {
            dt: dt.max(1),
            samples: VecDeque::new(),
        }
    }

    /// Forget the history (call on a floor change: the new floor's area starts from zero).
    pub fn reset(&mut self) {
        self.samples.clear();
    }

    /// Record the explored area at `step`. Non-finite or negative areas are ignored; steps that
    /// go backwards reset the history (a new episode).
    pub fn push(&mut self, step: u32, area_m2: f32) {
        if !area_m2.is_finite() || area_m2 < 0.0 {
            return;
        }
        if self.samples.back().is_some_and(|&(s, _)| step < s) {
            self.samples.clear();
        }
        self.samples.push_back((step, area_m2));
        while self
            .samples
            .get(1)
            .is_some_and(|&(s, _)| step.saturating_sub(s) >= self.dt)
        {
            self.samples.pop_front();
        }
    }

    /// E_t in [0, 1], or `None` until `dt` steps of history exist.
    pub fn growth(&self) -> Option<f32> {
        let &(s0, a0) = self.samples.front()?;
        let &(s1, a1) = self.samples.back()?;
        if s1.saturating_sub(s0) < self.dt {
            return None;
        }
        if a0 <= f32::EPSILON {
            // Nothing explored dt steps ago and something now: maximal growth.
            return Some(if a1 > f32::EPSILON { 1.0 } else { 0.0 });
        }
        Some(((a1 - a0) / a0).clamp(0.0, 1.0))
    }
}
