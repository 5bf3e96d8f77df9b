//! A hand-written FLOOR prior: which floor of a house a target usually is on, and what the floor
//! the robot is on looks like. Common household layout written down by hand (living room and
//! kitchen on the ground floor, bedrooms upstairs), not an LLM's output and not fitted to data.
//! * P_LLM, "search another floor now?" ([`floor_change_p`]), when no LLM answer is there;
//! * which way to go ([`way_to_usual_floor`]): the LLM is not asked that, so this holds
//!   with an answer too (and is off with the LLM term, in the `mfnp-no-llm` ablation).

use mfnp_shared::category;

use crate::inter_floor::Direction;
use crate::stair_policy::CategorySet;

/// The two kinds of floor of a house with stairs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FloorKind {
    /// Living room, kitchen, dining room.
    Ground,
    /// Bedrooms and bathrooms.
    Upper,
}

/// The floor a target is usually found on; `None` where it is found on any (chair, plant,
/// toilet: bathrooms are on every floor).
pub fn usual_floor(target: u8) -> Option<FloorKind> {
    match target {
        category::BED => Some(FloorKind::Upper),
        category::SOFA | category::TV_MONITOR => Some(FloorKind::Ground),
        _ => None,
    }
}

/// Objects that place a floor: kitchen appliances and a sofa say ground floor, a bed says upper.
fn ground_sign(seen: CategorySet) -> bool {
    [
        category::REFRIGERATOR,
        category::OVEN,
        category::COUNTER,
        category::SOFA,
    ]
    .iter()
    .any(|&id| seen.contains(id))
}

/// The kind of the current floor, from the objects seen on it and whether the only flights
/// mapped lead down from it (`top_floor`: then it is not the ground floor; a flight down beside
/// one up says nothing, it may go to a basement). `None` when nothing tells, or the signs
/// disagree.
pub fn floor_kind(seen: CategorySet, top_floor: bool) -> Option<FloorKind> {
    let upper = top_floor || seen.contains(category::BED);
    match (ground_sign(seen), upper) {
        (true, false) => Some(FloorKind::Ground),
        (false, true) => Some(FloorKind::Upper),
        _ => None,
    }
}

/// P("search another floor now?"). The target seen here: 0.1. Its usual floor known and the
/// current floor's kind told: 0.25 when they match, 0.85 when they do not. Otherwise the
/// co-occurrence stand-in ([`crate::prior::floor_change_prior`], 0.3..0.7).
pub fn floor_change_p(target: u8, seen: CategorySet, top_floor: bool) -> f32 {
    if seen.contains(target) {
        return 0.1;
    }
    match (usual_floor(target), floor_kind(seen, top_floor)) {
        (Some(u), Some(k)) if u == k => 0.25,
        (Some(_), Some(_)) => 0.85,
        _ => crate::prior::floor_change_prior(target, seen),
    }
}

/// The way to the target's usual floor: down to the ground floor, up to the bedrooms; `None`
/// when it has none, or the robot is already on a floor of that kind.
pub fn way_to_usual_floor(target: u8, seen: CategorySet, top_floor: bool) -> Option<Direction> {
    let usual = usual_floor(target)?;
    if floor_kind(seen, top_floor) == Some(usual) {
        return None;
    }
    Some(match usual {
        FloorKind::Ground => Direction::Down,
        FloorKind::Upper => Direction::Up,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use category::*;

    fn seen(ids: &[u8]) -> CategorySet {
        CategorySet::from_ids(ids.iter().copied())
    }

    #[test]
    fn a_kitchen_floor_without_the_bed_sends_the_robot_up() {
        let kitchen = seen(&[REFRIGERATOR, OVEN, TABLE]);
        assert_eq!(floor_kind(kitchen, false), Some(FloorKind::Ground));
        assert_eq!(floor_change_p(BED, kitchen, false), 0.85);
        assert_eq!(way_to_usual_floor(BED, kitchen, false), Some(Direction::Up));
        // The sofa usually is here: stay.
        assert_eq!(floor_change_p(SOFA, seen(&[OVEN]), false), 0.25);
        assert_eq!(way_to_usual_floor(SOFA, seen(&[OVEN]), false), None);
    }

    #[test]
    fn a_bedroom_floor_or_a_top_floor_sends_a_sofa_search_down() {
        assert_eq!(
            floor_kind(seen(&[BED, SINK]), false),
            Some(FloorKind::Upper)
        );
        assert_eq!(floor_kind(seen(&[SINK]), true), Some(FloorKind::Upper));
        assert_eq!(floor_change_p(SOFA, seen(&[BED]), false), 0.85);
        assert_eq!(
            way_to_usual_floor(TV_MONITOR, seen(&[]), true),
            Some(Direction::Down)
        );
        // Unknown floor: the usual floor's way still holds.
        assert_eq!(
            way_to_usual_floor(SOFA, seen(&[]), false),
            Some(Direction::Down)
        );
    }

    #[test]
    fn mixed_or_no_signs_and_neutral_targets_fall_back() {
        let mixed = seen(&[BED, OVEN]);
        assert_eq!(floor_kind(mixed, false), None);
        assert_eq!(
            floor_change_p(SOFA, mixed, false),
            crate::prior::floor_change_prior(SOFA, mixed)
        );
        assert_eq!(way_to_usual_floor(CHAIR, seen(&[OVEN]), false), None);
        assert_eq!(floor_change_p(SOFA, seen(&[SOFA, BED]), true), 0.1);
    }
}
