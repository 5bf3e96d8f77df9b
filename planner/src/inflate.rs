//! Disk dilation of u8 masks (obstacle inflation by the robot radius, goal inflation) and the
//! traversible map the planner marches on.
//!
//! Column-run method: two passes down and up the rows give every cell its vertical distance to
//! the nearest set cell; a cell is inside the dilation iff some column offset dc within the
//! radius has that distance <= floor(sqrt(r^2 - dc^2)). Every pass runs along whole rows with
//! no dependency between neighbouring cells, so each one is a straight loop the compiler
//! vectorises (the row-run form, with the distance carried along the row from cell to cell,
//! cost a re-plan about 5 M instructions of its 19 M). O(cells * (2r + 1)) compares, independent
//! of how many cells are set. Disk = {dr^2 + dc^2 <= r^2}, as skimage `disk(r)`.

use crate::grid::{check_len, SizeError};

/// Reusable scratch for dilation.
#[derive(Debug, Default, Clone)]
pub struct Inflater {
    vdist: Vec<u16>,
}

impl Inflater {
    pub fn new() -> Self {
        Self::default()
    }

    /// `out[i] = 1` where a cell with `mask > threshold` lies within `radius` cells, else 0.
    pub fn dilate(
        &mut self,
        mask: &[u8],
        rows: usize,
        cols: usize,
        radius: usize,
        threshold: u8,
        out: &mut [u8],
    ) -> Result<(), SizeError> {
        check_len(rows, cols, &[mask.len(), out.len()])?;
        let far = u16::MAX;
        let n = rows * cols;
        // Every cell is written by the downward pass, so the buffer needs no fill.
        self.vdist.resize(n, 0);
        out.fill(0);
        if n == 0 {
            return Ok(());
        }
        let v = &mut self.vdist;
        for (d, &m) in v[..cols].iter_mut().zip(&mask[..cols]) {
            *d = if m > threshold { 0 } else { far };
        }
        for r in 1..rows {
            let (above, rest) = v[(r - 1) * cols..].split_at_mut(cols);
            let m = &mask[r * cols..(r + 1) * cols];
            for ((d, &a), &m) in rest[..cols].iter_mut().zip(above.iter()).zip(m) {
                // A mask, not a select between widths, so the loop vectorises.
                let keep = 0u16.wrapping_sub(u16::from(m <= threshold));
                *d = a.saturating_add(1) & keep;
            }
        }
        for r in (0..rows - 1).rev() {
            let (row, below) = v[r * cols..].split_at_mut(cols);
            for (d, &b) in row.iter_mut().zip(&below[..cols]) {
                *d = (*d).min(b.saturating_add(1));
            }
        }
        let r2 = (radius * radius) as i64;
        let rad = radius.min(cols - 1) as isize;
        for r in 0..rows {
            let src = &v[r * cols..(r + 1) * cols];
            let dst = &mut out[r * cols..(r + 1) * cols];
            for dc in -rad..=rad {
                let w = (((r2 - (dc * dc) as i64) as f64).sqrt().floor()) as u16;
                let k = dc.unsigned_abs();
                // out[c] |= vdist[c + dc] <= w, over the columns where c + dc is in the row.
                let (o, h) = if dc >= 0 {
                    (&mut dst[..cols - k], &src[k..])
                } else {
                    (&mut dst[k..], &src[..cols - k])
                };
                for (o, &h) in o.iter_mut().zip(h) {
                    *o |= (h <= w) as u8;
                }
            }
        }
        Ok(())
    }
}

/// How the traversible map is built.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraversibleParams {
    /// Obstacle cell iff channel value > threshold.
    pub obstacle_threshold: u8,
    /// Robot radius plus margin, in cells (SemExp: disk(3)).
    pub inflate_radius: usize,
    /// Cells within this Chebyshev radius of the agent are forced free so the agent is never
    /// planned as standing inside an obstacle (SemExp: 3x3 -> 1).
    pub agent_clear_radius: usize,
}

impl Default for TraversibleParams {
    fn default() -> Self {
        Self {
            obstacle_threshold: 0,
            inflate_radius: 3,
            agent_clear_radius: 1,
        }
    }
}

/// Build `traversible` (1 free, 0 blocked) from the obstacle channel and the collision marks
/// (`collision > 0` is blocked, never inflated: the marks already cover the robot front).
/// `blocked` receives the inflated obstacle mask before the agent clearing.
#[allow(clippy::too_many_arguments)]
pub fn build_traversible(
    inflater: &mut Inflater,
    obstacle: &[u8],
    collision: Option<&[u8]>,
    rows: usize,
    cols: usize,
    agent: Option<(usize, usize)>,
    params: &TraversibleParams,
    blocked: &mut [u8],
    traversible: &mut [u8],
) -> Result<(), SizeError> {
    check_len(
        rows,
        cols,
        &[obstacle.len(), blocked.len(), traversible.len()],
    )?;
    inflater.dilate(
        obstacle,
        rows,
        cols,
        params.inflate_radius,
        params.obstacle_threshold,
        blocked,
    )?;
    if let Some(col) = collision {
        check_len(rows, cols, &[col.len()])?;
        for (b, &c) in blocked.iter_mut().zip(col) {
            *b |= (c > 0) as u8;
        }
    }
    for (t, &b) in traversible.iter_mut().zip(blocked.iter()) {
        *t = (b == 0) as u8;
    }
    if let Some((ar, ac)) = agent {
        let k = params.agent_clear_radius;
        for r in ar.saturating_sub(k)..(ar + k + 1).min(rows) {
            for c in ac.saturating_sub(k)..(ac + k + 1).min(cols) {
                traversible[r * cols + c] = 1;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive(mask: &[u8], rows: usize, cols: usize, r: isize) -> Vec<u8> {
        let mut out = vec![0u8; rows * cols];
        for y in 0..rows as isize {
            for x in 0..cols as isize {
                let mut hit = false;
                for dy in -r..=r {
                    for dx in -r..=r {
                        let (sy, sx) = (y + dy, x + dx);
                        if dy * dy + dx * dx <= r * r
                            && sy >= 0
                            && sx >= 0
                            && sy < rows as isize
                            && sx < cols as isize
                            && mask[(sy as usize) * cols + sx as usize] > 0
                        {
                            hit = true;
                        }
                    }
                }
                out[y as usize * cols + x as usize] = hit as u8;
            }
        }
        out
    }

    #[test]
    fn matches_naive_disk() {
        let (rows, cols) = (37, 41);
        let mut mask = vec![0u8; rows * cols];
        let mut s = 12345u32;
        for m in mask.iter_mut() {
            s = s.wrapping_mul(1664525).wrapping_add(1013904223);
            *m = ((s >> 24) < 8) as u8;
        }
        let mut inf = Inflater::new();
        let mut out = vec![0u8; rows * cols];
        for r in [0usize, 1, 2, 3, 5, 10, 45] {
            inf.dilate(&mask, rows, cols, r, 0, &mut out).unwrap();
            assert_eq!(out, naive(&mask, rows, cols, r as isize), "radius {r}");
        }
        // A threshold: only cells above it count; one row and one column grids.
        let graded: Vec<u8> = mask
            .iter()
            .enumerate()
            .map(|(i, &m)| m * (i % 3) as u8)
            .collect();
        let above_one: Vec<u8> = graded.iter().map(|&g| u8::from(g > 1)).collect();
        inf.dilate(&graded, rows, cols, 4, 1, &mut out).unwrap();
        assert_eq!(out, naive(&above_one, rows, cols, 4));
        for (r, c) in [(1, cols), (rows, 1)] {
            let m = &mask[..r * c];
            let mut o = vec![0u8; r * c];
            inf.dilate(m, r, c, 3, 0, &mut o).unwrap();
            assert_eq!(o, naive(m, r, c, 3), "{r}x{c}");
        }
    }

    #[test]
    fn disk3_has_29_cells_and_size_errors() {
        let (rows, cols) = (11, 11);
        let mut mask = vec![0u8; rows * cols];
        mask[5 * cols + 5] = 1;
        let mut out = vec![0u8; rows * cols];
        let mut inf = Inflater::new();
        inf.dilate(&mask, rows, cols, 3, 0, &mut out).unwrap();
        assert_eq!(out.iter().map(|&v| v as usize).sum::<usize>(), 29);
        assert!(inf.dilate(&mask, rows, cols + 1, 3, 0, &mut out).is_err());
    }
}
