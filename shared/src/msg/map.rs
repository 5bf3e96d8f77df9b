//! `map/semantic` (the planner's 480x480 local window), `map/full` (one floor's whole map) and
//! `map/summary`.

use iceoryx2::prelude::ZeroCopySend;

use super::EpisodeStep;

pub const MAP_MAX_CHANNELS: usize = 24;
pub const LOCAL_MAP_CELLS: usize = 480;
pub const FULL_MAP_CELLS: usize = 960;

/// Fixed channel indices; semantic channels follow from `CH_FIRST_OBJECT`, then stairs, the
/// object frames channel and the stair height channel (last).
pub const CH_OBSTACLE: usize = 0;
pub const CH_EXPLORED: usize = 1;
pub const CH_CURRENT: usize = 2;
pub const CH_PAST: usize = 3;
pub const CH_FIRST_OBJECT: usize = 4;

/// `channel_ids` tag of the stair height channel: per stair cell the highest stair point seen
/// there, relative to the map's floor (`stair_height_code`). It tells the head of a flight from
/// its foot, seen from either floor: the end level with the floor is where the flight is entered.
pub const CH_TAG_STAIR_HEIGHT: u8 = 0xE0;
/// `channel_ids` tag of the object frames channel: per cell the frames that labelled it with any
/// object class (saturating). An object channel counts the frames that labelled the cell with its
/// class, so their ratio is how consistently a detector saw that class there: one confused frame
/// out of ten is not an object.
pub const CH_TAG_OBJECT_FRAMES: u8 = 0xE1;
/// Metres per step of the stair height code.
pub const STAIR_HEIGHT_STEP_M: f32 = 0.05;

/// Code of a stair point `h` metres above the floor (the mapper's vectorised projection computes
/// the same code inline): 1..=255 (128 = level, 0.05 m steps,
/// saturating at about +-6.3 m); 0 means no stair point. Larger codes are higher, so a cell keeps
/// the highest point with a plain `max`. NaN maps to 0 (no point).
#[inline(always)]
pub fn stair_height_code(h: f32) -> u8 {
    if h.is_nan() {
        return 0;
    }
    (h / STAIR_HEIGHT_STEP_M + 128.5).clamp(1.0, 255.0) as u8
}

/// Height in metres of a stair height code; `None` for 0 (no stair point).
pub fn stair_height_m(code: u8) -> Option<f32> {
    (code != 0).then_some((code as f32 - 128.0) * STAIR_HEIGHT_STEP_M)
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("mfnp::MapHeader.v2")]
pub struct MapHeader {
    pub seq: u64,
    /// CLOCK_MONOTONIC nanoseconds when the map was published.
    pub stamp_ns: u64,
    /// `stamp_ns` of the newest camera frame integrated into this map (its capture time), for
    /// frame-to-command latency; 0 when unknown.
    pub frame_stamp_ns: u64,
    /// When the mapper took that frame from `camera/frame` (CLOCK_MONOTONIC); 0 when unknown.
    /// `frame_received_ns - frame_stamp_ns` is the camera's (or simulator's) own latency.
    pub frame_received_ns: u64,
    pub episode: EpisodeStep,
    /// Floor index (0 = the floor the run started on; negative below it).
    pub floor: i32,
    pub num_floors: u32,
    pub rows: u32,
    pub cols: u32,
    pub channels: u32,
    pub resolution_m: f32,
    /// World coordinates of the corner of cell (0, 0). Row r spans y in
    /// [origin_y + r*res, origin_y + (r+1)*res); column c spans x likewise.
    pub origin_x: f32,
    pub origin_y: f32,
    /// Height of this floor's walking surface.
    pub floor_z: f32,
    /// Agent position when the map was made.
    pub agent_x: f32,
    pub agent_y: f32,
    pub agent_yaw: f32,
    /// What each channel holds: for object channels the category id, for the fixed channels
    /// 0xF0 + index (obstacle, explored, current, past), for the stairs channel `category::STAIRS`,
    /// for the stair height channel `CH_TAG_STAIR_HEIGHT`.
    pub channel_ids: [u8; MAP_MAX_CHANNELS],
}

impl MapHeader {
    pub fn plane(&self) -> usize {
        self.rows as usize * self.cols as usize
    }
}

/// Channel-major `channels x rows x cols` u8 cells.
#[repr(C)]
#[derive(Debug, ZeroCopySend)]
#[type_name("mfnp::LocalMap.v2")]
pub struct LocalMap {
    pub header: MapHeader,
    pub cells: [u8; MAP_MAX_CHANNELS * LOCAL_MAP_CELLS * LOCAL_MAP_CELLS],
}

#[repr(C)]
#[derive(Debug, ZeroCopySend)]
#[type_name("mfnp::FullMap.v2")]
pub struct FullMap {
    pub header: MapHeader,
    pub cells: [u8; MAP_MAX_CHANNELS * FULL_MAP_CELLS * FULL_MAP_CELLS],
}

macro_rules! map_access {
    ($t:ty) => {
        impl $t {
            /// One channel plane, or an empty slice for a channel the header does not hold.
            pub fn channel(&self, ch: usize) -> &[u8] {
                let n = self.header.plane();
                if ch >= self.header.channels as usize || (ch + 1) * n > self.cells.len() {
                    return &[];
                }
                &self.cells[ch * n..(ch + 1) * n]
            }
        }
    };
}
map_access!(LocalMap);
map_access!(FullMap);

pub const SUMMARY_MAX_CATEGORIES: usize = 32;

#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, ZeroCopySend)]
#[type_name("mfnp::MapSummary.v1")]
pub struct MapSummary {
    pub seq: u64,
    pub stamp_ns: u64,
    pub episode: EpisodeStep,
    pub floor: i32,
    pub num_floors: u32,
    pub explored_m2: f32,
    /// Proportional growth of the explored area over the last `growth_window` updates (E_t).
    pub explored_growth: f32,
    pub growth_window: u32,
    /// Evidence (cells) per category id, indexed by id.
    pub category_cells: [u32; SUMMARY_MAX_CATEGORIES],
    pub stairs_cells: u32,
    pub stairs_x: f32,
    pub stairs_y: f32,
}
