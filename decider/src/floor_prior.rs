//! A hand-written FLOOR prior: which floor of a house a target usually is on, and what the floor
//! the robot is on looks like. Common household layout written down by hand (living room and
//! kitchen on the ground floor, bedrooms upstairs), not an LLM's output and not fitted to data;
//! which targets belong downstairs or upstairs is configurable ([`UsualFloors`]).
//! * P_LLM, "search another floor now?" ([`UsualFloors::floor_change_p`]), when no LLM answer is there;
//! * which way to go ([`UsualFloors::way_to_usual_floor`]): the LLM is not asked that, so this holds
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

/// Which targets are usually on which kind of floor (`decider.ground_floor_targets`,
/// `decider.upper_floor_targets`); a target on neither is found on any floor (a chair, a
/// plant, a toilet: bathrooms are on every floor).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UsualFloors {
    pub ground: CategorySet,
    pub upper: CategorySet,
}

impl UsualFloors {
    /// From category names; unknown names are left out (the config check reports them).
    pub fn from_names(ground: &[String], upper: &[String]) -> Self {
        let set = |names: &[String]| {
            CategorySet::from_ids(names.iter().filter_map(|n| category::id_of(n)))
        };
        Self {
            ground: set(ground),
            upper: set(upper),
        }
    }

    /// The floor a target is usually found on; `None` where it is found on any.
    pub fn of(self, target: u8) -> Option<FloorKind> {
        if self.upper.contains(target) {
            Some(FloorKind::Upper)
        } else if self.ground.contains(target) {
            Some(FloorKind::Ground)
        } else {
            None
        }
    }

    /// P("search another floor now?"). The target seen here: 0.1. Its usual floor known and the
    /// current floor's kind told: 0.25 when they match, 0.85 when they do not. Otherwise the
    /// co-occurrence stand-in ([`crate::prior::floor_change_prior`], 0.3..0.7).
    pub fn floor_change_p(self, target: u8, seen: CategorySet, top_floor: bool) -> f32 {
        if seen.contains(target) {
            return 0.1;
        }
        match (self.of(target), floor_kind(seen, top_floor)) {
            (Some(u), Some(k)) if u == k => 0.25,
            (Some(_), Some(_)) => 0.85,
            _ => crate::prior::floor_change_prior(target, seen),
        }
    }

    /// The way to the target's usual floor: down to the ground floor, up to the bedrooms; `None`
    /// when it has none, or the robot is already on a floor of that kind.
    pub fn way_to_usual_floor(
        self,
        target: u8,
        seen: CategorySet,
        top_floor: bool,
    ) -> Option<Direction> {
        let usual = self.of(target)?;
        if floor_kind(seen, top_floor) == Some(usual) {
            return None;
        }
        Some(match usual {
            FloorKind::Ground => Direction::Down,
            FloorKind::Upper => Direction::Up,
        })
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

#[cfg(test)]
mod tests {
    use super::*;
    use category::*;

    /// The config's default lists: a house.
    #[allow(non_snake_case)]
    fn H() -> UsualFloors {
        let d = mfnp_shared::config::Config::default().decider;
        UsualFloors::from_names(&d.ground_floor_targets, &d.upper_floor_targets)
    }

    fn seen(ids: &[u8]) -> CategorySet {
        CategorySet::from_ids(ids.iter().copied())
    }

    #[test]
    fn a_kitchen_floor_without_the_bed_sends_the_robot_up() {
        let kitchen = seen(&[REFRIGERATOR, OVEN, TABLE]);
        assert_eq!(floor_kind(kitchen, false), Some(FloorKind::Ground));
        assert_eq!(H().floor_change_p(BED, kitchen, false), 0.85);
        assert_eq!(
            H().way_to_usual_floor(BED, kitchen, false),
            Some(Direction::Up)
        );
        // The sofa usually is here: stay.
        assert_eq!(H().floor_change_p(SOFA, seen(&[OVEN]), false), 0.25);
        assert_eq!(H().way_to_usual_floor(SOFA, seen(&[OVEN]), false), None);
    }

    #[test]
    fn a_bedroom_floor_or_a_top_floor_sends_a_sofa_search_down() {
        assert_eq!(
            floor_kind(seen(&[BED, SINK]), false),
            Some(FloorKind::Upper)
        );
        assert_eq!(floor_kind(seen(&[SINK]), true), Some(FloorKind::Upper));
        assert_eq!(H().floor_change_p(SOFA, seen(&[BED]), false), 0.85);
        assert_eq!(
            H().way_to_usual_floor(TV_MONITOR, seen(&[]), true),
            Some(Direction::Down)
        );
        // Unknown floor: the usual floor's way still holds.
        assert_eq!(
            H().way_to_usual_floor(SOFA, seen(&[]), false),
            Some(Direction::Down)
        );
    }

    #[test]
    fn mixed_or_no_signs_and_neutral_targets_fall_back() {
        let mixed = seen(&[BED, OVEN]);
        assert_eq!(floor_kind(mixed, false), None);
        assert_eq!(
            H().floor_change_p(SOFA, mixed, false),
            crate::prior::floor_change_prior(SOFA, mixed)
        );
        assert_eq!(H().way_to_usual_floor(CHAIR, seen(&[OVEN]), false), None);
        assert_eq!(H().floor_change_p(SOFA, seen(&[SOFA, BED]), true), 0.1);
    }

    #[test]
    fn a_layout_from_the_config_moves_or_frees_a_target() {
        let names = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        // TVs on any floor, the sofa upstairs ("unicorn" is left out; the config check says so).
        let u = UsualFloors::from_names(&names(&["unicorn"]), &names(&["bed", "sofa"]));
        let kitchen = seen(&[OVEN]);
        assert_eq!(u.of(TV_MONITOR), None);
        assert_eq!(u.way_to_usual_floor(TV_MONITOR, kitchen, false), None);
        assert_eq!(
            u.floor_change_p(TV_MONITOR, kitchen, false),
            crate::prior::floor_change_prior(TV_MONITOR, kitchen)
        );
        assert_eq!(u.floor_change_p(SOFA, kitchen, false), 0.85);
        assert_eq!(
            u.way_to_usual_floor(SOFA, kitchen, false),
            Some(Direction::Up)
        );
        // The config's default lists are a house: the sofa and the TV in the living room
        // downstairs, the bed upstairs, the rest anywhere.
        assert_eq!(
            [BED, SOFA, TV_MONITOR, CHAIR].map(|t| H().of(t)),
            [
                Some(FloorKind::Upper),
                Some(FloorKind::Ground),
                Some(FloorKind::Ground),
                None
            ]
        );
    }
}
