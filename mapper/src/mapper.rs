//! The mapper: floors, the per-frame update and the window export.

use crate::agent::{clear_agent, mark_agent, near_stairs};
use crate::carve::carve;
use crate::channels::{self, CategoryLut, ChannelInfo};
use crate::floor::{FloorDecision, FloorMap, FloorTracker};
use crate::frame_marks::{FrameMarks, ObjectPlanes, ObjectRule};
use crate::params::MapParams;
use crate::project::{project, BearingBins, PassConfig, PassOutput, PixelCounts, RowScratch};
use crate::projector::{FrameFactors, Projector};
use crate::stairs::{largest_region, StairScratch};
use crate::summary::{CategoryEvidence, Growth, MapSummary, StairsLocation};
use crate::window::{self, WindowHeader};
use mfnp_shared::camera::Intrinsics;
use mfnp_shared::pose::CameraPose;

/// One perception frame, row-major `height x width` each.
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// z-depth in metres; NaN/inf/<= 0 are invalid, >= `max_depth_m` is a max-range return.
    pub depth_m: &'a [f32],
    /// Category id per pixel (category.rs).
    pub category: &'a [u8],
    /// Segmentation confidence per pixel, 0..255.
    pub confidence: &'a [u8],
    pub intrinsics: Intrinsics,
}

#[derive(Debug, Clone, PartialEq)]
pub enum MapError {
    /// A frame buffer does not match `width * height` of its intrinsics.
    FrameSize {
        expected: usize,
        depth: usize,
        category: usize,
        confidence: usize,
    },
    /// Zero size, non-finite or non-positive field of view or max depth.
    BadIntrinsics,
    /// A NaN/inf pose: the frame is dropped (counted in `Mapper::rejected_poses`).
    NonFinitePose,
    /// No frame accepted yet: the map origin is set by the first pose.
    NotStarted,
    /// The window buffer must be exactly `Mapper::window_len()` bytes.
    BufferSize { expected: usize, got: usize },
}

impl std::fmt::Display for MapError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::FrameSize { expected, depth, category, confidence } => write!(
                f,
                "frame size mismatch: expected {expected} pixels, got depth {depth}, category {category}, confidence {confidence}"
            ),
            Self::BadIntrinsics => write!(f, "invalid camera intrinsics"),
            Self::NonFinitePose => write!(f, "non-finite camera pose, frame dropped"),
            Self::NotStarted => write!(f, "no frame mapped yet"),
            Self::BufferSize { expected, got } => {
                write!(f, "window buffer is {got} bytes, expected {expected}")
            }
        }
    }
}

impl std::error::Error for MapError {}

/// A provisional floor whose height moves more than this drops its obstacle evidence.
const PROVISIONAL_REANCHOR_M: f32 = 0.05;

/// Stair points this close to the camera (horizontally) tell how far the flight under the agent
/// still rises.
const NEAR_STAIRS_M: f32 = 2.5;
/// At most this much of a flight's remaining rise lifts the obstacle band (see `update`): enough
/// for the last metre of a climb, not so much that the walls beside the flight go unmapped.
const MAX_OBSTACLE_LIFT_M: f32 = 1.2;

pub struct Mapper {
    params: MapParams,
    channels: Vec<ChannelInfo>,
    lut: CategoryLut,
    /// World coordinates of the south-west corner of full-map cell (0, 0); set by the first pose.
    origin: Option<(f32, f32)>,
    floors: Vec<FloorMap>,
    current: usize,
    tracker: FloorTracker,
    projector: Option<Projector>,
    factors: FrameFactors,
    bins: BearingBins,
    row: RowScratch,
    crossed: Vec<u32>,
    marks: FrameMarks,
    stair_scratch: StairScratch,
    growth: Growth,
    /// The episode step of the next update, when the caller knows it (see `set_step`).
    step: Option<u32>,
    summary: MapSummary,
    agent_rc: (f32, f32),
    rejected_poses: u64,
    /// World z of the highest stair point seen near the camera since the ground last went
    /// down (the last steps of a climb are below the camera's view).
    near_stair_top_z: Option<f32>,
    /// The highest ground since `near_stair_top_z` was last reset.
    top_ground: f32,
}

impl Mapper {
    pub fn new(params: MapParams) -> Result<Self, String> {
        params.validate()?;
        let channels = channels::channel_table(&params.categories);
        let lut = CategoryLut::new(&params.categories);
        let summary = MapSummary {
            categories: params
                .categories
                .iter()
                .map(|&category| CategoryEvidence { category, cells: 0 })
                .collect(),
            ..MapSummary::default()
        };
        Ok(Self {
            tracker: FloorTracker::new(
                params.floor_change_m,
                params.floor_match_m,
                params.floor_confirm_updates,
            ),
            growth: Growth::new(params.growth_window),
            step: None,
            crossed: vec![0; params.categories.len() + 1],
            marks: FrameMarks::new(),
            channels,
            lut,
            origin: None,
            floors: Vec::new(),
            current: 0,
            projector: None,
            factors: FrameFactors::default(),
            bins: BearingBins::new(),
            row: RowScratch::new(),
            stair_scratch: StairScratch::default(),
            summary,
            agent_rc: (0.0, 0.0),
            rejected_poses: 0,
            near_stair_top_z: None,
            top_ground: f32::NEG_INFINITY,
            params,
        })
    }

    pub fn params(&self) -> &MapParams {
        &self.params
    }

    /// The channel table (same for every floor and for the window).
    pub fn channels(&self) -> &[ChannelInfo] {
        &self.channels
    }

    pub fn num_channels(&self) -> usize {
        self.channels.len()
    }

    /// Bytes of one window copy: `channels * window_cells^2`.
    pub fn window_len(&self) -> usize {
        self.num_channels() * self.params.window_cells * self.params.window_cells
    }

    /// Bytes of one floor's full map (plus bookkeeping).
    pub fn floor_memory_bytes(&self) -> usize {
        self.num_channels() * self.params.full_cells * self.params.full_cells
            + std::mem::size_of::<FloorMap>()
            + 4 * (self.params.categories.len() + 1)
    }

    pub fn summary(&self) -> &MapSummary {
        &self.summary
    }

    pub fn current_floor(&self) -> Option<usize> {
        (!self.floors.is_empty()).then_some(self.current)
    }

    /// Puts back the floors of a snapshot (`crate::persist`) taken by an earlier instance for the
    /// same episode. The floor tracker and the growth window start afresh.
    pub fn restore(&mut self, r: crate::persist::Restored) {
        self.origin = r.origin;
        self.floors = r.floors;
        // Counted under this instance's rule, whatever the one that wrote the snapshot used.
        let rule = ObjectRule {
            min_frames: self.params.evidence_min_frames,
            share: self.params.label_share,
        };
        let objects = self.params.categories.len();
        // objects, stairs, object frames
        let frames_ch = channels::FIRST_OBJECT + objects + 1;
        for f in &mut self.floors {
            let counts: Vec<u32> = (0..objects)
                .map(|k| rule.count_cells(f.plane(channels::FIRST_OBJECT + k), f.plane(frames_ch)))
                .collect();
            f.evidence_cells[..objects].copy_from_slice(&counts);
        }
        self.current = r.current;
        self.tracker.reset();
    }

    /// All floors, indexed by floor id (creation order; 0 is the start floor).
    pub fn floors(&self) -> &[FloorMap] {
        &self.floors
    }

    pub fn floor(&self, id: usize) -> Option<&FloorMap> {
        self.floors.get(id)
    }

    /// Frames dropped for a non-finite pose.
    pub fn rejected_poses(&self) -> u64 {
        self.rejected_poses
    }

    /// World coordinates of the south-west corner of full-map cell (0, 0).
    pub fn origin(&self) -> Option<(f32, f32)> {
        self.origin
    }

    /// Full-map cell (row, col) containing a world point.
    pub fn world_to_cell(&self, x: f32, y: f32) -> Option<(usize, usize)> {
        let (ox, oy) = self.origin?;
        let inv = 1.0 / self.params.resolution_m;
        let (c, r) = ((x - ox) * inv, (y - oy) * inv);
        let n = self.params.full_cells as f32;
        (c >= 0.0 && r >= 0.0 && c < n && r < n).then_some((r as usize, c as usize))
    }

    /// World coordinates of the centre of full-map cell (row, col).
    pub fn cell_to_world(&self, row: f32, col: f32) -> Option<(f32, f32)> {
        let (ox, oy) = self.origin?;
        let res = self.params.resolution_m;
        Some((ox + (col + 0.5) * res, oy + (row + 0.5) * res))
    }

    /// The episode step the next updates belong to. E_t then counts steps, not updates: in
    /// real time several camera frames share a step.
    pub fn set_step(&mut self, step: u32) {
        self.step = Some(step);
    }

    /// Maps one frame seen from `pose`. Errors leave the map unchanged.
    pub fn update(&mut self, frame: &Frame, pose: &CameraPose) -> Result<&MapSummary, MapError> {
        let k = &frame.intrinsics;
        if k.width == 0
            || k.height == 0
            || !(k.hfov_rad > 0.0 && k.hfov_rad < std::f32::consts::PI)
            || !(k.max_depth_m > 0.0 && k.max_depth_m.is_finite())
        {
            return Err(MapError::BadIntrinsics);
        }
        let px = k.pixels();
        if frame.depth_m.len() != px || frame.category.len() != px || frame.confidence.len() != px {
            return Err(MapError::FrameSize {
                expected: px,
                depth: frame.depth_m.len(),
                category: frame.category.len(),
                confidence: frame.confidence.len(),
            });
        }
        if !pose.is_finite() {
            self.rejected_poses += 1;
            return Err(MapError::NonFinitePose);
        }
        let p = &self.params;
        let (n, res) = (p.full_cells, p.resolution_m);
        let ground = pose.z - p.camera_height_m;
        let (ox, oy) = *self.origin.get_or_insert_with(|| {
            let half = (n / 2) as f32 * res;
            (pose.x - half, pose.y - half)
        });
        let floor_changed = self.track_floor(ground, (pose.x, pose.y));
        // Going down, the steps seen before are above the agent: they say nothing of what is
        // ahead. Measured from the highest ground since the last reset, not from the previous
        // update: at 10 Hz a descent moves the ground 1-2 cm a frame, the top seen beside the
        // flight's head was kept all the way down, and the band lifted by it put the slab of
        // the floor above, seen over the room below, on the new floor's map as a wall.
        if ground < self.top_ground - PROVISIONAL_REANCHOR_M {
            self.near_stair_top_z = None;
            self.top_ground = ground;
        } else {
            self.top_ground = self.top_ground.max(ground);
        }
        if self.projector.as_ref().is_none_or(|pr| pr.intrinsics != *k) {
            self.projector = Some(Projector::new(*k));
        }
        let inv_res = 1.0 / res;
        let projector = self.projector.as_ref().expect("set above");
        projector.factors(pose.yaw, pose.pitch, inv_res, &mut self.factors);
        self.agent_rc = ((pose.y - oy) * inv_res, (pose.x - ox) * inv_res);

        let p = &self.params;
        let floor = &mut self.floors[self.current];
        let nn = n * n;
        let (obstacle, rest) = floor.data.split_at_mut(nn);
        let (explored, rest) = rest.split_at_mut(nn);
        // current, past | objects, stairs | object frames | stair height
        let semantic_len = rest.len() - (2 + channels::NON_EVIDENCE_TAIL) * nn;
        let (semantic, rest) = rest[2 * nn..].split_at_mut(semantic_len);
        let (object_frames, stair_height) = rest.split_at_mut(nn);
        self.marks.resize(nn);
        self.bins.reset();
        self.crossed.fill(0);
        // Mid-climb (a provisional floor follows the agent's ground) the landing ahead is a
        // floor above the agent's feet and would read as a wall across the top of the flight,
        // where the agent then stops. The landing lies at most a riser above the flight's
        // highest step, so the obstacle band starts that much higher while the floor is
        // provisional. Going down there is no landing ahead, and stairs seen above the agent
        // are a flight beside or behind it: no lift (with one, the slab of the floor left,
        // seen over the room below, was mapped onto the new floor as a wall).
        let lift = match self.near_stair_top_z {
            Some(top) if floor.provisional && floor.climbed_to => {
                (top - ground).clamp(0.0, MAX_OBSTACLE_LIFT_M)
            }
            _ => 0.0,
        };
        tracing::trace!(ground, provisional = floor.provisional, top = ?self.near_stair_top_z, lift, floor = floor.id, "obstacle lift");
        let near_cells = NEAR_STAIRS_M / res;
        let cfg = PassConfig {
            n,
            cam_col: self.agent_rc.1,
            cam_row: self.agent_rc.0,
            cam_h: pose.z - floor.height_m,
            max_depth: k.max_depth_m,
            range2_m: p.vision_range_m * p.vision_range_m,
            explored_lo: p.explored_min_h_m,
            obstacle_lo: p.obstacle_min_h_m + lift,
            obstacle_hi: p.obstacle_max_h_m + lift,
            object_band: (p.object_min_h_m, p.object_max_h_m),
            stairs_band: (p.stairs_min_h_m, p.stairs_max_h_m),
            near_r2_cells: near_cells * near_cells,
            min_conf: p.min_confidence,
            evidence_before: p.evidence_min_points - 1,
            max_range_carves: p.max_range_carves,
            lut: &self.lut,
            f: &self.factors,
        };
        let mut out = PassOutput {
            obstacle,
            semantic,
            stair_height,
            crossed: &mut self.crossed,
            marks: &mut self.marks,
            stairs_box: &mut floor.stairs_box,
            bins: &mut self.bins,
            near_stair_top: 0,
        };
        let pixels = project(
            &cfg,
            frame.depth_m,
            frame.category,
            frame.confidence,
            &mut self.row,
            &mut out,
        );
        let objects_len = p.categories.len() * nn;
        out.marks.apply(&mut ObjectPlanes {
            objects: &mut out.semantic[..objects_len],
            frames: object_frames,
            counted: &mut floor.evidence_cells[..p.categories.len()],
            rule: ObjectRule {
                min_frames: p.evidence_min_frames,
                share: p.label_share,
            },
        });
        if let Some(h) = mfnp_shared::msg::stair_height_m(out.near_stair_top) {
            let top = floor.height_m + h;
            self.near_stair_top_z = Some(self.near_stair_top_z.map_or(top, |t| t.max(top)));
        }
        floor.explored_cells += carve(
            explored,
            n,
            cfg.cam_col,
            cfg.cam_row,
            pose.yaw,
            &self.factors,
            &mut self.bins,
            inv_res,
            p.vision_range_m,
        );
        mark_agent(floor, self.agent_rc, p.agent_mark_radius_cells);
        for (total, &new) in floor.evidence_cells.iter_mut().zip(&self.crossed) {
            *total += new;
        }
        let stairs_plane = p.categories.len();
        if self.crossed[stairs_plane] > 0 {
            let plane = floor.plane(channels::FIRST_OBJECT + stairs_plane);
            floor.stairs_region = largest_region(
                plane,
                n,
                floor.stairs_box,
                p.evidence_min_points,
                &mut self.stair_scratch,
            );
        }
        floor.window_rc = window::recentre(
            floor.window_rc,
            self.agent_rc,
            n,
            p.window_cells,
            p.recentre_margin_cells,
        );
        self.fill_summary(floor_changed, pixels);
        Ok(&self.summary)
    }

    /// Runs the floor hysteresis; returns true if the current floor changed.
    fn track_floor(&mut self, ground: f32, xy: (f32, f32)) -> bool {
        let p = &self.params;
        if self.floors.is_empty() {
            self.floors.push(FloorMap::new(
                0,
                ground,
                p.full_cells,
                self.channels.len(),
                p.window_cells,
            ));
            self.current = 0;
            return true;
        }
        let target = match self.tracker.observe(ground, xy, &self.floors, self.current) {
            FloorDecision::Stay => None,
            FloorDecision::Switch(id) => Some(id),
            FloorDecision::New => {
                let id = self.floors.len();
                let mut f = FloorMap::new(
                    id,
                    ground,
                    p.full_cells,
                    self.channels.len(),
                    p.window_cells,
                );
                f.provisional = true;
                f.climbed_to = ground > self.floors[self.current].height_m;
                // start the new floor's window where the agent is
                f.window_rc = window::recentre(
                    (0, 0),
                    self.agent_rc,
                    p.full_cells,
                    p.window_cells,
                    p.full_cells,
                );
                self.floors.push(f);
                Some(id)
            }
        };
        if let Some(id) = target {
            clear_agent(&mut self.floors[self.current]);
            self.current = id;
            self.growth.reset();
            self.tracker.reset();
        }
        // A provisional floor follows the agent's ground until the agent settles off the stairs.
        let settled = self.tracker.settled();
        let thr = p.evidence_min_points;
        let stairs_ch = channels::FIRST_OBJECT + p.categories.len();
        let agent = self.agent_rc;
        // Off the stairs in every floor's map: the new floor's map has not seen the steps under
        // the agent (below the camera's view), the map of the floor it came from has.
        let off_stairs = settled.is_some()
            && !self
                .floors
                .iter()
                .any(|g| near_stairs(g, stairs_ch, agent, thr));
        let f = &mut self.floors[self.current];
        if f.provisional {
            // Obstacles are heights above the floor: those marked against another reference
            // height (the agent was still climbing) would turn the new floor's own surface into
            // a wall. A provisional floor is re-anchored, so its obstacle evidence starts over.
            // Stair heights are relative to the floor too. Measured from the height the evidence
            // was marked at, not the previous update's: at 10 Hz a descent moves the ground 1-2
            // cm a frame, and the ceiling of the room below, marked while the band reached it
            // just after the switch, stayed on the new floor's map as a wall.
            if (ground - f.obstacles_at_m).abs() > PROVISIONAL_REANCHOR_M {
                let n2 = f.n * f.n;
                f.data[channels::OBSTACLE * n2..(channels::OBSTACLE + 1) * n2].fill(0);
                let last = f.channels - 1;
                f.data[last * n2..].fill(0);
                f.obstacles_at_m = ground;
            }
            f.height_m = ground;
            if off_stairs {
                f.provisional = false;
            }
        }
        target.is_some()
    }

    fn fill_summary(&mut self, floor_changed: bool, pixels: PixelCounts) {
        let f = &self.floors[self.current];
        let res = self.params.resolution_m;
        let (growth, span) = self.growth.push(f.explored_cells, self.step);
        let s = &mut self.summary;
        s.update += 1;
        s.floor_id = f.id;
        s.floor_count = self.floors.len();
        s.floor_height_m = f.height_m;
        s.floor_changed = floor_changed;
        s.explored_cells = f.explored_cells;
        s.explored_area_m2 = f.explored_cells as f32 * res * res;
        s.explored_growth = growth;
        s.growth_span = span;
        for (c, &cells) in s.categories.iter_mut().zip(&f.evidence_cells) {
            c.cells = cells;
        }
        s.stairs_cells = *f.evidence_cells.last().unwrap_or(&0);
        let (ox, oy) = self.origin.unwrap_or_default();
        s.stairs = f.stairs_region.map(|r| StairsLocation {
            centroid_x_m: ox + r.centroid_rc.1 * res,
            centroid_y_m: oy + r.centroid_rc.0 * res,
            cells: r.cells,
        });
        s.pixels = pixels;
    }

    /// Header of the current floor's window (`None` before the first frame).
    pub fn window_header(&self) -> Option<WindowHeader> {
        let (ox, oy) = self.origin?;
        let f = self.floors.get(self.current)?;
        let p = &self.params;
        let (r0, c0) = f.window_rc;
        Some(WindowHeader {
            update: self.summary.update,
            floor_id: f.id as u32,
            floor_count: self.floors.len() as u32,
            floor_height_m: f.height_m,
            origin_x_m: ox + c0 as f32 * p.resolution_m,
            origin_y_m: oy + r0 as f32 * p.resolution_m,
            resolution_m: p.resolution_m,
            rows: p.window_cells as u32,
            cols: p.window_cells as u32,
            channels: self.channels.len() as u32,
            full_row0: r0 as u32,
            full_col0: c0 as u32,
            agent_row: self.agent_rc.0 - r0 as f32,
            agent_col: self.agent_rc.1 - c0 as f32,
        })
    }

    /// Copies the current floor's window into `dst` (`window_len()` bytes, `[ch][row][col]`).
    pub fn copy_window(&self, dst: &mut [u8]) -> Result<WindowHeader, MapError> {
        let hdr = self.window_header().ok_or(MapError::NotStarted)?;
        if dst.len() != self.window_len() {
            return Err(MapError::BufferSize {
                expected: self.window_len(),
                got: dst.len(),
            });
        }
        window::copy(&self.floors[self.current], self.params.window_cells, dst);
        Ok(hdr)
    }
}
