//! The recorder: the graph's services into an MCAP file that opens in Foxglove (JSON-encoded
//! Foxglove messages: images, poses, transforms, map grids, logs) and that carries every
//! message's raw bytes on raw channels, from which perception's replay source rebuilds the
//! messages bit for bit. `docs/recording.md` says what is recorded at what rate.

pub mod foxglove;
pub mod process;
pub mod raw;
pub mod reader;
pub mod recording;
/// Synthetic recordings for tests in this and other crates.
pub mod testing;

pub use mcap;
pub use process::{output_path, run, run_to, Report};
pub use raw::Kind;
pub use reader::{scan, RawMeta, RawReader, Scan};
