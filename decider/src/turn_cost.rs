//! The turn a frontier costs before the walk to it starts (`decider.frontier_turn_m_per_rad`).
//! The frontier score S = B - alpha * D counts the metres of way, not the turn to face that way.
//! Counting it moved neither SR nor the share of turns on tuning buildings, so it is off by
//! default: the turns come from walking between two lattice headings, not from which frontier
//! is picked (`docs/evaluation-history.md`, stop 41).

use mfnp_planner::descent::steepest_step;
use mfnp_planner::fmm::FastMarcher;
use mfnp_planner::local_policy::wrap;

/// Bearing, radians in the map's convention (atan2(d_row, d_col), as the agent's yaw), of the way
/// from `agent` to `target` where it is `lead_cells` from the agent, read off `field`: the
/// agent's distance field (the frontier extraction's solve). Found by steepest descent from the
/// target. None when the target is not reached in the field or is that near already.
pub fn way_bearing(
    field: &FastMarcher,
    agent: (usize, usize),
    target: (usize, usize),
    lead_cells: f32,
) -> Option<f32> {
    let (mut r, mut c) = (target.0 as isize, target.1 as isize);
    let mut d = field.distance(r, c);
    if !d.is_finite() || d <= lead_cells {
        return None;
    }
    // Every move lowers the distance by at least a little, and there are at most rows * cols
    // cells: the bound only guards against a field that is not one (NaN never compares less).
    for _ in 0..field.rows() * field.cols() {
        if d <= lead_cells {
            break;
        }
        match steepest_step(field, (r, c), d, |_| true) {
            Some(step) => ((r, c), d) = (step.cell, step.distance),
            None => break,
        }
    }
    let (dr, dc) = (r - agent.0 as isize, c - agent.1 as isize);
    (dr != 0 || dc != 0).then(|| (dr as f32).atan2(dc as f32))
}

/// Metres of way the turn from `yaw` to `bearing` counts as, at `m_per_rad`.
pub fn turn_m(yaw: f32, bearing: f32, m_per_rad: f32) -> f32 {
    wrap(bearing - yaw).abs() * m_per_rad
}

/// What a candidate's score loses to the turn from the agent's heading to its way (the bearing
/// `lead_cells` along it, where the planner aims), at `alpha` per metre like D.
#[derive(Debug, Clone, Copy)]
pub struct TurnCost {
    /// 0 (the default) switches the term off.
    pub m_per_rad: f32,
    pub alpha: f32,
    pub lead_cells: f32,
    pub yaw: f32,
    pub agent: (usize, usize),
}

impl TurnCost {
    /// The loss for candidate `cell`, its way read off `field` (the agent's distance field);
    /// 0 when the term is off, the heading unknown or the way not found.
    pub fn score_loss(&self, cell: (usize, usize), field: &FastMarcher) -> f32 {
        if self.m_per_rad <= 0.0 || !self.yaw.is_finite() {
            return 0.0;
        }
        way_bearing(field, self.agent, cell, self.lead_cells)
            .map_or(0.0, |b| self.alpha * turn_m(self.yaw, b, self.m_per_rad))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use mfnp_planner::fmm::{SolveOptions, Sources};
    use std::f32::consts::{FRAC_PI_2, PI};

    /// A 40x40 room with a wall across row 20 from column 0 to 29: the way from the agent
    /// (row 30, column 5) to a cell beyond the wall (row 10, column 5) starts east, along the
    /// wall to its end, though the cell lies straight north (row - 20).
    fn walled() -> (FastMarcher, (usize, usize)) {
        let (rows, cols) = (40, 40);
        let mut free = vec![1u8; rows * cols];
        for c in 0..30 {
            free[20 * cols + c] = 0;
        }
        let agent = (30, 5);
        let mut fm = FastMarcher::new();
        fm.solve(
            &free,
            rows,
            cols,
            Sources::Cells(&[agent]),
            &SolveOptions::default(),
        )
        .unwrap();
        (fm, agent)
    }

    #[test]
    fn the_way_round_a_wall_starts_along_it() {
        let (fm, agent) = walled();
        let b = way_bearing(&fm, agent, (10, 5), 5.0).unwrap();
        // East is 0; the straight line would be -90 degrees (row decreasing).
        assert!(b.abs() < 0.6, "bearing {b}");
        let straight = way_bearing(&fm, agent, (30, 35), 5.0).unwrap();
        assert!(straight.abs() < 0.05, "open way east: {straight}");
        let north = way_bearing(&fm, agent, (24, 5), 2.0).unwrap();
        assert!((north + FRAC_PI_2).abs() < 0.05, "open way north: {north}");
    }

    #[test]
    fn near_unreached_and_blocked_targets_have_no_bearing() {
        let (fm, agent) = walled();
        assert_eq!(way_bearing(&fm, agent, (30, 7), 5.0), None);
        assert_eq!(way_bearing(&fm, agent, (20, 3), 5.0), None, "a wall cell");
        assert_eq!(way_bearing(&fm, agent, (50, 3), 5.0), None, "outside");
    }

    #[test]
    fn turns_count_the_shorter_way_round() {
        assert!((turn_m(0.0, PI, 0.5) - PI * 0.5).abs() < 1e-5);
        assert!((turn_m(3.0, -3.0, 1.0) - (2.0 * PI - 6.0)).abs() < 1e-4);
        assert_eq!(turn_m(1.0, 1.0, 0.477), 0.0);
    }

    #[test]
    fn the_score_loss_is_the_turn_at_alpha_per_metre_and_off_without_a_heading() {
        let (fm, agent) = walled();
        let cost = TurnCost {
            m_per_rad: 0.5,
            alpha: 2.0,
            lead_cells: 2.0,
            // Facing east; the way north is a quarter turn.
            yaw: 0.0,
            agent,
        };
        let loss = cost.score_loss((24, 5), &fm);
        assert!((loss - 2.0 * 0.5 * FRAC_PI_2).abs() < 0.1, "loss {loss}");
        assert_eq!(cost.score_loss((30, 7), &fm), 0.0, "too near for a way");
        let off = TurnCost {
            m_per_rad: 0.0,
            ..cost
        };
        assert_eq!(off.score_loss((24, 5), &fm), 0.0);
        let no_heading = TurnCost {
            yaw: f32::NAN,
            ..cost
        };
        assert_eq!(no_heading.score_loss((24, 5), &fm), 0.0);
    }
}
