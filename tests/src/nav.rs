//! Multi-floor navigable grid: one layer per floor of 5 cm cells with a walkable surface height
//! (flat floor, or the stair ramp on the flight's lower floor). A cell is navigable for the
//! 0.18 m cylinder when every cell its footprint touches is supported: some layer (this one or
//! an adjacent one) has walkable, unobstructed ground there within 0.5 m of the centre's height.
//! Layers join where heights meet: at the top edge of each flight.

use crate::building::*;
use crate::consts::{AGENT_HEIGHT, AGENT_RADIUS, CELL, MAX_CLIMB};

/// Height tolerance for "the same walking surface" under one agent footprint.
const SUPPORT_TOL: f32 = 0.5;

#[derive(Debug, Clone)]
pub struct NavGrid {
    pub nx: usize,
    pub ny: usize,
    pub nlayers: usize,
    /// Walkable unobstructed surface height per node (layer-major), NaN where none.
    pub walk: Vec<f32>,
    pub nav: Vec<bool>,
    /// Flight index + 1 for stair nodes, else 0.
    pub stair: Vec<u8>,
    pub flights: Vec<Flight>,
    /// Per node, the reachable neighbour in each of the 8 directions of [`DIRS8`] (u32::MAX none).
    pub nbr8: Vec<[u32; 8]>,
}

/// Neighbour directions, counter-clockwise from +x: axis and diagonal alternate.
pub const DIRS8: [(i32, i32); 8] = [
    (1, 0),
    (1, 1),
    (0, 1),
    (-1, 1),
    (-1, 0),
    (-1, -1),
    (0, -1),
    (1, -1),
];

/// Cell offsets whose square lies within the agent radius of a cell centre.
fn stencil() -> Vec<(i32, i32)> {
    let r = (AGENT_RADIUS / CELL).ceil() as i32 + 1;
    let mut v = Vec::new();
    for dy in -r..=r {
        for dx in -r..=r {
            let ex = (dx.abs() as f32 * CELL - CELL * 0.5).max(0.0);
            let ey = (dy.abs() as f32 * CELL - CELL * 0.5).max(0.0);
            if (ex * ex + ey * ey).sqrt() < AGENT_RADIUS {
                v.push((dx, dy));
            }
        }
    }
    v
}

impl NavGrid {
    pub fn build(b: &Building) -> NavGrid {
        let (nx, ny, nl) = (b.nx, b.ny, b.floors.len());
        let per = nx * ny;
        let mut walk = vec![f32::NAN; per * nl];
        let mut stair = vec![0u8; per * nl];
        for (l, f) in b.floors.iter().enumerate() {
            for y in 0..ny {
                for x in 0..nx {
                    let i = l * per + y * nx + x;
                    match f.cells[y * nx + x] {
                        C_FREE | C_DOOR => walk[i] = f.z,
                        C_STAIR => {
                            if let Some(fi) = b
                                .flights
                                .iter()
                                .position(|fl| fl.lower == l && fl.run.contains(x as i32, y as i32))
                            {
                                walk[i] = b.flights[fi].ramp_z((x as f32 + 0.5) * CELL);
                                stair[i] = fi as u8 + 1;
                            }
                        }
                        _ => {}
                    }
                }
            }
        }
        for o in &b.objects {
            let fz = b.floors[o.floor].z;
            if o.z0 < fz + AGENT_HEIGHT {
                for y in o.rect.y0.max(0)..o.rect.y1.min(ny as i32) {
                    for x in o.rect.x0.max(0)..o.rect.x1.min(nx as i32) {
                        walk[o.floor * per + y as usize * nx + x as usize] = f32::NAN;
                    }
                }
            }
        }
        let mut g = NavGrid {
            nx,
            ny,
            nlayers: nl,
            walk,
            nav: vec![false; per * nl],
            stair,
            flights: b.flights.clone(),
            nbr8: Vec::new(),
        };
        let st = stencil();
        for l in 0..nl {
            let z = b.floors[l].z;
            // Flat cells: erode by the stencil around unsupported cells.
            let unsup: Vec<bool> = (0..per)
                .map(|c| !g.supported(l, (c % nx) as i32, (c / nx) as i32, z))
                .collect();
            for c in 0..per {
                let i = l * per + c;
                g.nav[i] = g.walk[i].is_finite() && g.stair[i] == 0;
            }
            for c in 0..per {
                if !unsup[c] {
                    continue;
                }
                let (x, y) = ((c % nx) as i32, (c / nx) as i32);
                let boundary = [(1, 0), (-1, 0), (0, 1), (0, -1)].iter().any(|&(dx, dy)| {
                    let (a, b2) = (x + dx, y + dy);
                    a >= 0
                        && b2 >= 0
                        && (a as usize) < nx
                        && (b2 as usize) < ny
                        && !unsup[b2 as usize * nx + a as usize]
                });
                if !boundary {
                    continue;
                }
                for &(dx, dy) in &st {
                    let (a, b2) = (x + dx, y + dy);
                    if a >= 0 && b2 >= 0 && (a as usize) < nx && (b2 as usize) < ny {
                        g.nav[l * per + b2 as usize * nx + a as usize] = false;
                    }
                }
            }
            // Stair cells: exact stencil test at their own height.
            for c in 0..per {
                let i = l * per + c;
                if g.stair[i] == 0 || !g.walk[i].is_finite() {
                    continue;
                }
                let (x, y) = ((c % nx) as i32, (c / nx) as i32);
                let h = g.walk[i];
                g.nav[i] = st.iter().all(|&(dx, dy)| g.supported(l, x + dx, y + dy, h));
            }
            // Cells near the grid edge are never navigable (the stencil would leave the grid).
            let m = st.iter().map(|p| p.0.abs()).max().unwrap_or(0) as usize;
            for y in 0..ny {
                for x in 0..nx {
                    if x < m || y < m || x + m >= nx || y + m >= ny {
                        g.nav[l * per + y * nx + x] = false;
                    }
                }
            }
        }
        g.nbr8 = (0..g.nav.len())
            .map(|n| {
                let mut a = [u32::MAX; 8];
                if g.nav[n] {
                    for (k, &(dx, dy)) in DIRS8.iter().enumerate() {
                        // No corner cutting: diagonals need both axis neighbours.
                        let diag_ok = dx == 0
                            || dy == 0
                            || (g.neighbor(n, dx, 0).is_some() && g.neighbor(n, 0, dy).is_some());
                        if !diag_ok {
                            continue;
                        }
                        if let Some(m) = g.neighbor(n, dx, dy) {
                            a[k] = m as u32;
                        }
                    }
                }
                a
            })
            .collect();
        g
    }

    fn supported(&self, l: usize, x: i32, y: i32, h: f32) -> bool {
        if x < 0 || y < 0 || x as usize >= self.nx || y as usize >= self.ny {
            return false;
        }
        let c = y as usize * self.nx + x as usize;
        let lo = l.saturating_sub(1);
        let hi = (l + 1).min(self.nlayers - 1);
        (lo..=hi).any(|k| {
            let w = self.walk[k * self.nx * self.ny + c];
            w.is_finite() && (w - h).abs() <= SUPPORT_TOL
        })
    }

    #[inline]
    pub fn per_layer(&self) -> usize {
        self.nx * self.ny
    }

    pub fn node(&self, layer: usize, x: i32, y: i32) -> Option<usize> {
        if layer >= self.nlayers || x < 0 || y < 0 || x as usize >= self.nx || y as usize >= self.ny
        {
            return None;
        }
        Some(layer * self.per_layer() + y as usize * self.nx + x as usize)
    }

    /// (layer, x, y) of a node.
    pub fn coords(&self, n: usize) -> (usize, i32, i32) {
        let per = self.per_layer();
        let c = n % per;
        (n / per, (c % self.nx) as i32, (c / self.nx) as i32)
    }

    /// Cell centre of a node, world metres.
    pub fn center(&self, n: usize) -> [f32; 3] {
        let (_, x, y) = self.coords(n);
        [
            (x as f32 + 0.5) * CELL,
            (y as f32 + 0.5) * CELL,
            self.walk[n],
        ]
    }

    pub fn cell_of(x: f32, y: f32) -> (i32, i32) {
        ((x / CELL).floor() as i32, (y / CELL).floor() as i32)
    }

    /// The neighbour of node `n` offset by (dx, dy) cells that the agent can step to: same
    /// layer preferred, else an adjacent layer at a matching height (flight tops).
    pub fn neighbor(&self, n: usize, dx: i32, dy: i32) -> Option<usize> {
        let (l, x, y) = self.coords(n);
        let h = self.walk[n];
        for k in [l as i64, l as i64 + 1, l as i64 - 1] {
            if k < 0 || k as usize >= self.nlayers {
                continue;
            }
            if let Some(m) = self.node(k as usize, x + dx, y + dy) {
                if self.nav[m] && (self.walk[m] - h).abs() <= MAX_CLIMB {
                    return Some(m);
                }
            }
        }
        None
    }

    /// Surface height of a navigable position on a layer (ramp height on stairs).
    pub fn surface(&self, layer: usize, x: f32, y: f32) -> Option<f32> {
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        let (cx, cy) = Self::cell_of(x, y);
        let n = self.node(layer, cx, cy)?;
        if !self.nav[n] {
            return None;
        }
        Some(match self.stair[n] {
            0 => self.walk[n],
            s => self.flights[s as usize - 1].ramp_z(x),
        })
    }

    /// The layer and height of a navigable position whose surface is closest to `z_hint`.
    pub fn locate(&self, x: f32, y: f32, z_hint: f32) -> Option<(usize, f32)> {
        (0..self.nlayers)
            .filter_map(|l| self.surface(l, x, y).map(|z| (l, z)))
            .min_by(|a, b| (a.1 - z_hint).abs().total_cmp(&(b.1 - z_hint).abs()))
    }

    /// Continuous move rule: from height z on `layer`, can the agent stand at (x, y)? Returns
    /// the new layer and height.
    pub fn step_to(&self, layer: usize, z: f32, x: f32, y: f32) -> Option<(usize, f32)> {
        for k in [layer as i64, layer as i64 + 1, layer as i64 - 1] {
            if k < 0 || k as usize >= self.nlayers {
                continue;
            }
            if let Some(h) = self.surface(k as usize, x, y) {
                if (h - z).abs() <= MAX_CLIMB {
                    return Some((k as usize, h));
                }
            }
        }
        None
    }

    pub fn is_stair(&self, layer: usize, x: f32, y: f32) -> bool {
        let (cx, cy) = Self::cell_of(x, y);
        self.node(layer, cx, cy).is_some_and(|n| self.stair[n] != 0)
    }

    /// Connected components over navigable nodes (4-neighbour moves); returns labels
    /// (u32::MAX for non-navigable) and component sizes.
    pub fn components(&self) -> (Vec<u32>, Vec<usize>) {
        let mut label = vec![u32::MAX; self.nav.len()];
        let mut sizes = Vec::new();
        let mut stack = Vec::new();
        for s in 0..self.nav.len() {
            if !self.nav[s] || label[s] != u32::MAX {
                continue;
            }
            let id = sizes.len() as u32;
            let mut count = 0;
            label[s] = id;
            stack.push(s);
            while let Some(n) = stack.pop() {
                count += 1;
                for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1)] {
                    if let Some(m) = self.neighbor(n, dx, dy) {
                        if label[m] == u32::MAX {
                            label[m] = id;
                            stack.push(m);
                        }
                    }
                }
            }
            sizes.push(count);
        }
        (label, sizes)
    }
}
