//! Stuck detection and escape for the real-time (velocity) mode.
//!
//! The discrete agent learns of a collision from a forward that did not move (`collision`). A
//! walking robot has no such event: it keeps trotting against a chair leg that the map does not
//! show. This monitor compares what the planner asked for with what the pose did over a window:
//! forward commands held for `window_s` with less than `min_progress_m` of displacement mean
//! stuck (four of five ticks of the window are enough: the pursuit dips for a tick or two when it
//! re-plans), and so is a pursuit that keeps its translation suppressed (`blocked`: every way on
//! is into a blocked cell) for a whole window, which would otherwise hold the dog still for
//! good. Then it asks the caller to mark a block ahead as blocked (the re-planned field goes
//! around it), backs off if the cells behind are free, turns away (alternating sides), and
//! hands control back. After `max_escapes` escapes without real progress it gives up and holds
//! still until the goal changes, so the decider can choose another one. It never wipes the map.

use std::collections::VecDeque;

use crate::local_policy::VelocityCommand;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StuckParams {
    /// Look back this far for progress.
    pub window_s: f32,
    /// Less displacement than this over a window of forward commands is stuck.
    pub min_progress_m: f32,
    /// Only commands at least this fast forward count as "asked to move".
    pub min_cmd_speed: f32,
    pub backup_s: f32,
    pub backup_speed: f32,
    pub turn_s: f32,
    pub turn_rate: f32,
    /// Escapes without progress before giving up.
    pub max_escapes: u32,
    /// Moving this far since the last escape counts as recovered.
    pub recovered_m: f32,
}

impl Default for StuckParams {
    fn default() -> Self {
        Self {
            window_s: 2.0,
            min_progress_m: 0.10,
            min_cmd_speed: 0.10,
            backup_s: 1.0,
            backup_speed: 0.15,
            turn_s: 1.2,
            turn_rate: 0.8,
            max_escapes: 4,
            recovered_m: 0.5,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Phase {
    Tracking,
    Backing { until_ns: u64 },
    Turning { until_ns: u64, left: bool },
    GaveUp,
}

/// What the caller should do this tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StuckOutput {
    pub cmd: VelocityCommand,
    /// Stuck was detected on this tick: mark the cells ahead and re-plan.
    pub mark_ahead: bool,
    pub phase: Phase,
}

#[derive(Debug, Clone)]
pub struct StuckMonitor {
    pub params: StuckParams,
    samples: VecDeque<(u64, f32, f32, bool)>,
    phase: Phase,
    escapes: u32,
    escape_at: Option<(f32, f32)>,
    /// Stuck detections since start (for logs).
    pub detections: u32,
}

impl Default for StuckMonitor {
    fn default() -> Self {
        Self::new(StuckParams::default())
    }
}

impl StuckMonitor {
    pub fn new(params: StuckParams) -> Self {
        Self {
            params,
            samples: VecDeque::with_capacity(256),
            phase: Phase::Tracking,
            escapes: 0,
            escape_at: None,
            detections: 0,
        }
    }

    /// New episode: forget everything.
    pub fn reset(&mut self) {
        self.samples.clear();
        self.phase = Phase::Tracking;
        self.escapes = 0;
        self.escape_at = None;
    }

    /// New goal: forget a give-up and the escapes counted, so the new goal gets its own tries.
    /// The history stays: a dog pinned against something the map does not show is pinned
    /// whichever goal it pushes for, and the decider re-decides every few seconds, so
    /// forgetting here could push on for a second window or for good. An escape under way
    /// finishes: it is a short manoeuvre away from the obstacle.
    pub fn new_goal(&mut self) {
        if self.phase == Phase::GaveUp {
            self.phase = Phase::Tracking;
        }
        self.escapes = 0;
        self.escape_at = None;
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// One tick at `now_ns` with the robot at world (x, y) metres. `wanted` is the pursuit's
    /// command; `rear_clear` says whether backing off stays in free cells (asked only while
    /// backing off, so a normal tick pays nothing for it); `walking` whether
    /// the robot reports the walking mode (while it stands up, or is held by the driver, no
    /// displacement is expected, so the history restarts). A non-finite pose is ignored (the
    /// command passes through and the history is kept).
    pub fn step(
        &mut self,
        now_ns: u64,
        x: f32,
        y: f32,
        wanted: VelocityCommand,
        rear_clear: impl FnOnce() -> bool,
        walking: bool,
    ) -> StuckOutput {
        let p = self.params;
        let mut out = StuckOutput {
            cmd: wanted,
            mark_ahead: false,
            phase: self.phase,
        };
        if !(x.is_finite() && y.is_finite()) {
            return out;
        }
        let secs = |s: f32| (s.max(0.0) * 1e9) as u64;
        if let Some((ex, ey)) = self.escape_at {
            if (x - ex).hypot(y - ey) >= p.recovered_m {
                self.escapes = 0;
                self.escape_at = None;
            }
        }
        match self.phase {
            Phase::GaveUp => {
                out.cmd = VelocityCommand {
                    blocked: true,
                    ..VelocityCommand::default()
                };
            }
            Phase::Backing { until_ns } if now_ns < until_ns && rear_clear() => {
                out.cmd = VelocityCommand {
                    vx: -p.backup_speed,
                    ..VelocityCommand::default()
                };
            }
            Phase::Backing { .. } => {
                let left = self.escapes % 2 == 1;
                self.phase = Phase::Turning {
                    until_ns: now_ns + secs(p.turn_s),
                    left,
                };
                out.cmd = turn(p.turn_rate, left);
            }
            Phase::Turning { until_ns, left } if now_ns < until_ns => {
                out.cmd = turn(p.turn_rate, left);
            }
            Phase::Turning { .. } => {
                self.phase = Phase::Tracking;
                self.samples.clear();
            }
            Phase::Tracking if !walking => self.samples.clear(),
            Phase::Tracking => {
                // Held blocked on a path counts as asked to move: the pursuit wants to go and
                // cannot. (Without a path there is nothing ahead to mark.)
                let held = wanted.blocked && wanted.lookahead.is_some();
                let asked = wanted.vx >= p.min_cmd_speed || held;
                self.samples.push_back((now_ns, x, y, asked));
                let window = secs(p.window_s);
                while self.samples.len() > 1 && now_ns.saturating_sub(self.samples[1].0) >= window {
                    self.samples.pop_front();
                }
                let (t0, x0, y0, _) = self.samples[0];
                let full = now_ns.saturating_sub(t0) >= window;
                // Mostly asked, not all: the pursuit slows for a tick or two as it re-plans or
                // bends its heading, and each dip used to restart the window.
                let asked_n = self.samples.iter().filter(|s| s.3).count();
                let mostly_asked = asked_n * 5 >= self.samples.len() * 4;
                if full && mostly_asked && (x - x0).hypot(y - y0) < p.min_progress_m {
                    self.detections += 1;
                    self.escapes += 1;
                    self.escape_at = Some((x, y));
                    self.samples.clear();
                    out.mark_ahead = true;
                    if self.escapes > p.max_escapes {
                        self.phase = Phase::GaveUp;
                        out.cmd = VelocityCommand {
                            blocked: true,
                            ..VelocityCommand::default()
                        };
                    } else {
                        self.phase = Phase::Backing {
                            until_ns: now_ns + secs(p.backup_s),
                        };
                        out.cmd = VelocityCommand::default();
                    }
                }
            }
        }
        out.phase = self.phase;
        out
    }
}

fn turn(rate: f32, left: bool) -> VelocityCommand {
    VelocityCommand {
        yaw_rate: if left { rate } else { -rate },
        ..VelocityCommand::default()
    }
}
