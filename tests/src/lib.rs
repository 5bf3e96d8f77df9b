//! The multi-floor ObjectNav simulator: procedural buildings, a ray-cast RGB-D-semantic camera,
//! a Habitat-style agent (plus a continuous integrator for the Go1 emulator), geodesics,
//! episodes, metrics and reference policies.

pub mod agent;
pub mod building;
pub mod consts;
pub mod fmm;
pub mod go1_emulator;
pub mod nav;
pub mod render;
pub mod rng;
pub mod scene;
pub mod world;

pub use agent::{Action, AgentState, MotionError, MotionResult, StepResult};
pub use fmm::DistanceField;
pub use nav::NavGrid;
pub use render::{FrameBuf, FrameMut, RenderError, Renderer};
pub use world::World;
pub mod episode;
pub mod eval;
pub mod metrics;
pub mod policy;
pub mod viewpoints;

pub use episode::{Episode, EpisodeSet, GoalEnv, Split};
pub use eval::{run_episode, run_episodes, score, EvalReport, StepCtx, Tally};
pub use metrics::{EpisodeResult, SplitSummary, Summary};
pub mod maps;
pub mod png;
