//! LowState::decode and LowCmd::decode on the same arbitrary bytes: the same frame rules as
//! the high-level messages; LowState round-trips byte for byte, LowCmd never re-emits bms.off.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mfnp_go1_driver::protocol::{LowCmd, LowState, LOW_CMD_LEN, LOW_STATE_LEN};
use mfnp_go1_driver_fuzz::{check_acceptance, check_rejection, resealed, wrong_length_neighbours};

/// Offset of `bms.off` in a LowCmd datagram.
const CMD_BMS_OFF: usize = 562;

fn check_state(data: &[u8]) -> bool {
    match LowState::decode(data) {
        Ok(d) => {
            check_acceptance(data, LOW_STATE_LEN, d.crc_form);
            assert_eq!(
                &d.msg.encode(d.crc_form)[..],
                data,
                "LowState is not a byte round trip"
            );
            for wrong in wrong_length_neighbours(data) {
                assert!(
                    LowState::decode(&wrong).is_err(),
                    "accepted a {}-byte LowState",
                    wrong.len()
                );
            }
            true
        }
        Err(e) => {
            check_rejection(data, LOW_STATE_LEN, e);
            false
        }
    }
}

fn check_cmd(data: &[u8]) -> bool {
    match LowCmd::decode(data) {
        Ok(d) => {
            check_acceptance(data, LOW_CMD_LEN, d.crc_form);
            assert_eq!(d.bms_off, data[CMD_BMS_OFF]);
            // LowCmd has only the plain encoder, so compare everything but bms.off and the CRC.
            let again = d.cmd.encode();
            assert_eq!(again[CMD_BMS_OFF], 0, "bms.off passed through the codec");
            assert_eq!(again[..CMD_BMS_OFF], data[..CMD_BMS_OFF]);
            assert_eq!(
                again[CMD_BMS_OFF + 1..LOW_CMD_LEN - 4],
                data[CMD_BMS_OFF + 1..LOW_CMD_LEN - 4]
            );
            for wrong in wrong_length_neighbours(data) {
                assert!(
                    LowCmd::decode(&wrong).is_err(),
                    "accepted a {}-byte LowCmd",
                    wrong.len()
                );
            }
            true
        }
        Err(e) => {
            check_rejection(data, LOW_CMD_LEN, e);
            false
        }
    }
}

fuzz_target!(|data: &[u8]| {
    check_state(data);
    check_cmd(data);
    if let Some((frame, _)) = resealed(data, LOW_STATE_LEN) {
        assert!(
            check_state(&frame),
            "a correctly sealed LowState was rejected"
        );
    }
    if let Some((frame, _)) = resealed(data, LOW_CMD_LEN) {
        assert!(check_cmd(&frame), "a correctly sealed LowCmd was rejected");
    }
});
