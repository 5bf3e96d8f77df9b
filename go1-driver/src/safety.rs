//! Pure safety logic between the planner's commands and the HighCmd encoder: limits and
//! clamping, the mode allow-list, a velocity ramp, a deadman, and the startup/shutdown
//! sequences. No I/O and no clock: every time is passed in as a monotonic `Duration`
//! (time since any fixed epoch), so all of it is testable and replayable.
//!
//! Deadman guarantee: when the followed command's `valid_until` passes, the commanded
//! velocity is not ramped with the normal acceleration limit (stopping from 3.5 m/s at
//! 1 m/s² would take 3.5 s). Instead it falls linearly to zero over `deadman_stop`
//! (≤ 100 ms) counted from `valid_until` itself, not from when a tick noticed the
//! expiry, so a late or jittery loop still outputs zero by `valid_until + deadman_stop`.

use std::time::Duration;

use crate::protocol::HighCmd;

/// HighCmd.mode values (§8).
pub mod mode {
    pub const IDLE: u8 = 0;
    pub const FORCE_STAND: u8 = 1;
    pub const WALK: u8 = 2;
    pub const STAND_DOWN: u8 = 5;
    pub const STAND_UP: u8 = 6;
    pub const DAMPING: u8 = 7;
    pub const RECOVERY_STAND: u8 = 8;
}

/// HighCmd.gaitType values (§4).
pub mod gait {
    pub const IDLE: u8 = 0;
    pub const TROT: u8 = 1;
    pub const TROT_RUNNING: u8 = 2;
    pub const CLIMB_STAIR: u8 = 3;
    pub const TROT_OBSTACLE: u8 = 4;
}

/// Closed interval `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: f32,
    pub max: f32,
}

impl Range {
    pub const fn new(min: f32, max: f32) -> Self {
        Range { min, max }
    }
    const fn sym(r: f32) -> Self {
        Range { min: -r, max: r }
    }
    pub fn contains(self, v: f32) -> bool {
        self.min <= v && v <= self.max
    }
}

/// foot raise height delta, m (§4).
pub const FOOT_RAISE_HEIGHT: Range = Range::new(-0.06, 0.03);
/// body height delta, m (§4).
pub const BODY_HEIGHT: Range = Range::new(-0.13, 0.03);
/// euler roll, pitch, yaw in stand mode, rad (§4).
pub const EULER: [Range; 3] = [Range::sym(0.75), Range::sym(0.75), Range::sym(0.6)];
/// Hard upper bound for [`SafetyConfig::deadman_stop`].
pub const DEADMAN_STOP_MAX: Duration = Duration::from_millis(100);

/// Velocity limits of one gait (§8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitLimits {
    /// m/s forward.
    pub vx: Range,
    /// m/s sideways.
    pub vy: Range,
    /// rad/s.
    pub yaw_speed: Range,
}

impl GaitLimits {
    fn contains(&self, v: [f32; 3]) -> bool {
        self.vx.contains(v[0]) && self.vy.contains(v[1]) && self.yaw_speed.contains(v[2])
    }
    fn clamp(&self, v: [f32; 3]) -> [f32; 3] {
        [
            v[0].clamp(self.vx.min, self.vx.max),
            v[1].clamp(self.vy.min, self.vy.max),
            v[2].clamp(self.yaw_speed.min, self.yaw_speed.max),
        ]
    }
}

const STILL: GaitLimits = GaitLimits {
    vx: Range::sym(0.0),
    vy: Range::sym(0.0),
    yaw_speed: Range::sym(0.0),
};
const TROT: GaitLimits = GaitLimits {
    vx: Range::new(-1.1, 1.5),
    vy: Range::sym(1.0),
    yaw_speed: Range::sym(4.0),
};
const TROT_RUNNING: GaitLimits = GaitLimits {
    vx: Range::new(-2.5, 3.5),
    vy: Range::sym(1.0),
    yaw_speed: Range::sym(4.0),
};
const CLIMB_STAIR: GaitLimits = GaitLimits {
    vx: Range::new(-0.2, 0.25),
    vy: Range::sym(0.15),
    yaw_speed: Range::sym(0.7),
};

/// Limits for a gaitType, `None` for an unknown one. The idle gait does not walk (all
/// zero); "trot obstacle" has no published limits, so it gets the slowest row (stairs).
pub fn gait_limits(gait_type: u8) -> Option<GaitLimits> {
    match gait_type {
        gait::IDLE => Some(STILL),
        gait::TROT => Some(TROT),
        gait::TROT_RUNNING => Some(TROT_RUNNING),
        gait::CLIMB_STAIR | gait::TROT_OBSTACLE => Some(CLIMB_STAIR),
        _ => None,
    }
}

/// Who asked for a command: only the operator may ask for damping.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Origin {
    /// The planner or any other software client.
    Planner,
    /// A deliberate human action (e.g. an operator console or stop button).
    Operator,
}

/// The mode allow-list: 0, 1, 2, 5, 6, 8 from anyone, 7 (damping) only from the
/// operator; 3, 4 (reserve), 9..14 (acrobatics) and unknown values never.
pub fn mode_allowed(m: u8, origin: Origin) -> bool {
    match m {
        mode::IDLE
        | mode::FORCE_STAND
        | mode::WALK
        | mode::STAND_DOWN
        | mode::STAND_UP
        | mode::RECOVERY_STAND => true,
        mode::DAMPING => origin == Origin::Operator,
        _ => false,
    }
}

/// Set of problems found in a request during one tick.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct Violations(u8);

impl Violations {
    pub const NONE: Self = Violations(0);
    /// A float was NaN or infinite and was replaced by 0.
    pub const NON_FINITE: Self = Violations(1 << 0);
    /// A float was outside its range and was clamped.
    pub const CLAMPED: Self = Violations(1 << 1);
    /// The requested mode is not allowed; the robot is stopped instead.
    pub const MODE_REFUSED: Self = Violations(1 << 2);
    /// Unknown gaitType; the idle gait (no walking) is used instead.
    pub const GAIT_REFUSED: Self = Violations(1 << 3);
    /// A request arrived during the startup sequence and was held at zero.
    pub const HELD_IN_STARTUP: Self = Violations(1 << 4);

    pub const fn bits(self) -> u8 {
        self.0
    }
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }
    pub fn insert(&mut self, other: Self) {
        self.0 |= other.0;
    }
}

impl core::ops::BitOr for Violations {
    type Output = Self;
    fn bitor(self, rhs: Self) -> Self {
        Violations(self.0 | rhs.0)
    }
}

/// A request whose mode is not on the allow-list.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RefusedMode(pub u8);

/// A command reduced to what the limits allow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sanitized {
    pub cmd: HighCmd,
    pub violations: Violations,
}

fn limit(v: f32, r: Range, viol: &mut Violations) -> f32 {
    if !v.is_finite() {
        viol.insert(Violations::NON_FINITE);
        return 0.0_f32.clamp(r.min, r.max);
    }
    let c = v.clamp(r.min, r.max);
    if c != v {
        viol.insert(Violations::CLAMPED);
    }
    c
}

/// Checks the mode and clamps every float to its range for the requested gait. The
/// result keeps only mode, gait, foot raise height, body height, euler and (in walk
/// mode) velocity/yaw speed; reserve, position, LED and remote bytes are zeroed and the
/// levelFlag is copied. Velocity is *not* ramped here (see [`Supervisor`]).
pub fn sanitize(req: &HighCmd, origin: Origin) -> Result<Sanitized, RefusedMode> {
    if !mode_allowed(req.mode, origin) {
        return Err(RefusedMode(req.mode));
    }
    let mut viol = Violations::NONE;
    let (gait_type, limits) = match gait_limits(req.gait_type) {
        Some(l) => (req.gait_type, l),
        None => {
            viol.insert(Violations::GAIT_REFUSED);
            (gait::IDLE, STILL)
        }
    };
    let mut cmd = HighCmd::with_level(req.header.level_flag);
    cmd.mode = req.mode;
    cmd.gait_type = gait_type;
    cmd.foot_raise_height = limit(req.foot_raise_height, FOOT_RAISE_HEIGHT, &mut viol);
    cmd.body_height = limit(req.body_height, BODY_HEIGHT, &mut viol);
    for ((out, &v), &r) in cmd.euler.iter_mut().zip(&req.euler).zip(&EULER) {
        *out = limit(v, r, &mut viol);
    }
    // Velocities only mean something in walk mode; elsewhere they are sent as zero.
    if req.mode == mode::WALK {
        cmd.velocity[0] = limit(req.velocity[0], limits.vx, &mut viol);
        cmd.velocity[1] = limit(req.velocity[1], limits.vy, &mut viol);
        cmd.yaw_speed = limit(req.yaw_speed, limits.yaw_speed, &mut viol);
    }
    Ok(Sanitized {
        cmd,
        violations: viol,
    })
}

mod supervisor;
pub use supervisor::*;

#[cfg(test)]
mod tests;
