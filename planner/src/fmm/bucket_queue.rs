//! Exact two-level bucket queue for fast marching.
//!
//! Keys fall into buckets of width 1/32 cell on a ring (8-cell horizon; FMM only pushes keys
//! within ~1.5 cells of the front). Only the current bucket is kept ordered, in a small binary
//! heap, so pops are exact while most pushes are an O(1) append. Ring entries carry no key:
//! when a bucket becomes current the live key is read back from the field, so a cell whose
//! tentative value drops inside the same bucket needs no second entry.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

const INV_WIDTH: f32 = 256.0;
const RING: usize = 2048;

#[derive(Debug)]
pub struct BucketQueue {
    ring: Vec<Vec<u32>>,
    /// Absolute index of the current bucket.
    cur: u64,
    /// Entries of buckets <= cur, ordered by `key bits << 32 | item` (non-negative f32 bits sort
    /// as the floats do), one integer compare per heap step.
    small: BinaryHeap<Reverse<u64>>,
    in_ring: usize,
    scratch: Vec<u32>,
}

impl Default for BucketQueue {
    fn default() -> Self {
        Self {
            ring: (0..RING).map(|_| Vec::new()).collect(),
            cur: 0,
            small: BinaryHeap::new(),
            in_ring: 0,
            scratch: Vec::new(),
        }
    }
}

/// Bucket of a non-negative key.
#[inline(always)]
pub fn bucket(v: f32) -> u64 {
    // Via i32: one truncating convert (f32 -> u64 is a slow path on x86-64). Saturates at
    // 2^31 buckets = 67 M cells of distance, far beyond any map.
    (v * INV_WIDTH) as i32 as u64
}

#[inline(always)]
fn pack(v: f32, item: u32) -> u64 {
    ((v.to_bits() as u64) << 32) | item as u64
}

impl BucketQueue {
    /// Empty the queue, keeping allocations.
    pub fn clear(&mut self) {
        for b in &mut self.ring {
            b.clear();
        }
        self.small.clear();
        self.cur = 0;
        self.in_ring = 0;
    }

    /// Insert `item` with key `v`. `old` is its previous tentative key (+inf if none): when it
    /// falls in the same future bucket the existing ring entry already covers the new key.
    #[inline(always)]
    pub fn push(&mut self, v: f32, item: u32, old: f32) {
        let b = bucket(v);
        if b <= self.cur {
            self.small.push(Reverse(pack(v, item)));
        } else if old == f32::INFINITY || bucket(old) != b {
            self.ring_insert(b, item);
        }
    }

    #[inline(always)]
    fn ring_insert(&mut self, b: u64, item: u32) {
        // Guard: a key past the horizon is parked at the horizon and re-filed when drained.
        let b = b.min(self.cur + RING as u64 - 1);
        self.ring[(b % RING as u64) as usize].push(item);
        self.in_ring += 1;
    }

    /// Pop the smallest live entry. `live(item)` returns the item's current key, or `None`
    /// when the entry is stale (already final).
    #[inline]
    pub fn pop(&mut self, live: impl Fn(u32) -> Option<f32>) -> Option<(f32, u32)> {
        loop {
            if let Some(Reverse(e)) = self.small.pop() {
                return Some((f32::from_bits((e >> 32) as u32), e as u32));
            }
            if self.in_ring == 0 {
                return None;
            }
            self.advance(&live);
        }
    }

    /// Move to the next non-empty bucket and load its live entries into the ordered heap.
    fn advance(&mut self, live: &impl Fn(u32) -> Option<f32>) {
        loop {
            self.cur += 1;
            let slot = (self.cur % RING as u64) as usize;
            if self.ring[slot].is_empty() {
                continue;
            }
            std::mem::swap(&mut self.scratch, &mut self.ring[slot]);
            self.in_ring -= self.scratch.len();
            let items = std::mem::take(&mut self.scratch);
            for &item in &items {
                if let Some(v) = live(item) {
                    let b = bucket(v);
                    if b <= self.cur {
                        self.small.push(Reverse(pack(v, item)));
                    } else {
                        self.ring_insert(b, item);
                    }
                }
            }
            self.scratch = items;
            self.scratch.clear();
            if !self.small.is_empty() || self.in_ring == 0 {
                return;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_order() {
        let keys = [3.0f32, 1.0, 1.01, 0.0, 7.25, 1.005];
        let mut q = BucketQueue::default();
        for (i, &k) in keys.iter().enumerate() {
            q.push(k, i as u32, f32::INFINITY);
        }
        let live = |i: u32| Some(keys[i as usize]);
        let got: Vec<f32> = std::iter::from_fn(|| q.pop(live).map(|e| e.0)).collect();
        assert_eq!(got, vec![0.0, 1.0, 1.005, 1.01, 3.0, 7.25]);
    }
}
