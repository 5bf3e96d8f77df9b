//! The building shell shared by all floors: footprint, floor height, stairwell, lanes and flights.

use super::types::{Flight, IRect};
use crate::consts::CELL;
use crate::rng::Rng;

/// Target stair dimensions (metres): riser ~0.17, tread ~0.28.
const RISER: f32 = 0.17;
const TREAD: f32 = 0.28;
/// Minimum side of a room, in cells (2.2 m).
pub const MIN_ROOM: i32 = 44;

#[derive(Debug, Clone)]
pub struct Plan {
    pub nx: i32,
    pub ny: i32,
    pub nfloors: usize,
    pub floor_height: f32,
    /// Stairwell interior, landings and the x range of the runs (multi-floor only).
    pub stairwell: Option<IRect>,
    pub landing_w: Option<IRect>,
    pub landing_e: Option<IRect>,
    /// One lane per flight, interior y range across the run x range.
    pub lanes: Vec<IRect>,
    pub flights: Vec<Flight>,
}

impl Plan {
    pub fn new(rng: &mut Rng) -> Plan {
        let u = rng.f32();
        let nfloors = if u < 0.1 {
            1
        } else if u < 0.62 {
            2
        } else {
            3
        };
        let floor_height = (rng.range_f32(2.5, 3.0) * 100.0).round() / 100.0;
        let risers = (floor_height / RISER).round().max(2.0) as u32;
        let run_cells = (risers as f32 * TREAD / CELL).round() as i32;
        let land = rng.range_i32(26, 32);
        let nlanes = nfloors as i32 - 1;
        let wc = rng.range_i32(22, 28);
        let ws = if nlanes > 0 {
            nlanes * wc + (nlanes - 1) * 2
        } else {
            0
        };
        let ls = 2 * land + run_cells;
        let nx = rng.range_i32(200.max(ls + 8), 300.max(ls + 60));
        let ny = rng.range_i32(170, 240);
        let mut plan = Plan {
            nx,
            ny,
            nfloors,
            floor_height,
            stairwell: None,
            landing_w: None,
            landing_e: None,
            lanes: Vec::new(),
            flights: Vec::new(),
        };
        if nfloors == 1 {
            return plan;
        }
        // Stairwell along the south wall: flush west, flush east or in the middle; leftover
        // strips narrower than a room are absorbed into the nearer landing.
        let min_piece = MIN_ROOM;
        let (mut sx0, mut sx1);
        let mode = rng.index(3);
        let middle_room = nx - 4 - ls - 4;
        if mode == 2 && middle_room >= 2 * min_piece {
            sx0 = 4 + rng.range_i32(min_piece, middle_room - min_piece);
            sx1 = sx0 + ls;
        } else if mode == 1 {
            sx1 = nx - 2;
            sx0 = sx1 - ls;
            if sx0 - 4 < min_piece {
                sx0 = 2;
            }
        } else {
            sx0 = 2;
            sx1 = sx0 + ls;
            if nx - 2 - (sx1 + 2) < min_piece {
                sx1 = nx - 2;
            }
        }
        if sx0 - 4 < min_piece {
            sx0 = 2;
        }
        if nx - 2 - (sx1 + 2) < min_piece {
            sx1 = nx - 2;
        }
        // Runs are centred in the stairwell so both landings get any slack.
        let slack = (sx1 - sx0) - ls;
        let run_x0 = sx0 + land + slack / 2;
        let run_x1 = run_x0 + run_cells;
        let y0 = 2;
        plan.stairwell = Some(IRect::new(sx0, y0, sx1, y0 + ws));
        plan.landing_w = Some(IRect::new(sx0, y0, run_x0, y0 + ws));
        plan.landing_e = Some(IRect::new(run_x1, y0, sx1, y0 + ws));
        let dir = if rng.chance(0.5) { 1 } else { -1 };
        for k in 0..nlanes {
            let ly0 = y0 + k * (wc + 2);
            let lane = IRect::new(run_x0, ly0, run_x1, ly0 + wc);
            plan.lanes.push(lane);
            plan.flights.push(Flight {
                lower: k as usize,
                run: lane,
                ascend: if k % 2 == 0 { dir } else { -dir },
                risers,
                z0: k as f32 * floor_height,
                rise_total: floor_height,
            });
        }
        plan
    }

    /// Lanes that are plain floor on floor `k` (neither a stair starting nor a well ending here).
    pub fn plain_lane(&self, k: usize) -> bool {
        (0..self.lanes.len()).any(|i| i != k && i + 1 != k)
    }

    /// Floor height of floor k.
    pub fn z(&self, k: usize) -> f32 {
        k as f32 * self.floor_height
    }
}
