//! The Unitree Go1 high-level UDP protocol and the safe 500 Hz driver.
//!
//! `protocol` is the wire format, `safety` the pure rules (limits, ramp, deadman, startup and
//! shutdown), `link` the UDP socket with its acceptance rules, `process` the send loop.
#[cfg(feature = "ipc")]
pub mod jitter;
pub mod link;
#[cfg(feature = "ipc")]
pub mod process;
pub mod protocol;
pub mod rt;
pub mod safety;
#[cfg(feature = "ipc")]
pub mod state_out;
