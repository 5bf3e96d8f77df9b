//! What the decider reads after every update: explored area and its growth, object evidence,
//! the stair region and the floor bookkeeping. Kept in place (no allocation per update).

use crate::project::PixelCounts;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Cells of one object category on the current floor labelled so in at least
/// `evidence_min_frames` frames and consistently (`MapParams::label_share`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct CategoryEvidence {
    pub category: u8,
    pub cells: u32,
}

/// The largest stair component of the current floor, in world coordinates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StairsLocation {
    pub centroid_x_m: f32,
    pub centroid_y_m: f32,
    pub cells: u32,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct MapSummary {
    /// Accepted updates so far (1 after the first).
    pub update: u64,
    pub floor_id: usize,
    pub floor_count: usize,
    pub floor_height_m: f32,
    /// True if this update switched (or created) the floor.
    pub floor_changed: bool,
    pub explored_cells: u32,
    pub explored_area_m2: f32,
    /// E_t = (A_t - A_{t-s}) / A_{t-s} over `growth_span` = s steps (s = `growth_window`
    /// once enough history exists on this floor; updates when no step is given, see
    /// `Mapper::set_step`). `None` while there is no non-zero base.
    pub explored_growth: Option<f32>,
    pub growth_span: u32,
    /// One entry per configured category, in channel order (cells may be 0).
    pub categories: Vec<CategoryEvidence>,
    /// Stair cells (at or above the evidence threshold) on this floor, all components.
    pub stairs_cells: u32,
    pub stairs: Option<StairsLocation>,
    /// Pixel accounting of the last frame.
    pub pixels: PixelCounts,
}

impl MapSummary {
    /// Categories with at least one evidence cell.
    pub fn seen(&self) -> impl Iterator<Item = &CategoryEvidence> {
        self.categories.iter().filter(|c| c.cells > 0)
    }
}

/// Explored-cell history of the current floor for E_t.
#[derive(Debug, Clone)]
pub(crate) struct Growth {
    window: usize,
    hist: VecDeque<u32>,
    /// The step of the newest entry, when steps are given.
    last_step: Option<u32>,
}

impl Growth {
    pub fn new(window: usize) -> Self {
        Self {
            window,
            hist: VecDeque::with_capacity(window + 1),
            last_step: None,
        }
    }

    pub fn reset(&mut self) {
        self.hist.clear();
        self.last_step = None;
    }

    /// Records this update's explored cells; returns (E_t, span). Updates of one `step` share
    /// an entry (the newest wins): in real time several frames make one step, and E_t is meant
    /// per step. `None`: one entry per update.
    pub fn push(&mut self, explored: u32, step: Option<u32>) -> (Option<f32>, u32) {
        let same_step = step.is_some() && step == self.last_step;
        self.last_step = step;
        if same_step {
            self.hist.pop_back();
        } else if self.hist.len() == self.window + 1 {
            self.hist.pop_front();
        }
        self.hist.push_back(explored);
        let base = self.hist[0];
        let span = (self.hist.len() - 1) as u32;
        let g = (base > 0 && span > 0).then(|| (explored as f32 - base as f32) / base as f32);
        (g, span)
    }
}

#[cfg(test)]
mod tests {
    use super::Growth;

    #[test]
    fn growth_counts_steps_when_given_updates_otherwise() {
        // Four frames per step (real time): the window of 2 spans two steps, not two frames.
        let mut g = Growth::new(2);
        let mut last = (None, 0);
        for (step, cells) in [(1, 100), (1, 110), (1, 120), (2, 150), (2, 160), (3, 200)] {
            last = g.push(cells, Some(step));
        }
        // Entries: step 1 -> 120, step 2 -> 160, step 3 -> 200.
        assert_eq!(last.1, 2);
        assert!((last.0.unwrap() - (200.0 - 120.0) / 120.0).abs() < 1e-6);
        // Without steps every update is an entry.
        let mut g = Growth::new(2);
        for cells in [100, 110, 120] {
            last = g.push(cells, None);
        }
        assert_eq!(last.1, 2);
        assert!((last.0.unwrap() - 0.2).abs() < 1e-6);
    }
}
