//! The stand-in server lives in the library (the soak harness uses it too).
#![allow(unused_imports)]
pub use mfnp_decider::llm::stand_in::*;
