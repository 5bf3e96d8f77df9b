//! The reusable fast marcher: owns the padded state array and the queue, so repeated solves
//! on the same map size allocate nothing.

use super::bucket_queue::BucketQueue;
use super::stencil::{first_reach, frozen_value, is_frozen, update, INF};
use super::{FmmError, Order, SolveOptions, SolveStats, Sources};
use crate::mask_scan::for_each_set;

/// Two pad cells on each side: the second-order stencil of an interior cell reads two cells
/// away, and pad cells are never solved (they read as blocked).
const PAD: usize = 2;

/// Fast marching solver (Sethian) for unit speed on a 4-connected grid, dx = 1 cell.
#[derive(Debug, Default)]
pub struct FastMarcher {
    rows: usize,
    cols: usize,
    pw: usize,
    /// Marching state, see `stencil` for the encoding.
    d: Vec<f32>,
    queue: BucketQueue,
    /// Padded flags of the cells `solve_until_all` waits for.
    watch: Vec<u8>,
}

impl FastMarcher {
    pub fn new() -> Self {
        Self::default()
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    #[inline]
    fn pidx(&self, r: usize, c: usize) -> usize {
        (r + PAD) * self.pw + c + PAD
    }

    /// Distance of (r, c) from the last solve in cells; +inf when unreachable, not reached
    /// before an early stop, or outside the grid.
    #[inline]
    pub fn distance(&self, r: isize, c: isize) -> f32 {
        if r < 0 || c < 0 || r as usize >= self.rows || c as usize >= self.cols {
            return INF;
        }
        frozen_value(self.d[self.pidx(r as usize, c as usize)])
    }

    /// Copy the field into `out` (row-major, rows*cols) with `unreachable` for +inf cells.
    pub fn write_field(&self, out: &mut [f32], unreachable: f32) -> Result<(), FmmError> {
        let n = self.rows * self.cols;
        if out.len() != n {
            return Err(FmmError::SizeMismatch {
                expected: n,
                got: out.len(),
            });
        }
        for r in 0..self.rows {
            let base = self.pidx(r, 0);
            let src = &self.d[base..base + self.cols];
            let dst = &mut out[r * self.cols..(r + 1) * self.cols];
            for (o, &s) in dst.iter_mut().zip(src) {
                *o = if is_frozen(s) { s } else { unreachable };
            }
        }
        Ok(())
    }

    /// The field as a new row-major vector (+inf unreachable).
    pub fn field(&self) -> Vec<f32> {
        let mut out = vec![0.0; self.rows * self.cols];
        // Length matches by construction.
        let _ = self.write_field(&mut out, INF);
        out
    }

    /// Solve on a code grid as written by `fmm_bench.py dump`: 0 obstacle, 1 free, 2 goal.
    pub fn solve_coded(
        &mut self,
        codes: &[u8],
        rows: usize,
        cols: usize,
        opts: &SolveOptions,
    ) -> Result<SolveStats, FmmError> {
        self.prepare(codes, rows, cols)?;
        let mut seeded = 0;
        for (i, &v) in codes.iter().enumerate() {
            if v == 2 {
                self.seed(i / cols, i % cols);
                seeded += 1;
            }
        }
        self.run::<false>(seeded, opts, 0)
    }

    /// Distances from `sources` over cells with `free[i] > 0`. Source cells are seeds even
    /// when they are obstacles (a goal object is usually mapped as an obstacle).
    pub fn solve(
        &mut self,
        free: &[u8],
        rows: usize,
        cols: usize,
        sources: Sources<'_>,
        opts: &SolveOptions,
    ) -> Result<SolveStats, FmmError> {
        self.prepare(free, rows, cols)?;
        let seeded = self.seed_sources(rows, cols, sources)?;
        self.run::<false>(seeded, opts, 0)
    }

    /// As [`solve`](Self::solve), but stops as soon as every cell of `targets` (row-major, set
    /// where above 0) that the front can reach is final; `reachable` says how many that is (a
    /// flood from the sources tells, `crate::reach`). A caller that reads only those cells'
    /// distances gets the same ones as from a whole solve; the cells not final then read
    /// +inf. With `reachable` 0 it waits for nothing and is a whole solve.
    #[allow(clippy::too_many_arguments)]
    pub fn solve_until_all(
        &mut self,
        free: &[u8],
        rows: usize,
        cols: usize,
        sources: Sources<'_>,
        opts: &SolveOptions,
        targets: &[u8],
        reachable: usize,
    ) -> Result<SolveStats, FmmError> {
        if targets.len() != rows * cols {
            return Err(FmmError::SizeMismatch {
                expected: rows * cols,
                got: targets.len(),
            });
        }
        self.prepare(free, rows, cols)?;
        let pw = self.pw;
        self.watch.clear();
        self.watch.resize(self.d.len(), 0);
        for (r, row) in targets.chunks_exact(cols).enumerate() {
            let base = (r + PAD) * pw + PAD;
            for (w, &t) in self.watch[base..base + cols].iter_mut().zip(row) {
                *w = u8::from(t > 0);
            }
        }
        let seeded = self.seed_sources(rows, cols, sources)?;
        self.run::<true>(seeded, opts, reachable)
    }

    fn seed_sources(
        &mut self,
        rows: usize,
        cols: usize,
        sources: Sources<'_>,
    ) -> Result<usize, FmmError> {
        let mut seeded = 0;
        match sources {
            Sources::Mask(mask) => {
                if mask.len() != rows * cols {
                    return Err(FmmError::SizeMismatch {
                        expected: rows * cols,
                        got: mask.len(),
                    });
                }
                for_each_set(mask, |i| {
                    self.seed(i / cols, i % cols);
                    seeded += 1;
                });
            }
            Sources::Cells(cells) => {
                for &(r, c) in cells {
                    if r >= rows || c >= cols {
                        return Err(FmmError::SourceOutOfRange { row: r, col: c });
                    }
                    self.seed(r, c);
                    seeded += 1;
                }
            }
        }
        Ok(seeded)
    }

    /// Size the state and mark free (far) and blocked cells; nothing is frozen yet.
    fn prepare(&mut self, free: &[u8], rows: usize, cols: usize) -> Result<(), FmmError> {
        if free.len() != rows * cols {
            return Err(FmmError::SizeMismatch {
                expected: rows * cols,
                got: free.len(),
            });
        }
        let pw = cols + 2 * PAD;
        let total = (rows + 2 * PAD).checked_mul(pw).ok_or(FmmError::TooLarge)?;
        if total > u32::MAX as usize {
            return Err(FmmError::TooLarge);
        }
        self.rows = rows;
        self.cols = cols;
        self.pw = pw;
        self.d.clear();
        self.d.resize(total, INF);
        for r in 0..rows {
            let base = (r + PAD) * pw + PAD;
            let row = &free[r * cols..(r + 1) * cols];
            for (t, &f) in self.d[base..base + cols].iter_mut().zip(row) {
                *t = if f > 0 { -INF } else { INF };
            }
        }
        self.queue.reset(total);
        Ok(())
    }

    fn seed(&mut self, r: usize, c: usize) {
        let p = self.pidx(r, c);
        if self.d[p].to_bits() != (-0.0f32).to_bits() {
            self.d[p] = -0.0;
            // Before the run nothing is queued.
            self.queue.push(0.0, p as u32, false);
        }
    }

    /// Recompute a non-final, non-blocked neighbour `n` of the cell `p` just frozen at `v`
    /// (sign bit set) and keep the smaller value; for a frozen neighbour tied with `p`, the
    /// jump update beyond it instead.
    #[inline(always)]
    fn relax(&mut self, n: usize, p: usize, v: f32, second: bool, pushes: &mut usize) {
        let x = self.d[n];
        if x.is_sign_negative() {
            // A far cell has no other frozen neighbour (each one relaxed it on freezing), so
            // its stencil is the one-axis answer through `p`: no quadratic to solve. (Testing
            // for far cells first, before the sign, measured 15 % slower.)
            let t = if x == -INF {
                let t = first_reach(&self.d, p, n, v, second);
                debug_assert_eq!(
                    t.to_bits(),
                    update(&self.d, n, self.pw, second).to_bits(),
                    "a far cell with another frozen neighbour"
                );
                t
            } else {
                update(&self.d, n, self.pw, second)
            };
            self.offer(n, x, t, pushes);
        } else if second && x == v {
            // A frozen neighbour tied with `p`: the "jump" update beyond it (see `relax_far`).
            // `n` is frozen, so not a pad: the cell beyond it is at worst in the second pad.
            self.relax_far(2 * n - p, pushes);
        }
    }

    /// Keep `t` if it improves cell `n`, which holds `x`; the encoding makes `t < -x` false
    /// for frozen (x >= 0) and blocked (x = +inf) cells.
    #[inline(always)]
    fn offer(&mut self, n: usize, x: f32, t: f32, pushes: &mut usize) {
        if t < -x {
            self.d[n] = -t;
            // Far cells hold -inf; a finite negative value is a queued tentative one.
            self.queue.push(t, n as u32, x != -INF);
            *pushes += 1;
        }
    }

    /// scikit-fmm also re-solves the cell `n2` two steps away once `p` freezes ("jump" update).
    /// Its stencil through the cell between is monotone only if d[p] <= d[between], and cells
    /// freeze in non-decreasing order (to within a bucket of the untidy queue), so that can
    /// only happen on a tie, which `relax` tests on the value it has loaded anyway.
    #[inline(always)]
    fn relax_far(&mut self, n2: usize, pushes: &mut usize) {
        let x = self.d[n2];
        if x.is_sign_negative() && x > -INF {
            let t = update(&self.d, n2, self.pw, true);
            self.offer(n2, x, t, pushes);
        }
    }

    /// The march. With `WATCH`, it also stops once `watched` cells flagged in `watch` are final
    /// (a const parameter, so the plain solve's loop has no test for it).
    fn run<const WATCH: bool>(
        &mut self,
        seeded: usize,
        opts: &SolveOptions,
        mut watched: usize,
    ) -> Result<SolveStats, FmmError> {
        if seeded == 0 {
            return Err(FmmError::NoSource);
        }
        let second = opts.order == Order::Second;
        let limit = opts.max_distance;
        let target = opts.stop_at.map(|(r, c)| {
            if r < self.rows && c < self.cols {
                self.pidx(r, c)
            } else {
                usize::MAX
            }
        });
        let pw = self.pw;
        let mut stats = SolveStats {
            sources: seeded,
            ..SolveStats::default()
        };
        let mut pushes = seeded;
        while let Some(p) = self.queue.pop() {
            let p = p as usize;
            // Queued cells hold their tentative value negated, and none is queued twice.
            let v = -self.d[p];
            if v > limit {
                stats.hit_limit = true;
                break;
            }
            self.d[p] = v;
            stats.frozen += 1;
            if target == Some(p) {
                stats.reached_target = true;
                break;
            }
            if WATCH && self.watch[p] != 0 {
                watched = watched.saturating_sub(1);
                if watched == 0 {
                    stats.reached_target = true;
                    break;
                }
            }
            // (Branch-free variants that always solve all four neighbours, scalar or as a 4-lane
            // batch, measured 1.5-2x slower: skipping frozen/blocked neighbours wins.)
            self.relax(p - 1, p, v, second, &mut pushes);
            self.relax(p + 1, p, v, second, &mut pushes);
            self.relax(p - pw, p, v, second, &mut pushes);
            self.relax(p + pw, p, v, second, &mut pushes);
        }
        // Cells left in the band by an early stop are not final: report them unreachable.
        if stats.hit_limit || stats.reached_target {
            // A select, not a branch, so the pass over the whole grid runs in vector lanes.
            for x in &mut self.d {
                *x = if x.is_sign_negative() { -INF } else { *x };
            }
        }
        stats.pushes = pushes;
        Ok(stats)
    }
}
