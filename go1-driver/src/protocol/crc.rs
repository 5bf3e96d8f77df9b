//! The SDK's "crc32": CRC-32/MPEG-2 fed one little-endian u32 word at a time, MSB first,
//! plus the obfuscated ("encrypted") form some HighState datagrams carry (§3).

/// Generator polynomial, not reflected.
pub const POLY: u32 = 0x04C1_1DB7;
/// Initial register; there is no final XOR.
pub const INIT: u32 = 0xFFFF_FFFF;
/// XOR key of the encrypted form.
const KEY: u32 = 0xEDCA_B9DE;

/// Reference implementation: the SDK's bit loop over whole 32-bit words.
///
/// Trailing bytes that do not fill a word are ignored, as in the SDK (it is always
/// called with a word count).
pub fn crc32_bitwise(data: &[u8]) -> u32 {
    let mut crc = INIT;
    for chunk in data.chunks_exact(4) {
        let word = u32::from_le_bytes([chunk[0], chunk[1], chunk[2], chunk[3]]);
        for bit in (0..32).rev() {
            let top = crc >> 31;
            crc <<= 1;
            if (top ^ ((word >> bit) & 1)) != 0 {
                crc ^= POLY;
            }
        }
    }
    crc
}

/// `TABLES[k][b]` = byte `b` advanced through `8·(k+1)` zero bits, so one word is four
/// look-ups ("slice-by-4"); equal to [`crc32_bitwise`] (tested).
static TABLES: [[u32; 256]; 4] = make_tables();

const fn make_tables() -> [[u32; 256]; 4] {
    let mut t = [[0u32; 256]; 4];
    let mut b = 0;
    while b < 256 {
        let mut crc = (b as u32) << 24;
        let mut i = 0;
        while i < 8 {
            crc = if crc & 0x8000_0000 != 0 {
                (crc << 1) ^ POLY
            } else {
                crc << 1
            };
            i += 1;
        }
        t[0][b] = crc;
        b += 1;
    }
    let mut k = 1;
    while k < 4 {
        let mut b = 0;
        while b < 256 {
            let prev = t[k - 1][b];
            t[k][b] = (prev << 8) ^ t[0][(prev >> 24) as usize];
            b += 1;
        }
        k += 1;
    }
    t
}

/// Table-driven word-wise CRC, same result as [`crc32_bitwise`].
pub fn crc32(data: &[u8]) -> u32 {
    let mut crc = INIT;
    for chunk in data.chunks_exact(4) {
        let x = crc ^ u32::from_le_bytes([chunk[0], chunk[1], chunk[2], chunk[3]]);
        crc = TABLES[3][(x >> 24) as usize]
            ^ TABLES[2][((x >> 16) & 0xFF) as usize]
            ^ TABLES[1][((x >> 8) & 0xFF) as usize]
            ^ TABLES[0][(x & 0xFF) as usize];
    }
    crc
}

/// Plain CRC → the value stored in encrypted form.
pub const fn encrypt(crc: u32) -> u32 {
    (crc ^ KEY).rotate_right(8)
}

/// Stored encrypted value → the plain CRC.
pub const fn decrypt(stored: u32) -> u32 {
    stored.rotate_left(8) ^ KEY
}

/// Number of bytes a datagram's CRC covers: `(len >> 2) - 1` words from offset 0.
pub const fn covered_len(datagram_len: usize) -> usize {
    ((datagram_len >> 2) - 1) * 4
}

/// Plain CRC of a whole datagram, computed over the covered words only.
pub fn datagram_crc(datagram: &[u8]) -> u32 {
    crc32(&datagram[..covered_len(datagram.len())])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_matches_bitwise_on_patterns() {
        let data: Vec<u8> = (0..1087u32)
            .map(|i| (i.wrapping_mul(131) ^ 0x5A) as u8)
            .collect();
        for len in [0, 3, 4, 8, 124, 1080, 1087] {
            assert_eq!(
                crc32(&data[..len]),
                crc32_bitwise(&data[..len]),
                "len {len}"
            );
        }
    }

    #[test]
    fn encrypt_decrypt_inverse() {
        for x in [0, 1, 0xDEAD_BEEF, u32::MAX, KEY] {
            assert_eq!(decrypt(encrypt(x)), x);
        }
    }

    #[test]
    fn coverage_matches_reference_table() {
        assert_eq!(covered_len(129), 124);
        assert_eq!(covered_len(1087), 1080);
        assert_eq!(covered_len(614), 608);
        assert_eq!(covered_len(807), 800);
    }
}
