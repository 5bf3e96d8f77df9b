//! Procedural seeded buildings: seed -> building, deterministic.

mod kinds;
mod layout;
mod objects;
mod plan;
pub mod types;

pub use types::*;

use crate::rng::Rng;

/// Generate attempt `attempt` of building `seed`. Deterministic; `None` when this attempt's
/// layout could not be connected (the caller moves on to the next attempt).
pub fn generate(seed: u64, attempt: u32) -> Option<Building> {
    let mut rng = Rng::new(seed).fork(attempt as u64 + 1);
    let plan = plan::Plan::new(&mut rng);
    let mut floors = Vec::new();
    for k in 0..plan.nfloors {
        let mut frng = rng.fork(100 + k as u64);
        let lay = (0..40).find_map(|_| layout::layout_floor(&plan, k, &mut frng))?;
        let mut rooms = lay.rooms;
        kinds::assign_kinds(&mut rooms, k, plan.nfloors, &mut frng);
        floors.push(Floor {
            index: k,
            z: plan.z(k),
            cells: lay.cells,
            rooms,
            doors: lay.doors,
        });
    }
    let mut objects = Vec::new();
    let mut orng = rng.fork(999);
    for f in &floors {
        objects::furnish(f.index, f.z, &f.rooms, &f.doors, &mut orng, &mut objects);
    }
    Some(Building {
        seed,
        nx: plan.nx as usize,
        ny: plan.ny as usize,
        floor_height: plan.floor_height,
        floors,
        flights: plan.flights,
        objects,
        stairwell: plan.stairwell,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::consts::CELL;

    #[test]
    fn stairs_meet_the_spec() {
        for seed in 0..40 {
            let Some(b) = (0..10).find_map(|a| generate(seed, a)) else {
                panic!("seed {seed}")
            };
            assert!((1..=3).contains(&b.floors.len()));
            assert!((2.5..=3.0).contains(&b.floor_height));
            assert_eq!(b.flights.len(), b.floors.len() - 1);
            for f in &b.flights {
                assert!(
                    (0.15..=0.19).contains(&f.riser_height()),
                    "{}",
                    f.riser_height()
                );
                assert!(
                    (0.25..=0.31).contains(&f.tread_depth()),
                    "{}",
                    f.tread_depth()
                );
                assert!(f.run.h() as f32 * CELL >= 0.9);
                // Well through the upper slab, stair on the lower floor.
                let (x, y) = (f.run.x0 + 2, f.run.y0 + 2);
                assert_eq!(b.cell(f.lower, x, y), C_STAIR);
                assert_eq!(b.cell(f.lower + 1, x, y), C_HOLE);
            }
            for fl in &b.floors {
                for d in &fl.doors {
                    let w = d.w().max(d.h()) as f32 * CELL;
                    assert!((0.8..=1.0).contains(&w), "door {w}");
                }
            }
        }
    }

    #[test]
    fn deterministic() {
        let a = serde_json::to_string(&generate(5, 0)).unwrap();
        let b = serde_json::to_string(&generate(5, 0)).unwrap();
        assert_eq!(a, b);
    }
}
