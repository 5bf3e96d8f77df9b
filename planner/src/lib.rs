//! Planner algorithm library for the MFNP navigation controller: fast marching distance
//! fields, obstacle/goal inflation, frontier candidates scored S = B - alpha * D, the local
//! policy (discrete Habitat actions and continuous Go1 velocity commands) and collision /
//! stuck handling. The real-time control loop lives in its own module next to these.
//!
//! Grid convention used throughout: row-major u8 channels, cell (r, c) at `r * cols + c`,
//! 5 cm cells. Continuous positions are (x = column, y = row) in cells with cell (r, c)
//! covering [c, c+1) x [r, r+1); headings are `atan2(d_row, d_col)`. With rows growing along
//! world +y this is the usual counter-clockwise yaw, so TURN_LEFT adds +30 deg.

pub mod background;
pub mod collision;
pub mod control_loop;
pub mod descent;
pub mod field;
pub mod fmm;
pub mod fmm_cli;
pub mod footprint;
pub mod frontier;
pub mod goal_cells;
pub mod grid;
pub mod inflate;
pub mod keepalive;
pub mod local_policy;
pub mod mask_scan;
pub mod navigate;
pub mod pocket;
pub mod reach;
pub mod replan_thread;
mod sight;
pub mod stuck;

/// Map cell size in metres.
pub const CELL_SIZE_M: f32 = 0.05;
