//! The reference vectors of `shared/reference/go1-udp.md` §11 as codec values: one copy, for the
//! codec tests (`tests/vectors.rs`) and the fuzz seed generator (`fuzz/examples/gen_seeds.rs`).

use mfnp_go1_driver::protocol::{BmsState, Header, HighCmd, HighState, Imu};

/// Vector A: walk forward.
pub fn vector_a_cmd() -> HighCmd {
    HighCmd {
        mode: 2,
        gait_type: 1,
        velocity: [0.3, -0.1],
        yaw_speed: 0.5,
        body_height: 0.05,
        ..HighCmd::default()
    }
}

/// Vector C: every field set.
pub fn vector_c_cmd() -> HighCmd {
    HighCmd {
        header: Header {
            level_flag: 0xEE,
            frame_reserve: 0x5A,
            sn: [0x0403_0201, 0x0807_0605],
            version: [0x0C0B_0A09, 0x100F_0E0D],
            band_width: 0x3AC0,
        },
        mode: 1,
        gait_type: 3,
        speed_level: 2,
        foot_raise_height: -0.02,
        body_height: -0.1,
        position: [1.5, -2.5],
        euler: [0.1, -0.2, 0.3],
        velocity: [0.2, 0.15],
        yaw_speed: -0.7,
        bms_reserve: [1, 2, 3],
        led: core::array::from_fn(|i| 100 + i as u8),
        wireless_remote: core::array::from_fn(|i| i as u8),
        reserve: 0x1122_3344,
    }
}

/// Vector D: a standing robot's HighState.
pub fn vector_d_state() -> HighState {
    HighState {
        imu: Imu {
            quaternion: [1.0, 0.0, 0.0, 0.0],
            accelerometer: [0.0, 0.0, 9.81],
            rpy: [0.0, 0.0, 0.1],
            temperature: 35,
            ..Imu::default()
        },
        bms: BmsState {
            soc: 87,
            current: -2500,
            cell_vol: [4000, 4000, 4000, 4000, 4000, 4000, 4000, 4000, 0, 0],
            ..BmsState::default()
        },
        foot_force: [100, 110, 120, 130],
        mode: 2,
        gait_type: 1,
        foot_raise_height: 0.08,
        position: [1.0, 2.0, 0.0],
        body_height: 0.28,
        velocity: [0.3, -0.1, 0.0],
        yaw_speed: 0.5,
        ..HighState::default()
    }
}
