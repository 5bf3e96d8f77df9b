//! `policy/events`: what the decider (and others) decided and why, for logs and recordings.

use iceoryx2::prelude::ZeroCopySend;
use serde::{Deserialize, Serialize};

use super::{EpisodeStep, Text64};

#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("mfnp::PolicyEvent.v1")]
pub struct PolicyEvent {
    pub seq: u64,
    pub stamp_ns: u64,
    pub episode: EpisodeStep,
    /// See [`EventKind`].
    pub kind: u16,
    pub _pad: u16,
    pub floor: i32,
    /// Kind-specific numbers (for a stair decision: N, w1*f, w2*O, w3*(1-E), w4*P, N_th).
    pub values: [f32; 8],
    pub text: Text64,
}

/// Kinds of [`PolicyEvent`], stable numbers.
#[repr(u16)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum EventKind {
    GoalChanged = 1,
    TargetDetected = 2,
    TargetConfirmed = 3,
    TargetRejected = 4,
    StairDecision = 5,
    InterFloorTransition = 6,
    FloorChanged = 7,
    Stuck = 8,
    LlmAnswer = 9,
    LlmFailure = 10,
    Deadman = 11,
    LinkLost = 12,
    LinkRestored = 13,
    EpisodeStart = 14,
    EpisodeEnd = 15,
    /// A confirmed target given up for lack of progress (x, y, distance m).
    TargetAbandoned = 16,
}

impl EventKind {
    pub fn from_u16(v: u16) -> Option<Self> {
        use EventKind::*;
        [
            GoalChanged,
            TargetDetected,
            TargetConfirmed,
            TargetRejected,
            StairDecision,
            InterFloorTransition,
            FloorChanged,
            Stuck,
            LlmAnswer,
            LlmFailure,
            Deadman,
            LinkLost,
            LinkRestored,
            EpisodeStart,
            EpisodeEnd,
            TargetAbandoned,
        ]
        .into_iter()
        .find(|k| *k as u16 == v)
    }
}
