//! Whether the stairs the planner keeps off shut the agent in, so that it must walk off over
//! them: it stands on a stair cell, or in a small pocket that stair cells and obstacles close
//! round it (a landing or a tread the map did not label as stairs). The question is asked of
//! the raw map, not the inflated grid: an agent inside an obstacle's inflation band is not in a
//! flight, and keeps the stairs off.
//!
//! val 00083: the robot slipped down a flight while exploring, stood on such a gap between two
//! labelled runs of the flight, and turned on the spot for 420 steps with every frontier
//! "unreachable" round the stairs.

/// A pocket holds at most this many free cells (2 m^2 at 5 cm: a landing of a turning flight);
/// a flood that finds more, or reaches the map's edge, is in the open.
pub const POCKET_CELLS: usize = 800;

/// Reusable flood buffers (the mark plane is cleared cell by cell after each probe).
#[derive(Debug, Clone)]
pub struct PocketProbe {
    /// Most free cells a pocket holds ([`POCKET_CELLS`]).
    pub max_cells: usize,
    mark: Vec<u8>,
    stack: Vec<u32>,
    seen: Vec<u32>,
}

impl Default for PocketProbe {
    fn default() -> Self {
        Self {
            max_cells: POCKET_CELLS,
            mark: Vec::new(),
            stack: Vec::new(),
            seen: Vec::new(),
        }
    }
}

impl PocketProbe {
    /// True if `agent` stands on an `avoid` cell (> 0), or the 4-connected cells it reaches
    /// that are neither avoided nor obstacle (> `threshold`) number at most `max_cells`
    /// and none lies on the map's edge. Planes of the wrong size or an agent off the map: false.
    pub fn shut_in(
        &mut self,
        avoid: &[u8],
        obstacle: &[u8],
        threshold: u8,
        (rows, cols): (usize, usize),
        agent: (usize, usize),
    ) -> bool {
        let n = rows * cols;
        if avoid.len() != n || obstacle.len() != n || agent.0 >= rows || agent.1 >= cols {
            return false;
        }
        let start = agent.0 * cols + agent.1;
        if avoid[start] > 0 {
            return true;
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
            if self.seen.len() > self.max_cells
                || r == 0
                || c == 0
                || r + 1 == rows
                || c + 1 == cols
            {
                enclosed = false;
                break;
            }
            for j in [i - 1, i + 1, i - cols, i + cols] {
                if avoid[j] == 0 && obstacle[j] <= threshold && self.mark[j] == 0 {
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
    const GRID: (usize, usize) = (N, N);

    /// (avoid, obstacle): a wall along row 5 and stair runs in columns 5..=8 and 15..=18 below
    /// it, rows 6..=20; the gap between the runs is closed by stairs at row 21 unless
    /// `open_below`.
    fn flight(open_below: bool) -> (Vec<u8>, Vec<u8>) {
        let mut avoid = vec![0u8; N * N];
        let mut obstacle = vec![0u8; N * N];
        for c in 0..N {
            obstacle[5 * N + c] = 255;
        }
        for r in 6..=20 {
            for c in (5..=8).chain(15..=18) {
                avoid[r * N + c] = 1;
            }
        }
        if !open_below {
            for c in 9..15 {
                avoid[21 * N + c] = 1;
            }
        }
        (avoid, obstacle)
    }

    #[test]
    fn on_a_stair_cell_or_in_a_closed_gap() {
        let mut p = PocketProbe::default();
        let (avoid, obstacle) = flight(false);
        assert!(
            p.shut_in(&avoid, &obstacle, 0, GRID, (10, 6)),
            "on a stair cell"
        );
        // The gap, 6 x 15 cells, closed by the wall, the runs and the bottom row of stairs.
        assert!(p.shut_in(&avoid, &obstacle, 0, GRID, (10, 12)));
        let mut small = PocketProbe {
            max_cells: 50,
            ..PocketProbe::default()
        };
        assert!(
            !small.shut_in(&avoid, &obstacle, 0, GRID, (10, 12)),
            "90 cells is more than 50"
        );
        // Beside the flight, in the open.
        assert!(!p.shut_in(&avoid, &obstacle, 0, GRID, (10, 2)));
        // The marks were cleared: the same probe answers the same again.
        assert!(p.shut_in(&avoid, &obstacle, 0, GRID, (10, 12)));
    }

    #[test]
    fn an_open_gap_or_bad_input_is_not_shut_in() {
        let mut p = PocketProbe::default();
        let (avoid, obstacle) = flight(true);
        assert!(!p.shut_in(&avoid, &obstacle, 0, GRID, (10, 12)));
        let (avoid, obstacle) = flight(false);
        // A threshold at the wall's value opens the wall: the gap leaks north.
        assert!(!p.shut_in(&avoid, &obstacle, 255, GRID, (10, 12)));
        assert!(!p.shut_in(&avoid[..10], &obstacle, 0, GRID, (10, 12)));
        assert!(!p.shut_in(&avoid, &obstacle, 0, GRID, (N, 0)));
        // A pocket touching the map's edge is open (unknown beyond it).
        let mut edge = vec![1u8; N * N];
        edge[0] = 0;
        edge[1] = 0;
        assert!(!p.shut_in(&edge, &obstacle, 0, GRID, (0, 1)));
    }
}
