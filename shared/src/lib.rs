//! The MFNP contract: what crosses process boundaries and what every process agrees on.
//! No algorithms live here.

pub mod camera;
pub mod category;
pub mod pose;
