//! The policy's tunables, read from the shared config: the stair decision, the inter-floor
//! state machine, candidate selection, target confirmation and frontier extraction.

use mfnp_planner::frontier::FrontierParams;
use mfnp_shared::config::Config;

use crate::candidates::SelectorConfig;
use crate::floor_prior::UsualFloors;
use crate::inter_floor::InterFloorConfig;
use crate::spent::SpentConfig;
use crate::stair_policy::{StairPolicyConfig, TermSwitches};
use crate::target::TargetConfig;

use super::map_features::LabelShare;

/// Radius of the stair entrance goal, metres.
pub(super) const ENTRANCE_RADIUS_M: f32 = 0.3;

#[derive(Debug, Clone)]
pub struct PolicyConfig {
    pub stair_policy: bool,
    pub stair: StairPolicyConfig,
    pub inter: InterFloorConfig,
    pub selector: SelectorConfig,
    /// `None`: spent goals are not tracked.
    pub spent: Option<SpentConfig>,
    /// Rank frontiers for stairs while leaving is wanted and no flight is mapped.
    pub seek_stairs: bool,
    /// While seeking stairs, walk to stair cells seen that are not a flight (`stair_lead.rs`).
    pub stair_leads: bool,
    /// ... at a flight's guessed foot first when only its upper part is seen (`stair_foot.rs`).
    pub stair_foot_leads: bool,
    pub target: TargetConfig,
    pub frontier: FrontierParams,
    pub replan_every: u32,
    /// Points a semantic cell needs to count (the mapper keeps raw counts).
    pub min_points: u8,
    /// Which target cells count, by how consistently they were labelled the target.
    pub label_share: LabelShare,
    pub object_radius_m: f32,
    pub explore_radius_m: f32,
    /// Half size of the square around a candidate whose objects and explored share are read
    /// (L3MVN's 80 x 80 cells = 4 m).
    pub surroundings_half: usize,
    /// The agent is at a stair entrance within this distance of it: the entrance radius plus
    /// the planner's stop radius (it counts a goal reached that far outside the goal disc and
    /// then only turns) plus 0.1 m. A tighter test left agents turning at the entrance until the
    /// floor change timed out.
    pub entrance_reached_m: f32,
    /// Metres of way a radian of turning to face a frontier's way counts as (0: not counted).
    pub frontier_turn_m_per_rad: f32,
    /// Turn this far on the spot at the start of an episode (0: no look).
    pub look_around_deg: f32,
    /// ... and again on arriving on a new floor.
    pub look_on_new_floor: bool,
    /// Camera tilt while the way wanted is down, whole 30-degree tilts (negative down).
    pub down_tilt: i8,
    /// Tilt for a target mounted high while seeking stairs too (not only walking to them).
    pub tilt_seeking_mounted_high: bool,
    /// The floor prior's lists of targets usually downstairs / upstairs.
    pub usual_floors: UsualFloors,
    /// Level glances while seeking with that tilt: (every, length) in steps; every 0 = none.
    pub seek_glance: (u32, u32),
}

impl PolicyConfig {
    pub fn from_config(cfg: &Config, vlm: bool) -> Self {
        let d = &cfg.decider;
        let s = &d.stair;
        let stair = StairPolicyConfig {
            episode_steps: cfg.task.max_steps,
            no_change_first: s.min_step,
            sure_p: s.sure_p,
            sure_first: s.sure_min_step,
            sure_last: s.sure_margin_end,
            no_change_last: s.margin_end,
            weights: [s.w_time, s.w_objects, s.w_explored, s.w_llm],
            threshold: s.threshold,
            terms: TermSwitches {
                time: s.w_time > 0.0,
                objects: s.w_objects > 0.0,
                stagnation: s.w_explored > 0.0,
                llm: s.w_llm > 0.0,
            },
            ..StairPolicyConfig::default()
        };
        let target = TargetConfig {
            min_cells: d.min_target_cells,
            beta: d.beta,
            threshold: d.confirm_threshold,
            // Without a VLM there is nothing to wait for: decide on the segmentation at once.
            vlm_wait_steps: if vlm {
                TargetConfig::default().vlm_wait_steps
            } else {
                0
            },
            give_up_steps: d.target_give_up_steps,
            seg_only_threshold: d.seg_only_threshold,
            ..TargetConfig::default()
        };
        Self {
            stair_policy: d.stair_policy,
            stair,
            inter: InterFloorConfig {
                timeout_steps: s.timeout_steps,
                progress_steps: s.progress_steps,
                climb_timeout_steps: s.climb_timeout_steps,
                cooldown_steps: s.cooldown_steps,
                ..InterFloorConfig::default()
            },
            selector: SelectorConfig::default(),
            spent: d.spent_goals.then(SpentConfig::default),
            seek_stairs: d.seek_stairs,
            stair_leads: d.stair_leads,
            stair_foot_leads: d.stair_foot_leads,
            target,
            frontier: FrontierParams {
                alpha: d.alpha,
                cell_size_m: cfg.mapper.resolution_m,
                obstacle_radius: ((cfg.planner.robot_radius_m) / cfg.mapper.resolution_m).round()
                    as usize,
                max_hole_cells: (d.frontier_pocket_m2 / cfg.mapper.resolution_m.powi(2)).round()
                    as usize,
                max_size_score: (d.frontier_size_cap_m / cfg.mapper.resolution_m).round() as usize,
                ..FrontierParams::default()
            },
            replan_every: d.replan_every,
            min_points: 1,
            label_share: LabelShare {
                min: d.label_share,
                prior_frames: d.label_prior_frames,
            },
            object_radius_m: 0.5,
            explore_radius_m: 0.4,
            surroundings_half: 40,
            entrance_reached_m: ENTRANCE_RADIUS_M + cfg.planner.stop_radius_m + 0.1,
            frontier_turn_m_per_rad: d.frontier_turn_m_per_rad,
            look_around_deg: d.look_around_deg,
            look_on_new_floor: d.look_on_new_floor,
            down_tilt: (d.down_tilt_deg / 30.0).round().clamp(-2.0, 0.0) as i8,
            tilt_seeking_mounted_high: d.tilt_seeking_mounted_high,
            seek_glance: (d.seek_glance_every_steps, d.seek_glance_steps),
            usual_floors: UsualFloors::from_names(&d.ground_floor_targets, &d.upper_floor_targets),
        }
    }
}
