//! Habitat ObjectNav metrics (habitat-lab nav.py): success, SPL, SoftSPL, DTG; summaries
//! overall and per split.

use crate::episode::Split;
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeResult {
    pub episode_id: String,
    pub seed: u64,
    pub category: String,
    pub split: Split,
    pub start_floor: usize,
    pub final_floor: usize,
    pub success: bool,
    pub spl: f32,
    pub softspl: f32,
    /// Geodesic distance to the nearest view point at the end.
    pub dtg: f32,
    /// Shortest-path length at the start (l).
    pub geodesic_distance: f32,
    pub steps: usize,
    pub stopped: bool,
    /// Summed 3-D displacement (p).
    pub path_length: f32,
    pub floor_changes: usize,
    pub collisions: usize,
}

/// SPL = S l / max(l, p).
pub fn spl(success: bool, l: f32, p: f32) -> f32 {
    if success && l > 0.0 {
        l / l.max(p)
    } else {
        0.0
    }
}

/// SoftSPL = max(0, 1 - dtg / l) * l / max(l, p).
pub fn softspl(dtg: f32, l: f32, p: f32) -> f32 {
    if l <= 0.0 || !dtg.is_finite() {
        return 0.0;
    }
    (1.0 - dtg / l).max(0.0) * l / l.max(p)
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Summary {
    pub n: usize,
    pub sr: f32,
    pub spl: f32,
    pub softspl: f32,
    pub dtg: f32,
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SplitSummary {
    pub n: usize,
    pub sr: f32,
    pub spl: f32,
    pub softspl: f32,
    pub dtg: f32,
    pub same_floor: Summary,
    pub other_floor: Summary,
}

pub fn summarize(results: &[EpisodeResult]) -> SplitSummary {
    let part = |f: &dyn Fn(&EpisodeResult) -> bool| {
        let v: Vec<&EpisodeResult> = results.iter().filter(|r| f(r)).collect();
        let n = v.len();
        let mean = |g: &dyn Fn(&EpisodeResult) -> f32| {
            if n == 0 {
                0.0
            } else {
                (v.iter().map(|r| g(r) as f64).sum::<f64>() / n as f64) as f32
            }
        };
        Summary {
            n,
            sr: mean(&|r| r.success as u8 as f32),
            spl: mean(&|r| r.spl),
            softspl: mean(&|r| r.softspl),
            // Unreachable ends would make the mean infinite; cap at the start distance.
            dtg: mean(&|r| {
                if r.dtg.is_finite() {
                    r.dtg
                } else {
                    r.geodesic_distance
                }
            }),
        }
    };
    let all = part(&|_| true);
    SplitSummary {
        n: all.n,
        sr: all.sr,
        spl: all.spl,
        softspl: all.softspl,
        dtg: all.dtg,
        same_floor: part(&|r| r.split == Split::SameFloor),
        other_floor: part(&|r| r.split == Split::OtherFloor),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spl_formulas() {
        assert_eq!(spl(true, 5.0, 10.0), 0.5);
        assert_eq!(spl(true, 5.0, 4.0), 1.0);
        assert_eq!(spl(false, 5.0, 5.0), 0.0);
        assert!((softspl(1.0, 5.0, 10.0) - 0.4).abs() < 1e-6);
        assert_eq!(softspl(6.0, 5.0, 5.0), 0.0);
    }
}
