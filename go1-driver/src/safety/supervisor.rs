//! The driver's safety state machine: startup, following with a ramp, the deadman stop and the
//! shutdown hold. Pure: time comes in as an argument.

use std::time::Duration;

use super::*;
use crate::protocol::{HighCmd, LEVEL_HIGH};

/// Limits `cur` → `target` to a change of at most `max_step` (Euclidean for 2-D).
fn step_towards<const N: usize>(cur: [f32; N], target: [f32; N], max_step: f32) -> [f32; N] {
    let d: [f32; N] = core::array::from_fn(|i| target[i] - cur[i]);
    let norm = d.iter().map(|x| x * x).sum::<f32>().sqrt();
    if norm <= max_step {
        return target;
    }
    let k = max_step / norm;
    core::array::from_fn(|i| cur[i] + d[i] * k)
}

/// Tunables of the [`Supervisor`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SafetyConfig {
    /// levelFlag put in every output (0xEE; some firmware reportedly wants 0x00).
    pub level_flag: u8,
    /// m/s² for (vx, vy) together.
    pub max_linear_accel: f32,
    /// rad/s².
    pub max_yaw_accel: f32,
    /// Largest dt one ramp step may use, so a stalled loop cannot cause a jump.
    pub max_ramp_step: Duration,
    /// Time from expiry to zero velocity; capped at [`DEADMAN_STOP_MAX`].
    pub deadman_stop: Duration,
    /// How long mode 6 (stand up) is sent at startup.
    pub stand_up: Duration,
    /// How long mode 1 (stand) is sent after standing up, before commands are followed.
    pub settle: Duration,
    /// How long to stand still after a shutdown request before reporting done.
    pub shutdown_hold: Duration,
}

impl Default for SafetyConfig {
    fn default() -> Self {
        SafetyConfig {
            level_flag: LEVEL_HIGH,
            max_linear_accel: 1.0,
            max_yaw_accel: 2.0,
            max_ramp_step: Duration::from_millis(10),
            deadman_stop: Duration::from_millis(50),
            stand_up: Duration::from_millis(1500),
            settle: Duration::from_millis(500),
            shutdown_hold: Duration::from_millis(500),
        }
    }
}

impl SafetyConfig {
    /// Replaces unusable values (non-positive or non-finite accelerations, a deadman stop
    /// longer than 100 ms) so the guarantees hold whatever the config file says.
    pub fn validated(mut self) -> Self {
        let d = SafetyConfig::default();
        if !(self.max_linear_accel.is_finite() && self.max_linear_accel > 0.0) {
            self.max_linear_accel = d.max_linear_accel;
        }
        if !(self.max_yaw_accel.is_finite() && self.max_yaw_accel > 0.0) {
            self.max_yaw_accel = d.max_yaw_accel;
        }
        self.deadman_stop = self.deadman_stop.min(DEADMAN_STOP_MAX);
        self
    }
}

/// The latest command from outside and until when it may be followed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Request {
    pub cmd: HighCmd,
    /// Monotonic stamp after which the command is stale.
    pub valid_until: Duration,
    pub origin: Origin,
}

/// Where the supervisor is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// Startup: sending mode 6.
    StandingUp,
    /// Startup: sending mode 1 with a neutral pose.
    Settling,
    /// No fresh command: standing still.
    Holding,
    /// Following fresh commands through the limits and the ramp.
    Following,
    /// Fast stop to zero velocity (deadman or refused request).
    Stopping,
    /// Standing still before shutdown completes.
    ShuttingDown,
    /// Shutdown complete; still outputs stand-still frames if called.
    Done,
}

/// Something the process should log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    Phase {
        from: Phase,
        to: Phase,
    },
    /// The followed command went stale; `late_by` is how long after `valid_until` the
    /// tick noticed it.
    DeadmanExpired {
        late_by: Duration,
    },
    /// The commanded velocity reached zero after a stop.
    StoppedMoving,
    /// The set of violations differs from the previous tick's.
    Violations(Violations),
}

/// The few events of one tick, without allocating.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Events {
    buf: [Option<Event>; 8],
    len: usize,
}

impl Events {
    fn push(&mut self, e: Event) {
        // A tick produces at most five events; drop rather than panic if that changes.
        if let Some(slot) = self.buf.get_mut(self.len) {
            *slot = Some(e);
            self.len += 1;
        }
    }
    pub fn len(&self) -> usize {
        self.len
    }
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    pub fn iter(&self) -> impl Iterator<Item = &Event> {
        self.buf[..self.len].iter().flatten()
    }
}

/// What to send this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TickOutput {
    pub cmd: HighCmd,
    pub events: Events,
    pub violations: Violations,
}

/// Linear fall to zero: `from` at `t_detect`, zero at `end`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct StopRamp {
    from: [f32; 3],
    t_detect: Duration,
    end: Duration,
}

/// The driver's safety state machine; call [`Supervisor::tick`] once per send tick.
#[derive(Debug, Clone)]
pub struct Supervisor {
    cfg: SafetyConfig,
    phase: Phase,
    phase_since: Duration,
    last_tick: Option<Duration>,
    out: HighCmd,
    /// Commanded (vx, vy, yaw speed): the ramp state.
    vel: [f32; 3],
    stop: Option<StopRamp>,
    following_until: Duration,
    shutdown_at: Option<Duration>,
    last_violations: Violations,
}

impl Supervisor {
    /// Starts the startup sequence at `now`.
    pub fn new(cfg: SafetyConfig, now: Duration) -> Self {
        let cfg = cfg.validated();
        let mut out = HighCmd::with_level(cfg.level_flag);
        out.mode = mode::STAND_UP;
        Supervisor {
            cfg,
            phase: Phase::StandingUp,
            phase_since: now,
            last_tick: None,
            out,
            vel: [0.0; 3],
            stop: None,
            following_until: now,
            shutdown_at: None,
            last_violations: Violations::NONE,
        }
    }

    pub fn config(&self) -> &SafetyConfig {
        &self.cfg
    }
    pub fn phase(&self) -> Phase {
        self.phase
    }
    /// The last command output.
    pub fn output(&self) -> &HighCmd {
        &self.out
    }
    pub fn is_done(&self) -> bool {
        self.phase == Phase::Done
    }
    /// True once startup is over and commands can be followed.
    pub fn accepts_motion(&self) -> bool {
        matches!(
            self.phase,
            Phase::Holding | Phase::Following | Phase::Stopping
        )
    }

    /// Asks for the shutdown sequence; it starts at the next tick, timed from `now`.
    pub fn begin_shutdown(&mut self, now: Duration) {
        if self.shutdown_at.is_none() {
            self.shutdown_at = Some(now);
        }
    }

    /// One control tick at `now` with the newest request (if any).
    pub fn tick(&mut self, now: Duration, req: Option<&Request>) -> TickOutput {
        let dt = self
            .last_tick
            .map_or(Duration::ZERO, |t| now.saturating_sub(t))
            .min(self.cfg.max_ramp_step)
            .as_secs_f32();
        self.last_tick = Some(now);
        let mut ev = Events::default();
        let mut viol = Violations::NONE;

        if let Some(at) = self.shutdown_at {
            if !matches!(self.phase, Phase::ShuttingDown | Phase::Done) {
                self.start_stop(now, at);
                self.set_phase(Phase::ShuttingDown, at, &mut ev);
            }
        }
        self.advance_timed_phases(now, &mut ev);

        match self.phase {
            Phase::StandingUp | Phase::Settling => {
                if req.is_some_and(|r| now < r.valid_until) {
                    viol.insert(Violations::HELD_IN_STARTUP);
                }
            }
            Phase::Holding | Phase::Following | Phase::Stopping => {
                self.run(now, dt, req, &mut viol, &mut ev);
            }
            Phase::ShuttingDown | Phase::Done => self.stop_step(now, &mut ev),
        }

        if viol != self.last_violations {
            ev.push(Event::Violations(viol));
            self.last_violations = viol;
        }
        self.out.header.level_flag = self.cfg.level_flag;
        TickOutput {
            cmd: self.out,
            events: ev,
            violations: viol,
        }
    }

    fn set_phase(&mut self, to: Phase, since: Duration, ev: &mut Events) {
        if self.phase != to {
            ev.push(Event::Phase {
                from: self.phase,
                to,
            });
            self.phase = to;
            self.phase_since = since;
        }
    }

    /// Startup steps and the shutdown hold are purely time-driven.
    fn advance_timed_phases(&mut self, now: Duration, ev: &mut Events) {
        let elapsed = now.saturating_sub(self.phase_since);
        match self.phase {
            Phase::StandingUp if elapsed >= self.cfg.stand_up => {
                let mut stand = HighCmd::with_level(self.cfg.level_flag);
                stand.mode = mode::FORCE_STAND;
                self.out = stand;
                let since = self.phase_since + self.cfg.stand_up;
                self.set_phase(Phase::Settling, since, ev);
                self.advance_timed_phases(now, ev);
            }
            Phase::Settling if elapsed >= self.cfg.settle => {
                self.set_phase(Phase::Holding, now, ev);
            }
            Phase::ShuttingDown if elapsed >= self.cfg.shutdown_hold => {
                self.set_phase(Phase::Done, now, ev);
            }
            _ => {}
        }
    }

    fn run(
        &mut self,
        now: Duration,
        dt: f32,
        req: Option<&Request>,
        viol: &mut Violations,
        ev: &mut Events,
    ) {
        match req.filter(|r| now < r.valid_until) {
            Some(r) => match sanitize(&r.cmd, r.origin) {
                Ok(s) => {
                    viol.insert(s.violations);
                    self.following_until = r.valid_until;
                    self.stop = None;
                    self.follow(dt, s.cmd, r.origin);
                    self.set_phase(Phase::Following, now, ev);
                }
                Err(_) => {
                    viol.insert(Violations::MODE_REFUSED);
                    if self.phase == Phase::Following {
                        self.start_stop(now, now);
                        self.set_phase(Phase::Stopping, now, ev);
                    }
                    self.stop_step(now, ev);
                }
            },
            None => {
                if self.phase == Phase::Following {
                    // Count from the stamp, not from this tick, so late ticks don't delay.
                    let expired_at = self.following_until.min(now);
                    ev.push(Event::DeadmanExpired {
                        late_by: now - expired_at,
                    });
                    self.start_stop(now, expired_at);
                    self.set_phase(Phase::Stopping, now, ev);
                }
                self.stop_step(now, ev);
            }
        }
        if self.phase == Phase::Stopping && self.stop.is_none() {
            self.set_phase(Phase::Holding, now, ev);
        }
    }

    /// Applies the mode-change rules and the acceleration ramp toward `target`.
    fn follow(&mut self, dt: f32, target: HighCmd, origin: Origin) {
        let moving = self.vel != [0.0; 3];
        let walking = self.out.mode == mode::WALK;
        // Leaving walk mode waits until the ramp has brought the dog to rest; an
        // operator's mode change (e.g. damping) takes effect at once.
        let hold_walk =
            walking && moving && target.mode != mode::WALK && origin != Origin::Operator;
        let (m, g) = if hold_walk {
            (mode::WALK, self.out.gait_type)
        } else if target.mode == mode::WALK {
            // A gait change waits until the velocity fits the new gait's limits.
            let fits = gait_limits(target.gait_type).is_some_and(|l| l.contains(self.vel));
            let keep_old = walking && !fits;
            let g = if keep_old {
                self.out.gait_type
            } else {
                target.gait_type
            };
            (mode::WALK, g)
        } else {
            (target.mode, target.gait_type)
        };

        if m == mode::WALK {
            let goal = if target.mode == mode::WALK {
                [target.velocity[0], target.velocity[1], target.yaw_speed]
            } else {
                [0.0; 3]
            };
            let lin = step_towards(
                [self.vel[0], self.vel[1]],
                [goal[0], goal[1]],
                self.cfg.max_linear_accel * dt,
            );
            let yaw = step_towards([self.vel[2]], [goal[2]], self.cfg.max_yaw_accel * dt);
            let v = [lin[0], lin[1], yaw[0]];
            self.vel = gait_limits(g).map_or([0.0; 3], |l| l.clamp(v));
        } else {
            self.vel = [0.0; 3];
        }

        let mut out = target;
        out.mode = m;
        out.gait_type = g;
        out.velocity = [self.vel[0], self.vel[1]];
        out.yaw_speed = self.vel[2];
        self.out = out;
    }

    /// Begins a fast stop that reaches zero at `from_stamp + deadman_stop`.
    fn start_stop(&mut self, now: Duration, from_stamp: Duration) {
        if self.stop.is_none() && self.vel != [0.0; 3] {
            self.stop = Some(StopRamp {
                from: self.vel,
                t_detect: now,
                end: from_stamp + self.cfg.deadman_stop,
            });
        }
    }

    fn stop_step(&mut self, now: Duration, ev: &mut Events) {
        let Some(s) = self.stop else {
            return;
        };
        let k = if now >= s.end || s.end <= s.t_detect {
            0.0
        } else {
            (s.end - now).as_secs_f32() / (s.end - s.t_detect).as_secs_f32()
        };
        self.vel = s.from.map(|v| v * k.min(1.0));
        if k <= 0.0 {
            self.vel = [0.0; 3];
            self.stop = None;
            ev.push(Event::StoppedMoving);
        }
        self.out.velocity = [self.vel[0], self.vel[1]];
        self.out.yaw_speed = self.vel[2];
    }
}
