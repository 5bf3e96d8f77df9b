//! Checks shared by the fuzz targets. Everything here re-derives the frame rules of
//! `mfnp_go1_driver::protocol` (length, head, CRC in either form) independently of the
//! decoder, so a target can tell a wrong verdict from a right one, not only a panic.

use mfnp_go1_driver::protocol::{crc, CrcForm, DecodeError, HEAD};

/// The CRC word stored in the last four bytes.
fn stored_crc(frame: &[u8]) -> u32 {
    let at = frame.len() - 4;
    u32::from_le_bytes([frame[at], frame[at + 1], frame[at + 2], frame[at + 3]])
}

/// Asserts that `err` is the right reason for rejecting `data` as an `n`-byte datagram.
pub fn check_rejection(data: &[u8], n: usize, err: DecodeError) {
    match err {
        DecodeError::Short { len, expected } => {
            assert_eq!((len, expected), (data.len(), n));
            assert!(len < n);
        }
        DecodeError::Long { len, expected } => {
            assert_eq!((len, expected), (data.len(), n));
            assert!(len > n);
        }
        DecodeError::BadHead(head) => {
            assert_eq!(data.len(), n);
            assert_eq!(head, [data[0], data[1]]);
            assert_ne!(head, HEAD);
        }
        DecodeError::BadCrc { stored, computed } => {
            assert_eq!(data.len(), n);
            assert_eq!(&data[..2], &HEAD);
            assert_eq!(stored, stored_crc(data));
            assert_eq!(computed, crc::datagram_crc(data));
            assert!(stored != computed && stored != crc::encrypt(computed));
        }
    }
}

/// Asserts the verdict on an accepted `data`: only an exact `n`-byte datagram with the right
/// head and a CRC in the reported form may be accepted.
pub fn check_acceptance(data: &[u8], n: usize, form: CrcForm) {
    assert_eq!(data.len(), n, "accepted a datagram of the wrong length");
    assert_eq!(&data[..2], &HEAD);
    let computed = crc::datagram_crc(data);
    let stored = stored_crc(data);
    match form {
        CrcForm::Plain => assert_eq!(stored, computed),
        // Plain is checked first, so "encrypted" also means "not plain".
        CrcForm::Encrypted => {
            assert_eq!(stored, crc::encrypt(computed));
            assert_ne!(stored, computed);
        }
    }
}

/// The accepted `data` with one byte dropped and with one byte added, both of which the
/// decoder must refuse for their length alone.
pub fn wrong_length_neighbours(data: &[u8]) -> [Vec<u8>; 2] {
    let shorter = data[..data.len() - 1].to_vec();
    let mut longer = data.to_vec();
    longer.push(data[0]);
    [shorter, longer]
}

/// `data` turned into a datagram that must be accepted: head set, CRC recomputed in a form
/// chosen by the input. `None` unless `data` is exactly `n` bytes long. This lets the fuzzer
/// reach the field decoding without having to solve the CRC.
pub fn resealed(data: &[u8], n: usize) -> Option<(Vec<u8>, CrcForm)> {
    if data.len() != n {
        return None;
    }
    let mut b = data.to_vec();
    b[..2].copy_from_slice(&HEAD);
    let computed = crc::datagram_crc(&b);
    let form = if data[2] & 1 == 0 {
        CrcForm::Plain
    } else {
        CrcForm::Encrypted
    };
    let stored = match form {
        CrcForm::Plain => computed,
        CrcForm::Encrypted => crc::encrypt(computed),
    };
    b[n - 4..].copy_from_slice(&stored.to_le_bytes());
    // In the (rare) fixed point encrypt(c) == c the decoder rightly reports Plain.
    let seen = if stored == computed {
        CrcForm::Plain
    } else {
        form
    };
    Some((b, seen))
}
