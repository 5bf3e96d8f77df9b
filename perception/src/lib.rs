//! Perception: frame sources (the simulator, a recording, a real camera later), segmentation
//! backends, sanitising of bad input, and the process that publishes `camera/frame` zero-copy.

pub mod frame_box;
pub mod noise;
mod process;
pub mod realtime_score;
pub mod replay;
pub mod sanitize;
pub mod segment;
pub mod sim_camera;
pub mod sim_lockstep;
pub mod sim_realtime;
pub mod source;
pub mod test_pattern;

pub use process::run;
