//! `[driver]`: the Go1 link.

use serde::{Deserialize, Serialize};

use super::Problems;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DriverConfig {
    /// The robot's sport-mode computer (high-level UDP).
    pub robot: String,
    pub local_port: u16,
    /// Local address to bind (0.0.0.0 on the robot's network).
    pub bind_addr: String,
    pub rate_hz: f32,
    /// HighCmd levelFlag (0xEE = high level; some firmware wants 0x00).
    pub level_flag: u8,
    /// No valid command for this long: stand still.
    pub deadman_ms: u64,
    /// No valid state for this long: the link is lost.
    pub link_timeout_ms: u64,
    /// Publish robot/state at this rate.
    pub state_rate_hz: f32,
    pub max_accel: f32,
    pub max_yaw_accel: f32,
    /// Stand still this long before exiting on SIGTERM.
    pub stop_hold_ms: u64,
    /// SCHED_FIFO priority for the send loop (0 = do not ask).
    pub realtime_priority: i32,
    /// CPU to pin the send loop to (-1 = no pinning).
    pub cpu: i32,
}

impl Default for DriverConfig {
    fn default() -> Self {
        Self {
            robot: "192.168.123.161:8082".into(),
            local_port: 8090,
            bind_addr: "0.0.0.0".into(),
            rate_hz: 500.0,
            level_flag: 0xEE,
            deadman_ms: 100,
            link_timeout_ms: 1000,
            state_rate_hz: 100.0,
            max_accel: 1.0,
            max_yaw_accel: 2.0,
            stop_hold_ms: 500,
            realtime_priority: 0,
            cpu: -1,
        }
    }
}

impl DriverConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        if self.robot.parse::<std::net::SocketAddr>().is_err() {
            p.add("driver.robot", "must be IP:PORT");
        }
        if self.bind_addr.parse::<std::net::IpAddr>().is_err() {
            p.add("driver.bind_addr", "must be an IP address");
        }
        p.range("driver.rate_hz", self.rate_hz as f64, 100.0, 1000.0);
        if !(10..=1000).contains(&self.deadman_ms) {
            p.add("driver.deadman_ms", "must be 10..=1000");
        }
        if !(50..=10_000).contains(&self.link_timeout_ms) {
            p.add("driver.link_timeout_ms", "must be 50..=10000");
        }
        p.range(
            "driver.state_rate_hz",
            self.state_rate_hz as f64,
            10.0,
            1000.0,
        );
        p.range("driver.max_accel", self.max_accel as f64, 0.1, 10.0);
        p.range("driver.max_yaw_accel", self.max_yaw_accel as f64, 0.1, 20.0);
        if !(0..=99).contains(&self.realtime_priority) {
            p.add("driver.realtime_priority", "must be 0..=99");
        }
    }
}
