//! Codec for the Unitree Go1 UDP datagrams (legged SDK v3.5+ layout, see
//! `shared/reference/go1-udp.md`). Pure byte work: no sockets, no clocks.
//!
//! Every encoder writes head `FE EF` itself and computes the CRC; every decoder checks
//! length, head and CRC (plain or encrypted) and reports which CRC form it saw.

pub mod crc;
pub mod high_cmd;
pub mod high_state;
pub mod low;
pub mod remote;
mod wire;

pub use high_cmd::{HighCmd, HIGH_CMD_LEN};
pub use high_state::{BmsState, HighState, Imu, MotorState, HIGH_STATE_LEN};
pub use low::{LowBmsState, LowCmd, LowMotorState, LowState, MotorCmd, LOW_CMD_LEN, LOW_STATE_LEN};
pub use remote::{Buttons, Remote};

use wire::{get, put};

/// First two bytes of every datagram.
pub const HEAD: [u8; 2] = [0xFE, 0xEF];
/// levelFlag of high-level (sport mode) messages.
pub const LEVEL_HIGH: u8 = 0xEE;
/// levelFlag of low-level messages.
pub const LEVEL_LOW: u8 = 0xFF;
/// Length of the common header; the first payload field starts here.
pub const HEADER_LEN: usize = 22;

/// How the CRC in the last four bytes was (or is to be) stored.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CrcForm {
    /// The word-wise CRC as is.
    Plain,
    /// `rotr32(crc ^ 0xEDCAB9DE, 8)`.
    Encrypted,
}

impl CrcForm {
    /// The form the stock SDK expects for a given levelFlag (encrypted only for 0xEE).
    pub const fn sdk_for_level(level_flag: u8) -> Self {
        if level_flag == LEVEL_HIGH {
            CrcForm::Encrypted
        } else {
            CrcForm::Plain
        }
    }

    fn store(self, crc: u32) -> u32 {
        match self {
            CrcForm::Plain => crc,
            CrcForm::Encrypted => crc::encrypt(crc),
        }
    }
}

/// Why a datagram was rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum DecodeError {
    #[error("datagram too short: {len} bytes, expected {expected}")]
    Short { len: usize, expected: usize },
    #[error("datagram too long: {len} bytes, expected {expected}")]
    Long { len: usize, expected: usize },
    #[error("bad head {0:02x?}, expected fe ef")]
    BadHead([u8; 2]),
    #[error("bad crc: stored {stored:#010x}, computed {computed:#010x} (plain form)")]
    BadCrc { stored: u32, computed: u32 },
}

/// The 22-byte header shared by all four messages (the head bytes are implied).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Header {
    pub level_flag: u8,
    pub frame_reserve: u8,
    pub sn: [u32; 2],
    pub version: [u32; 2],
    pub band_width: u16,
}

impl Header {
    /// All-zero header with the given levelFlag, as the SDK's `InitCmdData` leaves it.
    pub const fn with_level(level_flag: u8) -> Self {
        Header {
            level_flag,
            frame_reserve: 0,
            sn: [0; 2],
            version: [0; 2],
            band_width: 0,
        }
    }

    fn read(b: &[u8]) -> Self {
        Header {
            level_flag: get(b, 2),
            frame_reserve: get(b, 3),
            sn: get(b, 4),
            version: get(b, 12),
            band_width: get(b, 20),
        }
    }

    fn write(&self, b: &mut [u8]) {
        b[..2].copy_from_slice(&HEAD);
        put(b, 2, self.level_flag);
        put(b, 3, self.frame_reserve);
        put(b, 4, self.sn);
        put(b, 12, self.version);
        put(b, 20, self.band_width);
    }
}

/// A decoded state message and the CRC form it arrived with.
#[derive(Debug, Clone, PartialEq)]
pub struct Decoded<T> {
    pub msg: T,
    pub crc_form: CrcForm,
}

/// A decoded command. `bms_off` is kept apart from the command type so that a command
/// value can never carry the battery-off byte back into an encoder.
#[derive(Debug, Clone, PartialEq)]
pub struct DecodedCmd<T> {
    pub cmd: T,
    /// The raw `bms.off` byte; 0xA5 means "switch the battery off".
    pub bms_off: u8,
    pub crc_form: CrcForm,
}

/// The `bms.off` value that powers the robot down; no encoder here can emit it.
pub const BMS_OFF_POWER_DOWN: u8 = 0xA5;

/// Checks length, head and CRC; returns the fixed-size view and the CRC form seen.
fn check_frame<const N: usize>(bytes: &[u8]) -> Result<(&[u8; N], CrcForm), DecodeError> {
    let buf: &[u8; N] = match bytes.len() {
        len if len < N => return Err(DecodeError::Short { len, expected: N }),
        len if len > N => return Err(DecodeError::Long { len, expected: N }),
        // Length is exactly N here, so the conversion cannot fail.
        _ => bytes.try_into().map_err(|_| DecodeError::Short {
            len: bytes.len(),
            expected: N,
        })?,
    };
    if buf[..2] != HEAD {
        return Err(DecodeError::BadHead([buf[0], buf[1]]));
    }
    let stored: u32 = get(buf, N - 4);
    let computed = crc::datagram_crc(buf);
    if stored == computed {
        Ok((buf, CrcForm::Plain))
    } else if stored == crc::encrypt(computed) {
        Ok((buf, CrcForm::Encrypted))
    } else {
        Err(DecodeError::BadCrc { stored, computed })
    }
}

/// Computes the CRC over the covered words and stores it in the last four bytes.
fn seal(buf: &mut [u8], form: CrcForm) {
    let at = buf.len() - 4;
    let crc = crc::datagram_crc(buf);
    put(buf, at, form.store(crc));
}
