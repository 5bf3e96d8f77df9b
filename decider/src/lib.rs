//! The MFNP policy: candidate selection, target confirmation, stair decision.
//!
//! Library part of the decider. Everything except [`llm`] is pure logic on plain inputs (step
//! numbers, points, counts): no clock, no I/O, so it runs the same in lockstep evaluation and in
//! real time. [`llm`] talks to the LLM/VLM servers on worker threads; the control path only
//! polls it and falls back to the prior when no answer is there.
//!
//! * [`stair_policy`]: the floor-change score N and its gating.
//! * [`inter_floor`]: the state machine that goes up or down a flight of stairs.
//! * [`candidates`]: frontier choice, >90 % exclusion, repeated-selection detection.
//! * [`look_around`]: the turn on the spot before exploring a floor.
//! * [`spent`]: frontier goals that going there did not clear.
//! * [`target`]: target evidence + VLM double-check fusion.
//! * [`prior`]: the hand-written object co-occurrence prior (not an LLM).
//! * [`floor_prior`]: the hand-written floor prior: a target's usual floor, the current one's kind.

pub mod candidates;
pub mod floor_prior;
pub mod geom;
pub mod inter_floor;
pub mod llm;
pub mod look_around;
pub mod prior;
pub mod process;
pub mod spent;
pub mod stair_policy;
pub mod target;
pub mod turn_cost;

pub use geom::Point2;
