//! The channel layout of every map and window (channel-major planes of u8 cells).
//!
//! | channel | kind | cell value |
//! |---|---|---|
//! | 0 | obstacle | obstacle-band points seen in the cell, saturating at 255 |
//! | 1 | explored | 255 = observed (free space carved along the rays, or the agent stood there), 0 = unknown |
//! | 2 | current position | 255 in the agent's block this update, 0 elsewhere |
//! | 3 | past positions | 255 wherever the agent's block has ever been |
//! | 4 .. 4+n | object `categories[k]` | frames with confident points of that class in its height band, saturating |
//! | 4+n | stairs | confident `STAIRS` points in the stair band, saturating |
//! | 5+n | object frames | frames with confident points of any object class in the cell, saturating |
//! | 6+n (last) | stair height | highest stair point seen in the cell, `stair_height_code` (0 = none) |
//!
//! Stair points never add obstacle evidence, so a planner can walk stairs. The stair height
//! tells the end of a flight that is level with this floor (where it is entered) from the end
//! that is a floor above or below.
//!
//! Objects count frames, not points: a cell takes hundreds of points in one frame, so point
//! counts saturate at once and one mislabelled frame looks like a hundred good ones. An object
//! channel over the object frames channel is the share of the frames that gave the cell this
//! class, which tells a chair read as a sofa in one frame of ten from a sofa.

use mfnp_shared::category;
use serde::{Deserialize, Serialize};

pub const OBSTACLE: usize = 0;
pub const EXPLORED: usize = 1;
pub const CURRENT_POSITION: usize = 2;
pub const PAST_POSITIONS: usize = 3;
/// First semantic (object) channel.
pub const FIRST_OBJECT: usize = 4;
/// Channels after the semantic ones that are not evidence of one class (object frames, stair
/// height).
pub const NON_EVIDENCE_TAIL: usize = 2;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum ChannelKind {
    Obstacle,
    Explored,
    CurrentPosition,
    PastPositions,
    Object,
    Stairs,
    ObjectFrames,
    StairHeight,
}

/// One row of the channel table sent with the window header.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct ChannelInfo {
    pub index: usize,
    pub kind: ChannelKind,
    /// Category id for object and stair channels, `category::VOID` otherwise.
    pub category: u8,
    pub name: &'static str,
}

/// Channel table for a category list: `4 + categories.len() + 3` rows.
pub fn channel_table(categories: &[u8]) -> Vec<ChannelInfo> {
    let fixed = [
        (ChannelKind::Obstacle, "obstacle"),
        (ChannelKind::Explored, "explored"),
        (ChannelKind::CurrentPosition, "current_position"),
        (ChannelKind::PastPositions, "past_positions"),
    ];
    let mut t: Vec<ChannelInfo> = fixed
        .iter()
        .map(|&(kind, name)| (kind, category::VOID, name))
        .chain(
            categories
                .iter()
                .map(|&c| (ChannelKind::Object, c, category::name(c))),
        )
        .chain([
            (ChannelKind::Stairs, category::STAIRS, "stairs"),
            (ChannelKind::ObjectFrames, category::VOID, "object_frames"),
            (ChannelKind::StairHeight, category::VOID, "stair_height"),
        ])
        .enumerate()
        .map(|(index, (kind, category, name))| ChannelInfo {
            index,
            kind,
            category,
            name,
        })
        .collect();
    t.shrink_to_fit();
    t
}

/// Per category id: which semantic plane (0 = first object channel) it feeds, or `UNMAPPED`.
#[derive(Debug, Clone)]
pub(crate) struct CategoryLut {
    pub plane: [u8; 256],
}

impl CategoryLut {
    pub const UNMAPPED: u8 = u8::MAX;

    pub fn new(categories: &[u8]) -> Self {
        let mut plane = [Self::UNMAPPED; 256];
        for (k, &c) in categories.iter().enumerate() {
            plane[c as usize] = k as u8;
        }
        plane[category::STAIRS as usize] = categories.len() as u8;
        Self { plane }
    }
}
