//! Which cells a fast marching solve from one cell would reach, without its distances: a
//! breadth-first flood over the same 4-connected traversible cells, a small fraction of a
//! solve's cost. The planner asks it whether a goal is cut off from the agent before it
//! solves, and which cells the agent can reach when it is (`field`).

use crate::grid::{check_len, SizeError};
use crate::mask_scan::for_each_set;

/// Outcome of a flood.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flood {
    /// A solve from the sources would reach the start: the flood met a cell one step from a
    /// source (or the start is one) and stopped there.
    Found,
    /// Every cell connected to the start was reached, and none is one step from a source.
    Exhausted,
}

// Cell states in the padded grid; the one-cell pad is CLOSED, so no neighbour needs a bounds
// check.
const CLOSED: u8 = 0;
const OPEN: u8 = 1;
/// Open and one step from a source (a source itself, or a free neighbour of one).
const TARGET: u8 = 2;
const REACHED: u8 = 3;

/// The reached cells of the last flood and the queue to flood again, reused across calls.
#[derive(Debug, Default)]
pub struct Reach {
    rows: usize,
    cols: usize,
    state: Vec<u8>,
    queue: Vec<u32>,
}

impl Reach {
    #[inline]
    fn pad(&self, r: usize, c: usize) -> usize {
        (r + 1) * (self.cols + 2) + c + 1
    }

    /// Floods from `start` over cells with `trav > 0`, breadth first. The start is reached even
    /// when it is blocked, as a solve's source is. With `sources` (a row-major mask, > 0 =
    /// source), it stops at the first cell one step from a source, which is where a solve
    /// from them would reach the start from (a solve seeds a source even when it is blocked,
    /// and never freezes a blocked cell: a blocked start is not reached from any source but
    /// itself). A start outside the grid reaches nothing.
    pub fn flood(
        &mut self,
        trav: &[u8],
        rows: usize,
        cols: usize,
        start: (usize, usize),
        sources: Option<&[u8]>,
    ) -> Result<Flood, SizeError> {
        check_len(rows, cols, &[trav.len()])?;
        if let Some(src) = sources {
            check_len(rows, cols, &[src.len()])?;
        }
        let n = rows * cols;
        let pw = cols + 2;
        self.rows = rows;
        self.cols = cols;
        self.state.clear();
        self.state.resize((rows + 2) * pw, CLOSED);
        if start.0 >= rows || start.1 >= cols {
            return Ok(Flood::Exhausted);
        }
        for (r, row) in trav.chunks_exact(cols).enumerate() {
            let base = (r + 1) * pw + 1;
            for (s, &t) in self.state[base..base + cols].iter_mut().zip(row) {
                *s = u8::from(t > 0);
            }
        }
        let s = start.0 * cols + start.1;
        let ps = self.pad(start.0, start.1);
        if let Some(src) = sources {
            if src[s] > 0 {
                return Ok(Flood::Found);
            }
            if trav[s] > 0 {
                let state = &mut self.state;
                for_each_set(src, |i| {
                    let p = (i / cols + 1) * pw + i % cols + 1;
                    for q in [p, p - 1, p + 1, p - pw, p + pw] {
                        if state[q] == OPEN {
                            state[q] = TARGET;
                        }
                    }
                });
                if self.state[ps] == TARGET {
                    return Ok(Flood::Found);
                }
            }
        }
        self.state[ps] = REACHED;
        // Every cell enters the queue once, so it never needs to grow: no capacity test per
        // push (a quarter of the flood's instructions when it pushed). Entries are written
        // before they are read, so the queue is not cleared.
        if self.queue.len() < n + 1 {
            self.queue.resize(n + 1, 0);
        }
        let (queue, state) = (&mut self.queue[..], &mut self.state[..]);
        queue[0] = ps as u32;
        let (mut head, mut tail) = (0, 1);
        while head < tail {
            let p = queue[head] as usize;
            head += 1;
            for q in [p - 1, p + 1, p - pw, p + pw] {
                let st = state[q];
                if st == TARGET {
                    return Ok(Flood::Found);
                }
                if st == OPEN {
                    state[q] = REACHED;
                    queue[tail] = q as u32;
                    tail += 1;
                }
            }
        }
        Ok(Flood::Exhausted)
    }

    /// Whether the last flood reached (r, c).
    pub fn reached(&self, r: usize, c: usize) -> bool {
        r < self.rows && c < self.cols && self.state[self.pad(r, c)] == REACHED
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fmm::{FastMarcher, SolveOptions, Sources};

    /// Walls with gaps and scattered blocked cells: several regions, some sealed off.
    fn walled(rows: usize, cols: usize) -> Vec<u8> {
        let mut trav = vec![1u8; rows * cols];
        for r in 0..rows {
            for c in 0..cols {
                let wall = (c % 10 == 5 && r % 13 != 3) || (r % 9 == 4 && c % 17 != 8);
                if wall || (r * 31 + c * 17) % 23 == 0 {
                    trav[r * cols + c] = 0;
                }
            }
        }
        trav
    }

    /// The flood reaches exactly the cells a solve from the same cell gives a distance, on a
    /// grid of walls with gaps, from a free start and from a blocked one.
    #[test]
    fn reaches_what_a_solve_reaches() {
        let (rows, cols) = (40, 50);
        let trav = walled(rows, cols);
        let blocked_start = (4, 5);
        assert_eq!(trav[blocked_start.0 * cols + blocked_start.1], 0);
        for start in [(0, 0), (20, 21), blocked_start, (39, 49)] {
            let mut fmm = FastMarcher::new();
            fmm.solve(
                &trav,
                rows,
                cols,
                Sources::Cells(&[start]),
                &SolveOptions::default(),
            )
            .unwrap();
            let mut reach = Reach::default();
            assert_eq!(
                reach.flood(&trav, rows, cols, start, None),
                Ok(Flood::Exhausted)
            );
            let mut count = 0;
            for r in 0..rows {
                for c in 0..cols {
                    let solved = fmm.distance(r as isize, c as isize).is_finite();
                    assert_eq!(
                        reach.reached(r, c),
                        solved,
                        "start {start:?} cell ({r}, {c})"
                    );
                    count += usize::from(solved);
                }
            }
            assert!(count > 1, "start {start:?} reached nothing");
        }
    }

    /// With sources, the flood says whether a solve from them reaches the start, on the same
    /// walled grid: sources free and blocked, next to the start or a long way off, the start
    /// free or blocked.
    #[test]
    fn tells_whether_a_solve_from_the_sources_reaches_the_start() {
        let (rows, cols) = (40, 50);
        let trav = walled(rows, cols);
        let blocked: Vec<usize> = (0..rows * cols).filter(|&i| trav[i] == 0).collect();
        let free: Vec<usize> = (0..rows * cols).filter(|&i| trav[i] > 0).collect();
        let mut reach = Reach::default();
        let mut found = 0;
        for k in 0..60 {
            let start = if k % 7 == 0 {
                blocked[(k * 37) % blocked.len()]
            } else {
                free[(k * 53) % free.len()]
            };
            let start = (start / cols, start % cols);
            let mut sources = vec![0u8; rows * cols];
            for j in 0..1 + k % 3 {
                let pool = if (k + j) % 2 == 0 { &free } else { &blocked };
                sources[pool[(k * 101 + j * 7) % pool.len()]] = 1;
            }
            if k % 5 == 0 {
                sources[start.0 * cols + start.1] = 1;
            }
            let mut fmm = FastMarcher::new();
            fmm.solve(
                &trav,
                rows,
                cols,
                Sources::Mask(&sources),
                &SolveOptions::default(),
            )
            .unwrap();
            let solved = fmm.distance(start.0 as isize, start.1 as isize).is_finite();
            let flood = reach.flood(&trav, rows, cols, start, Some(&sources));
            assert_eq!(
                flood == Ok(Flood::Found),
                solved,
                "case {k}, start {start:?}"
            );
            found += usize::from(solved);
        }
        // Both answers occur.
        assert!(found > 5 && found < 55, "found {found}");
    }

    #[test]
    fn bad_sizes_are_errors_and_a_start_off_the_grid_reaches_nothing() {
        let trav = vec![1u8; 12];
        let mut reach = Reach::default();
        assert!(reach.flood(&trav, 3, 5, (0, 0), None).is_err());
        assert!(reach.flood(&trav, 3, 4, (0, 0), Some(&[0u8; 11])).is_err());
        assert_eq!(reach.flood(&trav, 3, 4, (3, 0), None), Ok(Flood::Exhausted));
        assert!((0..3).all(|r| (0..4).all(|c| !reach.reached(r, c))));
    }
}
