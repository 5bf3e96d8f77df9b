//! Service names and the quality of service of each, in one place, so that every process opens a
//! service with identical settings. Names are relative: the iceoryx2 prefix from the config
//! (`graph.prefix`) isolates two graphs on one machine.
//!
//! Every publish-subscribe service has an event service of the same name: publishers notify it
//! after `send()`, so that receivers can sleep in a WaitSet instead of polling.

/// Settings of one publish-subscribe service.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PubSubSpec {
    pub name: &'static str,
    pub max_publishers: usize,
    pub max_subscribers: usize,
    /// Queue per subscriber; with safe overflow the oldest sample is dropped when full.
    pub buffer: usize,
    /// Samples a subscriber may hold at once.
    pub borrowed: usize,
    /// Samples a late joiner (a restarted process) receives on connect.
    pub history: usize,
    /// Samples a publisher may hold loaned at once.
    pub loaned: usize,
}

impl PubSubSpec {
    /// Shared-memory chunks preallocated per publisher (iceoryx2's formula).
    pub const fn chunks(&self) -> usize {
        self.max_subscribers * (self.buffer + self.borrowed) + self.history + self.loaned
    }
}

const fn spec(name: &'static str, subs: usize, history: usize) -> PubSubSpec {
    PubSubSpec {
        name,
        max_publishers: 2,
        max_subscribers: subs,
        buffer: 1,
        borrowed: 1,
        history,
        loaned: 1,
    }
}

/// `CameraFrame` from perception to mapper, decider, recorder, viewers.
pub const CAMERA_FRAME: PubSubSpec = spec("mfnp/camera/frame", 4, 0);
/// `LocalMap` (480x480 window) from mapper to planner, decider, recorder, viewers.
pub const MAP_SEMANTIC: PubSubSpec = spec("mfnp/map/semantic", 4, 1);
/// `FullMap` (one whole floor) at a low rate, for viewers and recordings.
pub const MAP_FULL: PubSubSpec = spec("mfnp/map/full", 2, 1);
/// `MapSummary` from mapper to decider.
pub const MAP_SUMMARY: PubSubSpec = spec("mfnp/map/summary", 4, 1);
/// `RobotState` from go1-driver (or the simulator source in lockstep) to everyone.
pub const ROBOT_STATE: PubSubSpec = PubSubSpec {
    buffer: 4,
    ..spec("mfnp/robot/state", 8, 1)
};
/// `NavGoal` from decider to planner.
pub const NAV_GOAL: PubSubSpec = spec("mfnp/nav/goal", 4, 1);
/// `NavCmd` from planner to go1-driver (real time) or the simulator source (lockstep).
pub const NAV_CMD: PubSubSpec = PubSubSpec {
    buffer: 2,
    ..spec("mfnp/nav/cmd", 4, 0)
};
/// `PolicyEvent`s; a deeper queue because events must not be lost.
pub const POLICY_EVENTS: PubSubSpec = PubSubSpec {
    buffer: 64,
    ..spec("mfnp/policy/events", 4, 0)
};

pub const ALL: [PubSubSpec; 8] = [
    CAMERA_FRAME,
    MAP_SEMANTIC,
    MAP_FULL,
    MAP_SUMMARY,
    ROBOT_STATE,
    NAV_GOAL,
    NAV_CMD,
    POLICY_EVENTS,
];
