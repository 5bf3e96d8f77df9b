//! Room types per floor: the floor priors that make targets live on particular floors
//! (bedrooms and bathrooms upstairs, living room and kitchen on the ground floor, with exceptions).

use super::types::{Room, RoomKind};
use crate::rng::Rng;

/// Rooms narrower than this (cells, 2.0 m) are hallways.
const HALL_SIDE: i32 = 40;

pub fn assign_kinds(rooms: &mut [Room], floor: usize, nfloors: usize, rng: &mut Rng) {
    use RoomKind::*;
    // (kind, probability, takes a small room)
    let wanted: Vec<(RoomKind, f32, bool)> = if nfloors == 1 {
        vec![
            (LivingRoom, 1.0, false),
            (Bathroom, 1.0, true),
            (Kitchen, 1.0, false),
            (Bedroom, 1.0, false),
            (DiningRoom, 0.7, false),
            (Office, 0.5, false),
            (Bedroom, 0.5, false),
        ]
    } else if floor == 0 {
        vec![
            (LivingRoom, 1.0, false),
            (Kitchen, 1.0, false),
            (Bathroom, 0.5, true),
            (DiningRoom, 0.7, false),
            (Office, 0.35, false),
            (Bedroom, 0.15, false),
        ]
    } else {
        vec![
            (Bedroom, 1.0, false),
            (Bathroom, 1.0, true),
            (Bedroom, 0.7, false),
            (LivingRoom, 0.2, false),
            (Office, 0.4, false),
            (Bedroom, 0.3, false),
        ]
    };
    let fill: &[RoomKind] = if nfloors > 1 && floor > 0 {
        &[Bedroom, Office, Bathroom, Hallway]
    } else {
        &[Office, DiningRoom, LivingRoom, Hallway, Bathroom]
    };
    let mut free: Vec<usize> = (0..rooms.len())
        .filter(|&i| rooms[i].kind != Stairwell)
        .filter(|&i| rooms[i].rect.w().min(rooms[i].rect.h()) >= HALL_SIDE)
        .collect();
    for &i in &free {
        rooms[i].kind = Hallway;
    }
    // Largest first; small kinds take from the back.
    free.sort_by_key(|&i| std::cmp::Reverse(rooms[i].rect.area()));
    for (kind, p, small) in wanted {
        if free.is_empty() {
            break;
        }
        if !rng.chance(p) {
            continue;
        }
        let i = if small {
            free.pop()
        } else {
            Some(free.remove(0))
        };
        if let Some(i) = i {
            rooms[i].kind = kind;
        }
    }
    for i in free {
        rooms[i].kind = fill[rng.index(fill.len())];
    }
}
