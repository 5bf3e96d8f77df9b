//! `[sim]`: the built-in simulator when it serves the graph.

use serde::{Deserialize, Serialize};

use super::Problems;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    /// Episode set: "val-mini", "val", "tune" or a seed range "START..END".
    pub episodes: String,
    /// Run at most this many episodes of the set (0 = all).
    pub limit: u32,
    /// Skip the first episodes of the set (used to split a set over parallel graphs).
    pub offset: u32,
    /// Take every `stride`-th episode after `offset`.
    pub stride: u32,
    /// Where per-episode results (JSON lines) and the summary are written.
    pub out_dir: String,
    /// Real-time mode: frames per second the simulated camera delivers.
    pub frame_rate_hz: f32,
    /// Real-time mode: the UDP address the Go1 emulator binds (the driver's `robot`).
    pub go1_emulator_addr: String,
    /// Real-time mode: where the driver sends instead of the emulator when a fault-injecting
    /// proxy sits in between (`mfnp soak` sets it; "" = straight to the emulator).
    pub robot_proxy_addr: String,
    /// Lockstep: republish the current frame if no answer came within this time, so that a
    /// restarted process picks the episode up again.
    pub lockstep_resend_ms: u64,
    /// Seed of the single building used when no episode set is run (real-time soak).
    pub building_seed: u64,
    /// Real-time mode: score the episode and end the run when the planner stands at the target
    /// (its STOP) or the step budget is spent, appending the result to `out_dir`'s
    /// `results.jsonl` (`mfnp eval --realtime`). Off: the episode has no end (soak, latency).
    pub realtime_scored: bool,
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            episodes: "val-mini".into(),
            limit: 0,
            offset: 0,
            stride: 1,
            out_dir: "out/run".into(),
            frame_rate_hz: 10.0,
            go1_emulator_addr: "127.0.0.1:18082".into(),
            robot_proxy_addr: String::new(),
            lockstep_resend_ms: 2000,
            building_seed: 1,
            realtime_scored: false,
        }
    }
}

impl SimConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        // `SET:N,N` picks episodes of SET by number (the numbers are checked when the set is built).
        let (e, picks) = match self.episodes.split_once(':') {
            Some((set, picks)) => (set, Some(picks)),
            None => (self.episodes.as_str(), None),
        };
        if picks.is_some_and(|p| p.split(',').any(|n| n.trim().parse::<u32>().is_err())) {
            p.add(
                "sim.episodes",
                "after SET: must come episode numbers separated by commas",
            );
        }
        let range_ok = e.split_once("..").is_some_and(
            |(a, b)| matches!((a.parse::<u64>(), b.parse::<u64>()), (Ok(a), Ok(b)) if a < b),
        );
        if !matches!(e, "val-mini" | "val" | "tune") && !range_ok {
            p.add(
                "sim.episodes",
                "must be val-mini, val, tune or START..END with START < END, optionally :N,N,...",
            );
        }
        if self.stride == 0 {
            p.add("sim.stride", "must be >= 1");
        }
        p.range("sim.frame_rate_hz", self.frame_rate_hz as f64, 0.5, 60.0);
        if self
            .go1_emulator_addr
            .parse::<std::net::SocketAddr>()
            .is_err()
        {
            p.add(
                "sim.go1_emulator_addr",
                "must be HOST:PORT with a numeric address",
            );
        }
        if !self.robot_proxy_addr.is_empty()
            && self
                .robot_proxy_addr
                .parse::<std::net::SocketAddr>()
                .is_err()
        {
            p.add(
                "sim.robot_proxy_addr",
                "must be empty or HOST:PORT with a numeric address",
            );
        }
        if self.lockstep_resend_ms < 100 {
            p.add("sim.lockstep_resend_ms", "must be >= 100");
        }
    }
}
