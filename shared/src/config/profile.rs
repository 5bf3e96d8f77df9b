//! `[profile]`: latency histograms written to files (`mfnp profile DIR` reads them).

use serde::{Deserialize, Serialize};

use super::Problems;

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ProfileConfig {
    /// Directory for `<process>.json` latency histograms; empty: histograms are kept in memory
    /// (and summarised in the exit log) but no files are written.
    pub dir: String,
    /// Seconds between periodic writes (a file is also written at exit).
    pub write_every_s: u32,
}

impl Default for ProfileConfig {
    fn default() -> Self {
        Self {
            dir: String::new(),
            write_every_s: 10,
        }
    }
}

impl ProfileConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        if !(1..=3600).contains(&self.write_every_s) {
            p.add("profile.write_every_s", "must be 1..=3600");
        }
    }
}
