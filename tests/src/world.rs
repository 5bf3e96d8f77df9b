//! A world = building + render scene + nav grid, generated from a seed. Layout attempts that
//! leave the building disconnected (furniture walling off rooms, unreachable floors) are
//! rejected and the next attempt is taken, deterministically.

use crate::building::{self, Building};
use crate::nav::NavGrid;
use crate::scene::Scene;

pub struct World {
    pub building: Building,
    pub scene: Scene,
    pub nav: NavGrid,
}

const MAX_ATTEMPTS: u32 = 16;

impl World {
    pub fn generate(seed: u64) -> World {
        let mut fallback = None;
        for attempt in 0..MAX_ATTEMPTS {
            let Some(b) = building::generate(seed, attempt) else {
                continue;
            };
            let nav = NavGrid::build(&b);
            if connected(&b, &nav) {
                return World::from_parts(b, nav);
            }
            if fallback.is_none() {
                fallback = Some((b, nav));
            }
        }
        let (b, nav) = fallback.unwrap_or_else(|| {
            // Unreachable in practice; a one-floor box keeps the API total.
            let b = (0..)
                .find_map(|a| building::generate(seed.wrapping_add(a), 0))
                .expect("layout");
            let nav = NavGrid::build(&b);
            (b, nav)
        });
        World::from_parts(b, nav)
    }

    pub fn from_parts(building: Building, nav: NavGrid) -> World {
        let scene = Scene::build(&building);
        World {
            building,
            scene,
            nav,
        }
    }
}

/// The largest nav component reaches every floor and holds >= 90 % of navigable cells.
fn connected(b: &Building, nav: &NavGrid) -> bool {
    let (label, sizes) = nav.components();
    let total: usize = sizes.iter().sum();
    let Some((big, &size)) = sizes.iter().enumerate().max_by_key(|p| *p.1) else {
        return false;
    };
    if (size as f32) < 0.9 * total as f32 {
        return false;
    }
    let per = nav.per_layer();
    (0..b.floors.len()).all(|l| label[l * per..(l + 1) * per].contains(&(big as u32)))
}
