//! The agent, Habitat's way: six discrete actions with no-sliding collision, and a
//! continuous velocity integrator for the Go1 emulator with the same collision rule.

use crate::consts::*;
use crate::nav::NavGrid;
use mfnp_shared::pose::{wrap_angle, CameraPose};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AgentState {
    pub x: f32,
    pub y: f32,
    /// Height of the surface under the agent (ramp height on stairs).
    pub z: f32,
    /// Nav layer = floor index (a flight belongs to its lower floor until its top edge).
    pub floor: usize,
    pub yaw: f32,
    /// Camera pitch, positive looking up.
    pub pitch: f32,
}

impl AgentState {
    pub fn camera_pose(&self) -> CameraPose {
        CameraPose {
            x: self.x,
            y: self.y,
            z: self.z + CAMERA_HEIGHT,
            yaw: self.yaw,
            pitch: self.pitch,
        }
    }
    pub fn position(&self) -> [f32; 3] {
        [self.x, self.y, self.z]
    }
}

/// Habitat ObjectNav v1 action ids 0..5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "SCREAMING_SNAKE_CASE")]
#[repr(u8)]
pub enum Action {
    Stop = 0,
    MoveForward = 1,
    TurnLeft = 2,
    TurnRight = 3,
    LookUp = 4,
    LookDown = 5,
}

impl Action {
    pub fn from_id(id: u8) -> Option<Action> {
        use Action::*;
        [Stop, MoveForward, TurnLeft, TurnRight, LookUp, LookDown]
            .get(id as usize)
            .copied()
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct StepResult {
    /// Moved less than asked (Habitat: |moved|^2 + 1e-5 < |asked|^2, horizontal).
    pub collided: bool,
    /// 3-D displacement, metres (adds to the path length).
    pub displacement: f32,
    pub floor_changed: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MotionResult {
    pub collided: bool,
    pub displacement: f32,
    pub floor_changed: bool,
    /// On a flight (the emulator applies stair-gait limits there).
    pub on_stairs: bool,
    /// Some input was clamped to its limit.
    pub clamped: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MotionError {
    NonFinite,
    BadDt,
}

impl std::fmt::Display for MotionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{self:?}")
    }
}
impl std::error::Error for MotionError {}

/// Velocity limits of the integrator (well above a Go1's).
pub const MAX_SPEED: f32 = 3.0;
pub const MAX_YAW_RATE: f32 = 6.0;
pub const MAX_DT: f32 = 1.0;

/// Sub-step length of the straight-line move, then bisection to the boundary.
const SUB: f32 = 0.02;

impl NavGrid {
    /// An agent standing at (x, y) on the surface nearest `z_hint`, if navigable.
    pub fn place(&self, x: f32, y: f32, z_hint: f32, yaw: f32) -> Option<AgentState> {
        let (floor, z) = self.locate(x, y, z_hint)?;
        Some(AgentState {
            x,
            y,
            z,
            floor,
            yaw: wrap_angle(yaw),
            pitch: 0.0,
        })
    }

    /// Move along (dx, dy) until blocked, without sliding. Returns the horizontal distance moved.
    fn slide_free_move(&self, s: &mut AgentState, dx: f32, dy: f32) -> f32 {
        let len = (dx * dx + dy * dy).sqrt();
        if len < 1e-9 || self.surface(s.floor, s.x, s.y).is_none() {
            return 0.0;
        }
        let (ux, uy) = (dx / len, dy / len);
        let n = (len / SUB).ceil() as usize;
        let mut done = 0.0f32;
        for i in 1..=n {
            let d = (i as f32 * SUB).min(len);
            match self.step_to(s.floor, s.z, s.x + ux * (d - done), s.y + uy * (d - done)) {
                Some((l, z)) => {
                    s.x += ux * (d - done);
                    s.y += uy * (d - done);
                    s.floor = l;
                    s.z = z;
                    done = d;
                }
                None => {
                    // Bisect towards the boundary inside the failed sub-step.
                    let (mut lo, mut hi) = (0.0f32, d - done);
                    for _ in 0..8 {
                        let mid = 0.5 * (lo + hi);
                        if self
                            .step_to(s.floor, s.z, s.x + ux * mid, s.y + uy * mid)
                            .is_some()
                        {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    if lo > 0.0 {
                        if let Some((l, z)) =
                            self.step_to(s.floor, s.z, s.x + ux * lo, s.y + uy * lo)
                        {
                            s.x += ux * lo;
                            s.y += uy * lo;
                            s.floor = l;
                            s.z = z;
                            done += lo;
                        }
                    }
                    break;
                }
            }
        }
        done
    }

    /// One discrete action. STOP does nothing here (the episode runner ends the episode).
    pub fn step(&self, s: &mut AgentState, a: Action) -> StepResult {
        let before = *s;
        match a {
            Action::Stop => return StepResult::default(),
            Action::TurnLeft => s.yaw = wrap_angle(s.yaw + TURN_DEG.to_radians()),
            Action::TurnRight => s.yaw = wrap_angle(s.yaw - TURN_DEG.to_radians()),
            Action::LookUp => {
                s.pitch = (s.pitch + TILT_DEG.to_radians()).min(MAX_PITCH_DEG.to_radians())
            }
            Action::LookDown => {
                s.pitch = (s.pitch - TILT_DEG.to_radians()).max(-MAX_PITCH_DEG.to_radians())
            }
            Action::MoveForward => {
                let (sy, cy) = s.yaw.sin_cos();
                let moved = self.slide_free_move(s, FORWARD_STEP * cy, FORWARD_STEP * sy);
                return StepResult {
                    collided: moved * moved + 1e-5 < FORWARD_STEP * FORWARD_STEP,
                    displacement: dist3(&before, s),
                    floor_changed: before.floor != s.floor,
                };
            }
        }
        StepResult::default()
    }

    /// Integrate body-frame velocities (vx forward, vy left, m/s; yaw_rate rad/s) over dt s.
    pub fn integrate(
        &self,
        s: &mut AgentState,
        vx: f32,
        vy: f32,
        yaw_rate: f32,
        dt: f32,
    ) -> Result<MotionResult, MotionError> {
        if !(vx.is_finite() && vy.is_finite() && yaw_rate.is_finite() && dt.is_finite()) {
            return Err(MotionError::NonFinite);
        }
        if dt <= 0.0 || dt > MAX_DT {
            return Err(MotionError::BadDt);
        }
        let speed = (vx * vx + vy * vy).sqrt();
        let k = if speed > MAX_SPEED {
            MAX_SPEED / speed
        } else {
            1.0
        };
        let w = yaw_rate.clamp(-MAX_YAW_RATE, MAX_YAW_RATE);
        let clamped = k < 1.0 || w != yaw_rate;
        let before = *s;
        let mid = s.yaw + 0.5 * w * dt;
        let (sy, cy) = mid.sin_cos();
        let (bx, by) = (vx * k * dt, vy * k * dt);
        let (dx, dy) = (bx * cy - by * sy, bx * sy + by * cy);
        let asked = (dx * dx + dy * dy).sqrt();
        let moved = self.slide_free_move(s, dx, dy);
        s.yaw = wrap_angle(s.yaw + w * dt);
        Ok(MotionResult {
            collided: asked > 0.0
                && moved * moved + 1e-5 * (asked / FORWARD_STEP).powi(2) < asked * asked,
            displacement: dist3(&before, s),
            floor_changed: before.floor != s.floor,
            on_stairs: self.is_stair(s.floor, s.x, s.y),
            clamped,
        })
    }

    pub fn on_stairs(&self, s: &AgentState) -> bool {
        self.is_stair(s.floor, s.x, s.y)
    }
}

fn dist3(a: &AgentState, b: &AgentState) -> f32 {
    ((a.x - b.x).powi(2) + (a.y - b.y).powi(2) + (a.z - b.z).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::World;

    fn world() -> World {
        World::generate(200_000)
    }

    #[test]
    fn walls_stop_without_sliding() {
        let w = world();
        let nav = &w.nav;
        // Walk west from a navigable cell until blocked; the heading never changes and y is kept.
        let n = (0..nav.nav.len())
            .find(|&n| nav.nav[n] && nav.stair[n] == 0)
            .unwrap();
        let c = nav.center(n);
        let mut s = nav.place(c[0], c[1], c[2], 0.3).unwrap();
        let mut collided = false;
        for _ in 0..200 {
            let before = s;
            let r = nav.step(&mut s, Action::MoveForward);
            let (dx, dy) = (s.x - before.x, s.y - before.y);
            if dx.abs() + dy.abs() > 1e-6 {
                assert!((dy.atan2(dx) - 0.3).abs() < 1e-3, "direction changed");
            }
            if r.collided {
                collided = true;
                assert!(nav.step(&mut s.clone(), Action::MoveForward).displacement < 0.01);
                break;
            }
        }
        assert!(collided);
    }

    #[test]
    fn stairs_change_floor_both_ways() {
        let w = world();
        let nav = &w.nav;
        let f = &w.building.flights[0];
        let [x0, y0, x1, y1] = f.run.world();
        let yc = 0.5 * (y0 + y1);
        let (start_x, yaw) = if f.ascend > 0 {
            (x0 - 0.4, 0.0)
        } else {
            (x1 + 0.4, std::f32::consts::PI)
        };
        let mut s = nav.place(start_x, yc, f.z0, yaw).unwrap();
        assert_eq!(s.floor, f.lower);
        let mut saw_stairs = false;
        for _ in 0..60 {
            nav.step(&mut s, Action::MoveForward);
            saw_stairs |= nav.on_stairs(&s);
            if s.floor == f.lower + 1 {
                break;
            }
        }
        assert!(saw_stairs);
        assert_eq!(s.floor, f.lower + 1);
        assert!((s.z - (f.z0 + f.rise_total)).abs() < 1e-3);
        // Turn around and walk down.
        for _ in 0..6 {
            nav.step(&mut s, Action::TurnLeft);
        }
        for _ in 0..60 {
            nav.step(&mut s, Action::MoveForward);
            if s.floor == f.lower && !nav.on_stairs(&s) {
                break;
            }
        }
        assert_eq!(s.floor, f.lower);
        assert!((s.z - f.z0).abs() < 1e-3);
    }

    #[test]
    fn integrate_rejects_bad_input_and_clamps() {
        let w = world();
        let nav = &w.nav;
        let n = (0..nav.nav.len()).find(|&n| nav.nav[n]).unwrap();
        let c = nav.center(n);
        let mut s = nav.place(c[0], c[1], c[2], 0.0).unwrap();
        let before = s;
        assert_eq!(
            nav.integrate(&mut s, f32::NAN, 0.0, 0.0, 0.02),
            Err(MotionError::NonFinite)
        );
        assert_eq!(
            nav.integrate(&mut s, 0.1, 0.0, 0.0, -1.0),
            Err(MotionError::BadDt)
        );
        assert_eq!(s, before);
        let r = nav.integrate(&mut s, 100.0, 0.0, 100.0, 0.01).unwrap();
        assert!(r.clamped);
        // Off-grid poses are handled without panics.
        let mut off = AgentState {
            x: -50.0,
            y: 1e9,
            ..before
        };
        assert!(nav.step(&mut off, Action::MoveForward).collided);
        assert!(
            nav.integrate(&mut off, 0.5, 0.0, 0.0, 0.1)
                .unwrap()
                .collided
        );
    }
}
