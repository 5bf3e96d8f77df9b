//! The MFNP contract: what crosses process boundaries and what every process agrees on — message
//! layouts, service names and QoS, the one configuration file, and the runtime helpers (nodes,
//! tracing, signals, systemd, clock). No algorithms live here.

pub mod camera;
pub mod category;
pub mod label_share;
pub mod pose;

#[cfg(feature = "ipc")]
pub mod config;
#[cfg(feature = "ipc")]
pub mod msg;
#[cfg(feature = "ipc")]
pub mod runtime;
#[cfg(feature = "ipc")]
pub mod services;
