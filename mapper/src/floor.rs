//! One full map per floor, and the hysteresis that decides which floor the agent is on.

use crate::project::CellBox;
use crate::stairs::StairRegion;

/// The map of one floor: `channels` planes of `n x n` u8 cells, channel-major, row-major.
/// Row index grows with world y (north), column index with world x (east).
#[derive(Debug, Clone)]
pub struct FloorMap {
    pub(crate) id: usize,
    pub(crate) height_m: f32,
    /// Created mid-transition: its height is re-anchored once the agent settles.
    pub(crate) provisional: bool,
    /// Created by a climb (above the floor left), not a descent.
    pub(crate) climbed_to: bool,
    /// The height its obstacle evidence was marked against (a provisional floor's moves).
    pub(crate) obstacles_at_m: f32,
    pub(crate) n: usize,
    pub(crate) channels: usize,
    pub(crate) data: Vec<u8>,
    /// Window offset (row, col) of its cell (0,0) in this map.
    pub(crate) window_rc: (usize, usize),
    pub(crate) explored_cells: u32,
    /// Per semantic plane: object cells that count (enough frames, a consistent label), then
    /// stair cells at or above the point threshold.
    pub(crate) evidence_cells: Vec<u32>,
    pub(crate) stairs_box: CellBox,
    pub(crate) stairs_region: Option<StairRegion>,
    /// Agent block written last update (to clear the current-position channel cheaply).
    pub(crate) agent_box: Option<CellBox>,
}

impl FloorMap {
    pub(crate) fn new(id: usize, height_m: f32, n: usize, channels: usize, window: usize) -> Self {
        let centre = (n - window) / 2;
        Self {
            id,
            height_m,
            provisional: false,
            climbed_to: false,
            obstacles_at_m: height_m,
            n,
            channels,
            // zeroed allocation: pages are only touched when written
            data: vec![0; channels * n * n],
            window_rc: (centre, centre),
            explored_cells: 0,
            evidence_cells: vec![
                0;
                channels.saturating_sub(
                    crate::channels::FIRST_OBJECT + crate::channels::NON_EVIDENCE_TAIL
                )
            ],
            stairs_box: CellBox::EMPTY,
            stairs_region: None,
            agent_box: None,
        }
    }

    pub fn id(&self) -> usize {
        self.id
    }

    /// Floor height (ground z, metres) this map is anchored at.
    pub fn height_m(&self) -> f32 {
        self.height_m
    }

    /// Map edge in cells.
    pub fn cells(&self) -> usize {
        self.n
    }

    pub fn channels(&self) -> usize {
        self.channels
    }

    /// All planes, channel-major: `data[(ch * n + row) * n + col]`.
    pub fn data(&self) -> &[u8] {
        &self.data
    }

    /// One channel plane.
    pub fn plane(&self, ch: usize) -> &[u8] {
        let nn = self.n * self.n;
        &self.data[ch * nn..][..nn]
    }

    pub fn explored_cells(&self) -> u32 {
        self.explored_cells
    }

    /// (row, col) of the window's cell (0,0) in this map.
    pub fn window_offset(&self) -> (usize, usize) {
        self.window_rc
    }

    pub(crate) fn plane_mut(&mut self, ch: usize) -> &mut [u8] {
        let nn = self.n * self.n;
        &mut self.data[ch * nn..][..nn]
    }

    /// Bytes held by this floor.
    pub fn memory_bytes(&self) -> usize {
        self.data.len() + std::mem::size_of::<Self>() + self.evidence_cells.len() * 4
    }
}

/// Where the floor tracker wants the agent to be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum FloorDecision {
    Stay,
    Switch(usize),
    New,
}

/// Hysteresis on the ground height (camera z minus camera height): switch only after the ground
/// has stayed more than `change_m` from the current floor for `confirm` updates, so the agent
/// can climb stairs (intermediate heights) without the map flapping between floors.
#[derive(Debug, Clone)]
pub(crate) struct FloorTracker {
    change_m: f32,
    match_m: f32,
    confirm: u32,
    away: u32,
    /// Ground heights sampled every [`SETTLE_SAMPLE_M`] of travel, to detect that the agent
    /// has settled; and where the last one was taken.
    recent: Vec<f32>,
    last_sample_xy: Option<(f32, f32)>,
}

/// Ground heights within this band over `confirm` samples mean the agent stands on a level.
const SETTLED_SPREAD_M: f32 = 0.1;
/// Horizontal travel between settle samples. By distance, not by update: at 10 Hz a dog walking
/// down a flight moves its ground 1-2 cm a frame, so `confirm` frames in a row sat within the
/// spread mid-flight and the new floor was fixed at the height of a step. Standing still tells
/// nothing of the surface. Below the lockstep forward step (0.25 m), which samples every step.
const SETTLE_SAMPLE_M: f32 = 0.2;

impl FloorTracker {
    pub fn new(change_m: f32, match_m: f32, confirm: u32) -> Self {
        let confirm = confirm.max(1);
        Self {
            change_m,
            match_m,
            confirm,
            away: 0,
            recent: Vec::with_capacity(confirm as usize),
            last_sample_xy: None,
        }
    }

    /// Observes one ground height at the agent's position `xy` against the floor heights and
    /// the current floor. A provisional floor follows the agent's ground, so it is only left for
    /// a floor that matches.
    pub fn observe(
        &mut self,
        ground: f32,
        xy: (f32, f32),
        floors: &[FloorMap],
        current: usize,
    ) -> FloorDecision {
        let moved = self
            .last_sample_xy
            .is_none_or(|(x, y)| (xy.0 - x).hypot(xy.1 - y) >= SETTLE_SAMPLE_M);
        if moved {
            if self.recent.len() == self.confirm as usize {
                self.recent.remove(0);
            }
            self.recent.push(ground);
            self.last_sample_xy = Some(xy);
        }
        let best = floors
            .iter()
            .filter(|f| f.id != current)
            .map(|f| (f.id, (f.height_m - ground).abs()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .filter(|&(_, dz)| dz < self.match_m);
        let cur = &floors[current];
        let away = if cur.provisional {
            best.is_some()
        } else {
            (ground - cur.height_m).abs() > self.change_m
        };
        if !away {
            self.away = 0;
            return FloorDecision::Stay;
        }
        self.away += 1;
        if self.away < self.confirm {
            return FloorDecision::Stay;
        }
        self.away = 0;
        match best {
            Some((id, _)) => FloorDecision::Switch(id),
            None => FloorDecision::New,
        }
    }

    /// Ground height to re-anchor a provisional floor at, once the agent has settled.
    pub fn settled(&self) -> Option<f32> {
        if self.recent.len() < self.confirm as usize {
            return None;
        }
        let lo = self.recent.iter().copied().fold(f32::INFINITY, f32::min);
        let hi = self
            .recent
            .iter()
            .copied()
            .fold(f32::NEG_INFINITY, f32::max);
        (hi - lo < SETTLED_SPREAD_M).then_some(0.5 * (lo + hi))
    }

    /// Forget the settle history (after a floor switch).
    pub fn reset(&mut self) {
        self.away = 0;
        self.recent.clear();
        self.last_sample_xy = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn floors(heights: &[f32]) -> Vec<FloorMap> {
        heights
            .iter()
            .enumerate()
            .map(|(i, &h)| FloorMap::new(i, h, 4, 5, 2))
            .collect()
    }

    #[test]
    fn switches_only_after_confirmation_and_matches_known_floors() {
        let fl = floors(&[0.0, 3.0]);
        let mut t = FloorTracker::new(1.5, 1.0, 3);
        assert_eq!(t.observe(1.4, (0.0, 0.0), &fl, 0), FloorDecision::Stay);
        assert_eq!(t.observe(1.6, (0.0, 0.0), &fl, 0), FloorDecision::Stay);
        assert_eq!(
            t.observe(1.2, (0.0, 0.0), &fl, 0),
            FloorDecision::Stay,
            "back within the band resets"
        );
        assert_eq!(t.observe(2.5, (0.0, 0.0), &fl, 0), FloorDecision::Stay);
        assert_eq!(t.observe(2.8, (0.0, 0.0), &fl, 0), FloorDecision::Stay);
        assert_eq!(t.observe(2.9, (0.0, 0.0), &fl, 0), FloorDecision::Switch(1));
        let mut t = FloorTracker::new(1.5, 1.0, 2);
        t.observe(-1.7, (0.0, 0.0), &fl, 0);
        assert_eq!(t.observe(-1.8, (0.0, 0.0), &fl, 0), FloorDecision::New);
    }

    #[test]
    fn settles_on_ground_that_stays_level_over_travel_not_over_updates() {
        let fl = floors(&[0.0]);
        let mut t = FloorTracker::new(1.5, 1.0, 3);
        // A 10 Hz walk down a flight: 2.5 cm forward and 1.5 cm down a frame.
        for i in 0..40 {
            t.observe(-0.015 * i as f32, (0.025 * i as f32, 0.0), &fl, 0);
            assert_eq!(t.settled(), None, "frame {i}: still on the flight");
        }
        // Standing still on a step says nothing of the surface.
        let mut t = FloorTracker::new(1.5, 1.0, 3);
        for _ in 0..10 {
            t.observe(-0.3, (1.0, 0.0), &fl, 0);
        }
        assert_eq!(t.settled(), None);
        // Level ground over 0.5 m of travel.
        for i in 1..=2 {
            t.observe(-0.3, (1.0 + 0.25 * i as f32, 0.0), &fl, 0);
        }
        assert!(t.settled().is_some_and(|h| (h + 0.3).abs() < 1e-6));
    }
}
