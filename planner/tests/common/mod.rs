//! Shared helpers for the integration tests: a tiny deterministic RNG and map generators.
#![allow(dead_code)]

pub struct Lcg(pub u64);

impl Lcg {
    pub fn next_u32(&mut self) -> u32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 33) as u32
    }
    pub fn range(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.next_u32() as usize) % (hi - lo)
    }
}

/// Free grid (1) with random obstacle boxes (0) and a border wall.
pub fn random_boxes(
    rows: usize,
    cols: usize,
    boxes: usize,
    min: usize,
    max: usize,
    rng: &mut Lcg,
) -> Vec<u8> {
    let mut g = vec![1u8; rows * cols];
    for _ in 0..boxes {
        let h = rng.range(min, max + 1);
        let w = rng.range(min, max + 1);
        let r0 = rng.range(0, rows - h);
        let c0 = rng.range(0, cols - w);
        for r in r0..r0 + h {
            for c in c0..c0 + w {
                g[r * cols + c] = 0;
            }
        }
    }
    for r in 0..rows {
        g[r * cols] = 0;
        g[r * cols + cols - 1] = 0;
    }
    for c in 0..cols {
        g[c] = 0;
        g[(rows - 1) * cols + c] = 0;
    }
    g
}
