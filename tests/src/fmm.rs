//! Geodesic distance fields by the fast marching method (first-order upwind Eikonal solver)
//! on the multi-floor nav grid. 8-connected Dijkstra overestimates diagonal-ish distances by up
//! to ~8 %; FMM stays within ~1-2 % of Euclidean in open space (see the tests). Stair nodes are
//! slowed by the ramp's length factor, so distances are 3-D path lengths.

use crate::consts::CELL;
use crate::nav::NavGrid;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

#[derive(Debug, Clone)]
pub struct DistanceField {
    /// Distance per node, metres; infinite where unreachable or not navigable.
    pub t: Vec<f32>,
}

impl DistanceField {
    /// Multi-source field: 0 at every source node.
    pub fn compute(nav: &NavGrid, sources: &[usize]) -> DistanceField {
        let n = nav.nav.len();
        let mut t = vec![f32::INFINITY; n];
        let mut known = vec![false; n];
        let mut heap = BinaryHeap::new();
        // Per-node cell cost: stairs cost their ramp length per unit plan length.
        let cost: Vec<f32> = nav
            .flights
            .iter()
            .map(|f| {
                let run = f.run.w() as f32 * CELL;
                (1.0 + (f.rise_total / run).powi(2)).sqrt()
            })
            .collect();
        for &s in sources {
            if s < n && nav.nav[s] {
                t[s] = 0.0;
                heap.push(Reverse((0u32, s as u32)));
            }
        }
        while let Some(Reverse((_, u))) = heap.pop() {
            let u = u as usize;
            if known[u] {
                continue;
            }
            known[u] = true;
            for &v in &nav.nbr8[u] {
                if v == u32::MAX || known[v as usize] {
                    continue;
                }
                let v = v as usize;
                let c = match nav.stair[v] {
                    0 => 1.0,
                    s => cost[s as usize - 1] as f64,
                };
                let nt = update(nav, &t, &known, v, CELL as f64 * c) as f32;
                if nt < t[v] {
                    t[v] = nt;
                    heap.push(Reverse((nt.to_bits(), v as u32)));
                }
            }
        }
        DistanceField { t }
    }

    /// Distance at a continuous position on a layer: bilinear between the four surrounding
    /// cell centres when all are reachable on that layer, else the containing cell's value.
    pub fn at(&self, nav: &NavGrid, layer: usize, x: f32, y: f32) -> f32 {
        if !(x.is_finite() && y.is_finite()) {
            return f32::INFINITY;
        }
        let fx = x / CELL - 0.5;
        let fy = y / CELL - 0.5;
        let (ix, iy) = (fx.floor() as i32, fy.floor() as i32);
        let (tx, ty) = (fx - ix as f32, fy - iy as f32);
        let get = |cx: i32, cy: i32| nav.node(layer, cx, cy).map_or(f32::INFINITY, |n| self.t[n]);
        let v = [
            get(ix, iy),
            get(ix + 1, iy),
            get(ix, iy + 1),
            get(ix + 1, iy + 1),
        ];
        if v.iter().all(|a| a.is_finite()) {
            let top = v[0] * (1.0 - tx) + v[1] * tx;
            let bot = v[2] * (1.0 - tx) + v[3] * tx;
            return top * (1.0 - ty) + bot * ty;
        }
        let (cx, cy) = NavGrid::cell_of(x, y);
        get(cx, cy)
    }
}

/// Eikonal update of node `v` from its known neighbours: over each of the 8 right triangles
/// (axis neighbour a at distance h, diagonal neighbour d at h*sqrt2), the arrival time is
/// minimised over points on the edge a-d with linear interpolation of T along it.
fn update(nav: &NavGrid, t: &[f32], known: &[bool], v: usize, h: f64) -> f64 {
    let nb = &nav.nbr8[v];
    let val = |k: usize| {
        let m = nb[k % 8];
        if m != u32::MAX && known[m as usize] {
            t[m as usize] as f64
        } else {
            f64::INFINITY
        }
    };
    let mut best = f64::INFINITY;
    for axis in [0usize, 2, 4, 6] {
        let ta = val(axis);
        best = best.min(ta + h);
        for diag in [axis + 1, axis + 7] {
            let td = val(diag);
            best = best.min(td + h * std::f64::consts::SQRT_2);
            if ta.is_finite() && td.is_finite() {
                // p = a + s (d - a), |v - p| = h sqrt(1 + s^2).
                let q = (ta - td) / h;
                if q > 0.0 && q < std::f64::consts::FRAC_1_SQRT_2 {
                    let s = q / (1.0 - q * q).sqrt();
                    best = best.min(ta + s * (td - ta) + h * (1.0 + s * s).sqrt());
                }
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::building::*;

    /// An empty 12 x 12 m single room.
    pub(crate) fn open_room() -> NavGrid {
        let n = 244usize;
        let mut cells = vec![C_WALL; n * n];
        for y in 2..n - 2 {
            for x in 2..n - 2 {
                cells[y * n + x] = C_FREE;
            }
        }
        let b = Building {
            seed: 0,
            nx: n,
            ny: n,
            floor_height: 2.7,
            floors: vec![Floor {
                index: 0,
                z: 0.0,
                cells,
                rooms: vec![],
                doors: vec![],
            }],
            flights: vec![],
            objects: vec![],
            stairwell: None,
        };
        NavGrid::build(&b)
    }

    #[test]
    fn close_to_euclidean_in_open_space() {
        let nav = open_room();
        let src = nav.node(0, 30, 30).unwrap();
        let f = DistanceField::compute(&nav, &[src]);
        let s = nav.center(src);
        let mut worst = 0.0f32;
        for n in 0..nav.nav.len() {
            if !nav.nav[n] {
                continue;
            }
            let p = nav.center(n);
            let e = ((p[0] - s[0]).powi(2) + (p[1] - s[1]).powi(2)).sqrt();
            if e >= 1.0 {
                worst = worst.max((f.t[n] - e).abs() / e);
            }
        }
        assert!(worst < 0.02, "worst relative error {worst}");
    }
}

#[cfg(test)]
mod more_tests {
    use super::*;

    #[test]
    fn unreachable_is_infinite() {
        let w = crate::world::World::generate(200_000);
        let nav = &w.nav;
        let (label, sizes) = nav.components();
        let big = sizes.iter().enumerate().max_by_key(|p| *p.1).unwrap().0 as u32;
        let src = (0..nav.nav.len()).find(|&n| label[n] == big).unwrap();
        let f = DistanceField::compute(nav, &[src]);
        for (n, (t, l)) in f.t.iter().zip(&label).enumerate() {
            assert_eq!(t.is_finite(), *l == big, "node {n}");
        }
    }
}
