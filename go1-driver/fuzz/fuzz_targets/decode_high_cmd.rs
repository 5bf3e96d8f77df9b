//! HighCmd::decode on arbitrary bytes. Whatever arrives, a decoded command must never carry
//! the battery-off byte back out: the re-encoded command has bms.off (byte 65) == 0, and
//! otherwise equals the input.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mfnp_go1_driver::protocol::{CrcForm, HighCmd, HIGH_CMD_LEN};
use mfnp_go1_driver_fuzz::{check_acceptance, check_rejection, resealed, wrong_length_neighbours};

/// Offset of `bms.off` in a HighCmd datagram.
const BMS_OFF: usize = 65;
/// Offset of the CRC word.
const CRC: usize = HIGH_CMD_LEN - 4;

fn check(data: &[u8]) -> bool {
    match HighCmd::decode(data) {
        Ok(d) => {
            check_acceptance(data, HIGH_CMD_LEN, d.crc_form);
            assert_eq!(d.bms_off, data[BMS_OFF]);
            let again = d.cmd.encode_with(d.crc_form);
            assert_eq!(again[BMS_OFF], 0, "bms.off passed through the codec");
            for form in [CrcForm::Plain, CrcForm::Encrypted] {
                assert_eq!(d.cmd.encode_with(form)[BMS_OFF], 0);
            }
            assert_eq!(d.cmd.encode()[BMS_OFF], 0);
            // Every other field is carried over unchanged.
            assert_eq!(again[..BMS_OFF], data[..BMS_OFF]);
            assert_eq!(again[BMS_OFF + 1..CRC], data[BMS_OFF + 1..CRC]);
            if data[BMS_OFF] == 0 {
                assert_eq!(
                    &again[..],
                    data,
                    "HighCmd decode/encode is not a byte round trip"
                );
            }
            let back = HighCmd::decode(&again).expect("re-encoded HighCmd rejected");
            assert_eq!(back.bms_off, 0);
            for wrong in wrong_length_neighbours(data) {
                match HighCmd::decode(&wrong) {
                    Ok(_) => panic!("accepted a {}-byte HighCmd", wrong.len()),
                    Err(e) => check_rejection(&wrong, HIGH_CMD_LEN, e),
                }
            }
            true
        }
        Err(e) => {
            check_rejection(data, HIGH_CMD_LEN, e);
            false
        }
    }
}

fuzz_target!(|data: &[u8]| {
    check(data);
    if let Some((frame, form)) = resealed(data, HIGH_CMD_LEN) {
        assert!(check(&frame), "a correctly sealed HighCmd was rejected");
        assert_eq!(HighCmd::decode(&frame).map(|d| d.crc_form), Ok(form));
    }
});
