//! A hand-written co-occurrence PRIOR: how strongly each object class suggests that a target
//! class is nearby. It is common-sense household layout written down by hand, NOT the output of
//! an LLM and not fitted to data; it ranks candidates and stands in for P_LLM only when no LLM
//! answer is available.

use mfnp_shared::category::{self, NUM_OBJECTS, NUM_TARGETS};

use crate::stair_policy::CategorySet;

/// Affinity in percent, rows = the six targets (chair, bed, plant, toilet, tv_monitor, sofa),
/// columns = object index in `category::OBJECT_NAMES` order:
/// chair bed plant toilet tv sofa table sink bathtub shower cabinet fridge oven desk bookshelf
/// counter picture.
const AFFINITY: [[u8; NUM_OBJECTS]; NUM_TARGETS] = [
    [
        100, 20, 40, 5, 40, 50, 90, 20, 5, 5, 30, 30, 30, 90, 50, 50, 40,
    ], // chair
    [
        30, 100, 30, 20, 40, 20, 30, 15, 15, 15, 50, 5, 5, 40, 30, 5, 50,
    ], // bed
    [
        40, 30, 100, 10, 40, 60, 50, 20, 10, 10, 30, 20, 10, 30, 40, 30, 50,
    ], // plant
    [5, 20, 10, 100, 5, 5, 5, 90, 80, 80, 40, 5, 5, 5, 5, 20, 10], // toilet
    [
        50, 40, 40, 2, 100, 90, 50, 5, 2, 2, 50, 10, 10, 60, 40, 20, 40,
    ], // tv_monitor
    [
        50, 20, 50, 2, 90, 100, 70, 5, 2, 2, 30, 10, 10, 20, 40, 20, 50,
    ], // sofa
];

/// Affinity of anything but stairs for stairs as the search target: furniture marks a room, and
/// rooms are where a stair search ends (stairs are reached from halls and landings).
const STAIRS_FURNISHED: f32 = 0.05;

/// Affinity in [0, 1] of `object` (a category id) for `target` (a category id). Unknown or
/// non-target ids give 0. Stairs are a target too (the search for a way to another floor): stair
/// evidence has affinity 1 for them, every object [`STAIRS_FURNISHED`].
pub fn affinity(target: u8, object: u8) -> f32 {
    if target == category::STAIRS {
        return if object == category::STAIRS {
            1.0
        } else {
            STAIRS_FURNISHED
        };
    }
    let (Some(t), Some(o)) = (
        category::object_index(target),
        category::object_index(object),
    ) else {
        return 0.0;
    };
    if t >= NUM_TARGETS {
        // Non-HM3D targets: only the object itself is evidence.
        return if t == o { 1.0 } else { 0.0 };
    }
    AFFINITY[t][o] as f32 / 100.0
}

/// Prior score of a place given the objects seen near it: the strongest affinity among them
/// (one sink is enough to suggest a bathroom). `no_objects` when nothing was seen there.
pub fn place_score(target: u8, objects: &[(u8, u32)], no_objects: f32) -> f32 {
    objects
        .iter()
        .filter(|&&(_, n)| n > 0)
        .map(|&(id, _)| affinity(target, id))
        .fold(None, |m: Option<f32>, a| Some(m.map_or(a, |m| m.max(a))))
        .unwrap_or(no_objects)
}

/// Prior stand-in for P_LLM ("search another floor now?"): if the objects that usually come
/// with the target have already been seen on this floor and the target has not, the rooms where
/// it would be are probably explored, so leaving is more attractive. Returns 0.3..0.7 (never
/// as confident as an answer): 0.3 + 0.4 * (seen companion weight / total companion weight),
/// companions being the objects with affinity >= 0.5. 0.1 if the target itself was seen here.
pub fn floor_change_prior(target: u8, seen_on_floor: CategorySet) -> f32 {
    if seen_on_floor.contains(target) {
        return 0.1;
    }
    let mut total = 0.0f32;
    let mut seen = 0.0f32;
    for k in 0..NUM_OBJECTS {
        let id = category::OBJECT_BASE + k as u8;
        if id == target {
            continue;
        }
        let a = affinity(target, id);
        if a >= 0.5 {
            total += a;
            if seen_on_floor.contains(id) {
                seen += a;
            }
        }
    }
    if total <= 0.0 {
        return 0.5;
    }
    0.3 + 0.4 * (seen / total)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SINK: u8 = category::OBJECT_BASE + 7;

    #[test]
    fn stair_evidence_outranks_a_bare_place_and_a_room_for_the_stair_search() {
        let stairs = place_score(category::STAIRS, &[(SINK, 9), (category::STAIRS, 3)], 0.15);
        let bare = place_score(category::STAIRS, &[], 0.15);
        let room = place_score(category::STAIRS, &[(SINK, 9)], 0.15);
        assert_eq!(stairs, 1.0);
        assert!(bare > room, "{bare} vs {room}");
        // Stair evidence says nothing about a bed.
        assert_eq!(affinity(category::OBJECT_BASE + 1, category::STAIRS), 0.0);
    }
}
