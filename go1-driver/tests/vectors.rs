//! Reference vectors A–E of shared/reference/go1-udp.md §11 (produced or accepted by the
//! vendor SDK), plus the acceptance rules of §3.

mod common;

use common::reference_vectors::{vector_a_cmd, vector_c_cmd, vector_d_state};
use mfnp_go1_driver::protocol::{
    crc, CrcForm, DecodeError, HighCmd, HighState, HIGH_CMD_LEN, HIGH_STATE_LEN,
};

/// Builds a datagram from "offset: hex bytes" dump lines; unlisted bytes are zero.
fn from_dump<const N: usize>(lines: &[&str]) -> [u8; N] {
    let mut b = [0u8; N];
    for line in lines {
        let (off, hex) = line.split_once(':').unwrap();
        let off: usize = off.trim().parse().unwrap();
        for (i, h) in hex.split_whitespace().enumerate() {
            b[off + i] = u8::from_str_radix(h, 16).unwrap();
        }
    }
    b
}

const A: &[&str] = &[
    "0000: fe ef ee 00 00 00 00 00 00 00 00 00 00 00 00 00",
    "0016: 00 00 00 00 00 00 02 01 00 00 00 00 00 cd cc 4c",
    "0032: 3d 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00",
    "0048: 00 00 00 00 00 9a 99 99 3e cd cc cc bd 00 00 00",
    "0064: 3f 00 00 00 00 00 00 00 00 00 00 00 00 00 00 00",
    "0112: 00 00 00 00 00 00 00 00 00 00 00 00 00 60 66 91",
    "0128: 3e",
];

const C: &[&str] = &[
    "0000: fe ef ee 5a 01 02 03 04 05 06 07 08 09 0a 0b 0c",
    "0016: 0d 0e 0f 10 c0 3a 01 03 02 0a d7 a3 bc cd cc cc",
    "0032: bd 00 00 c0 3f 00 00 20 c0 cd cc cc 3d cd cc 4c",
    "0048: be 9a 99 99 3e cd cc 4c 3e 9a 99 19 3e 33 33 33",
    "0064: bf 00 01 02 03 64 65 66 67 68 69 6a 6b 6c 6d 6e",
    "0080: 6f 00 01 02 03 04 05 06 07 08 09 0a 0b 0c 0d 0e",
    "0096: 0f 10 11 12 13 14 15 16 17 18 19 1a 1b 1c 1d 1e",
    "0112: 1f 20 21 22 23 24 25 26 27 44 33 22 11 f8 e6 3a",
    "0128: 21",
];

const D: &[&str] = &[
    "0000: fe ef ee 00 00 00 00 00 00 00 00 00 00 00 00 00",
    "0016: 00 00 00 00 00 00 00 00 80 3f 00 00 00 00 00 00",
    "0048: 00 00 00 00 00 00 00 00 00 00 c3 f5 1c 41 00 00",
    "0064: 00 00 00 00 00 00 cd cc cc 3d 23 00 00 00 00 00",
    "0832: 00 00 00 00 00 00 57 3c f6 ff ff 00 00 00 00 00",
    "0848: 00 a0 0f a0 0f a0 0f a0 0f a0 0f a0 0f a0 0f a0",
    "0864: 0f 00 00 00 00 64 00 6e 00 78 00 82 00 00 00 00",
    "0880: 00 00 00 00 00 02 00 00 00 00 01 0a d7 a3 3d 00",
    "0896: 00 80 3f 00 00 00 40 00 00 00 00 29 5c 8f 3e 9a",
    "0912: 99 99 3e cd cc cc bd 00 00 00 00 00 00 00 3f 00",
    "1072: 00 00 00 00 00 00 00 00 00 00 00 d1 16 af af",
];

#[test]
fn vector_a_walk() {
    let want: [u8; HIGH_CMD_LEN] = from_dump(A);
    let got = vector_a_cmd().encode();
    assert_eq!(got, want);
    assert_eq!(crc::datagram_crc(&got), 0x3E91_6660);
    let d = HighCmd::decode(&want).unwrap();
    assert_eq!(d.cmd, vector_a_cmd());
    assert_eq!(d.crc_form, CrcForm::Plain);
    assert_eq!(d.bms_off, 0);
}

#[test]
fn vector_b_idle() {
    let got = HighCmd::default().encode();
    assert_eq!(&got[..3], &[0xFE, 0xEF, 0xEE]);
    assert!(got[3..125].iter().all(|&b| b == 0));
    assert_eq!(&got[125..], &[0x0B, 0x0F, 0xFC, 0xD8]);
    assert_eq!(crc::datagram_crc(&got), 0xD8FC_0F0B);
}

#[test]
fn vector_c_all_fields() {
    let want: [u8; HIGH_CMD_LEN] = from_dump(C);
    let got = vector_c_cmd().encode();
    assert_eq!(got, want);
    assert_eq!(crc::datagram_crc(&got), 0x213A_E6F8);
    let d = HighCmd::decode(&want).unwrap();
    assert_eq!(d.cmd, vector_c_cmd());
}

#[test]
fn vector_d_high_state_decode() {
    let bytes: [u8; HIGH_STATE_LEN] = from_dump(D);
    let d = HighState::decode(&bytes).unwrap();
    assert_eq!(d.crc_form, CrcForm::Encrypted);
    assert_eq!(d.msg, vector_d_state());
    assert_eq!(d.msg.header.level_flag, 0xEE);
    assert_eq!(d.msg.bms.current, -2500);
    assert_eq!(d.msg.imu.accelerometer[2], 9.81);
}

#[test]
fn vector_d_high_state_encode_both_forms() {
    let want: [u8; HIGH_STATE_LEN] = from_dump(D);
    let s = vector_d_state();
    assert_eq!(s.encode(CrcForm::Encrypted), want);
    assert_eq!(
        CrcForm::sdk_for_level(s.header.level_flag),
        CrcForm::Encrypted
    );
    assert_eq!(crc::datagram_crc(&want), 0x42DC_6871);
    assert_eq!(crc::encrypt(0x42DC_6871), 0xAFAF_16D1);
    let plain = s.encode(CrcForm::Plain);
    assert_eq!(&plain[1083..], &0x42DC_6871u32.to_le_bytes());
    assert_eq!(plain[..1083], want[..1083]);
    let d = HighState::decode(&plain).unwrap();
    assert_eq!(d.crc_form, CrcForm::Plain);
    assert_eq!(d.msg, s);
}

#[test]
fn vector_e_crc_values() {
    let cases: [(&[u8], u32, u32); 4] = [
        (b"12345678", 0xFEFC_54F9, 0x2713_36ED),
        (&[1, 2, 3, 4], 0x1DAB_E74F, 0x91F0_615E),
        (&[0; 124], 0xCF8F_1457, 0x8922_45AD),
        (&[0; 1080], 0x3685_7082, 0x5CDB_4FC9),
    ];
    for (data, plain, enc) in cases {
        assert_eq!(crc::crc32_bitwise(data), plain, "bitwise {data:02x?}");
        assert_eq!(crc::crc32(data), plain, "table {data:02x?}");
        assert_eq!(crc::encrypt(plain), enc);
        assert_eq!(crc::decrypt(enc), plain);
    }
}

#[test]
fn acceptance_rules() {
    let good: [u8; HIGH_STATE_LEN] = from_dump(D);

    let mut flipped = good;
    flipped[500] ^= 0x10;
    assert!(matches!(
        HighState::decode(&flipped),
        Err(DecodeError::BadCrc {
            stored: 0xAFAF_16D1,
            ..
        })
    ));

    let mut bad_crc = good;
    bad_crc[1086] ^= 1;
    assert!(matches!(
        HighState::decode(&bad_crc),
        Err(DecodeError::BadCrc { .. })
    ));

    let mut head = good;
    head[1] = 0xEE;
    assert_eq!(
        HighState::decode(&head),
        Err(DecodeError::BadHead([0xFE, 0xEE]))
    );

    // Bytes 1080..1082 are outside the CRC: a corrupt reserve still passes (as in the SDK).
    let mut unprotected = good;
    unprotected[1080..1083].copy_from_slice(&[1, 2, 3]);
    let d = HighState::decode(&unprotected).unwrap();
    assert_eq!(d.msg.reserve, 0x0302_0100);

    let cmd = HighCmd::default().encode();
    assert_eq!(
        HighState::decode(&cmd),
        Err(DecodeError::Short {
            len: 129,
            expected: 1087
        })
    );
    let mut long = good.to_vec();
    long.push(0);
    assert_eq!(
        HighState::decode(&long),
        Err(DecodeError::Long {
            len: 1088,
            expected: 1087
        })
    );
    assert_eq!(
        HighCmd::decode(&[]),
        Err(DecodeError::Short {
            len: 0,
            expected: 129
        })
    );
}

#[test]
fn high_cmd_byte_124_is_unprotected_and_encrypted_form_accepted() {
    let mut b = vector_a_cmd().encode();
    b[124] = 0x77;
    assert_eq!(HighCmd::decode(&b).unwrap().cmd.reserve, 0x7700_0000);
    let enc = vector_a_cmd().encode_with(CrcForm::Encrypted);
    assert_eq!(&enc[125..], &crc::encrypt(0x3E91_6660).to_le_bytes());
    assert_eq!(HighCmd::decode(&enc).unwrap().crc_form, CrcForm::Encrypted);
}

#[test]
fn bms_off_is_reported_by_the_decoder_but_never_encoded() {
    let mut b = HighCmd::default().encode();
    b[65] = 0xA5;
    let crc = crc::datagram_crc(&b);
    b[125..].copy_from_slice(&crc.to_le_bytes());
    let d = HighCmd::decode(&b).unwrap();
    assert_eq!(d.bms_off, 0xA5);
    // Re-encoding what was decoded cannot carry the battery-off byte along.
    assert_eq!(d.cmd.encode()[65], 0);
}

#[test]
fn motor_states_at_38_byte_stride() {
    let mut s = HighState::default();
    for (i, m) in s.motor_state.iter_mut().enumerate() {
        m.mode = 0x0A;
        m.q = i as f32;
        m.temperature = i as i8;
        m.reserve = [i as u32, 0];
    }
    let b = s.encode(CrcForm::Plain);
    for i in 0..20 {
        let at = 75 + 38 * i;
        assert_eq!(b[at], 0x0A);
        assert_eq!(&b[at + 1..at + 5], &(i as f32).to_le_bytes());
        assert_eq!(b[at + 29], i as u8);
        assert_eq!(&b[at + 30..at + 34], &(i as u32).to_le_bytes());
    }
    assert_eq!(HighState::decode(&b).unwrap().msg, s);
}

#[test]
fn remote_view_from_state() {
    let mut remote = [0u8; 40];
    remote[2] = 0b0010_0000; // L2
    remote[3] = 0b0000_0010; // B
    remote[12..16].copy_from_slice(&0.25f32.to_le_bytes()); // ry
    let s = HighState {
        wireless_remote: remote,
        ..HighState::default()
    };
    let b = s.encode(CrcForm::Plain);
    assert_eq!(b[1039 + 2], 0b0010_0000);
    let r = HighState::decode(&b).unwrap().msg.remote();
    assert!(r.buttons.l2() && r.buttons.b() && !r.buttons.a());
    assert_eq!(r.ry, 0.25);
}
