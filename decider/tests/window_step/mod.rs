//! One policy step on a synthetic map window (origin at 0, 5 cm cells, one floor, an empty
//! summary), for the tests that drive the whole policy through made-up maps.

use mfnp_decider::process::map_features::MapWindow;
use mfnp_decider::process::policy::{Policy, StepInput, StepOutput};
use mfnp_decider::Point2;
use mfnp_shared::msg::MapSummary;

/// `cells` is channel-major, `ids` the channel tags, `rows x cols` cells a plane.
pub struct Window<'a> {
    pub cells: &'a [u8],
    pub ids: &'a [u8],
    pub rows: usize,
    pub cols: usize,
}

pub fn step(policy: &mut Policy, w: &Window, target: u8, agent: Point2, step: u32) -> StepOutput {
    let summary = MapSummary::default();
    policy.step(&StepInput {
        episode_id: 1,
        step,
        target,
        map: MapWindow {
            cells: w.cells,
            rows: w.rows,
            cols: w.cols,
            channel_ids: w.ids,
            channels: w.ids.len(),
            origin_x: 0.0,
            origin_y: 0.0,
            resolution_m: 0.05,
        },
        summary: &summary,
        floor: 0,
        floor_z: 0.0,
        agent,
        agent_yaw: 0.0,
        on_stairs: false,
    })
}
