//! Which object classes labelled which cells in the frame being projected, so that each object
//! channel and the object frames channel count a frame once however many of its points land
//! in the cell. A sparse accumulator: marks are set during the pixel pass and applied (and
//! cleared) at the end of the frame by visiting only the cells the frame touched. Applying them
//! also keeps each object plane's count of the cells that count as that object (the summary's
//! "seen on this floor"), which a frame can raise or lower only in the cells it touched.

use mfnp_shared::label_share::LabelShare;

/// Object planes a mark holds: one bit each.
pub const MAX_OBJECT_PLANES: usize = 32;

pub(crate) struct FrameMarks {
    /// Per full-map cell, a bit per object plane labelled there this frame.
    mask: Vec<u32>,
    /// Cells with a non-zero mask, in first-touch order.
    touched: Vec<u32>,
}

/// When a cell counts as an object (the summary's "seen on this floor").
#[derive(Debug, Clone, Copy)]
pub(crate) struct ObjectRule {
    /// Labelled so in at least this many frames...
    pub min_frames: u8,
    /// ...and consistently.
    pub share: LabelShare,
}

impl ObjectRule {
    fn counts(&self, labelled: u8, frames: u8) -> bool {
        labelled >= self.min_frames && self.share.accepts(labelled, frames)
    }

    /// Cells of one object plane that count, from the planes (after a restore).
    pub fn count_cells(&self, plane: &[u8], frames: &[u8]) -> u32 {
        plane
            .iter()
            .zip(frames)
            .filter(|&(&c, &f)| c > 0 && self.counts(c, f))
            .count() as u32
    }
}

/// The object planes of one floor the marks are applied to.
pub(crate) struct ObjectPlanes<'a> {
    /// The object planes, contiguous (plane `p` at `p * nn`).
    pub objects: &'a mut [u8],
    /// The object frames plane.
    pub frames: &'a mut [u8],
    /// Per object plane: the cells that count as that object, kept up to date.
    pub counted: &'a mut [u32],
    pub rule: ObjectRule,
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
    /// updates the counted cells, and clears the marks.
    pub fn apply(&mut self, out: &mut ObjectPlanes) {
        let nn = self.mask.len();
        let planes = out.counted.len();
        for &cell in &self.touched {
            let i = cell as usize;
            let bits = std::mem::take(&mut self.mask[i]);
            let f_old = out.frames[i];
            let f_new = f_old.saturating_add(1);
            out.frames[i] = f_new;
            // The new frame is one more of every class's denominator here: a class it did not
            // label can stop counting, so every class present is looked at, not only the marked.
            for p in 0..planes {
                let marked = bits >> p & 1 != 0;
                let c = &mut out.objects[p * nn + i];
                let old = *c;
                if old == 0 && !marked {
                    continue;
                }
                let new = if marked { old.saturating_add(1) } else { old };
                *c = new;
                match (
                    old > 0 && out.rule.counts(old, f_old),
                    out.rule.counts(new, f_new),
                ) {
                    (false, true) => out.counted[p] += 1,
                    (true, false) => out.counted[p] = out.counted[p].saturating_sub(1),
                    _ => {}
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
        let mut counted = vec![0u32; 2];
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
                counted: &mut counted,
                rule: ObjectRule {
                    min_frames: 2,
                    share: LabelShare::ANY,
                },
            });
        }
        assert_eq!(objects[5], 3);
        assert_eq!(objects[nn + 5], 3);
        assert_eq!(objects[nn + 9], 3);
        assert_eq!(frames[5], 3, "two classes in one frame are one frame");
        assert_eq!(frames[9], 3);
        assert_eq!(frames.iter().map(|&f| f as u32).sum::<u32>(), 6);
        // each (plane, cell) counts from its second frame on
        assert_eq!(counted, vec![1, 2]);
        // the marks are cleared: an empty frame changes nothing
        marks.apply(&mut ObjectPlanes {
            objects: &mut objects,
            frames: &mut frames,
            counted: &mut counted,
            rule: ObjectRule {
                min_frames: 2,
                share: LabelShare::ANY,
            },
        });
        assert_eq!(frames[5], 3);
    }

    #[test]
    fn counts_saturate() {
        let mut marks = FrameMarks::new();
        marks.resize(1);
        let (mut objects, mut frames, mut counted) = (vec![254u8], vec![254u8], vec![1u32]);
        for _ in 0..3 {
            marks.mark(0, 0);
            marks.apply(&mut ObjectPlanes {
                objects: &mut objects,
                frames: &mut frames,
                counted: &mut counted,
                rule: ObjectRule {
                    min_frames: 1,
                    share: LabelShare::DEFAULT,
                },
            });
        }
        assert_eq!((objects[0], frames[0], counted[0]), (255, 255, 1));
    }

    #[test]
    fn a_cell_counts_while_its_label_is_consistent() {
        const CHAIR: usize = 0;
        const SOFA: usize = 1;
        let mut marks = FrameMarks::new();
        marks.resize(1);
        let (mut objects, mut frames, mut counted) = (vec![0u8; 2], vec![0u8], vec![0u32; 2]);
        // (classes the frame labels the cell with, chair counted, sofa counted)
        let frames_seen: [(&[usize], u32, u32); 7] = [
            (&[CHAIR], 0, 0),
            (&[CHAIR], 0, 0),
            (&[CHAIR], 1, 0), // 3 / (3 + 2)
            (&[SOFA], 0, 0),  // chair 3 / (4 + 2): a frame it did not label lowers its share
            (&[CHAIR], 0, 0), // 4 / 7
            (&[CHAIR], 1, 0), // 5 / 8
            (&[CHAIR, SOFA], 1, 0),
        ];
        for (k, &(labels, chair, sofa)) in frames_seen.iter().enumerate() {
            for &p in labels {
                marks.mark(0, p);
            }
            let mut planes = ObjectPlanes {
                objects: &mut objects,
                frames: &mut frames,
                counted: &mut counted,
                rule: ObjectRule {
                    min_frames: 1,
                    share: LabelShare::DEFAULT,
                },
            };
            marks.apply(&mut planes);
            let rule = planes.rule;
            let recounted = [
                rule.count_cells(&objects[..1], &frames),
                rule.count_cells(&objects[1..], &frames),
            ];
            assert_eq!(counted, vec![chair, sofa], "after frame {k}");
            assert_eq!(counted, recounted, "after frame {k}");
        }
    }
}
