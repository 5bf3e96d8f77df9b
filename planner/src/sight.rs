//! Whether a goal object can be seen from a cell, read off the map, so that a STOP beside a
//! target is made where the camera would see it and not from the far side of the wall it stands
//! against (val 00175, 00192: the goal disc round a TV reached through the wall into the next
//! room, and the agent stopped there, 0.5 m from the TV and out of sight of it).
//!
//! The map is 2D: it cannot tell a wall from a low cabinet a TV stands on by height. What it
//! can tell is structure from furniture: an obstacle cell no frame ever gave an object label
//! (a wall, a door jamb) hides what is behind it; a labelled one (a cabinet, a bed, the target
//! itself) is taken to be seen over. Tall furniture (a bookshelf, a fridge) is therefore taken
//! as see-through, which errs toward the old behaviour of stopping anywhere in the disc, and so
//! is a wall cell a detector labelled once. The other way round, a detector whose masks are
//! smaller than the object leaves an unlabelled rim that hides the object from its near side
//! (the goal then moves round it, or stays as it was when no cell sees it).

use crate::local_policy::segment_cells;
use crate::navigate::MapView;

/// The cells that hide what lies behind them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sight<'a> {
    obstacle: &'a [u8],
    labelled: &'a [u8],
    /// Obstacle iff the channel value is above this (the traversible map's threshold).
    threshold: u8,
    rows: usize,
    cols: usize,
}

impl<'a> Sight<'a> {
    /// `None` when the map has no object frames channel (nothing tells structure apart).
    pub fn of(map: &MapView<'a>, threshold: u8) -> Option<Self> {
        let n = map.rows * map.cols;
        let labelled = map.object_frames.filter(|l| l.len() == n)?;
        (map.obstacle.len() == n).then_some(Self {
            obstacle: map.obstacle,
            labelled,
            threshold,
            rows: map.rows,
            cols: map.cols,
        })
    }

    fn hides(&self, r: isize, c: isize) -> bool {
        if r < 0 || c < 0 || r as usize >= self.rows || c as usize >= self.cols {
            return false;
        }
        let i = r as usize * self.cols + c as usize;
        self.obstacle[i] > self.threshold && self.labelled[i] == 0
    }

    /// True when no structure cell lies between the centre of cell (r, c) and the point
    /// (x, y) in cell coordinates (x = column), both ends excepted.
    pub fn sees(&self, (r, c): (usize, usize), (x, y): (f32, f32)) -> bool {
        let end = (y.floor() as isize, x.floor() as isize);
        segment_cells((c as f32 + 0.5, r as f32 + 0.5), (x, y))
            .all(|(rr, cc)| (rr, cc) == end || !self.hides(rr, cc))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn view<'a>(obstacle: &'a [u8], labelled: &'a [u8], n: usize) -> MapView<'a> {
        MapView {
            obstacle,
            avoid: None,
            explored: None,
            object_frames: Some(labelled),
            rows: n,
            cols: n,
            origin_x: 0.0,
            origin_y: 0.0,
            resolution_m: 0.05,
            floor: 0,
        }
    }

    #[test]
    fn a_wall_hides_and_furniture_does_not() {
        let n = 20;
        let mut obstacle = vec![0u8; n * n];
        let mut labelled = vec![0u8; n * n];
        // A wall along column 10, a labelled cabinet along column 5.
        for r in 0..n {
            obstacle[r * n + 10] = 9;
            obstacle[r * n + 5] = 9;
            labelled[r * n + 5] = 3;
        }
        let map = view(&obstacle, &labelled, n);
        let s = Sight::of(&map, 0).unwrap();
        let target = (7.5, 10.5);
        assert!(s.sees((10, 2), target), "over the cabinet");
        assert!(!s.sees((10, 14), target), "through the wall");
        // The wall cell at the far end is the point's own cell: it does not hide itself.
        assert!(s.sees((10, 14), (10.5, 10.5)));
        assert!(s.sees((3, 8), target), "same side, nothing between");
    }

    #[test]
    fn no_object_frames_channel_no_sight_test() {
        let obstacle = vec![0u8; 16];
        let mut map = view(&obstacle, &obstacle, 4);
        map.object_frames = None;
        assert!(Sight::of(&map, 0).is_none());
        let short = vec![0u8; 15];
        map.object_frames = Some(&short);
        assert!(Sight::of(&map, 0).is_none(), "a plane of the wrong size");
    }

    #[test]
    fn only_cells_above_the_obstacle_threshold_hide() {
        let n = 10;
        let mut obstacle = vec![0u8; n * n];
        let labelled = vec![0u8; n * n];
        for r in 0..n {
            obstacle[r * n + 5] = 2;
        }
        let map = view(&obstacle, &labelled, n);
        let (from, to) = ((5, 1), (8.5, 5.5));
        assert!(!Sight::of(&map, 1).unwrap().sees(from, to));
        assert!(Sight::of(&map, 2).unwrap().sees(from, to));
    }
}
