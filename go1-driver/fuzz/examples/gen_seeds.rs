//! Writes the seed corpus of the fuzz targets from the reference vectors of
//! `shared/reference/go1-udp.md` §11 (the values of `go1-driver/tests/common/reference_vectors.rs`, shared with the codec tests),
//! encoded by the codec and checked against the reference CRCs, so no byte is hand-typed.
//!
//!     cargo run --manifest-path go1-driver/fuzz/Cargo.toml --example gen_seeds

use std::fs;
use std::path::{Path, PathBuf};

use mfnp_go1_driver::protocol::{crc, CrcForm, HighCmd, LowCmd, LowState};

#[path = "../../tests/common/reference_vectors.rs"]
mod reference_vectors;

use reference_vectors::{vector_a_cmd, vector_c_cmd, vector_d_state};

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
