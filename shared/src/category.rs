//! Semantic categories: the one table every component agrees on.
//!
//! Ids are `u8` on the wire (camera frames carry one per pixel). `0..OBJECT_BASE` are structure
//! classes that are never goals; `OBJECT_BASE..` are object classes, of which the first six are the
//! HM3D ObjectNav targets in HM3D's task order. `STAIRS` has its own id (and its own map channel):
//! the anchor code wired its stair channel to the *sink* label by an off-by-one; here the stair id
//! is a named constant used by the simulator, the segmentation class table and the mapper alike.

/// No surface hit, or a pixel the segmentation could not label.
pub const VOID: u8 = 0;
pub const FLOOR: u8 = 1;
pub const WALL: u8 = 2;
pub const CEILING: u8 = 3;
/// Stair treads and risers. Feeds the mapper's stairs channel.
pub const STAIRS: u8 = 4;
pub const DOOR_FRAME: u8 = 5;

/// First object id. Object `OBJECT_BASE + k` is object index `k`.
pub const OBJECT_BASE: u8 = 10;

/// Object classes in id order (`OBJECT_BASE + index`). The first six are the HM3D targets.
pub const OBJECT_NAMES: [&str; 17] = [
    "chair",
    "bed",
    "plant",
    "toilet",
    "tv_monitor",
    "sofa",
    "table",
    "sink",
    "bathtub",
    "shower",
    "cabinet",
    "refrigerator",
    "oven",
    "desk",
    "bookshelf",
    "counter",
    "picture",
];

/// Number of object classes.
pub const NUM_OBJECTS: usize = OBJECT_NAMES.len();
/// The HM3D ObjectNav goal categories are object indices `0..NUM_TARGETS`.
pub const NUM_TARGETS: usize = 6;

pub const CHAIR: u8 = OBJECT_BASE;
pub const BED: u8 = OBJECT_BASE + 1;
pub const PLANT: u8 = OBJECT_BASE + 2;
pub const TOILET: u8 = OBJECT_BASE + 3;
pub const TV_MONITOR: u8 = OBJECT_BASE + 4;
pub const SOFA: u8 = OBJECT_BASE + 5;
pub const TABLE: u8 = OBJECT_BASE + 6;
pub const SINK: u8 = OBJECT_BASE + 7;
pub const BATHTUB: u8 = OBJECT_BASE + 8;
pub const SHOWER: u8 = OBJECT_BASE + 9;
pub const CABINET: u8 = OBJECT_BASE + 10;
pub const REFRIGERATOR: u8 = OBJECT_BASE + 11;
pub const OVEN: u8 = OBJECT_BASE + 12;
pub const DESK: u8 = OBJECT_BASE + 13;
pub const BOOKSHELF: u8 = OBJECT_BASE + 14;
pub const COUNTER: u8 = OBJECT_BASE + 15;
pub const PICTURE: u8 = OBJECT_BASE + 16;

/// One past the largest valid id.
pub const NUM_IDS: usize = OBJECT_BASE as usize + NUM_OBJECTS;

/// Object index (`0..NUM_OBJECTS`) of an id, or `None` for structure classes and unknown ids.
pub fn object_index(id: u8) -> Option<usize> {
    let k = id.checked_sub(OBJECT_BASE)? as usize;
    (k < NUM_OBJECTS).then_some(k)
}

/// Name of any id, for logs, prompts and configs.
pub fn name(id: u8) -> &'static str {
    match id {
        VOID => "void",
        FLOOR => "floor",
        WALL => "wall",
        CEILING => "ceiling",
        STAIRS => "stairs",
        DOOR_FRAME => "door_frame",
        _ => object_index(id).map_or("unknown", |k| OBJECT_NAMES[k]),
    }
}

/// Id of a name (structure or object), `None` if unknown.
pub fn id_of(name_: &str) -> Option<u8> {
    (0..NUM_IDS as u8).find(|&id| name(id) == name_)
}

/// True for the six HM3D target categories.
pub fn is_target(id: u8) -> bool {
    object_index(id).is_some_and(|k| k < NUM_TARGETS)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for id in 0..NUM_IDS as u8 {
            if name(id) != "unknown" {
                assert_eq!(id_of(name(id)), Some(id));
            }
        }
        assert_eq!(id_of("bed"), Some(BED));
        assert_eq!(id_of("stairs"), Some(STAIRS));
        assert_eq!(object_index(STAIRS), None);
        assert!(is_target(SOFA) && !is_target(TABLE));
    }
}
