//! HighState, 1087 bytes, robot → PC (§5).

use super::remote::Remote;
use super::wire::{get, put};
use super::{check_frame, seal, CrcForm, DecodeError, Decoded, Header, LEVEL_HIGH};

/// Datagram length.
pub const HIGH_STATE_LEN: usize = 1087;

const IMU: usize = 22;
const MOTOR_STATE: usize = 75;
const MOTOR_STATE_SIZE: usize = 38;
const MOTORS: usize = 20;
const BMS: usize = 835;
const FOOT_FORCE: usize = 869;
const FOOT_FORCE_EST: usize = 877;
const MODE: usize = 885;
const PROGRESS: usize = 886;
const GAIT_TYPE: usize = 890;
const FOOT_RAISE_HEIGHT: usize = 891;
const POSITION: usize = 895;
const BODY_HEIGHT: usize = 907;
const VELOCITY: usize = 911;
const YAW_SPEED: usize = 923;
const RANGE_OBSTACLE: usize = 927;
const FOOT_POSITION_2_BODY: usize = 943;
const FOOT_SPEED_2_BODY: usize = 991;
const WIRELESS_REMOTE: usize = 1039;
const RESERVE: usize = 1079;
const CRC: usize = 1083;
const _: () = assert!(MOTOR_STATE + MOTORS * MOTOR_STATE_SIZE == BMS);
const _: () = assert!(CRC + 4 == HIGH_STATE_LEN);

/// IMU block, 53 bytes; the same layout is used in LowState.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Imu {
    /// Normalised, order w, x, y, z.
    pub quaternion: [f32; 4],
    /// rad/s, raw.
    pub gyroscope: [f32; 3],
    /// m/s², raw.
    pub accelerometer: [f32; 3],
    /// rad; drifts under acceleration.
    pub rpy: [f32; 3],
    /// °C.
    pub temperature: i8,
}

impl Imu {
    pub(crate) fn read(b: &[u8], at: usize) -> Self {
        Imu {
            quaternion: get(b, at),
            gyroscope: get(b, at + 16),
            accelerometer: get(b, at + 28),
            rpy: get(b, at + 40),
            temperature: get(b, at + 52),
        }
    }

    pub(crate) fn write(&self, b: &mut [u8], at: usize) {
        put(b, at, self.quaternion);
        put(b, at + 16, self.gyroscope);
        put(b, at + 28, self.accelerometer);
        put(b, at + 40, self.rpy);
        put(b, at + 52, self.temperature);
    }
}

/// One joint as reported in HighState (38 bytes).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorState {
    /// 0x0A servo, 0x00 damping, 0x08 overheat.
    pub mode: u8,
    /// rad.
    pub q: f32,
    /// rad/s.
    pub dq: f32,
    pub ddq: f32,
    /// N·m.
    pub tau_est: f32,
    pub q_raw: f32,
    pub dq_raw: f32,
    pub ddq_raw: f32,
    /// °C, lags the winding.
    pub temperature: i8,
    pub reserve: [u32; 2],
}

impl MotorState {
    fn read(b: &[u8], at: usize) -> Self {
        MotorState {
            mode: get(b, at),
            q: get(b, at + 1),
            dq: get(b, at + 5),
            ddq: get(b, at + 9),
            tau_est: get(b, at + 13),
            q_raw: get(b, at + 17),
            dq_raw: get(b, at + 21),
            ddq_raw: get(b, at + 25),
            temperature: get(b, at + 29),
            reserve: get(b, at + 30),
        }
    }

    fn write(&self, b: &mut [u8], at: usize) {
        put(b, at, self.mode);
        put(b, at + 1, self.q);
        put(b, at + 5, self.dq);
        put(b, at + 9, self.ddq);
        put(b, at + 13, self.tau_est);
        put(b, at + 17, self.q_raw);
        put(b, at + 21, self.dq_raw);
        put(b, at + 25, self.ddq_raw);
        put(b, at + 29, self.temperature);
        put(b, at + 30, self.reserve);
    }
}

/// Battery management block of HighState (34 bytes).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BmsState {
    pub version_h: u8,
    pub version_l: u8,
    /// 0 wakeup, 1 discharge, 2 charge, 3 charger, 4 precharge, 5 charge_err, ...
    pub bms_status: u8,
    /// State of charge, %.
    pub soc: u8,
    /// mA; sign convention undocumented.
    pub current: i32,
    pub cycle: u16,
    /// °C.
    pub bq_ntc: [i8; 2],
    /// °C.
    pub mcu_ntc: [i8; 2],
    /// mV per cell.
    pub cell_vol: [u16; 10],
}

impl BmsState {
    fn read(b: &[u8], at: usize) -> Self {
        BmsState {
            version_h: get(b, at),
            version_l: get(b, at + 1),
            bms_status: get(b, at + 2),
            soc: get(b, at + 3),
            current: get(b, at + 4),
            cycle: get(b, at + 8),
            bq_ntc: get(b, at + 10),
            mcu_ntc: get(b, at + 12),
            cell_vol: get(b, at + 14),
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
        put(b, at + 14, self.cell_vol);
    }
}

/// The robot's high-level state.
#[derive(Debug, Clone, PartialEq)]
pub struct HighState {
    pub header: Header,
    pub imu: Imu,
    /// 0..11 used: FR, FL, RR, RL × (hip, thigh, calf).
    pub motor_state: [MotorState; MOTORS],
    pub bms: BmsState,
    pub foot_force: [i16; 4],
    pub foot_force_est: [i16; 4],
    pub mode: u8,
    pub progress: f32,
    pub gait_type: u8,
    /// m.
    pub foot_raise_height: f32,
    /// m, the robot's own drifting odometry.
    pub position: [f32; 3],
    /// m.
    pub body_height: f32,
    /// m/s in the body frame.
    pub velocity: [f32; 3],
    /// rad/s.
    pub yaw_speed: f32,
    pub range_obstacle: [f32; 4],
    /// (x, y, z) per foot, relative to the body.
    pub foot_position_2_body: [[f32; 3]; 4],
    pub foot_speed_2_body: [[f32; 3]; 4],
    pub wireless_remote: [u8; 40],
    pub reserve: u32,
}

impl Default for HighState {
    fn default() -> Self {
        HighState {
            header: Header::with_level(LEVEL_HIGH),
            imu: Imu::default(),
            motor_state: [MotorState::default(); MOTORS],
            bms: BmsState::default(),
            foot_force: [0; 4],
            foot_force_est: [0; 4],
            mode: 0,
            progress: 0.0,
            gait_type: 0,
            foot_raise_height: 0.0,
            position: [0.0; 3],
            body_height: 0.0,
            velocity: [0.0; 3],
            yaw_speed: 0.0,
            range_obstacle: [0.0; 4],
            foot_position_2_body: [[0.0; 3]; 4],
            foot_speed_2_body: [[0.0; 3]; 4],
            wireless_remote: [0; 40],
            reserve: 0,
        }
    }
}

impl HighState {
    /// Parsed handheld-remote view of `wireless_remote`.
    pub fn remote(&self) -> Remote {
        Remote::parse(&self.wireless_remote)
    }

    /// Decodes after checking length (1087), head and CRC (plain or encrypted).
    pub fn decode(bytes: &[u8]) -> Result<Decoded<HighState>, DecodeError> {
        let (b, crc_form) = check_frame::<HIGH_STATE_LEN>(bytes)?;
        let msg = HighState {
            header: Header::read(b),
            imu: Imu::read(b, IMU),
            motor_state: core::array::from_fn(|i| {
                MotorState::read(b, MOTOR_STATE + i * MOTOR_STATE_SIZE)
            }),
            bms: BmsState::read(b, BMS),
            foot_force: get(b, FOOT_FORCE),
            foot_force_est: get(b, FOOT_FORCE_EST),
            mode: get(b, MODE),
            progress: get(b, PROGRESS),
            gait_type: get(b, GAIT_TYPE),
            foot_raise_height: get(b, FOOT_RAISE_HEIGHT),
            position: get(b, POSITION),
            body_height: get(b, BODY_HEIGHT),
            velocity: get(b, VELOCITY),
            yaw_speed: get(b, YAW_SPEED),
            range_obstacle: get(b, RANGE_OBSTACLE),
            foot_position_2_body: get(b, FOOT_POSITION_2_BODY),
            foot_speed_2_body: get(b, FOOT_SPEED_2_BODY),
            wireless_remote: get(b, WIRELESS_REMOTE),
            reserve: get(b, RESERVE),
        };
        Ok(Decoded { msg, crc_form })
    }

    /// Encodes (robot emulator side) with the chosen CRC form; the stock SDK client wants
    /// `CrcForm::sdk_for_level(self.header.level_flag)`.
    pub fn encode(&self, form: CrcForm) -> [u8; HIGH_STATE_LEN] {
        let mut b = [0u8; HIGH_STATE_LEN];
        self.header.write(&mut b);
        self.imu.write(&mut b, IMU);
        for (i, m) in self.motor_state.iter().enumerate() {
            m.write(&mut b, MOTOR_STATE + i * MOTOR_STATE_SIZE);
        }
        self.bms.write(&mut b, BMS);
        put(&mut b, FOOT_FORCE, self.foot_force);
        put(&mut b, FOOT_FORCE_EST, self.foot_force_est);
        put(&mut b, MODE, self.mode);
        put(&mut b, PROGRESS, self.progress);
        put(&mut b, GAIT_TYPE, self.gait_type);
        put(&mut b, FOOT_RAISE_HEIGHT, self.foot_raise_height);
        put(&mut b, POSITION, self.position);
        put(&mut b, BODY_HEIGHT, self.body_height);
        put(&mut b, VELOCITY, self.velocity);
        put(&mut b, YAW_SPEED, self.yaw_speed);
        put(&mut b, RANGE_OBSTACLE, self.range_obstacle);
        put(&mut b, FOOT_POSITION_2_BODY, self.foot_position_2_body);
        put(&mut b, FOOT_SPEED_2_BODY, self.foot_speed_2_body);
        put(&mut b, WIRELESS_REMOTE, self.wireless_remote);
        put(&mut b, RESERVE, self.reserve);
        seal(&mut b, form);
        b
    }
}
