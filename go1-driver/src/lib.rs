//! The Unitree Go1 high-level UDP protocol and the safe 500 Hz driver.
pub mod protocol;
pub mod safety;
