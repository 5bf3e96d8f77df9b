//! The per-floor semantic map: projection of RGB-D frames into the map tensor.
//!
//! One [`Mapper`] keeps one full map per floor (default 960 x 960 cells of 5 cm, the start at the
//! centre) with the channel layout of [`channels`] (obstacle, explored, current and past
//! position, one channel per object category counting the frames that labelled each cell, stairs,
//! object frames and stair height; u8 cells). Each
//! [`Mapper::update`] projects a depth + category + confidence frame straight into the world-fixed
//! grid of the current floor (no egocentric canvas, no resampling), carves explored space along
//! the rays, tracks the floor from the pose height with hysteresis and refreshes a
//! [`MapSummary`]. [`Mapper::copy_window`] exports the planner's local window.
//!
//! Grid convention: full-map cell (row, col) covers world `x in [ox + col*res, ox + (col+1)*res)`,
//! `y in [oy + row*res, ...)` — columns grow east, rows grow north — with `(ox, oy)`
//! = [`Mapper::origin`]. Height bands are measured from the current floor's height.

mod agent;
pub mod bench;
mod carve;
pub mod channels;
pub mod floor;
mod frame_marks;
pub mod mapper;
pub mod params;
pub mod persist;
mod pixel;
pub mod process;
mod project;
mod projector;
pub mod stairs;
pub mod summary;
pub mod synth;
pub mod window;

pub use bench::bench_cli;
pub use channels::{ChannelInfo, ChannelKind};
pub use floor::FloorMap;
pub use mapper::{Frame, MapError, Mapper};
pub use params::MapParams;
pub use project::{CellBox, PixelCounts};
pub use projector::Projector;
pub use stairs::StairRegion;
pub use summary::{CategoryEvidence, MapSummary, StairsLocation};
pub use window::WindowHeader;
