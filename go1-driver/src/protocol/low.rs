//! Low-level datagrams (§7): LowCmd 614 B and LowState 807 B. Not used for navigation;
//! kept so the emulator and tools can speak the format. The wire form is the SDK's
//! compressed one, so some fields are scaled integers; they are stored raw here so that
//! decode/encode round-trips exactly, with helpers for physical units.

use super::high_state::Imu;
use super::wire::{get, put};
use super::{check_frame, seal, CrcForm, DecodeError, Decoded, DecodedCmd, Header, LEVEL_LOW};

/// LowCmd datagram length (the C struct is 734).
pub const LOW_CMD_LEN: usize = 614;
/// LowState datagram length (the C struct is 937).
pub const LOW_STATE_LEN: usize = 807;

const MOTORS: usize = 20;

const CMD_MOTOR: usize = 22;
const CMD_MOTOR_SIZE: usize = 27;
const CMD_BMS_OFF: usize = 562;
const CMD_BMS_RESERVE: usize = 563;
const CMD_REMOTE: usize = 566;
const CMD_RESERVE: usize = 606;
const CMD_CRC: usize = 610;
const _: () = assert!(CMD_MOTOR + MOTORS * CMD_MOTOR_SIZE == CMD_BMS_OFF);
const _: () = assert!(CMD_CRC + 4 == LOW_CMD_LEN);

const ST_IMU: usize = 22;
const ST_MOTOR: usize = 75;
const ST_MOTOR_SIZE: usize = 32;
const ST_BMS: usize = 715;
const ST_FOOT_FORCE: usize = 739;
const ST_FOOT_FORCE_EST: usize = 747;
const ST_TICK: usize = 755;
const ST_REMOTE: usize = 759;
const ST_RESERVE: usize = 799;
const ST_CRC: usize = 803;
const _: () = assert!(ST_MOTOR + MOTORS * ST_MOTOR_SIZE == ST_BMS);
const _: () = assert!(ST_CRC + 4 == LOW_STATE_LEN);

/// The SDK's "do not hold position" marker for `q`.
pub const POS_STOP_F: f32 = 2.146e9;
/// The SDK's "do not hold velocity" marker for `dq`.
pub const VEL_STOP_F: f32 = 16000.0;

/// One joint command (27 bytes on the wire).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorCmd {
    pub mode: u8,
    /// rad.
    pub q: f32,
    /// rad/s.
    pub dq: f32,
    /// trunc(tau · 256).
    pub tau_raw: i16,
    /// trunc(Kp · 32).
    pub kp_raw: u16,
    /// trunc(Kd · 16).
    pub kd_raw: u16,
    pub reserve: [u32; 3],
}

impl Default for MotorCmd {
    /// The SDK's `InitCmdData` value: servo mode, holding nothing.
    fn default() -> Self {
        MotorCmd {
            mode: 0x0A,
            q: POS_STOP_F,
            dq: VEL_STOP_F,
            tau_raw: 0,
            kp_raw: 0,
            kd_raw: 0,
            reserve: [0; 3],
        }
    }
}

impl MotorCmd {
    /// Sets the scaled fields from physical values, truncating like the SDK (Rust's
    /// float→int casts saturate and map NaN to 0).
    pub fn set_gains(&mut self, tau: f32, kp: f32, kd: f32) {
        self.tau_raw = (tau * 256.0) as i16;
        self.kp_raw = (kp * 32.0) as u16;
        self.kd_raw = (kd * 16.0) as u16;
    }
    /// N·m.
    pub fn tau(&self) -> f32 {
        f32::from(self.tau_raw) / 256.0
    }
    pub fn kp(&self) -> f32 {
        f32::from(self.kp_raw) / 32.0
    }
    pub fn kd(&self) -> f32 {
        f32::from(self.kd_raw) / 16.0
    }

    fn read(b: &[u8], at: usize) -> Self {
        MotorCmd {
            mode: get(b, at),
            q: get(b, at + 1),
            dq: get(b, at + 5),
            tau_raw: get(b, at + 9),
            kp_raw: get(b, at + 11),
            kd_raw: get(b, at + 13),
            reserve: get(b, at + 15),
        }
    }

    fn write(&self, b: &mut [u8], at: usize) {
        put(b, at, self.mode);
        put(b, at + 1, self.q);
        put(b, at + 5, self.dq);
        put(b, at + 9, self.tau_raw);
        put(b, at + 11, self.kp_raw);
        put(b, at + 13, self.kd_raw);
        put(b, at + 15, self.reserve);
    }
}

/// Low-level command. As with HighCmd, `bms.off` is not a field: it is always sent as 0.
#[derive(Debug, Clone, PartialEq)]
pub struct LowCmd {
    pub header: Header,
    pub motor_cmd: [MotorCmd; MOTORS],
    pub bms_reserve: [u8; 3],
    pub wireless_remote: [u8; 40],
    pub reserve: u32,
}

impl Default for LowCmd {
    /// The SDK's `InitCmdData`: levelFlag 0xFF, every motor holding nothing.
    fn default() -> Self {
        LowCmd {
            header: Header::with_level(LEVEL_LOW),
            motor_cmd: [MotorCmd::default(); MOTORS],
            bms_reserve: [0; 3],
            wireless_remote: [0; 40],
            reserve: 0,
        }
    }
}

impl LowCmd {
    /// Encodes with the plain CRC, as the SDK does.
    pub fn encode(&self) -> [u8; LOW_CMD_LEN] {
        let mut b = [0u8; LOW_CMD_LEN];
        self.header.write(&mut b);
        for (i, m) in self.motor_cmd.iter().enumerate() {
            m.write(&mut b, CMD_MOTOR + i * CMD_MOTOR_SIZE);
        }
        put(&mut b, CMD_BMS_OFF, 0u8);
        put(&mut b, CMD_BMS_RESERVE, self.bms_reserve);
        put(&mut b, CMD_REMOTE, self.wireless_remote);
        put(&mut b, CMD_RESERVE, self.reserve);
        seal(&mut b, CrcForm::Plain);
        b
    }

    pub fn decode(bytes: &[u8]) -> Result<DecodedCmd<LowCmd>, DecodeError> {
        let (b, crc_form) = check_frame::<LOW_CMD_LEN>(bytes)?;
        let cmd = LowCmd {
            header: Header::read(b),
            motor_cmd: core::array::from_fn(|i| MotorCmd::read(b, CMD_MOTOR + i * CMD_MOTOR_SIZE)),
            bms_reserve: get(b, CMD_BMS_RESERVE),
            wireless_remote: get(b, CMD_REMOTE),
            reserve: get(b, CMD_RESERVE),
        };
        Ok(DecodedCmd {
            cmd,
            bms_off: get(b, CMD_BMS_OFF),
            crc_form,
        })
    }
}

/// One joint as reported in LowState (32 bytes).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LowMotorState {
    pub mode: u8,
    /// rad.
    pub q: f32,
    /// rad/s.
    pub dq: f32,
    /// As is.
    pub ddq: i16,
    /// tauEst · 256.
    pub tau_est_raw: i16,
    pub q_raw: f32,
    pub dq_raw: f32,
    pub ddq_raw: i16,
    /// °C.
    pub temperature: i8,
    pub reserve: [u32; 2],
}

impl LowMotorState {
    /// N·m.
    pub fn tau_est(&self) -> f32 {
        f32::from(self.tau_est_raw) / 256.0
    }

    fn read(b: &[u8], at: usize) -> Self {
        LowMotorState {
            mode: get(b, at),
            q: get(b, at + 1),
            dq: get(b, at + 5),
            ddq: get(b, at + 9),
            tau_est_raw: get(b, at + 11),
            q_raw: get(b, at + 13),
            dq_raw: get(b, at + 17),
            ddq_raw: get(b, at + 21),
            temperature: get(b, at + 23),
            reserve: get(b, at + 24),
        }
    }

    fn write(&self, b: &mut [u8], at: usize) {
        put(b, at, self.mode);
        put(b, at + 1, self.q);
        put(b, at + 5, self.dq);
        put(b, at + 9, self.ddq);
        put(b, at + 11, self.tau_est_raw);
        put(b, at + 13, self.q_raw);
        put(b, at + 17, self.dq_raw);
        put(b, at + 21, self.ddq_raw);
        put(b, at + 23, self.temperature);
        put(b, at + 24, self.reserve);
    }
}

/// Battery block of LowState (24 bytes; cell voltages compressed to u8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct LowBmsState {
    pub version_h: u8,
    pub version_l: u8,
    pub bms_status: u8,
    pub soc: u8,
    /// mA.
    pub current: i32,
    pub cycle: u16,
    pub bq_ntc: [i8; 2],
    pub mcu_ntc: [i8; 2],
    /// mV / 32 per cell.
    pub cell_vol_raw: [u8; 10],
}

impl LowBmsState {
    /// mV of cell `i` (0..10).
    pub fn cell_mv(&self, i: usize) -> Option<u16> {
        self.cell_vol_raw.get(i).map(|&v| u16::from(v) * 32)
    }

    fn read(b: &[u8], at: usize) -> Self {
        LowBmsState {
            version_h: get(b, at),
            version_l: get(b, at + 1),
            bms_status: get(b, at + 2),
            soc: get(b, at + 3),
            current: get(b, at + 4),
            cycle: get(b, at + 8),
            bq_ntc: get(b, at + 10),
            mcu_ntc: get(b, at + 12),
            cell_vol_raw: get(b, at + 14),
        }
    }

    fn write(&self, b: &mut [u8], at: usize) {
        put(b, at, self.version_h);
        put(b, at + 1, self.version_l);
        put(b, at + 2, self.bms_status);
        put(b, at + 3, self.soc);
        put(b, at + 4, self.current);
        put(b, at + 8, self.cycle);
        put(b, at + 10, self.bq_ntc);
        put(b, at + 12, self.mcu_ntc);
        put(b, at + 14, self.cell_vol_raw);
    }
}

/// Low-level state.
#[derive(Debug, Clone, PartialEq)]
pub struct LowState {
    pub header: Header,
    pub imu: Imu,
    pub motor_state: [LowMotorState; MOTORS],
    pub bms: LowBmsState,
    pub foot_force: [i16; 4],
    pub foot_force_est: [i16; 4],
    /// ms.
    pub tick: u32,
    pub wireless_remote: [u8; 40],
    pub reserve: u32,
}

impl Default for LowState {
    fn default() -> Self {
        LowState {
            header: Header::with_level(LEVEL_LOW),
            imu: Imu::default(),
            motor_state: [LowMotorState::default(); MOTORS],
            bms: LowBmsState::default(),
            foot_force: [0; 4],
            foot_force_est: [0; 4],
            tick: 0,
            wireless_remote: [0; 40],
            reserve: 0,
        }
    }
}

impl LowState {
    pub fn decode(bytes: &[u8]) -> Result<Decoded<LowState>, DecodeError> {
        let (b, crc_form) = check_frame::<LOW_STATE_LEN>(bytes)?;
        let msg = LowState {
            header: Header::read(b),
            imu: Imu::read(b, ST_IMU),
            motor_state: core::array::from_fn(|i| {
                LowMotorState::read(b, ST_MOTOR + i * ST_MOTOR_SIZE)
            }),
            bms: LowBmsState::read(b, ST_BMS),
            foot_force: get(b, ST_FOOT_FORCE),
            foot_force_est: get(b, ST_FOOT_FORCE_EST),
            tick: get(b, ST_TICK),
            wireless_remote: get(b, ST_REMOTE),
            reserve: get(b, ST_RESERVE),
        };
        Ok(Decoded { msg, crc_form })
    }

    /// Encodes; the SDK uses the plain form for LowState.
    pub fn encode(&self, form: CrcForm) -> [u8; LOW_STATE_LEN] {
        let mut b = [0u8; LOW_STATE_LEN];
        self.header.write(&mut b);
        self.imu.write(&mut b, ST_IMU);
        for (i, m) in self.motor_state.iter().enumerate() {
            m.write(&mut b, ST_MOTOR + i * ST_MOTOR_SIZE);
        }
        self.bms.write(&mut b, ST_BMS);
        put(&mut b, ST_FOOT_FORCE, self.foot_force);
        put(&mut b, ST_FOOT_FORCE_EST, self.foot_force_est);
        put(&mut b, ST_TICK, self.tick);
        put(&mut b, ST_REMOTE, self.wireless_remote);
        put(&mut b, ST_RESERVE, self.reserve);
        seal(&mut b, form);
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn init_cmd_holds_nothing_and_scales_truncate() {
        let mut c = LowCmd::default();
        assert_eq!(c.header.level_flag, 0xFF);
        assert!(c
            .motor_cmd
            .iter()
            .all(|m| m.mode == 0x0A && m.q == POS_STOP_F));
        c.motor_cmd[0].set_gains(1.999, 20.03, 0.5);
        assert_eq!(c.motor_cmd[0].tau_raw, 511); // trunc(511.74)
        assert_eq!(c.motor_cmd[0].kp_raw, 640);
        assert_eq!(c.motor_cmd[0].kd_raw, 8);
        let b = c.encode();
        assert_eq!(&b[22 + 9..22 + 11], &511i16.to_le_bytes());
        assert_eq!(b[CMD_BMS_OFF], 0);
        assert_eq!(LowCmd::decode(&b).unwrap().cmd, c);
    }

    #[test]
    fn low_state_offsets() {
        let mut s = LowState::default();
        s.bms.cell_vol_raw[0] = 125;
        s.tick = 0xAABBCCDD;
        s.motor_state[19].temperature = -5;
        let b = s.encode(CrcForm::Plain);
        assert_eq!(b[729], 125);
        assert_eq!(&b[755..759], &0xAABBCCDDu32.to_le_bytes());
        assert_eq!(b[75 + 19 * 32 + 23] as i8, -5);
        let d = LowState::decode(&b).unwrap();
        assert_eq!(d.crc_form, CrcForm::Plain);
        assert_eq!(d.msg.bms.cell_mv(0), Some(4000));
        assert_eq!(d.msg, s);
    }
}
