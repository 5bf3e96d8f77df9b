//! Top-down floor maps for looking at buildings, episodes and trajectories.

use crate::agent::AgentState;
use crate::building::*;
use crate::episode::GoalEnv;
use crate::scene::category_rgb;
use crate::world::World;

/// Pixels per cell of the map images.
pub const SCALE: usize = 2;

/// RGB image of one floor (north up): walls, doors, stairs, wells, objects by category,
/// non-navigable floor darker; optional view points (green), trajectory (red), start (blue).
pub fn floor_map(
    world: &World,
    floor: usize,
    goals: Option<&GoalEnv>,
    start: Option<&AgentState>,
    traj: &[AgentState],
) -> (usize, usize, Vec<u8>) {
    let b = &world.building;
    let nav = &world.nav;
    let (nx, ny) = (b.nx, b.ny);
    let mut img = vec![0u8; nx * ny * 3];
    let per = nav.per_layer();
    for y in 0..ny {
        for x in 0..nx {
            let code = b.cell(floor, x as i32, y as i32);
            let n = floor * per + y * nx + x;
            let mut c = match code {
                C_WALL => [60, 60, 60],
                C_JAMB => [110, 70, 40],
                C_DOOR => [200, 170, 120],
                C_STAIR => {
                    let h = (nav.walk[n] - b.floors[floor].z) / b.floor_height;
                    let v = (120.0 + 120.0 * h.clamp(0.0, 1.0)) as u8;
                    [v, v / 2, 40]
                }
                C_HOLE => [20, 20, 70],
                C_FREE => [225, 225, 215],
                _ => [0, 0, 0],
            };
            if matches!(code, C_FREE | C_DOOR | C_STAIR) && !nav.nav[n] {
                c = c.map(|v| (v as f32 * 0.75) as u8);
            }
            let i = ((ny - 1 - y) * nx + x) * 3;
            img[i..i + 3].copy_from_slice(&c);
        }
    }
    for o in b.objects.iter().filter(|o| o.floor == floor) {
        let c = category_rgb(o.category);
        for y in o.rect.y0..o.rect.y1 {
            for x in o.rect.x0..o.rect.x1 {
                let i = ((ny - 1 - y as usize) * nx + x as usize) * 3;
                img[i..i + 3].copy_from_slice(&c);
            }
        }
    }
    if let Some(g) = goals {
        for &n in &g.view_points {
            let (l, x, y) = nav.coords(n);
            if l == floor {
                let i = ((ny - 1 - y as usize) * nx + x as usize) * 3;
                img[i] /= 2;
                img[i + 2] /= 2;
                img[i + 1] = img[i + 1].saturating_add(60);
            }
        }
    }
    let dot = |img: &mut Vec<u8>, x: f32, y: f32, r: i32, c: [u8; 3]| {
        let (cx, cy) = crate::nav::NavGrid::cell_of(x, y);
        for dy in -r..=r {
            for dx in -r..=r {
                let (px, py) = (cx + dx, cy + dy);
                if dx * dx + dy * dy <= r * r
                    && px >= 0
                    && py >= 0
                    && (px as usize) < nx
                    && (py as usize) < ny
                {
                    let i = ((ny - 1 - py as usize) * nx + px as usize) * 3;
                    img[i..i + 3].copy_from_slice(&c);
                }
            }
        }
    };
    for s in traj.iter().filter(|s| s.floor == floor) {
        dot(&mut img, s.x, s.y, 1, [220, 30, 30]);
    }
    if let Some(s) = start.filter(|s| s.floor == floor) {
        dot(&mut img, s.x, s.y, 4, [30, 60, 230]);
        let (sy, cy) = s.yaw.sin_cos();
        for k in 1..8 {
            let d = k as f32 * 0.05;
            dot(&mut img, s.x + cy * d, s.y + sy * d, 1, [30, 60, 230]);
        }
    }
    // Upscale.
    let (w, h) = (nx * SCALE, ny * SCALE);
    let mut out = vec![0u8; w * h * 3];
    for y in 0..h {
        for x in 0..w {
            let s = ((y / SCALE) * nx + x / SCALE) * 3;
            out[(y * w + x) * 3..(y * w + x) * 3 + 3].copy_from_slice(&img[s..s + 3]);
        }
    }
    (w, h, out)
}
