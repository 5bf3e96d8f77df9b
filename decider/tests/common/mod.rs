//! The stand-in server lives in the library (the soak harness uses it too).
#![allow(unused_imports)]
pub use mfnp_decider::llm::stand_in::*;

use mfnp_decider::process::map_features::MapWindow;

/// A map window of the whole test floor with its origin at (0, 0), one plane per channel id.
#[allow(dead_code)]
pub fn window_at_origin<'a>(
    cells: &'a [u8],
    ids: &'a [u8],
    rows: usize,
    cols: usize,
    resolution_m: f32,
) -> MapWindow<'a> {
    MapWindow {
        cells,
        rows,
        cols,
        channel_ids: ids,
        channels: ids.len(),
        origin_x: 0.0,
        origin_y: 0.0,
        resolution_m,
    }
}
