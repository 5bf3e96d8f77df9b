//! View points of a goal object: navigable cells on the object's floor within 1.0 m (plan
//! distance) of its box from which it can be seen. Visibility test (cheap stand-in for
//! Habitat's pixel coverage): a ray from the camera position (0.88 m above the surface) to
//! any of three points on the box (centre, top centre, the box point nearest the camera)
//! first hits this object, and its elevation is within reach of the tilt range
//! (30 deg tilt + half the vertical FOV), so turning and tilting brings it into view.

use crate::building::Object;
use crate::consts::{CAMERA_HEIGHT, CELL, TILT_DEG, VIEW_POINT_RADIUS};
use crate::render::trace::trace;
use crate::world::World;

fn max_elevation() -> f32 {
    let k = mfnp_shared::camera::Intrinsics::default();
    let vfov_half = ((k.height as f32 * 0.5) / k.focal_px()).atan();
    TILT_DEG.to_radians() + vfov_half
}

pub fn visible_from(world: &World, o: &Object, cam: [f32; 3]) -> bool {
    let [x0, y0, x1, y1] = o.rect.world();
    let eps = 0.01;
    let c = o.center();
    let near = [
        cam[0].clamp(x0 + eps, x1 - eps),
        cam[1].clamp(y0 + eps, y1 - eps),
        cam[2].clamp(o.z0 + eps, o.z1 - eps),
    ];
    let targets = [c, [c[0], c[1], o.z1 - eps], near];
    let max_el = max_elevation();
    targets.iter().any(|p| {
        let d = [p[0] - cam[0], p[1] - cam[1], p[2] - cam[2]];
        let horiz = (d[0] * d[0] + d[1] * d[1]).sqrt();
        if d[2].atan2(horiz).abs() > max_el {
            return false;
        }
        trace(&world.scene, cam, d, 1.001)
            .is_some_and(|h| world.scene.mats[h.mat as usize].instance == o.instance)
    })
}

/// Nav node ids of the view points of `o`.
pub fn view_points(world: &World, o: &Object) -> Vec<usize> {
    let nav = &world.nav;
    let r = (VIEW_POINT_RADIUS / CELL).ceil() as i32 + 1;
    let mut out = Vec::new();
    for y in o.rect.y0 - r..o.rect.y1 + r {
        for x in o.rect.x0 - r..o.rect.x1 + r {
            let Some(n) = nav.node(o.floor, x, y) else {
                continue;
            };
            if !nav.nav[n] {
                continue;
            }
            let p = nav.center(n);
            if o.plan_distance(p[0], p[1]) > VIEW_POINT_RADIUS {
                continue;
            }
            if visible_from(world, o, [p[0], p[1], p[2] + CAMERA_HEIGHT]) {
                out.push(n);
            }
        }
    }
    out
}
