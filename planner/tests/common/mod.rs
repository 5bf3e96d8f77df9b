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

/// A map window with no obstacles at 5 cm, origin (0, 0), floor 0, over `obstacle`.
pub fn open_map(obstacle: &[u8], rows: usize, cols: usize) -> mfnp_planner::navigate::MapView<'_> {
    mfnp_planner::navigate::MapView {
        obstacle,
        avoid: None,
        explored: None,
        object_frames: None,
        rows,
        cols,
        origin_x: 0.0,
        origin_y: 0.0,
        resolution_m: 0.05,
        floor: 0,
    }
}

/// An exploration-style goal (no stop on arrival, nothing blocked) at world (x, y).
pub fn goal_at(x: f32, y: f32, radius_m: f32) -> mfnp_planner::navigate::GoalSpec {
    mfnp_planner::navigate::GoalSpec {
        x,
        y,
        radius_m,
        stop_at_goal: false,
        approach_if_cut_off: false,
        pass_through: false,
        block: None,
    }
}
