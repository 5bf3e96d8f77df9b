//! `robot/state`: what the Go1 (or the simulator) reports, published at >= 100 Hz.

use iceoryx2::prelude::ZeroCopySend;

use super::Pose3;

pub const LINK_OK: u8 = 0;
/// No valid state for longer than the link timeout: the planner must not ask for motion.
pub const LINK_LOST: u8 = 1;
/// The driver has not heard from the robot yet.
pub const LINK_WAITING: u8 = 2;
/// Go1 high-level `mode` while walking: the only mode in which velocity commands move the dog.
pub const MODE_WALK: u8 = 2;

#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("mfnp::RobotState.v1")]
pub struct RobotState {
    pub seq: u64,
    pub stamp_ns: u64,
    pub pose: Pose3,
    /// Body-frame velocity: forward, left (m/s), yaw rate (rad/s).
    pub vx: f32,
    pub vy: f32,
    pub yaw_rate: f32,
    /// IMU quaternion w, x, y, z.
    pub quaternion: [f32; 4],
    pub gyro: [f32; 3],
    pub accel: [f32; 3],
    pub foot_force: [i16; 4],
    /// Go1 high-level mode and gait as reported.
    pub mode: u8,
    pub gait: u8,
    pub battery_soc: u8,
    pub link: u8,
    pub on_stairs: u8,
    pub _pad: [u8; 7],
    /// Age of the newest valid robot datagram when this was published.
    pub state_age_ns: u64,
}
