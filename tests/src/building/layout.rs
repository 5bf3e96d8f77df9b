//! One floor's rooms and doors: BSP of the space outside the stairwell, doors along a random
//! spanning tree of room adjacency (plus a few loops), rasterised into cell codes.

use super::plan::{Plan, MIN_ROOM};
use super::types::*;
use crate::consts::WALL_CELLS;
use crate::rng::Rng;

pub struct FloorLayout {
    pub cells: Vec<u8>,
    pub rooms: Vec<Room>,
    pub doors: Vec<IRect>,
}

fn bsp(r: IRect, rng: &mut Rng, out: &mut Vec<IRect>) {
    let (w, h) = (r.w(), r.h());
    let area_m2 = r.area() as f32 * 0.0025;
    let can_x = w >= 2 * MIN_ROOM + WALL_CELLS;
    let can_y = h >= 2 * MIN_ROOM + WALL_CELLS;
    let target = rng.range_f32(12.0, 24.0);
    let elongated = w.max(h) as f32 > 2.2 * w.min(h) as f32;
    if (!can_x && !can_y) || (area_m2 < target && !elongated) {
        out.push(r);
        return;
    }
    let split_x = if can_x && can_y { w >= h } else { can_x };
    if split_x {
        let p = rng.range_i32(r.x0 + MIN_ROOM, r.x1 - MIN_ROOM - WALL_CELLS);
        bsp(IRect::new(r.x0, r.y0, p, r.y1), rng, out);
        bsp(IRect::new(p + WALL_CELLS, r.y0, r.x1, r.y1), rng, out);
    } else {
        let p = rng.range_i32(r.y0 + MIN_ROOM, r.y1 - MIN_ROOM - WALL_CELLS);
        bsp(IRect::new(r.x0, r.y0, r.x1, p), rng, out);
        bsp(IRect::new(r.x0, p + WALL_CELLS, r.x1, r.y1), rng, out);
    }
}

/// A doorway between two interiors separated by one wall, if they share enough wall.
fn door_between(a: &IRect, b: &IRect, rng: &mut Rng) -> Option<IRect> {
    let dw = rng.range_i32(16, 20); // 0.8 - 1.0 m
    let margin = 3;
    let (lo_a, hi_a) = if a.x1 + WALL_CELLS == b.x0 {
        (a.x1, b.x0)
    } else if b.x1 + WALL_CELLS == a.x0 {
        (b.x1, a.x0)
    } else {
        (0, 0)
    };
    if hi_a > lo_a {
        let o0 = a.y0.max(b.y0) + margin;
        let o1 = a.y1.min(b.y1) - margin;
        if o1 - o0 >= dw {
            let y = rng.range_i32(o0, o1 - dw);
            return Some(IRect::new(lo_a, y, hi_a, y + dw));
        }
        return None;
    }
    let (lo, hi) = if a.y1 + WALL_CELLS == b.y0 {
        (a.y1, b.y0)
    } else if b.y1 + WALL_CELLS == a.y0 {
        (b.y1, a.y0)
    } else {
        return None;
    };
    let o0 = a.x0.max(b.x0) + margin;
    let o1 = a.x1.min(b.x1) - margin;
    if o1 - o0 >= dw {
        let x = rng.range_i32(o0, o1 - dw);
        return Some(IRect::new(x, lo, x + dw, hi));
    }
    None
}

fn find(p: &mut [usize], mut i: usize) -> usize {
    while p[i] != i {
        p[i] = p[p[i]];
        i = p[i];
    }
    i
}

/// Lay out floor `k`; `None` when the sampled rooms cannot be connected (caller retries).
pub fn layout_floor(plan: &Plan, k: usize, rng: &mut Rng) -> Option<FloorLayout> {
    let (nx, ny) = (plan.nx, plan.ny);
    let mut rects = Vec::new();
    let north_y0 = plan.stairwell.map_or(2, |s| s.y1 + WALL_CELLS);
    bsp(IRect::new(2, north_y0, nx - 2, ny - 2), rng, &mut rects);
    if let Some(s) = plan.stairwell {
        if s.x0 > 2 {
            rects.push(IRect::new(2, s.y0, s.x0 - WALL_CELLS, s.y1));
        }
        if s.x1 < nx - 2 {
            rects.push(IRect::new(s.x1 + WALL_CELLS, s.y0, nx - 2, s.y1));
        }
    }
    let nrooms = rects.len();
    // Graph nodes: rooms, then the two landings.
    let mut nodes = rects.clone();
    if let (Some(a), Some(b)) = (plan.landing_w, plan.landing_e) {
        nodes.push(a);
        nodes.push(b);
    }
    let mut parent: Vec<usize> = (0..nodes.len()).collect();
    if nodes.len() > nrooms && plan.plain_lane(k) {
        parent[nrooms + 1] = nrooms;
    }
    let mut cands = Vec::new();
    for i in 0..nodes.len() {
        for j in i + 1..nodes.len() {
            if i >= nrooms && j >= nrooms {
                continue;
            }
            if let Some(d) = door_between(&nodes[i], &nodes[j], rng) {
                cands.push((i, j, d));
            }
        }
    }
    rng.shuffle(&mut cands);
    let mut doors = Vec::new();
    for &(i, j, d) in &cands {
        let (ri, rj) = (find(&mut parent, i), find(&mut parent, j));
        if ri != rj {
            parent[ri] = rj;
            doors.push(d);
        } else if rng.chance(0.15) {
            doors.push(d);
        }
    }
    let root = find(&mut parent, 0);
    if (0..nodes.len()).any(|i| find(&mut parent, i) != root) {
        return None;
    }
    // Rasterise: footprint walls, interiors free, stair cells, divider, doors.
    let mut cells = vec![C_WALL; (nx * ny) as usize];
    let fill = |r: &IRect, code: u8, cells: &mut Vec<u8>| {
        for y in r.y0.max(0)..r.y1.min(ny) {
            for x in r.x0.max(0)..r.x1.min(nx) {
                cells[(y * nx + x) as usize] = code;
            }
        }
    };
    for r in &rects {
        fill(r, C_FREE, &mut cells);
    }
    if let Some(s) = plan.stairwell {
        fill(&s, C_FREE, &mut cells);
        for (i, lane) in plan.lanes.iter().enumerate() {
            if i + 1 < plan.lanes.len() {
                fill(
                    &IRect::new(lane.x0, lane.y1, lane.x1, lane.y1 + WALL_CELLS),
                    C_WALL,
                    &mut cells,
                );
            }
        }
        for f in &plan.flights {
            if f.lower == k {
                fill(&f.run, C_STAIR, &mut cells);
            } else if f.lower + 1 == k {
                fill(&f.run, C_HOLE, &mut cells);
            }
        }
    }
    for d in &doors {
        fill(d, C_DOOR, &mut cells);
        // Jambs: the wall cells just beyond both ends of the gap.
        let jambs = if d.w() == WALL_CELLS {
            [
                IRect::new(d.x0, d.y0 - 1, d.x1, d.y0),
                IRect::new(d.x0, d.y1, d.x1, d.y1 + 1),
            ]
        } else {
            [
                IRect::new(d.x0 - 1, d.y0, d.x0, d.y1),
                IRect::new(d.x1, d.y0, d.x1 + 1, d.y1),
            ]
        };
        for j in &jambs {
            for y in j.y0..j.y1 {
                for x in j.x0..j.x1 {
                    let c = &mut cells[(y * nx + x) as usize];
                    if *c == C_WALL {
                        *c = C_JAMB;
                    }
                }
            }
        }
    }
    let mut rooms: Vec<Room> = rects
        .iter()
        .map(|&rect| Room {
            rect,
            kind: RoomKind::Hallway,
        })
        .collect();
    if let Some(s) = plan.stairwell {
        rooms.push(Room {
            rect: s,
            kind: RoomKind::Stairwell,
        });
    }
    Some(FloorLayout {
        cells,
        rooms,
        doors,
    })
}
