//! Mapper parameters. Defaults follow the L3MVN/SemExp HM3D setting (reference parameter table);
//! deviations are explained on the field.

use mfnp_shared::camera::DEFAULT_CAMERA_HEIGHT_M;
use mfnp_shared::category::{object_index, NUM_OBJECTS, OBJECT_BASE};
use mfnp_shared::label_share::LabelShare;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapParams {
    /// Cell edge in metres (reference `map_resolution` 5 cm).
    pub resolution_m: f32,
    /// Full map edge in cells, one map per floor (L3MVN 4800 cm -> 960).
    pub full_cells: usize,
    /// Local window edge in cells handed to the planner (L3MVN 480 = 24 m).
    pub window_cells: usize,
    /// The window is re-centred on the agent when the agent is closer than this to its edge.
    pub recentre_margin_cells: usize,
    /// Camera height above the floor the agent stands on; floor z = camera z - this.
    pub camera_height_m: f32,
    /// Horizontal range beyond which nothing is mapped (reference `vision_range` 100 cells).
    pub vision_range_m: f32,
    /// Obstacle band above the ground under the agent. 0.25 m as the reference (steps and rugs
    /// stay free); top 1.35 m as L3MVN (camera + 0.47 m): covers the 0.88 m agent with margin
    /// (home-robot#119: SemExp's 0.89 m top missed tall obstacles) and stays far below 2.5 m
    /// ceilings and ~2.0 m door lintels.
    pub obstacle_min_h_m: f32,
    pub obstacle_max_h_m: f32,
    /// Returns below this height (drops) neither carve explored space nor mark anything unless
    /// they are stairs. -0.40 m is the reference's lowest height bin.
    pub explored_min_h_m: f32,
    /// Height band for object evidence. Wider than the obstacle band: TVs and pictures hang
    /// above 1.35 m; the 5 cm floor keeps mislabelled floor pixels out.
    pub object_min_h_m: f32,
    pub object_max_h_m: f32,
    /// Height band for stair evidence: flights rise and fall well beyond the obstacle band.
    pub stairs_min_h_m: f32,
    pub stairs_max_h_m: f32,
    /// Per-pixel confidence (0..255) needed for a pixel to add object/stair evidence
    /// (reference `sem_pred_prob_thr` 0.9 -> 230).
    pub min_confidence: u8,
    /// Points needed before a stair cell counts in the summary (reference
    /// `cat_pred_threshold` 5). The map itself keeps the raw counts.
    pub evidence_min_points: u8,
    /// Frames that must label an object cell before it counts in the summary. One frame puts
    /// far more than the reference's 5 points in a cell, so 1 is its equivalent.
    pub evidence_min_frames: u8,
    /// ...and consistently (the decider's rule, `decider.label_share`): a chair read as a sofa
    /// in one frame does not put a sofa on the floor.
    pub label_share: LabelShare,
    /// Agent mark half-size: a (2r+1)^2 block (reference: 5x5 -> r = 2).
    pub agent_mark_radius_cells: usize,
    /// If true, max-range returns carve explored space up to the max depth along their ray
    /// (VLFM style). Default false: as the reference, they mark nothing.
    pub max_range_carves: bool,
    /// Object category ids (category.rs) that get a channel, in channel order.
    pub categories: Vec<u8>,
    /// Floor switch: the ground must stay more than this away from the current floor...
    pub floor_change_m: f32,
    /// ...for this many consecutive updates.
    pub floor_confirm_updates: u32,
    /// A ground height within this of a known floor re-enters that floor.
    pub floor_match_m: f32,
    /// Updates over which explored-area growth E_t is measured.
    pub growth_window: usize,
}

impl Default for MapParams {
    fn default() -> Self {
        Self {
            resolution_m: 0.05,
            full_cells: 960,
            window_cells: 480,
            recentre_margin_cells: 120,
            camera_height_m: DEFAULT_CAMERA_HEIGHT_M,
            vision_range_m: 5.0,
            obstacle_min_h_m: 0.25,
            obstacle_max_h_m: 1.35,
            explored_min_h_m: -0.40,
            object_min_h_m: 0.05,
            object_max_h_m: 2.0,
            stairs_min_h_m: -3.0,
            stairs_max_h_m: 3.0,
            min_confidence: 230,
            evidence_min_points: 5,
            evidence_min_frames: 1,
            label_share: LabelShare::DEFAULT,
            agent_mark_radius_cells: 2,
            max_range_carves: false,
            categories: (0..NUM_OBJECTS as u8).map(|k| OBJECT_BASE + k).collect(),
            floor_change_m: 1.5,
            floor_confirm_updates: 3,
            floor_match_m: 1.0,
            growth_window: 10,
        }
    }
}

impl MapParams {
    /// Checks the invariants the projection relies on.
    pub fn validate(&self) -> Result<(), String> {
        let ok = self.resolution_m > 0.0
            && self.full_cells > 0
            && self.window_cells > 0
            && self.window_cells <= self.full_cells
            && self.vision_range_m > 0.0
            && self.obstacle_min_h_m < self.obstacle_max_h_m
            && self.evidence_min_points > 0
            && self.evidence_min_frames > 0
            && (0.0..=1.0).contains(&self.label_share.min)
            && (0.0..=255.0).contains(&self.label_share.prior_frames)
            && self.categories.len() <= crate::frame_marks::MAX_OBJECT_PLANES
            && self.floor_match_m < self.floor_change_m
            && self.growth_window > 0
            && self
                .full_cells
                .checked_mul(self.full_cells)
                .is_some_and(|n| n < i32::MAX as usize);
        if !ok {
            return Err(format!("invalid map parameters: {self:?}"));
        }
        let mut seen = [false; 256];
        for &c in &self.categories {
            if object_index(c).is_none() || std::mem::replace(&mut seen[c as usize], true) {
                return Err(format!(
                    "category id {c} is not an object id or is repeated"
                ));
            }
        }
        Ok(())
    }
}
