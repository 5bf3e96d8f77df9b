//! `nav/goal` (decider -> planner) and `nav/cmd` (planner -> driver, or -> simulator in lockstep).

use iceoryx2::prelude::ZeroCopySend;

use super::EpisodeStep;

pub const GOAL_NONE: u8 = 0;
/// Explore towards a frontier point.
pub const GOAL_EXPLORE: u8 = 1;
/// Go to the target object; stop when within `radius_m`.
pub const GOAL_OBJECT: u8 = 2;
/// Go to the stair entrance.
pub const GOAL_STAIRS_ENTRY: u8 = 3;
/// Traverse the flight to its far end.
pub const GOAL_STAIRS_TRAVERSE: u8 = 4;
/// Stop now (target reached or given up).
pub const GOAL_STOP: u8 = 5;

#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("mfnp::NavGoal.v2")]
pub struct NavGoal {
    pub seq: u64,
    pub stamp_ns: u64,
    pub episode: EpisodeStep,
    pub kind: u8,
    /// 1: the planner may call STOP when it reaches the goal (object goals).
    pub stop_at_goal: u8,
    /// Camera tilt wanted, in whole Habitat tilts of 30 degrees (negative looks down). The
    /// lockstep planner issues LOOK_DOWN / LOOK_UP until the camera is there before it moves;
    /// a fixed camera (the Go1's) ignores it.
    pub camera_tilt: i8,
    pub _pad: u8,
    pub floor: i32,
    pub x: f32,
    pub y: f32,
    /// Goal region radius.
    pub radius_m: f32,
    /// A disc the planner must treat as obstacle (the stair entrance behind the agent); radius 0
    /// when none.
    pub block_x: f32,
    pub block_y: f32,
    pub block_radius_m: f32,
    /// Decision epoch; increments whenever the decider changes its mind.
    pub epoch: u32,
    pub _pad2: u32,
}

pub const CMD_STAND: u8 = 0;
pub const CMD_VELOCITY: u8 = 1;
pub const CMD_DISCRETE: u8 = 2;

/// With `CMD_STAND`: the planner stands because it has reached an object goal, the real-time
/// counterpart of a lockstep STOP (the simulator ends a scored real-time episode on it).
pub const CMD_FLAG_AT_TARGET: u8 = 1;

/// Habitat discrete actions (ids as in Habitat's v1 action space).
pub const ACT_STOP: u8 = 0;
pub const ACT_FORWARD: u8 = 1;
pub const ACT_TURN_LEFT: u8 = 2;
pub const ACT_TURN_RIGHT: u8 = 3;
pub const ACT_LOOK_UP: u8 = 4;
pub const ACT_LOOK_DOWN: u8 = 5;

pub const GAIT_TROT: u8 = 1;
pub const GAIT_STAIRS: u8 = 3;

#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("mfnp::NavCmd.v1")]
pub struct NavCmd {
    pub seq: u64,
    pub stamp_ns: u64,
    /// The driver's deadman: after this CLOCK_MONOTONIC time the command is void.
    pub valid_until_ns: u64,
    pub episode: EpisodeStep,
    pub kind: u8,
    pub action: u8,
    pub gait: u8,
    /// `CMD_FLAG_*` bits; the driver ignores them.
    pub flags: u8,
    /// Body frame: forward, left (m/s), yaw rate (rad/s, counter-clockwise).
    pub vx: f32,
    pub vy: f32,
    pub yaw_rate: f32,
    pub _pad2: [u32; 2],
}
