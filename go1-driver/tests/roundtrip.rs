//! Property tests: encode/decode round trips over every bit pattern of every field, and
//! decoders never panic on arbitrary bytes.

use mfnp_go1_driver::protocol::{
    crc, CrcForm, Header, HighCmd, HighState, LowCmd, LowState, HIGH_CMD_LEN, HIGH_STATE_LEN,
    LOW_CMD_LEN, LOW_STATE_LEN,
};
use proptest::prelude::*;

/// Any f32 bit pattern, NaNs and infinities included (the codec must carry them exactly).
fn any_f32() -> impl Strategy<Value = f32> {
    any::<u32>().prop_map(f32::from_bits)
}

fn form() -> impl Strategy<Value = CrcForm> {
    prop_oneof![Just(CrcForm::Plain), Just(CrcForm::Encrypted)]
}

fn header() -> impl Strategy<Value = Header> {
    (
        any::<u8>(),
        any::<u8>(),
        any::<[u32; 2]>(),
        any::<[u32; 2]>(),
        any::<u16>(),
    )
        .prop_map(
            |(level_flag, frame_reserve, sn, version, band_width)| Header {
                level_flag,
                frame_reserve,
                sn,
                version,
                band_width,
            },
        )
}

fn high_cmd() -> impl Strategy<Value = HighCmd> {
    (
        header(),
        any::<[u8; 3]>(),
        prop::array::uniform8(any_f32()),
        prop::array::uniform3(any::<u8>()),
        prop::array::uniform12(any::<u8>()),
        prop::collection::vec(any::<u8>(), 40),
        any::<u32>(),
    )
        .prop_map(|(header, mgs, f, bms_reserve, led, remote, reserve)| {
            let mut c = HighCmd::with_level(0);
            c.header = header;
            [c.mode, c.gait_type, c.speed_level] = mgs;
            c.foot_raise_height = f[0];
            c.body_height = f[1];
            c.position = [f[2], f[3]];
            c.euler = [f[4], f[5], f[6]];
            c.velocity = [f[7], f[0]];
            c.yaw_speed = f[1];
            c.bms_reserve = bms_reserve;
            c.led = led;
            c.wireless_remote.copy_from_slice(&remote);
            c.reserve = reserve;
            c
        })
}

/// Random bytes with a valid head and CRC, so decoding reaches every field.
fn valid_frame(len: usize) -> impl Strategy<Value = (Vec<u8>, CrcForm)> {
    (prop::collection::vec(any::<u8>(), len), form()).prop_map(move |(mut b, f)| {
        b[0] = 0xFE;
        b[1] = 0xEF;
        let c = crc::datagram_crc(&b);
        let stored = match f {
            CrcForm::Plain => c,
            CrcForm::Encrypted => crc::encrypt(c),
        };
        b[len - 4..].copy_from_slice(&stored.to_le_bytes());
        (b, f)
    })
}

proptest! {
    #[test]
    fn high_cmd_round_trip(c in high_cmd(), f in form()) {
        let b = c.encode_with(f);
        prop_assert_eq!(b[65], 0, "bms.off must always be 0");
        let d = HighCmd::decode(&b).unwrap();
        prop_assert_eq!(d.bms_off, 0);
        prop_assert_eq!(d.crc_form, f);
        // Bytes compare NaN payloads exactly, where PartialEq on floats would not.
        prop_assert_eq!(d.cmd.encode_with(f), b);
    }

    #[test]
    fn high_cmd_bytes_round_trip((b, f) in valid_frame(HIGH_CMD_LEN)) {
        let d = HighCmd::decode(&b).unwrap();
        prop_assert_eq!(d.crc_form, f);
        let mut want = b.clone();
        want[65] = 0; // the only byte the encoder refuses to reproduce
        let c = crc::datagram_crc(&want);
        let stored = if f == CrcForm::Plain { c } else { crc::encrypt(c) };
        want[HIGH_CMD_LEN - 4..].copy_from_slice(&stored.to_le_bytes());
        prop_assert_eq!(d.cmd.encode_with(f).to_vec(), want);
    }

    #[test]
    fn high_state_bytes_round_trip((b, f) in valid_frame(HIGH_STATE_LEN)) {
        let d = HighState::decode(&b).unwrap();
        prop_assert_eq!(d.crc_form, f);
        prop_assert_eq!(d.msg.encode(f).to_vec(), b);
    }

    #[test]
    fn low_cmd_bytes_round_trip((b, f) in valid_frame(LOW_CMD_LEN)) {
        let d = LowCmd::decode(&b).unwrap();
        prop_assert_eq!(d.crc_form, f);
        let mut re = d.cmd.encode().to_vec();
        prop_assert_eq!(re[562], 0);
        re[562] = b[562];
        prop_assert_eq!(&re[..LOW_CMD_LEN - 4], &b[..LOW_CMD_LEN - 4]);
    }

    #[test]
    fn low_state_bytes_round_trip((b, f) in valid_frame(LOW_STATE_LEN)) {
        let d = LowState::decode(&b).unwrap();
        prop_assert_eq!(d.crc_form, f);
        prop_assert_eq!(d.msg.encode(f).to_vec(), b);
    }

    #[test]
    fn finite_high_state_fields_compare_equal(
        f in prop::array::uniform32(-1.0e6f32..1.0e6),
        i in any::<[i16; 8]>(),
        fm in form(),
    ) {
        let mut s = HighState::default();
        s.imu.quaternion = [f[0], f[1], f[2], f[3]];
        s.imu.gyroscope = [f[4], f[5], f[6]];
        s.motor_state[19].tau_est = f[7];
        s.position = [f[8], f[9], f[10]];
        s.velocity = [f[11], f[12], f[13]];
        s.foot_position_2_body[3] = [f[14], f[15], f[16]];
        s.foot_speed_2_body[0] = [f[17], f[18], f[19]];
        s.range_obstacle = [f[20], f[21], f[22], f[23]];
        s.foot_force = [i[0], i[1], i[2], i[3]];
        s.foot_force_est = [i[4], i[5], i[6], i[7]];
        s.bms.current = i32::from(i[0]) * 1000;
        let d = HighState::decode(&s.encode(fm)).unwrap();
        prop_assert_eq!(d.msg, s);
    }

    #[test]
    fn decoders_never_panic(b in prop::collection::vec(any::<u8>(), 0..1200)) {
        let _ = HighCmd::decode(&b);
        let _ = HighState::decode(&b);
        let _ = LowCmd::decode(&b);
        let _ = LowState::decode(&b);
    }

    #[test]
    fn decoders_never_panic_at_exact_lengths(
        len in prop::sample::select(vec![
            HIGH_CMD_LEN, HIGH_STATE_LEN, LOW_CMD_LEN, LOW_STATE_LEN,
        ]),
        seed in prop::collection::vec(any::<u8>(), 1200),
        head in any::<bool>(),
    ) {
        let mut b = seed[..len].to_vec();
        if head {
            b[0] = 0xFE;
            b[1] = 0xEF;
        }
        // Random CRC: almost always rejected, but it must be an Err, never a panic.
        let _ = HighCmd::decode(&b);
        let _ = HighState::decode(&b);
        let _ = LowCmd::decode(&b);
        let _ = LowState::decode(&b);
    }

    #[test]
    fn table_crc_equals_bitwise(b in prop::collection::vec(any::<u8>(), 0..1100)) {
        prop_assert_eq!(crc::crc32(&b), crc::crc32_bitwise(&b));
    }

    #[test]
    fn single_bit_flip_in_covered_range_is_rejected(
        (b, _f) in valid_frame(HIGH_STATE_LEN),
        bit in 16usize..(1080 * 8),
    ) {
        let mut x = b;
        x[bit / 8] ^= 1 << (bit % 8);
        prop_assert!(HighState::decode(&x).is_err());
    }
}
