//! Plain data of a generated building: floors as cell rasters, rooms, doors, flights, objects.

use crate::consts::CELL;
use serde::{Deserialize, Serialize};

/// Cell codes of a floor raster.
pub const C_OUT: u8 = 0;
pub const C_FREE: u8 = 1;
pub const C_WALL: u8 = 2;
/// Doorway gap: walkable, with a lintel above.
pub const C_DOOR: u8 = 3;
/// Wall cell beside a doorway, rendered as door frame up to the lintel.
pub const C_JAMB: u8 = 4;
/// Stair run of a flight whose lower floor is this floor.
pub const C_STAIR: u8 = 5;
/// Stair well: no slab under this cell on this floor.
pub const C_HOLE: u8 = 6;

/// Half-open integer cell rectangle [x0, x1) x [y0, y1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct IRect {
    pub x0: i32,
    pub y0: i32,
    pub x1: i32,
    pub y1: i32,
}

impl IRect {
    pub fn new(x0: i32, y0: i32, x1: i32, y1: i32) -> Self {
        IRect { x0, y0, x1, y1 }
    }
    pub fn w(&self) -> i32 {
        self.x1 - self.x0
    }
    pub fn h(&self) -> i32 {
        self.y1 - self.y0
    }
    pub fn area(&self) -> i64 {
        self.w().max(0) as i64 * self.h().max(0) as i64
    }
    pub fn contains(&self, x: i32, y: i32) -> bool {
        x >= self.x0 && x < self.x1 && y >= self.y0 && y < self.y1
    }
    pub fn intersects(&self, o: &IRect) -> bool {
        self.x0 < o.x1 && o.x0 < self.x1 && self.y0 < o.y1 && o.y0 < self.y1
    }
    pub fn grow(&self, d: i32) -> IRect {
        IRect::new(self.x0 - d, self.y0 - d, self.x1 + d, self.y1 + d)
    }
    pub fn inside(&self, o: &IRect) -> bool {
        self.x0 >= o.x0 && self.y0 >= o.y0 && self.x1 <= o.x1 && self.y1 <= o.y1
    }
    /// World-metre bounds (min x, min y, max x, max y).
    pub fn world(&self) -> [f32; 4] {
        [
            self.x0 as f32 * CELL,
            self.y0 as f32 * CELL,
            self.x1 as f32 * CELL,
            self.y1 as f32 * CELL,
        ]
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RoomKind {
    Bedroom,
    Bathroom,
    Kitchen,
    LivingRoom,
    DiningRoom,
    Office,
    Hallway,
    Stairwell,
}

impl RoomKind {
    pub fn name(self) -> &'static str {
        match self {
            RoomKind::Bedroom => "bedroom",
            RoomKind::Bathroom => "bathroom",
            RoomKind::Kitchen => "kitchen",
            RoomKind::LivingRoom => "living_room",
            RoomKind::DiningRoom => "dining_room",
            RoomKind::Office => "office",
            RoomKind::Hallway => "hallway",
            RoomKind::Stairwell => "stairwell",
        }
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Room {
    /// Interior (walls excluded).
    pub rect: IRect,
    pub kind: RoomKind,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Floor {
    pub index: usize,
    /// Height of the walking surface, metres.
    pub z: f32,
    /// Cell codes, row-major (`y * nx + x`).
    pub cells: Vec<u8>,
    pub rooms: Vec<Room>,
    /// Doorway gaps (the wall cells removed).
    pub doors: Vec<IRect>,
}

/// A straight flight from `lower` to `lower + 1`, ascending along +x (`ascend = 1`) or -x.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Flight {
    pub lower: usize,
    /// The run (treads) in plan; landings are the free cells beyond both x ends.
    pub run: IRect,
    pub ascend: i32,
    pub risers: u32,
    pub z0: f32,
    pub rise_total: f32,
}

impl Flight {
    /// Progress 0..1 along the run at world x (clamped).
    pub fn progress(&self, x: f32) -> f32 {
        let [x0, _, x1, _] = self.run.world();
        let t = if self.ascend > 0 {
            (x - x0) / (x1 - x0)
        } else {
            (x1 - x) / (x1 - x0)
        };
        t.clamp(0.0, 1.0)
    }
    /// Walkable (navmesh-like ramp) height at world x.
    pub fn ramp_z(&self, x: f32) -> f32 {
        self.z0 + self.rise_total * self.progress(x)
    }
    /// Top of the quantised step under world x (rendering).
    pub fn step_top(&self, x: f32) -> f32 {
        let n = self.risers as f32;
        let i = (self.progress(x) * n).floor().min(n - 1.0);
        self.z0 + self.rise_total * (i + 1.0) / n
    }
    pub fn riser_height(&self) -> f32 {
        self.rise_total / self.risers as f32
    }
    pub fn tread_depth(&self) -> f32 {
        self.run.w() as f32 * CELL / self.risers as f32
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Object {
    /// Instance id as rendered (>= 1; 0 is structure).
    pub instance: u16,
    pub category: u8,
    pub floor: usize,
    /// Room index on that floor.
    pub room: usize,
    /// Footprint in cells.
    pub rect: IRect,
    /// Absolute bottom and top heights, metres.
    pub z0: f32,
    pub z1: f32,
}

impl Object {
    pub fn name(&self) -> &'static str {
        mfnp_shared::category::name(self.category)
    }
    pub fn center(&self) -> [f32; 3] {
        let [a, b, c, d] = self.rect.world();
        [(a + c) * 0.5, (b + d) * 0.5, (self.z0 + self.z1) * 0.5]
    }
    /// Horizontal distance from a point to the footprint (0 inside).
    pub fn plan_distance(&self, x: f32, y: f32) -> f32 {
        let [a, b, c, d] = self.rect.world();
        let dx = (a - x).max(x - c).max(0.0);
        let dy = (b - y).max(y - d).max(0.0);
        (dx * dx + dy * dy).sqrt()
    }
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Building {
    pub seed: u64,
    pub nx: usize,
    pub ny: usize,
    /// Floor-to-floor height, metres.
    pub floor_height: f32,
    pub floors: Vec<Floor>,
    pub flights: Vec<Flight>,
    pub objects: Vec<Object>,
    /// Stairwell interior (same on every floor), if the building has more than one floor.
    pub stairwell: Option<IRect>,
}

impl Building {
    pub fn cell(&self, floor: usize, x: i32, y: i32) -> u8 {
        if x < 0 || y < 0 || x as usize >= self.nx || y as usize >= self.ny {
            return C_OUT;
        }
        self.floors
            .get(floor)
            .map_or(C_OUT, |f| f.cells[y as usize * self.nx + x as usize])
    }
    /// The flight whose run covers cell (x, y), searched among flights with the given lower floor.
    pub fn flight_at(&self, lower: usize, x: i32, y: i32) -> Option<&Flight> {
        self.flights
            .iter()
            .find(|f| f.lower == lower && f.run.contains(x, y))
    }
    pub fn width_m(&self) -> f32 {
        self.nx as f32 * CELL
    }
    pub fn depth_m(&self) -> f32 {
        self.ny as f32 * CELL
    }
    /// Ceiling height (underside of the next slab) of a floor.
    pub fn ceiling_z(&self, floor: usize) -> f32 {
        floor as f32 * self.floor_height + self.floor_height - crate::consts::SLAB
    }
    /// Floors on which an object category occurs.
    pub fn floors_of(&self, category: u8) -> Vec<usize> {
        let mut v: Vec<usize> = self
            .objects
            .iter()
            .filter(|o| o.category == category)
            .map(|o| o.floor)
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }
}
