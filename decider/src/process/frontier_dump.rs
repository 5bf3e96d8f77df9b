//! Debug aid: with `MFNP_DEBUG_FRONTIER_DIR` set, every frontier extraction writes
//! `ep{E}-floor{F}-step{S}.bin` there: four u32 (rows, cols, agent row, agent col), then the
//! obstacle, explored, frontier, stair and stair height planes (u8, row-major), then
//! (row, col, size) u32 triples of the candidates, best first. `scripts/frontier_png.py` turns them into PNGs.

use mfnp_shared::category;

use super::policy::StepInput;

/// With `MFNP_DEBUG_FRONTIER_DIR` set, every extraction writes the obstacle, explored and
/// frontier planes and the candidates there (for looking at exploration by eye).
pub(super) fn write(
    inp: &StepInput,
    agent: (usize, usize),
    frontier: &[u8],
    res: &mfnp_planner::frontier::FrontierResult,
) {
    // Read once: this runs on every extraction.
    static DIR: std::sync::OnceLock<Option<std::ffi::OsString>> = std::sync::OnceLock::new();
    let Some(dir) = DIR.get_or_init(|| std::env::var_os("MFNP_DEBUG_FRONTIER_DIR")) else {
        return;
    };
    let w = &inp.map;
    let mut bytes = Vec::with_capacity(16 + 5 * w.rows * w.cols);
    for v in [w.rows as u32, w.cols as u32, agent.0 as u32, agent.1 as u32] {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    bytes.extend_from_slice(w.plane(0));
    bytes.extend_from_slice(w.plane(1));
    bytes.extend_from_slice(frontier);
    for id in [category::STAIRS, mfnp_shared::msg::CH_TAG_STAIR_HEIGHT] {
        match w.channel_of(id).map(|ch| w.plane(ch)) {
            Some(p) if p.len() == frontier.len() => bytes.extend_from_slice(p),
            _ => bytes.resize(bytes.len() + frontier.len(), 0),
        }
    }
    for c in &res.candidates {
        for v in [c.row as u32, c.col as u32, c.size_cells as u32] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
    }
    let path = std::path::Path::new(&dir).join(format!(
        "ep{}-floor{}-step{:04}.bin",
        inp.episode_id, inp.floor, inp.step
    ));
    if let Err(e) = std::fs::write(&path, bytes) {
        tracing::warn!(path = %path.display(), error = %e, "frontier dump not written");
    }
}
