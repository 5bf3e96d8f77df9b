//! HighState::decode on arbitrary bytes. Accepted datagrams must be exactly 1087 bytes and
//! re-encode (with the CRC form the decoder reported) to the very same bytes.
#![no_main]

use libfuzzer_sys::fuzz_target;
use mfnp_go1_driver::protocol::{HighState, HIGH_STATE_LEN};
use mfnp_go1_driver_fuzz::{check_acceptance, check_rejection, resealed, wrong_length_neighbours};

/// Returns whether `data` was accepted.
fn check(data: &[u8]) -> bool {
    match HighState::decode(data) {
        Ok(d) => {
            check_acceptance(data, HIGH_STATE_LEN, d.crc_form);
            let again = d.msg.encode(d.crc_form);
            assert_eq!(
                &again[..],
                data,
                "HighState decode/encode is not a byte round trip"
            );
            for wrong in wrong_length_neighbours(data) {
                match HighState::decode(&wrong) {
                    Ok(_) => panic!("accepted a {}-byte HighState", wrong.len()),
                    Err(e) => check_rejection(&wrong, HIGH_STATE_LEN, e),
                }
            }
            true
        }
        Err(e) => {
            check_rejection(data, HIGH_STATE_LEN, e);
            false
        }
    }
}

fuzz_target!(|data: &[u8]| {
    check(data);
    if let Some((frame, form)) = resealed(data, HIGH_STATE_LEN) {
        assert!(check(&frame), "a correctly sealed HighState was rejected");
        assert_eq!(HighState::decode(&frame).map(|d| d.crc_form), Ok(form));
    }
});
