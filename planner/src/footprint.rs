//! The robot's own footprint, for the lockstep step the inflated map refuses while every
//! heading it allows leads uphill (`DiscretePolicy::act_with`).

use crate::local_policy::segment_cells;

/// Obstacle cells (channel value > `threshold`) keep `radius` cells off the path; collision
/// marks are tested on it alone (they are never inflated, as in the traversible map).
#[derive(Debug, Clone, Copy)]
pub struct Footprint<'a> {
    pub obstacle: &'a [u8],
    pub threshold: u8,
    pub marks: &'a [u8],
    pub radius: usize,
}

impl Footprint<'_> {
    fn cell_clear(&self, rows: usize, cols: usize, r: isize, c: isize) -> bool {
        let inside =
            |r: isize, c: isize| r >= 0 && c >= 0 && (r as usize) < rows && (c as usize) < cols;
        if !inside(r, c) || self.marks[r as usize * cols + c as usize] > 0 {
            return false;
        }
        let k = self.radius as isize;
        for dr in -k..=k {
            for dc in -k..=k {
                let (rr, cc) = (r + dr, c + dc);
                if dr * dr + dc * dc <= k * k
                    && inside(rr, cc)
                    && self.obstacle[rr as usize * cols + cc as usize] > self.threshold
                {
                    return false;
                }
            }
        }
        true
    }

    /// As `local_policy::segment_clear`, for the footprint: the start cell excepted.
    pub fn segment_clear(
        &self,
        rows: usize,
        cols: usize,
        from: (f32, f32),
        to: (f32, f32),
    ) -> bool {
        if self.obstacle.len() != rows * cols || self.marks.len() != rows * cols {
            return false;
        }
        segment_cells(from, to).all(|(r, c)| self.cell_clear(rows, cols, r, c))
    }
}
