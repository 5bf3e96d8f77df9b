//! `[mapper]`: the semantic map.

use serde::{Deserialize, Serialize};

use super::Problems;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MapperConfig {
    pub resolution_m: f32,
    /// Cells per side of one floor's full map (agent starts at its centre).
    pub full_cells: u32,
    /// Cells per side of the local window the planner gets.
    pub local_cells: u32,
    /// Obstacle band above the current floor.
    pub obstacle_min_m: f32,
    pub obstacle_max_m: f32,
    pub vision_range_m: f32,
    /// Minimum segmentation confidence (0..1) for semantic evidence.
    pub min_confidence: f32,
    /// Window dt of the explored-area growth E_t (the stair policy's explored term), in steps:
    /// the frames of one step share an entry, so it means the same in lockstep and real time
    /// (in map updates for frames that carry no step).
    pub growth_window: u32,
    /// Publish the full floor map every N updates (0 = never).
    pub full_map_every: u32,
    /// Directory for the floor-map snapshot that survives a mapper restart ("" = off).
    pub persist_dir: String,
    /// Write the snapshot at most this often while the map changes (and always at exit).
    pub persist_every_ms: u64,
}

impl Default for MapperConfig {
    fn default() -> Self {
        Self {
            resolution_m: 0.05,
            full_cells: 960,
            local_cells: 480,
            obstacle_min_m: 0.25,
            obstacle_max_m: 1.35,
            vision_range_m: 5.0,
            min_confidence: 0.5,
            growth_window: 10,
            full_map_every: 0,
            persist_dir: String::new(),
            persist_every_ms: 2000,
        }
    }
}

impl MapperConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        p.range("mapper.resolution_m", self.resolution_m as f64, 0.01, 0.5);
        if !(64..=crate::msg::FULL_MAP_CELLS as u32).contains(&self.full_cells) {
            p.add("mapper.full_cells", "must be 64..=960");
        }
        if self.local_cells != crate::msg::LOCAL_MAP_CELLS as u32 {
            p.add(
                "mapper.local_cells",
                "must be 480 (the size of the map/semantic message)",
            );
        }
        if self.local_cells > self.full_cells {
            p.add("mapper.local_cells", "must not exceed mapper.full_cells");
        }
        p.range(
            "mapper.obstacle_min_m",
            self.obstacle_min_m as f64,
            0.0,
            2.0,
        );
        p.range(
            "mapper.obstacle_max_m",
            self.obstacle_max_m as f64,
            0.1,
            3.0,
        );
        if self.obstacle_min_m >= self.obstacle_max_m {
            p.add(
                "mapper.obstacle_min_m",
                "must be below mapper.obstacle_max_m",
            );
        }
        p.range(
            "mapper.vision_range_m",
            self.vision_range_m as f64,
            0.5,
            20.0,
        );
        p.range(
            "mapper.min_confidence",
            self.min_confidence as f64,
            0.0,
            1.0,
        );
        if self.growth_window == 0 {
            p.add("mapper.growth_window", "must be >= 1");
        }
        if !(100..=600_000).contains(&self.persist_every_ms) {
            p.add("mapper.persist_every_ms", "must be 100..=600000");
        }
    }
}
