//! The HighState the emulated dog reports.

use mfnp_go1_driver::protocol::high_state::HighState;
use mfnp_go1_driver::safety::gait;

use crate::AgentState;

pub fn high_state(
    a: &AgentState,
    (vx, vy, w): (f32, f32, f32),
    mode: u8,
    on_stairs: bool,
    tick: u64,
) -> HighState {
    let mut s = HighState::default();
    let (sh, ch) = (0.5 * a.yaw).sin_cos();
    s.imu.quaternion = [ch, 0.0, 0.0, sh];
    s.imu.rpy = [0.0, 0.0, a.yaw];
    s.imu.accelerometer = [0.0, 0.0, 9.81];
    s.imu.gyroscope = [0.0, 0.0, w];
    s.imu.temperature = 35;
    s.position = [a.x, a.y, a.z];
    s.velocity = [vx, vy, 0.0];
    s.yaw_speed = w;
    s.mode = mode;
    s.gait_type = if on_stairs {
        gait::CLIMB_STAIR
    } else {
        gait::TROT
    };
    s.body_height = 0.28;
    s.foot_raise_height = 0.08;
    s.bms.soc = 90u8.saturating_sub((tick / 500_000) as u8);
    // Feet loaded: a trotting dog has two feet down at a time.
    s.foot_force = if tick.is_multiple_of(2) {
        [120, 10, 10, 120]
    } else {
        [10, 120, 120, 10]
    };
    s
}
