//! HighCmd, 129 bytes, PC → robot (§4).

use super::wire::{get, put};
use super::{check_frame, seal, CrcForm, DecodeError, DecodedCmd, Header, LEVEL_HIGH};

/// Datagram length.
pub const HIGH_CMD_LEN: usize = 129;

const MODE: usize = 22;
const GAIT_TYPE: usize = 23;
const SPEED_LEVEL: usize = 24;
const FOOT_RAISE_HEIGHT: usize = 25;
const BODY_HEIGHT: usize = 29;
const POSITION: usize = 33;
const EULER: usize = 41;
const VELOCITY: usize = 53;
const YAW_SPEED: usize = 61;
const BMS_OFF: usize = 65;
const BMS_RESERVE: usize = 66;
const LED: usize = 69;
const WIRELESS_REMOTE: usize = 81;
const RESERVE: usize = 121;
const CRC: usize = 125;
const _: () = assert!(CRC + 4 == HIGH_CMD_LEN);

/// A high-level command. There is deliberately no `bms.off` field: the encoder always
/// writes 0 there, so the battery-off value cannot be sent by any caller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HighCmd {
    pub header: Header,
    pub mode: u8,
    pub gait_type: u8,
    pub speed_level: u8,
    /// m, delta to the default 0.09 m.
    pub foot_raise_height: f32,
    /// m, delta to the default 0.31 m.
    pub body_height: f32,
    pub position: [f32; 2],
    /// rad: roll, pitch, yaw (mode 1).
    pub euler: [f32; 3],
    /// m/s: forward, sideways in the body frame (mode 2).
    pub velocity: [f32; 2],
    /// rad/s (mode 2).
    pub yaw_speed: f32,
    pub bms_reserve: [u8; 3],
    pub led: [u8; 12],
    pub wireless_remote: [u8; 40],
    pub reserve: u32,
}

impl Default for HighCmd {
    /// What the SDK's `InitCmdData` produces: levelFlag 0xEE, everything else 0.
    fn default() -> Self {
        HighCmd::with_level(LEVEL_HIGH)
    }
}

impl HighCmd {
    /// All-zero command with a configurable levelFlag (0xEE normally; some Go1 firmware
    /// reportedly wants 0x00).
    pub const fn with_level(level_flag: u8) -> Self {
        HighCmd {
            header: Header::with_level(level_flag),
            mode: 0,
            gait_type: 0,
            speed_level: 0,
            foot_raise_height: 0.0,
            body_height: 0.0,
            position: [0.0; 2],
            euler: [0.0; 3],
            velocity: [0.0; 2],
            yaw_speed: 0.0,
            bms_reserve: [0; 3],
            led: [0; 12],
            wireless_remote: [0; 40],
            reserve: 0,
        }
    }

    /// Encodes like the SDK: head FE EF, plain CRC of bytes 0..123 at 125.
    pub fn encode(&self) -> [u8; HIGH_CMD_LEN] {
        self.encode_with(CrcForm::Plain)
    }

    /// Encodes with a chosen CRC form (the stock SDK robot side wants encrypted).
    pub fn encode_with(&self, form: CrcForm) -> [u8; HIGH_CMD_LEN] {
        let mut b = [0u8; HIGH_CMD_LEN];
        self.header.write(&mut b);
        put(&mut b, MODE, self.mode);
        put(&mut b, GAIT_TYPE, self.gait_type);
        put(&mut b, SPEED_LEVEL, self.speed_level);
        put(&mut b, FOOT_RAISE_HEIGHT, self.foot_raise_height);
        put(&mut b, BODY_HEIGHT, self.body_height);
        put(&mut b, POSITION, self.position);
        put(&mut b, EULER, self.euler);
        put(&mut b, VELOCITY, self.velocity);
        put(&mut b, YAW_SPEED, self.yaw_speed);
        // Structural guarantee: bms.off is never taken from the caller.
        put(&mut b, BMS_OFF, 0u8);
        put(&mut b, BMS_RESERVE, self.bms_reserve);
        put(&mut b, LED, self.led);
        put(&mut b, WIRELESS_REMOTE, self.wireless_remote);
        put(&mut b, RESERVE, self.reserve);
        seal(&mut b, form);
        b
    }

    /// Decodes a received command (robot emulator side). Accepts either CRC form.
    pub fn decode(bytes: &[u8]) -> Result<DecodedCmd<HighCmd>, DecodeError> {
        let (b, crc_form) = check_frame::<HIGH_CMD_LEN>(bytes)?;
        let cmd = HighCmd {
            header: Header::read(b),
            mode: get(b, MODE),
            gait_type: get(b, GAIT_TYPE),
            speed_level: get(b, SPEED_LEVEL),
            foot_raise_height: get(b, FOOT_RAISE_HEIGHT),
            body_height: get(b, BODY_HEIGHT),
            position: get(b, POSITION),
            euler: get(b, EULER),
            velocity: get(b, VELOCITY),
            yaw_speed: get(b, YAW_SPEED),
            bms_reserve: get(b, BMS_RESERVE),
            led: get(b, LED),
            wireless_remote: get(b, WIRELESS_REMOTE),
            reserve: get(b, RESERVE),
        };
        Ok(DecodedCmd {
            cmd,
            bms_off: get(b, BMS_OFF),
            crc_form,
        })
    }
}
