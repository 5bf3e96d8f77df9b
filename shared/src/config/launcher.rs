//! `[launcher]`: how `mfnp run` supervises the graph.

use serde::{Deserialize, Serialize};

use super::Problems;

pub const PROCESS_NAMES: [&str; 6] = [
    "perception",
    "mapper",
    "planner",
    "decider",
    "go1-driver",
    "recorder",
];

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct LauncherConfig {
    /// Which processes to start (default: all that the run mode needs).
    pub processes: Vec<String>,
    /// Directory of the process binaries (empty: next to the `mfnp` binary).
    pub bin_dir: String,
    pub restart_backoff_ms: u64,
    pub max_backoff_ms: u64,
    /// Give up on a process after this many restarts in a row without a stable minute.
    pub max_restarts: u32,
    /// How long children get to exit after SIGTERM before SIGKILL.
    pub stop_timeout_ms: u64,
}

impl Default for LauncherConfig {
    fn default() -> Self {
        Self {
            processes: Vec::new(),
            bin_dir: String::new(),
            restart_backoff_ms: 250,
            max_backoff_ms: 8000,
            max_restarts: 10,
            stop_timeout_ms: 3000,
        }
    }
}

impl LauncherConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        for (i, name) in self.processes.iter().enumerate() {
            if !PROCESS_NAMES.contains(&name.as_str()) {
                p.add(
                    &format!("launcher.processes[{i}]"),
                    format!("unknown process {name:?}"),
                );
            }
        }
        if self.restart_backoff_ms == 0 || self.restart_backoff_ms > self.max_backoff_ms {
            p.add(
                "launcher.restart_backoff_ms",
                "must be > 0 and <= max_backoff_ms",
            );
        }
    }
}
