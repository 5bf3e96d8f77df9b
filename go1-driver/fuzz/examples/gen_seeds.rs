//! Writes the seed corpus of the fuzz targets from the reference vectors of
//! `shared/reference/go1-udp.md` §11 (the same values as `go1-driver/tests/vectors.rs`),
//! encoded by the codec and checked against the reference CRCs, so no byte is hand-typed.
//!
//!     cargo run --manifest-path go1-driver/fuzz/Cargo.toml --example gen_seeds

use std::fs;
use std::path::{Path, PathBuf};

use mfnp_go1_driver::protocol::{
    crc, BmsState, CrcForm, Header, HighCmd, HighState, Imu, LowCmd, LowState,
};

/// Vector A: walk forward.
fn vector_a_cmd() -> HighCmd {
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
fn vector_c_cmd() -> HighCmd {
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
fn vector_d_state() -> HighState {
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

fn write(dir: &Path, target: &str, name: &str, bytes: &[u8]) {
    let d = dir.join(target);
    fs::create_dir_all(&d).unwrap();
    let p = d.join(format!("seed-{name}"));
    fs::write(&p, bytes).unwrap();
    println!("{} ({} bytes)", p.display(), bytes.len());
}

fn main() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("corpus");

    let a = vector_a_cmd().encode();
    assert_eq!(crc::datagram_crc(&a), 0x3E91_6660, "vector A");
    let b = HighCmd::default().encode();
    assert_eq!(crc::datagram_crc(&b), 0xD8FC_0F0B, "vector B");
    let c = vector_c_cmd().encode();
    assert_eq!(crc::datagram_crc(&c), 0x213A_E6F8, "vector C");
    let d = vector_d_state().encode(CrcForm::Encrypted);
    assert_eq!(crc::datagram_crc(&d), 0x42DC_6871, "vector D");
    assert_eq!(
        &d[1083..],
        &0xAFAF_16D1u32.to_le_bytes(),
        "vector D, encrypted CRC"
    );

    // A valid command asking for battery-off (0xA5 at byte 65), resealed: no encoder here can
    // make it, but the robot-side decoder has to face it.
    let mut off = a;
    off[65] = 0xA5;
    let at = off.len() - 4;
    let sealed = crc::datagram_crc(&off);
    off[at..].copy_from_slice(&sealed.to_le_bytes());
    assert_eq!(HighCmd::decode(&off).unwrap().bms_off, 0xA5);

    write(&dir, "decode_high_cmd", "vector-a", &a);
    write(&dir, "decode_high_cmd", "vector-b", &b);
    write(&dir, "decode_high_cmd", "vector-c", &c);
    write(
        &dir,
        "decode_high_cmd",
        "vector-c-encrypted",
        &vector_c_cmd().encode_with(CrcForm::Encrypted),
    );
    write(&dir, "decode_high_cmd", "bms-off-a5", &off);
    write(&dir, "decode_high_state", "vector-d", &d);
    write(
        &dir,
        "decode_high_state",
        "vector-d-plain",
        &vector_d_state().encode(CrcForm::Plain),
    );
    write(
        &dir,
        "decode_low",
        "low-cmd-default",
        &LowCmd::default().encode(),
    );
    write(
        &dir,
        "decode_low",
        "low-state-default",
        &LowState::default().encode(CrcForm::Plain),
    );
}
