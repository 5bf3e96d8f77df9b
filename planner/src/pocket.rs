//! Whether the agent stands in a small pocket of free cells, closed round it. The planner asks
//! after keeping the stairs off: if that shuts the agent in, it is in the flight (on a landing
//! or a tread the map did not label as stairs) and has to walk off along the flight, so the
//! stair layer is dropped, as it is when the agent stands on a stair cell.
//!
//! val 00083: the robot slipped down a flight while exploring, stood on such a gap between two
//! labelled runs of the flight, and turned on the spot for 420 steps with every frontier
//! "unreachable" round the stairs.

/// A pocket holds at most this many free cells (2 m^2 at 5 cm: a landing of a turning flight);
/// a flood that finds more, or reaches the map's edge, is in the open.
pub const POCKET_CELLS: usize = 800;

/// Reusable flood buffers (the mark plane is cleared cell by cell after each probe).
#[derive(Debug, Clone, Default)]
pub struct PocketProbe {
    mark: Vec<u8>,
    stack: Vec<u32>,
    seen: Vec<u32>,
}

impl PocketProbe {
    /// True if the 4-connected free cells (`free[i] > 0`) reached from `agent` number at most
    /// `max_cells` and none lies on the map's edge. A plane of the wrong size or an agent off
    /// the map or on a blocked cell is no pocket (nothing to say about it).
    pub fn enclosed(
        &mut self,
        free: &[u8],
        rows: usize,
        cols: usize,
        agent: (usize, usize),
        max_cells: usize,
    ) -> bool {
        let n = rows * cols;
        if free.len() != n || agent.0 >= rows || agent.1 >= cols {
            return false;
        }
        let start = agent.0 * cols + agent.1;
        if free[start] == 0 {
            return false;
        }
        self.mark.resize(n, 0);
        self.stack.clear();
        self.seen.clear();
        self.mark[start] = 1;
        self.seen.push(start as u32);
        self.stack.push(start as u32);
        let mut enclosed = true;
        while let Some(i) = self.stack.pop() {
            let i = i as usize;
            let (r, c) = (i / cols, i % cols);
            if self.seen.len() > max_cells || r == 0 || c == 0 || r + 1 == rows || c + 1 == cols {
                enclosed = false;
                break;
            }
            for j in [i - 1, i + 1, i - cols, i + cols] {
                if free[j] > 0 && self.mark[j] == 0 {
                    self.mark[j] = 1;
                    self.seen.push(j as u32);
                    self.stack.push(j as u32);
                }
            }
        }
        for &i in &self.seen {
            self.mark[i as usize] = 0;
        }
        enclosed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const N: usize = 30;

    /// Free everywhere but a wall along row 5 and stair runs in columns 5..=8 and 15..=18
    /// below it, rows 6..=20; the gap between the runs is closed at row 21 unless `open_below`.
    fn flight(open_below: bool) -> Vec<u8> {
        let mut free = vec![1u8; N * N];
        for c in 0..N {
            free[5 * N + c] = 0;
        }
        for r in 6..=20 {
            for c in (5..=8).chain(15..=18) {
                free[r * N + c] = 0;
            }
        }
        if !open_below {
            for c in 9..15 {
                free[21 * N + c] = 0;
            }
        }
        free
    }

    #[test]
    fn a_closed_gap_is_a_pocket() {
        let mut p = PocketProbe::default();
        let free = flight(false);
        // The gap, 6 x 15 cells, closed by wall, runs and the bottom row of stairs.
        assert!(p.enclosed(&free, N, N, (10, 12), POCKET_CELLS));
        assert!(
            !p.enclosed(&free, N, N, (10, 12), 50),
            "90 cells is more than 50"
        );
        // Beside the flight, in the open.
        assert!(!p.enclosed(&free, N, N, (10, 2), POCKET_CELLS));
        // The marks were cleared: the same probe answers the same again.
        assert!(p.enclosed(&free, N, N, (10, 12), POCKET_CELLS));
    }

    #[test]
    fn an_open_gap_or_bad_input_is_no_pocket() {
        let mut p = PocketProbe::default();
        assert!(!p.enclosed(&flight(true), N, N, (10, 12), POCKET_CELLS));
        let free = flight(false);
        assert!(
            !p.enclosed(&free, N, N, (10, 6), POCKET_CELLS),
            "on a blocked cell"
        );
        assert!(!p.enclosed(&free[..10], N, N, (10, 12), POCKET_CELLS));
        assert!(!p.enclosed(&free, N, N, (N, 0), POCKET_CELLS));
        // A pocket touching the map's edge is open (unknown beyond it).
        let mut edge = vec![0u8; N * N];
        edge[0] = 1;
        edge[1] = 1;
        assert!(!p.enclosed(&edge, N, N, (0, 1), POCKET_CELLS));
    }
}
