//! The mapper process: every `camera/frame` goes into the current floor's map; the local window
//! is copied straight into a loaned `map/semantic` sample, and the summary goes to `map/summary`.
//! A new episode (frame flag or episode id change) starts fresh maps; a repeated frame (a
//! lockstep resend after a restart elsewhere) is not integrated twice but its map is republished.

use std::time::Duration;

use mfnp_shared::category;
use mfnp_shared::config::Config;
use mfnp_shared::label_share::LabelShare;
use mfnp_shared::msg::{
    CameraFrame, FullMap, LocalMap, MapHeader, MapSummary as SummaryMsg, FRAME_FLAG_EPISODE_START,
    MAP_MAX_CHANNELS, SUMMARY_MAX_CATEGORIES,
};
use mfnp_shared::pose::CameraPose;
use mfnp_shared::runtime::{create_node, now_ns, Inlet, Outlet, Profiler, Shutdown, Systemd};
use mfnp_shared::services;

use crate::persist::Persistence;
use crate::{ChannelKind, Frame, MapParams, Mapper, WindowHeader};

pub fn params_from_config(cfg: &Config) -> MapParams {
    let m = &cfg.mapper;
    MapParams {
        resolution_m: m.resolution_m,
        full_cells: m.full_cells as usize,
        window_cells: m.local_cells as usize,
        camera_height_m: cfg.camera.height_m,
        vision_range_m: m.vision_range_m,
        obstacle_min_h_m: m.obstacle_min_m,
        obstacle_max_h_m: m.obstacle_max_m,
        min_confidence: (m.min_confidence * 255.0).round() as u8,
        growth_window: m.growth_window as usize,
        label_share: LabelShare {
            min: cfg.decider.label_share,
            prior_frames: cfg.decider.label_prior_frames,
        },
        ..MapParams::default()
    }
}

/// The channel tags of the contract: 0xF0 + index for fixed channels, category ids otherwise.
fn channel_ids(mapper: &Mapper) -> [u8; MAP_MAX_CHANNELS] {
    let mut ids = [0u8; MAP_MAX_CHANNELS];
    for (i, c) in mapper.channels().iter().enumerate().take(MAP_MAX_CHANNELS) {
        ids[i] = match c.kind {
            ChannelKind::Object | ChannelKind::Stairs => c.category,
            ChannelKind::StairHeight => mfnp_shared::msg::CH_TAG_STAIR_HEIGHT,
            ChannelKind::ObjectFrames => mfnp_shared::msg::CH_TAG_OBJECT_FRAMES,
            _ => 0xF0 + i as u8,
        };
    }
    ids
}

fn fill_header(
    h: &mut MapHeader,
    w: &WindowHeader,
    mapper: &Mapper,
    frame: &CameraFrame,
    seq: u64,
    now: u64,
) {
    let p = frame.header.pose;
    *h = MapHeader {
        seq,
        stamp_ns: now,
        frame_stamp_ns: frame.header.stamp_ns,
        frame_received_ns: 0,
        episode: frame.header.episode,
        floor: w.floor_id as i32,
        num_floors: w.floor_count,
        rows: w.rows,
        cols: w.cols,
        channels: w.channels,
        resolution_m: w.resolution_m,
        origin_x: w.origin_x_m,
        origin_y: w.origin_y_m,
        floor_z: w.floor_height_m,
        agent_x: p.x,
        agent_y: p.y,
        agent_yaw: p.yaw,
        channel_ids: channel_ids(mapper),
    };
}

fn summary_msg(mapper: &Mapper, frame: &CameraFrame, seq: u64, now: u64) -> SummaryMsg {
    let s = mapper.summary();
    let mut cells = [0u32; SUMMARY_MAX_CATEGORIES];
    for c in &s.categories {
        if (c.category as usize) < SUMMARY_MAX_CATEGORIES {
            cells[c.category as usize] = c.cells;
        }
    }
    cells[category::STAIRS as usize] = s.stairs_cells;
    let (sx, sy, sc) = s.stairs.map_or((0.0, 0.0, 0), |st| {
        (st.centroid_x_m, st.centroid_y_m, st.cells)
    });
    SummaryMsg {
        seq,
        stamp_ns: now,
        episode: frame.header.episode,
        floor: s.floor_id as i32,
        num_floors: s.floor_count as u32,
        explored_m2: s.explored_area_m2,
        explored_growth: s.explored_growth.unwrap_or(1.0),
        growth_window: s.growth_span,
        category_cells: cells,
        stairs_cells: sc,
        stairs_x: sx,
        stairs_y: sy,
    }
}

pub fn run(cfg: &Config, shutdown: Shutdown) -> Result<(), String> {
    let params = params_from_config(cfg);
    params.validate()?;
    let mut mapper = Mapper::new(params.clone())?;
    if mapper.num_channels() > MAP_MAX_CHANNELS {
        return Err(format!(
            "{} map channels exceed the message's {MAP_MAX_CHANNELS}",
            mapper.num_channels()
        ));
    }
    let node = create_node(&cfg.graph, "mapper").map_err(|e| e.to_string())?;
    let frames =
        Inlet::<CameraFrame>::open(&node, services::CAMERA_FRAME).map_err(|e| e.to_string())?;
    let mut maps =
        Outlet::<LocalMap>::open(&node, services::MAP_SEMANTIC).map_err(|e| e.to_string())?;
    let mut summaries =
        Outlet::<SummaryMsg>::open(&node, services::MAP_SUMMARY).map_err(|e| e.to_string())?;
    let mut full = (cfg.mapper.full_map_every > 0)
        .then(|| Outlet::<FullMap>::open(&node, services::MAP_FULL))
        .transpose()
        .map_err(|e| e.to_string())?;
    let mut systemd = Systemd::from_env();
    let (mut seq, mut last_frame, mut episode, mut ready) = (0u64, 0u64, u32::MAX, false);
    let (mut bad_frames, mut slow) = (0u64, mfnp_shared::runtime::LatencyHistogram::default());
    let mut prof = Profiler::new("mapper", &cfg.profile);
    let sp_age = prof.span(
        "frame_age",
        "camera frame capture stamp -> taken by the mapper (render, sanitise, IPC, wake-up)",
    );
    let sp_update = prof.span(
        "update",
        "map update of one frame (projection into the map)",
    );
    let sp_publish = prof.span(
        "publish",
        "local window copied into shared memory + map/semantic and map/summary sent",
    );
    let sp_frame_to_map = prof.span("frame_to_map", "frame capture stamp -> its map published");
    // When the mapper took the current frame (carried in the map header).
    let mut taken = 0u64;
    let mut persist = Persistence::open(
        &cfg.mapper.persist_dir,
        cfg.mapper.persist_every_ms,
        params.full_cells,
        mapper.num_channels(),
        params.window_cells,
    );
    systemd.status("waiting for the first camera/frame");
    while !shutdown.requested() {
        systemd.pet(now_ns());
        let Some(frame) = frames.latest() else {
            prof.maybe_write(now_ns());
            frames.wait(Duration::from_millis(50));
            frames.drain_wakeups();
            continue;
        };
        let h = frame.header;
        let is_new = h.seq != last_frame;
        if is_new {
            taken = now_ns();
            prof.record(sp_age, taken.saturating_sub(h.stamp_ns));
        }
        if h.episode.episode_id != episode
            || h.flags & FRAME_FLAG_EPISODE_START != 0 && h.seq != last_frame
        {
            mapper = Mapper::new(params.clone())?;
            episode = h.episode.episode_id;
            persist.on_new_mapper(&mut mapper, episode);
        }
        if h.seq != last_frame {
            let n = frame.pixels();
            let f = Frame {
                depth_m: &frame.depth[..n],
                category: &frame.category[..n],
                confidence: &frame.confidence[..n],
                intrinsics: mfnp_shared::camera::Intrinsics {
                    width: h.width,
                    height: h.height,
                    hfov_rad: h.hfov_rad,
                    min_depth_m: h.min_depth_m,
                    max_depth_m: h.max_depth_m,
                },
            };
            let t0 = now_ns();
            let span = tracing::debug_span!("map_update", frame = h.seq).entered();
            mapper.set_step(h.episode.step);
            let updated = mapper.update(&f, &CameraPose::from(h.pose));
            drop(span);
            if let Err(e) = updated {
                bad_frames += 1;
                tracing::warn!(seq = h.seq, error = %e, bad_frames, "frame not mapped");
                continue;
            }
            let took = now_ns() - t0;
            slow.record(took);
            prof.record(sp_update, took);
            last_frame = h.seq;
            persist.after_update(now_ns(), &mapper, episode);
        }
        let now = now_ns();
        seq += 1;
        let mut copy_err = None;
        // The summary goes first: the decider wakes on the map and needs both with one seq.
        summaries.publish(summary_msg(&mapper, &frame, seq, now));
        maps.publish_in_place(
            |m| match mapper.copy_window(&mut m.cells[..mapper.window_len()]) {
                Ok(w) => {
                    fill_header(&mut m.header, &w, &mapper, &frame, seq, now);
                    m.header.frame_received_ns = taken;
                    true
                }
                Err(e) => {
                    copy_err = Some(e);
                    false
                }
            },
        );
        if let Some(e) = copy_err {
            tracing::warn!(error = %e, "window not published");
        }
        if let Some(out) = full
            .as_mut()
            .filter(|_| seq % cfg.mapper.full_map_every as u64 == 0)
        {
            publish_full(out, &mapper, &frame, seq, now);
        }
        let done = prof.record_since(sp_publish, now);
        if is_new {
            prof.record(sp_frame_to_map, done.saturating_sub(h.stamp_ns));
        }
        prof.maybe_write(done);
        if !ready {
            systemd.ready();
            systemd.status("mapping");
            ready = true;
        }
    }
    let snapshot_errors = persist.finish(&mapper, episode);
    tracing::info!(maps = maps.sent, bad_frames, snapshots = persist.saves, snapshot_errors, snapshot_busy = persist.busy_skips, update = ?slow.summary(), profile = %prof.log_line(), "mapper stopping");
    Ok(())
}

fn publish_full(
    out: &mut Outlet<FullMap>,
    mapper: &Mapper,
    frame: &CameraFrame,
    seq: u64,
    now: u64,
) {
    let (Some(id), Some(w)) = (mapper.current_floor(), mapper.window_header()) else {
        return;
    };
    let Some(floor) = mapper.floor(id) else {
        return;
    };
    let data = floor.data();
    out.publish_in_place(|m| {
        if data.len() > m.cells.len() {
            return false;
        }
        m.cells[..data.len()].copy_from_slice(data);
        fill_header(&mut m.header, &w, mapper, frame, seq, now);
        let n = floor.cells() as u32;
        let (ox, oy) = mapper.origin().unwrap_or((0.0, 0.0));
        (
            m.header.rows,
            m.header.cols,
            m.header.origin_x,
            m.header.origin_y,
        ) = (n, n, ox, oy);
        true
    });
}
