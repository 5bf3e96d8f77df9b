//! HighState -> the robot-state message.

use mfnp_shared::msg::{Pose3, RobotState};

use crate::protocol::high_state::HighState;
use crate::safety::gait;

/// Fills a robot state from the Go1's own report. Pose: the dog's odometry position and IMU
/// attitude (it drifts; the mapper is fed the camera pose, which a localisation layer may correct).
pub fn to_robot_state(s: &HighState, seq: u64, now_ns: u64, age_ns: u64, link: u8) -> RobotState {
    let finite = |v: f32| if v.is_finite() { v } else { 0.0 };
    RobotState {
        seq,
        stamp_ns: now_ns,
        pose: Pose3 {
            x: finite(s.position[0]),
            y: finite(s.position[1]),
            z: finite(s.position[2]),
            roll: finite(s.imu.rpy[0]),
            pitch: finite(s.imu.rpy[1]),
            yaw: finite(s.imu.rpy[2]),
        },
        vx: finite(s.velocity[0]),
        vy: finite(s.velocity[1]),
        yaw_rate: finite(s.yaw_speed),
        quaternion: s.imu.quaternion.map(finite),
        gyro: s.imu.gyroscope.map(finite),
        accel: s.imu.accelerometer.map(finite),
        foot_force: s.foot_force,
        mode: s.mode,
        gait: s.gait_type,
        battery_soc: s.bms.soc,
        link,
        on_stairs: u8::from(s.gait_type == gait::CLIMB_STAIR),
        _pad: [0; 7],
        state_age_ns: age_ns,
    }
}
