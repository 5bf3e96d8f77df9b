//! The renderable scene: per grid cell a short list of solid height intervals (spans), each
//! with a material. Floors, walls, lintels, stair steps and object boxes all become spans, so
//! one 2-D DDA over the grid sees the whole multi-floor building.

use crate::building::*;
use crate::consts::{CELL, DOOR_HEIGHT, SLAB};
use mfnp_shared::category as cat;

#[derive(Debug, Clone, Copy)]
pub struct Span {
    pub lo: f32,
    pub hi: f32,
    pub mat: u16,
}

#[derive(Debug, Clone, Copy)]
pub struct Material {
    pub cat_top: u8,
    pub cat_side: u8,
    pub cat_bottom: u8,
    pub instance: u16,
    pub rgb: [u8; 3],
}

#[derive(Debug, Clone)]
pub struct Scene {
    pub nx: usize,
    pub ny: usize,
    /// `spans[starts[c]..starts[c + 1]]` belong to cell `c`, sorted by `lo`.
    pub starts: Vec<u32>,
    pub spans: Vec<Span>,
    pub mats: Vec<Material>,
}

/// Base colour of a category (structure and objects), also used by the top-down maps.
pub fn category_rgb(id: u8) -> [u8; 3] {
    match id {
        cat::FLOOR => [170, 150, 120],
        cat::WALL => [200, 200, 190],
        cat::CEILING => [235, 235, 230],
        cat::STAIRS => [150, 90, 60],
        cat::DOOR_FRAME => [110, 70, 40],
        cat::CHAIR => [230, 120, 30],
        cat::BED => [60, 90, 200],
        cat::PLANT => [40, 170, 60],
        cat::TOILET => [240, 240, 255],
        cat::TV_MONITOR => [30, 30, 40],
        cat::SOFA => [170, 40, 50],
        cat::TABLE => [140, 100, 60],
        cat::SINK => [180, 200, 210],
        cat::BATHTUB => [210, 230, 240],
        cat::SHOWER => [120, 180, 200],
        cat::CABINET => [120, 80, 50],
        cat::REFRIGERATOR => [220, 220, 225],
        cat::OVEN => [80, 80, 85],
        cat::DESK => [160, 120, 80],
        cat::BOOKSHELF => [100, 60, 30],
        cat::COUNTER => [190, 170, 150],
        cat::PICTURE => [200, 60, 160],
        _ => [0, 0, 0],
    }
}

fn tint(rgb: [u8; 3], seed: u32, amount: f32) -> [u8; 3] {
    let h = seed.wrapping_mul(2_654_435_761);
    let mut out = rgb;
    for (i, c) in out.iter_mut().enumerate() {
        let r = ((h >> (i * 8)) & 0xff) as f32 / 255.0 - 0.5;
        *c = (*c as f32 * (1.0 + amount * r)).clamp(0.0, 255.0) as u8;
    }
    out
}

const MAT_SLAB: u16 = 0;
const MAT_WALL: u16 = 1;
const MAT_DOOR: u16 = 2;
const MAT_STAIRS: u16 = 3;
const MAT_ROOF: u16 = 4;
const MAT_OBJECTS: u16 = 5;

impl Scene {
    pub fn build(b: &Building) -> Scene {
        let structure = |t: u8, s: u8, bo: u8, rgb: u8| Material {
            cat_top: t,
            cat_side: s,
            cat_bottom: bo,
            instance: 0,
            rgb: category_rgb(rgb),
        };
        let mut mats = vec![
            structure(cat::FLOOR, cat::WALL, cat::CEILING, cat::FLOOR),
            structure(cat::WALL, cat::WALL, cat::WALL, cat::WALL),
            structure(
                cat::DOOR_FRAME,
                cat::DOOR_FRAME,
                cat::DOOR_FRAME,
                cat::DOOR_FRAME,
            ),
            structure(cat::STAIRS, cat::STAIRS, cat::STAIRS, cat::STAIRS),
            structure(cat::CEILING, cat::WALL, cat::CEILING, cat::CEILING),
        ];
        for o in &b.objects {
            mats.push(Material {
                cat_top: o.category,
                cat_side: o.category,
                cat_bottom: o.category,
                instance: o.instance,
                rgb: tint(category_rgb(o.category), o.instance as u32, 0.35),
            });
        }
        let (nx, ny) = (b.nx, b.ny);
        // Objects per cell, so the per-cell loop stays linear.
        let mut obj_at: Vec<Vec<u16>> = vec![Vec::new(); nx * ny];
        for (i, o) in b.objects.iter().enumerate() {
            for y in o.rect.y0.max(0)..o.rect.y1.min(ny as i32) {
                for x in o.rect.x0.max(0)..o.rect.x1.min(nx as i32) {
                    obj_at[y as usize * nx + x as usize].push(i as u16);
                }
            }
        }
        let hf = b.floor_height;
        let mut starts = Vec::with_capacity(nx * ny + 1);
        let mut spans = Vec::new();
        let mut tmp: Vec<Span> = Vec::new();
        for y in 0..ny {
            for x in 0..nx {
                tmp.clear();
                let ci = y * nx + x;
                for f in &b.floors {
                    let z = f.z;
                    let ceil = b.ceiling_z(f.index);
                    let code = f.cells[ci];
                    if code != C_HOLE {
                        tmp.push(Span {
                            lo: z - SLAB,
                            hi: z,
                            mat: MAT_SLAB,
                        });
                    }
                    match code {
                        C_WALL => tmp.push(Span {
                            lo: z,
                            hi: ceil,
                            mat: MAT_WALL,
                        }),
                        C_JAMB => {
                            tmp.push(Span {
                                lo: z,
                                hi: z + DOOR_HEIGHT,
                                mat: MAT_DOOR,
                            });
                            tmp.push(Span {
                                lo: z + DOOR_HEIGHT,
                                hi: ceil,
                                mat: MAT_WALL,
                            });
                        }
                        C_DOOR => tmp.push(Span {
                            lo: z + DOOR_HEIGHT,
                            hi: ceil,
                            mat: MAT_DOOR,
                        }),
                        C_STAIR => {
                            if let Some(fl) = b.flight_at(f.index, x as i32, y as i32) {
                                let top = fl.step_top((x as f32 + 0.5) * CELL);
                                tmp.push(Span {
                                    lo: z,
                                    hi: top,
                                    mat: MAT_STAIRS,
                                });
                            }
                        }
                        _ => {}
                    }
                    for &oi in &obj_at[ci] {
                        let o = &b.objects[oi as usize];
                        if o.floor == f.index {
                            tmp.push(Span {
                                lo: o.z0,
                                hi: o.z1,
                                mat: MAT_OBJECTS + oi,
                            });
                        }
                    }
                }
                let top = b.floors.len() as f32 * hf;
                tmp.push(Span {
                    lo: top - SLAB,
                    hi: top,
                    mat: MAT_ROOF,
                });
                tmp.sort_by(|a, b| a.lo.total_cmp(&b.lo));
                starts.push(spans.len() as u32);
                spans.extend_from_slice(&tmp);
            }
        }
        starts.push(spans.len() as u32);
        Scene {
            nx,
            ny,
            starts,
            spans,
            mats,
        }
    }

    #[inline]
    pub fn cell_spans(&self, x: usize, y: usize) -> &[Span] {
        let c = y * self.nx + x;
        &self.spans[self.starts[c] as usize..self.starts[c + 1] as usize]
    }
}
