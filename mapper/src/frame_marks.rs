//! Which object classes labelled which cells in the frame being projected, so that each object
//! channel and the object frames channel count a frame once however many of its points land
//! in the cell. A sparse accumulator: marks are set during the pixel pass and applied (and
//! cleared) at the end of the frame by visiting only the cells the frame touched.

/// Object planes a mark holds: one bit each.
pub const MAX_OBJECT_PLANES: usize = 32;

pub(crate) struct FrameMarks {
    /// Per full-map cell, a bit per object plane labelled there this frame.
    mask: Vec<u32>,
    /// Cells with a non-zero mask, in first-touch order.
    touched: Vec<u32>,
}

/// The object planes of one floor the marks are applied to.
pub(crate) struct ObjectPlanes<'a> {
    /// The object planes, contiguous (plane `p` at `p * nn`).
    pub objects: &'a mut [u8],
    /// The object frames plane.
    pub frames: &'a mut [u8],
    /// Per object plane: cells that reached `min_frames` this frame (added to).
    pub crossed: &'a mut [u32],
    pub min_frames: u8,
}

impl FrameMarks {
    pub fn new() -> Self {
        Self {
            mask: Vec::new(),
            touched: Vec::new(),
        }
    }

    /// Sizes the marks for a map of `nn` cells (no-op once sized).
    pub fn resize(&mut self, nn: usize) {
        if self.mask.len() != nn {
            self.mask = vec![0; nn];
            self.touched.clear();
        }
    }

    /// Object plane `plane` labelled cell `cell` in this frame.
    #[inline(always)]
    pub fn mark(&mut self, cell: usize, plane: usize) {
        let m = &mut self.mask[cell];
        if *m == 0 {
            self.touched.push(cell as u32);
        }
        *m |= 1 << plane;
    }

    /// Adds one frame to every marked (plane, cell) and to each touched cell's object frames,
    /// and clears the marks.
    pub fn apply(&mut self, out: &mut ObjectPlanes) {
        let nn = self.mask.len();
        for &cell in &self.touched {
            let i = cell as usize;
            let mut bits = std::mem::take(&mut self.mask[i]);
            let f = &mut out.frames[i];
            *f = f.saturating_add(1);
            while bits != 0 {
                let p = bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let c = &mut out.objects[p * nn + i];
                let old = *c;
                *c = old.saturating_add(1);
                if old < out.min_frames && *c >= out.min_frames {
                    out.crossed[p] += 1;
                }
            }
        }
        self.touched.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_counts_once_per_cell_and_class() {
        let nn = 16;
        let mut marks = FrameMarks::new();
        marks.resize(nn);
        let mut objects = vec![0u8; 2 * nn];
        let mut frames = vec![0u8; nn];
        let mut crossed = vec![0u32; 2];
        for _frame in 0..3 {
            // many points of class 0 in cell 5, one of class 1 there too, class 1 in cell 9
            for _ in 0..100 {
                marks.mark(5, 0);
            }
            marks.mark(5, 1);
            marks.mark(9, 1);
            marks.apply(&mut ObjectPlanes {
                objects: &mut objects,
                frames: &mut frames,
                crossed: &mut crossed,
                min_frames: 2,
            });
        }
        assert_eq!(objects[5], 3);
        assert_eq!(objects[nn + 5], 3);
        assert_eq!(objects[nn + 9], 3);
        assert_eq!(frames[5], 3, "two classes in one frame are one frame");
        assert_eq!(frames[9], 3);
        assert_eq!(frames.iter().map(|&f| f as u32).sum::<u32>(), 6);
        // each (plane, cell) crosses the threshold once, on its second frame
        assert_eq!(crossed, vec![1, 2]);
        // the marks are cleared: an empty frame changes nothing
        marks.apply(&mut ObjectPlanes {
            objects: &mut objects,
            frames: &mut frames,
            crossed: &mut crossed,
            min_frames: 2,
        });
        assert_eq!(frames[5], 3);
    }

    #[test]
    fn counts_saturate() {
        let mut marks = FrameMarks::new();
        marks.resize(1);
        let (mut objects, mut frames, mut crossed) = (vec![254u8], vec![254u8], vec![0u32]);
        for _ in 0..3 {
            marks.mark(0, 0);
            marks.apply(&mut ObjectPlanes {
                objects: &mut objects,
                frames: &mut frames,
                crossed: &mut crossed,
                min_frames: 1,
            });
        }
        assert_eq!((objects[0], frames[0], crossed[0]), (255, 255, 0));
    }
}
