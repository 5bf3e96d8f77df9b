//! Untidy bucket queue for fast marching (Yatziv, Bartesaghi & Sapiro 2006), O(1) per operation.
//!
//! Keys fall into buckets of width 1/256 cell on a ring. Inside a bucket cells come out first in,
//! first out, not sorted. That costs almost nothing here: a neighbour whose value is within one
//! bucket below a cell's changes that cell's eikonal solution by O(width^2) (the quadratic's
//! root is tangent to the one-axis answer where the second axis starts to count).
//!
//! Each bucket is an intrusive circular doubly linked list threaded through one array indexed by
//! cell, so a cell sits in at most one bucket: a decrease-key is an unlink and a link, and no
//! stale entry is ever popped. The caller says whether the cell is queued (the marching state
//! knows); a cell that is not unlinks a dummy node instead, so there is no branch on it, and
//! cell nodes need no initialising: a reset touches the ring's heads only, which matters for
//! the planner's many short solves that stop at the agent's cell.

/// Buckets per cell of distance.
const INV_WIDTH: f32 = 256.0;
/// Ring length: 8 cells of horizon. A marching update lies at most ~1 cell beyond the value
/// being frozen, so the ring never wraps onto live buckets.
const RING: usize = 2048;

#[derive(Debug, Default)]
pub struct BucketQueue {
    /// `[prev, next]` per node: cells first, then one head node per ring slot, then the dummy.
    links: Vec<[u32; 2]>,
    /// Absolute index of the current bucket.
    cur: u64,
    /// Cells in the queue.
    len: usize,
    heads: usize,
    dummy: u32,
}

/// Bucket of a non-negative key.
#[inline(always)]
fn bucket(v: f32) -> u64 {
    // Via i32: one truncating convert (f32 -> u64 is a slow path on x86-64). Saturates at
    // 2^31 buckets = 8 M cells of distance, far beyond any map.
    (v * INV_WIDTH) as i32 as u64
}

impl BucketQueue {
    /// Empty the queue for `cells` items (ids `0..cells`), keeping allocations. Cell nodes keep
    /// whatever they held: one is read only after the push that writes it.
    pub fn reset(&mut self, cells: usize) {
        self.heads = cells;
        self.dummy = (cells + RING) as u32;
        if self.links.len() < cells + RING + 1 {
            self.links.resize(cells + RING + 1, [0, 0]);
        }
        for h in cells..=cells + RING {
            self.links[h] = [h as u32, h as u32];
        }
        self.cur = 0;
        self.len = 0;
    }

    #[inline(always)]
    fn head(&self, b: u64) -> usize {
        self.heads + (b as usize & (RING - 1))
    }

    #[inline(always)]
    fn unlink(&mut self, c: usize) {
        let [p, n] = self.links[c];
        self.links[p as usize][1] = n;
        self.links[n as usize][0] = p;
    }

    /// Queue `item` with key `v`; `queued` says whether it is queued already (then it moves).
    #[inline(always)]
    pub fn push(&mut self, v: f32, item: u32, queued: bool) {
        let c = item as usize;
        self.len += usize::from(!queued);
        self.unlink(if queued { c } else { self.dummy as usize });
        // Keys behind the current bucket (rounding) go into it; none reaches the horizon.
        let b = bucket(v).clamp(self.cur, self.cur + RING as u64 - 1);
        let h = self.head(b);
        let tail = self.links[h][0];
        self.links[tail as usize][1] = item;
        self.links[c] = [tail, h as u32];
        self.links[h][0] = item;
    }

    /// Take the oldest cell of the lowest non-empty bucket.
    #[inline(always)]
    pub fn pop(&mut self) -> Option<u32> {
        if self.len == 0 {
            return None;
        }
        loop {
            let h = self.head(self.cur);
            let c = self.links[h][1];
            if c as usize != h {
                self.unlink(c as usize);
                self.len -= 1;
                return Some(c);
            }
            self.cur += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn drain(q: &mut BucketQueue) -> Vec<u32> {
        std::iter::from_fn(|| q.pop()).collect()
    }

    #[test]
    fn ordered_across_buckets_fifo_within() {
        let mut q = BucketQueue::default();
        q.reset(8);
        // 1.0 and 1.001 share a bucket (width 1/256): first in, first out.
        for (i, k) in [3.0f32, 1.001, 1.0, 0.0, 7.25, 1.5].into_iter().enumerate() {
            q.push(k, i as u32, false);
        }
        assert_eq!(drain(&mut q), vec![3, 1, 2, 5, 0, 4]);
    }

    #[test]
    fn decrease_key_moves_the_cell() {
        let mut q = BucketQueue::default();
        q.reset(4);
        q.push(5.0, 0, false);
        q.push(3.0, 1, false);
        q.push(2.0, 0, true);
        q.push(2.5, 1, true);
        assert_eq!(drain(&mut q), vec![0, 1]);
        assert_eq!(q.pop(), None);
        // Reuse after draining, and after a reset with items still queued.
        q.push(1.0, 2, false);
        q.reset(4);
        assert_eq!(q.pop(), None);
    }
}
