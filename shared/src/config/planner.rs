//! `[planner]`: the real-time control loop and its planning parameters.

use serde::{Deserialize, Serialize};

use super::Problems;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlannerConfig {
    /// Real-time loop rate: a command goes out at least this often.
    pub rate_hz: f32,
    /// Real time: also answer every new local map at once instead of at the next tick (the
    /// fixed rate still holds between maps).
    pub wake_on_map: bool,
    /// Real time: re-plans (inflation and fast marching for a new map or goal) run on their
    /// own thread, and the tick pursues the field in hand until the new one is in, so a
    /// re-plan longer than a period does not hold up the command. Off = inside the tick, with
    /// the last command sent again before each re-plan to cover it.
    pub replan_in_thread: bool,
    /// How long a command stays valid (the driver's deadman uses it).
    pub cmd_valid_ms: u64,
    /// Maps or poses older than this are stale: stand still.
    pub stale_ms: u64,
    pub robot_radius_m: f32,
    /// Extra clearance added to the radius when inflating obstacles.
    pub clearance_m: f32,
    /// Stop this close to an object goal.
    pub stop_radius_m: f32,
    /// Lockstep short-term goals pay up to `clearance_cost_weight * band` extra cells of
    /// distance near obstacles, falling to 0 this far from them (L3MVN's 9x9 band is 0.2 m at
    /// 5 cm cells). 0 switches it off.
    pub clearance_cost_band_m: f32,
    pub clearance_cost_weight: f32,
    /// Lockstep: steer at the farthest point in line of sight this far along the way from the
    /// short-term goal, not at the short-term goal one step ahead (fewer zigzag turns).
    /// 0 = steer at the short-term goal.
    pub aim_m: f32,
    /// ... used only when it lies beyond the short-term goal and within this angle of it; 180
    /// = always (the default: a 45 degree guard cost same-floor episodes, 0.912 against 0.963
    /// on 160 tuning episodes, `out/sweep14`). A way bending back past the agent puts the aim
    /// beside it, where its bearing can fall between two whole turns; forgetting collision
    /// marks when boxed in keeps such an agent moving on its own.
    pub aim_within_deg: f32,
    /// Lockstep: while walking, keep stepping forward until the aim is this far off the
    /// heading (the dead band when turning is 15 degrees, half a turn). A way between two
    /// headings of the 30 degree lattice otherwise costs a turn each way per step or two (left,
    /// forward, right, forward). 15 = no hysteresis. 20 won 17 more episodes than 15 of 320 on
    /// tuning buildings 0..64 (25: 4 of 160), `docs/evaluation-history.md`, stop 41.
    pub walk_deadband_deg: f32,
    /// Lockstep: STOP at an object goal from up to this far when no step brings the agent
    /// nearer (it stands as close as the inflated map lets it).
    pub stall_stop_m: f32,
    /// Lockstep: an object goal cut off by the map is approached at the nearest reachable
    /// point; STOP there when that point is at most this far from the goal. 0 = never. The
    /// success zone reaches 1 m from the object's box (its view points lie on a 0.1 m grid) and
    /// the goal point is a mapped cell of its surface, so 1.05 m (0.8 m before: val 00171
    /// turned on the spot 1.03 m away, in the zone, for 90 steps, as good as a timeout).
    pub approach_stop_m: f32,
    /// Lockstep: when the step along the planned heading is blocked in the inflated map and
    /// every clear whole-turn heading leads uphill, step on anyway if the robot's own radius
    /// fits. A passage the inflation leaves two or three cells wide can lie between two
    /// headings of the 30 degree lattice; without this the agent walks away and back for the
    /// rest of the episode (val 00277). Off = the inflated map alone.
    pub body_step: bool,
    /// STOP at an object goal only where no structure (an obstacle no frame labelled as an
    /// object: a wall) lies between the robot and the object, not from the far side of the wall
    /// it stands against (val 00175, 00192; `planner/src/sight.rs`). Off = anywhere within the
    /// goal's radius.
    pub stop_in_sight: bool,
    /// Real time: forward commands held this long with less than `stuck_min_progress_m` of
    /// displacement mean the dog is stuck (against something the map does not show): mark the
    /// cells ahead, back off, turn away (`planner/src/stuck.rs`). Slippery floors or a slow
    /// pose source may want it longer; the soak's held-forward check reads it.
    pub stuck_window_s: f32,
    pub stuck_min_progress_m: f32,
    /// Velocity limits (trot); the stair gait limits are the Go1's own.
    pub max_vx: f32,
    pub max_vy: f32,
    pub max_yaw_rate: f32,
}

impl Default for PlannerConfig {
    fn default() -> Self {
        Self {
            rate_hz: 50.0,
            wake_on_map: true,
            replan_in_thread: true,
            cmd_valid_ms: 40,
            stale_ms: 1000,
            robot_radius_m: 0.18,
            clearance_m: 0.05,
            stop_radius_m: 0.25,
            clearance_cost_band_m: 0.2,
            clearance_cost_weight: 1.0,
            aim_m: 1.0,
            aim_within_deg: 180.0,
            walk_deadband_deg: 20.0,
            stall_stop_m: 0.5,
            approach_stop_m: 1.05,
            body_step: true,
            stop_in_sight: true,
            stuck_window_s: 2.0,
            stuck_min_progress_m: 0.1,
            max_vx: 0.6,
            max_vy: 0.3,
            max_yaw_rate: 1.2,
        }
    }
}

impl PlannerConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        p.range("planner.rate_hz", self.rate_hz as f64, 1.0, 500.0);
        if !(20..=1000).contains(&self.cmd_valid_ms) {
            p.add("planner.cmd_valid_ms", "must be 20..=1000");
        } else if self.rate_hz > 0.0 && (self.cmd_valid_ms as f32) < 1500.0 / self.rate_hz {
            // Shorter than 1.5 periods, the driver's deadman would fire between two commands.
            p.add(
                "planner.cmd_valid_ms",
                "must be at least 1.5 periods of planner.rate_hz",
            );
        }
        if self.stale_ms < 50 {
            p.add("planner.stale_ms", "must be >= 50");
        }
        p.range(
            "planner.robot_radius_m",
            self.robot_radius_m as f64,
            0.05,
            1.0,
        );
        p.range("planner.clearance_m", self.clearance_m as f64, 0.0, 1.0);
        p.range(
            "planner.stop_radius_m",
            self.stop_radius_m as f64,
            0.05,
            2.0,
        );
        p.range(
            "planner.clearance_cost_band_m",
            self.clearance_cost_band_m as f64,
            0.0,
            1.0,
        );
        p.range(
            "planner.clearance_cost_weight",
            self.clearance_cost_weight as f64,
            0.0,
            10.0,
        );
        p.range("planner.aim_m", self.aim_m as f64, 0.0, 5.0);
        p.range(
            "planner.aim_within_deg",
            self.aim_within_deg as f64,
            0.0,
            180.0,
        );
        p.range(
            "planner.walk_deadband_deg",
            self.walk_deadband_deg as f64,
            15.0,
            60.0,
        );
        p.range("planner.stall_stop_m", self.stall_stop_m as f64, 0.0, 2.0);
        p.range(
            "planner.approach_stop_m",
            self.approach_stop_m as f64,
            0.0,
            2.0,
        );
        p.range(
            "planner.stuck_window_s",
            self.stuck_window_s as f64,
            0.5,
            60.0,
        );
        p.range(
            "planner.stuck_min_progress_m",
            self.stuck_min_progress_m as f64,
            0.01,
            1.0,
        );
        p.range("planner.max_vx", self.max_vx as f64, 0.0, 1.5);
        p.range("planner.max_vy", self.max_vy as f64, 0.0, 1.0);
        p.range("planner.max_yaw_rate", self.max_yaw_rate as f64, 0.0, 4.0);
    }
}
