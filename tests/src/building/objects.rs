//! Furniture placement by room type. Objects are axis-aligned boxes snapped to the cell grid;
//! they keep clear of doorways and leave walking room so rooms stay traversable.

use super::types::*;
use crate::consts::CELL;
use crate::rng::Rng;
use mfnp_shared::category as cat;

/// Metres to cells.
fn c(m: f32) -> i32 {
    (m / CELL).round() as i32
}

#[derive(Clone, Copy)]
enum Place {
    Wall,
    Center,
    Picture,
    /// A TV on a low cabinet against a wall.
    TvStand,
    /// A table in the room centre with chairs around it.
    TableSet,
    /// A desk against a wall with a chair in front and maybe a monitor on it.
    DeskSet,
}

struct Spec {
    category: u8,
    p: f32,
    max_count: i32,
    place: Place,
}

const fn s(category: u8, p: f32, max_count: i32, place: Place) -> Spec {
    Spec {
        category,
        p,
        max_count,
        place,
    }
}

fn specs(kind: RoomKind) -> Vec<Spec> {
    use Place::*;
    match kind {
        RoomKind::Bedroom => vec![
            s(cat::BED, 1.0, 1, Wall),
            s(cat::CABINET, 0.6, 1, Wall),
            s(cat::TV_MONITOR, 0.25, 1, TvStand),
            s(cat::DESK, 0.25, 1, DeskSet),
            s(cat::CHAIR, 0.35, 1, Wall),
            s(cat::PLANT, 0.35, 1, Wall),
            s(cat::BOOKSHELF, 0.25, 1, Wall),
            s(cat::PICTURE, 0.5, 2, Picture),
        ],
        RoomKind::Bathroom => vec![
            s(cat::TOILET, 1.0, 1, Wall),
            s(cat::SINK, 1.0, 1, Wall),
            s(cat::BATHTUB, 0.5, 1, Wall),
            s(cat::SHOWER, 0.4, 1, Wall),
            s(cat::CABINET, 0.2, 1, Wall),
            s(cat::PLANT, 0.1, 1, Wall),
            s(cat::PICTURE, 0.2, 1, Picture),
        ],
        RoomKind::Kitchen => vec![
            s(cat::COUNTER, 1.0, 1, Wall),
            s(cat::REFRIGERATOR, 1.0, 1, Wall),
            s(cat::OVEN, 1.0, 1, Wall),
            s(cat::SINK, 0.8, 1, Wall),
            s(cat::TABLE, 0.35, 1, TableSet),
            s(cat::CABINET, 0.5, 2, Wall),
            s(cat::PLANT, 0.25, 1, Wall),
            s(cat::CHAIR, 0.2, 1, Wall),
        ],
        RoomKind::LivingRoom => vec![
            s(cat::SOFA, 1.0, 1, Wall),
            s(cat::TV_MONITOR, 0.9, 1, TvStand),
            s(cat::TABLE, 0.5, 1, Center),
            s(cat::CHAIR, 0.5, 2, Wall),
            s(cat::PLANT, 0.6, 2, Wall),
            s(cat::BOOKSHELF, 0.4, 1, Wall),
            s(cat::CABINET, 0.3, 1, Wall),
            s(cat::PICTURE, 0.6, 2, Picture),
        ],
        RoomKind::DiningRoom => vec![
            s(cat::TABLE, 1.0, 1, TableSet),
            s(cat::CABINET, 0.5, 1, Wall),
            s(cat::PLANT, 0.3, 1, Wall),
            s(cat::TV_MONITOR, 0.1, 1, TvStand),
            s(cat::PICTURE, 0.4, 2, Picture),
        ],
        RoomKind::Office => vec![
            s(cat::DESK, 1.0, 1, DeskSet),
            s(cat::BOOKSHELF, 0.7, 2, Wall),
            s(cat::CABINET, 0.4, 1, Wall),
            s(cat::PLANT, 0.3, 1, Wall),
            s(cat::SOFA, 0.1, 1, Wall),
            s(cat::CHAIR, 0.3, 1, Wall),
            s(cat::PICTURE, 0.3, 1, Picture),
        ],
        RoomKind::Hallway => vec![
            s(cat::PLANT, 0.25, 1, Wall),
            s(cat::CABINET, 0.2, 1, Wall),
            s(cat::CHAIR, 0.1, 1, Wall),
            s(cat::PICTURE, 0.3, 2, Picture),
        ],
        RoomKind::Stairwell => vec![],
    }
}

/// (along-wall width, depth, height) in metres.
fn size(category: u8, rng: &mut Rng) -> (f32, f32, f32) {
    match category {
        cat::CHAIR => (0.45, 0.45, 0.9),
        cat::BED => (rng.range_f32(1.4, 1.8), 2.0, 0.55),
        cat::PLANT => {
            let w = rng.range_f32(0.35, 0.5);
            (w, w, rng.range_f32(0.6, 1.2))
        }
        cat::TOILET => (0.4, 0.65, 0.75),
        cat::TV_MONITOR => (rng.range_f32(0.9, 1.3), 0.1, 0.6),
        cat::SOFA => (rng.range_f32(1.7, 2.2), 0.9, 0.85),
        cat::TABLE => (rng.range_f32(1.2, 1.6), rng.range_f32(0.8, 1.0), 0.75),
        cat::SINK => (0.6, 0.5, 0.9),
        cat::BATHTUB => (1.6, 0.75, 0.55),
        cat::SHOWER => (0.9, 0.9, 2.0),
        cat::CABINET => (0.8, 0.45, 0.9),
        cat::REFRIGERATOR => (0.7, 0.7, 1.8),
        cat::OVEN => (0.6, 0.6, 0.9),
        cat::DESK => (1.2, 0.6, 0.75),
        cat::BOOKSHELF => (0.9, 0.35, 1.9),
        cat::COUNTER => (rng.range_f32(1.6, 2.4), 0.6, 0.9),
        _ => (rng.range_f32(0.6, 1.0), 0.05, rng.range_f32(0.4, 0.7)),
    }
}

struct Ctx<'a> {
    room: IRect,
    zones: &'a [IRect],
    placed: Vec<(IRect, f32, f32)>,
}

impl Ctx<'_> {
    fn free(&self, r: &IRect, z0: f32, z1: f32, gap: i32) -> bool {
        r.inside(&self.room)
            && !self.zones.iter().any(|z| z.intersects(r))
            && !self
                .placed
                .iter()
                .any(|(p, a, b)| *a < z1 && z0 < *b && p.grow(gap).intersects(r))
    }
}

/// A rect of along-wall width w and depth d against wall `side` (0 S, 1 N, 2 W, 3 E).
fn against(room: &IRect, side: usize, w: i32, d: i32, t: i32) -> IRect {
    match side {
        0 => IRect::new(t, room.y0, t + w, room.y0 + d),
        1 => IRect::new(t, room.y1 - d, t + w, room.y1),
        2 => IRect::new(room.x0, t, room.x0 + d, t + w),
        _ => IRect::new(room.x1 - d, t, room.x1, t + w),
    }
}

fn try_wall(ctx: &Ctx, w: i32, d: i32, z0: f32, z1: f32, rng: &mut Rng) -> Option<(IRect, usize)> {
    let r = ctx.room;
    for _ in 0..24 {
        let side = rng.index(4);
        let (lo, hi, across) = if side < 2 {
            (r.x0, r.x1 - w, r.h())
        } else {
            (r.y0, r.y1 - w, r.w())
        };
        // Leave at least 1.0 m of floor in front of deep furniture.
        if hi < lo || across - d < 20 {
            continue;
        }
        let rect = against(&r, side, w, d, rng.range_i32(lo, hi));
        if ctx.free(&rect, z0, z1, 2) {
            return Some((rect, side));
        }
    }
    None
}

fn try_center(ctx: &Ctx, w: i32, d: i32, z0: f32, z1: f32, rng: &mut Rng) -> Option<IRect> {
    let r = ctx.room;
    let m = 16;
    for _ in 0..16 {
        let (w, d) = if rng.chance(0.5) { (w, d) } else { (d, w) };
        if r.w() < w + 2 * m || r.h() < d + 2 * m {
            continue;
        }
        let x = rng.range_i32(r.x0 + m, r.x1 - m - w);
        let y = rng.range_i32(r.y0 + m, r.y1 - m - d);
        let rect = IRect::new(x, y, x + w, y + d);
        if ctx.free(&rect, z0, z1, 12) {
            return Some(rect);
        }
    }
    None
}

/// Place furniture for every room of one floor.
pub fn furnish(
    floor: usize,
    z: f32,
    rooms: &[Room],
    doors: &[IRect],
    rng: &mut Rng,
    out: &mut Vec<Object>,
) {
    let zones: Vec<IRect> = doors.iter().map(|d| d.grow(16)).collect();
    for (ri, room) in rooms.iter().enumerate() {
        let mut ctx = Ctx {
            room: room.rect,
            zones: &zones,
            placed: Vec::new(),
        };
        let mut push = |ctx: &mut Ctx, category: u8, rect: IRect, z0: f32, z1: f32| {
            ctx.placed.push((rect, z0, z1));
            let instance = out.len() as u16 + 1;
            out.push(Object {
                instance,
                category,
                floor,
                room: ri,
                rect,
                z0,
                z1,
            });
        };
        for spec in &specs(room.kind) {
            for n in 0..spec.max_count {
                if !rng.chance(if n == 0 { spec.p } else { spec.p * 0.5 }) {
                    break;
                }
                let (w, d, h) = size(spec.category, rng);
                let (w, d) = (c(w), c(d).max(1));
                match spec.place {
                    Place::Wall => {
                        if let Some((r, _)) = try_wall(&ctx, w, d, z, z + h, rng) {
                            push(&mut ctx, spec.category, r, z, z + h);
                        }
                    }
                    Place::Center => {
                        let h = 0.45; // coffee table
                        if let Some(r) = try_center(&ctx, w, d, z, z + h, rng) {
                            push(&mut ctx, spec.category, r, z, z + h);
                        }
                    }
                    Place::Picture => {
                        let z0 = z + rng.range_f32(1.25, 1.5);
                        if let Some((r, _)) = try_wall(&ctx, w, 1, z0, z0 + h, rng) {
                            push(&mut ctx, spec.category, r, z0, z0 + h);
                        }
                    }
                    Place::TvStand => {
                        let sw = w + c(0.2);
                        let top = z + 0.5;
                        if let Some((r, side)) = try_wall(&ctx, sw, c(0.45), z, top, rng) {
                            push(&mut ctx, cat::CABINET, r, z, top);
                            let tv = inset_back(&r, side, w, d);
                            push(&mut ctx, cat::TV_MONITOR, tv, top, top + h);
                        }
                    }
                    Place::TableSet => {
                        if let Some(t) = try_center(&ctx, w, d, z, z + h, rng) {
                            push(&mut ctx, spec.category, t, z, z + h);
                            chairs_around(&mut ctx, &t, z, rng, &mut push);
                        }
                    }
                    Place::DeskSet => {
                        if let Some((r, side)) = try_wall(&ctx, w, d, z, z + h, rng) {
                            push(&mut ctx, spec.category, r, z, z + h);
                            if rng.chance(0.5) {
                                let m = inset_back(&r, side, c(0.55), 2);
                                push(&mut ctx, cat::TV_MONITOR, m, z + h, z + h + 0.35);
                            }
                            let ch = in_front(&r, side, c(0.45));
                            if ctx.free(&ch, z, z + 0.9, 0) {
                                push(&mut ctx, cat::CHAIR, ch, z, z + 0.9);
                            }
                        }
                    }
                }
            }
        }
    }
}

/// A w x d rect centred along the wall side of `r`.
fn inset_back(r: &IRect, side: usize, w: i32, d: i32) -> IRect {
    match side {
        0 => {
            let x = r.x0 + (r.w() - w) / 2;
            IRect::new(x, r.y0, x + w, r.y0 + d)
        }
        1 => {
            let x = r.x0 + (r.w() - w) / 2;
            IRect::new(x, r.y1 - d, x + w, r.y1)
        }
        2 => {
            let y = r.y0 + (r.h() - w) / 2;
            IRect::new(r.x0, y, r.x0 + d, y + w)
        }
        _ => {
            let y = r.y0 + (r.h() - w) / 2;
            IRect::new(r.x1 - d, y, r.x1, y + w)
        }
    }
}

/// A square of side s in front of `r` (away from its wall), 1 cell gap.
fn in_front(r: &IRect, side: usize, s: i32) -> IRect {
    let cx = r.x0 + (r.w() - s) / 2;
    let cy = r.y0 + (r.h() - s) / 2;
    match side {
        0 => IRect::new(cx, r.y1 + 1, cx + s, r.y1 + 1 + s),
        1 => IRect::new(cx, r.y0 - 1 - s, cx + s, r.y0 - 1),
        2 => IRect::new(r.x1 + 1, cy, r.x1 + 1 + s, cy + s),
        _ => IRect::new(r.x0 - 1 - s, cy, r.x0 - 1, cy + s),
    }
}

fn chairs_around(
    ctx: &mut Ctx,
    t: &IRect,
    z: f32,
    rng: &mut Rng,
    push: &mut impl FnMut(&mut Ctx, u8, IRect, f32, f32),
) {
    let n = rng.range_i32(2, 4) as usize;
    let mut sides = [0usize, 1, 2, 3];
    rng.shuffle(&mut sides);
    for &side in sides.iter().take(n) {
        // Same geometry as "in front of a desk against wall `side`", mirrored.
        let ch = in_front(t, [1, 0, 3, 2][side], 9);
        if ctx.free(&ch, z, z + 0.9, 0) {
            push(ctx, cat::CHAIR, ch, z, z + 0.9);
        }
    }
}
