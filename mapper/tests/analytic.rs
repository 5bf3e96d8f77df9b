//! Analytic scenes: the expected cells follow from geometry.

use mfnp_mapper::channels::{ChannelKind, EXPLORED, FIRST_OBJECT, OBSTACLE, PAST_POSITIONS};
use mfnp_mapper::synth::Scene;
use mfnp_mapper::{MapError, MapParams, Mapper};
use mfnp_shared::camera::Intrinsics;
use mfnp_shared::category::{self, CHAIR, STAIRS, TABLE};
use mfnp_shared::pose::CameraPose;

fn pose(x: f32, y: f32, z: f32, yaw_deg: f32, pitch_deg: f32) -> CameraPose {
    CameraPose {
        x,
        y,
        z,
        yaw: yaw_deg.to_radians(),
        pitch: pitch_deg.to_radians(),
    }
}

fn level() -> CameraPose {
    pose(0.0, 0.0, 0.88, 0.0, 0.0)
}

/// Cells (row, col) of a plane with a value of at least `min`.
fn cells(m: &Mapper, ch: usize, min: u8) -> Vec<(usize, usize)> {
    let f = m.floor(m.current_floor().unwrap()).unwrap();
    let n = f.cells();
    f.plane(ch)
        .iter()
        .enumerate()
        .filter(|(_, &v)| v >= min)
        .map(|(i, _)| (i / n, i % n))
        .collect()
}

fn col_of(m: &Mapper, x: f32) -> f32 {
    (x - m.origin().unwrap().0) / m.params().resolution_m
}

fn object_channel(m: &Mapper, id: u8) -> usize {
    m.channels()
        .iter()
        .find(|c| c.category == id)
        .unwrap()
        .index
}

#[test]
fn wall_lands_in_the_right_cells_at_any_pitch() {
    let k = Intrinsics::default();
    let mut scene = Scene::default();
    scene
        .floor(0.0)
        .push([3.0, -6.0, 0.0], [3.1, 6.0, 2.5], category::WALL);
    for pitch in [0.0, -30.0, 30.0] {
        let mut m = Mapper::new(MapParams::default()).unwrap();
        let p = pose(0.0, 0.0, 0.88, 0.0, pitch);
        m.update(&scene.render(&k, &p).frame(), &p).unwrap();
        let obst = cells(&m, OBSTACLE, 1);
        assert!(
            obst.len() > 50,
            "pitch {pitch}: only {} obstacle cells",
            obst.len()
        );
        let wall_col = col_of(&m, 3.0);
        for &(_, c) in &obst {
            assert!(
                (c as f32 - wall_col).abs() <= 1.0,
                "pitch {pitch}: obstacle at col {c}, wall at {wall_col}"
            );
        }
        // explored in front of the wall, not behind it
        let (r0, c_front) = m.world_to_cell(1.5, 0.0).unwrap();
        let (_, c_behind) = m.world_to_cell(3.6, 0.0).unwrap();
        let f = m.floor(0).unwrap();
        let n = f.cells();
        assert_eq!(f.plane(EXPLORED)[r0 * n + c_front], 255, "pitch {pitch}");
        assert_eq!(f.plane(EXPLORED)[r0 * n + c_behind], 0, "pitch {pitch}");
        // the wall's own cell is explored (it was seen)
        let (_, cw) = m.world_to_cell(3.02, 0.0).unwrap();
        assert_eq!(f.plane(EXPLORED)[r0 * n + cw], 255, "pitch {pitch}");
    }
}

#[test]
fn object_lands_in_its_channel() {
    let k = Intrinsics::default();
    let mut scene = Scene::default();
    scene
        .floor(0.0)
        .push([2.0, 0.5, 0.0], [2.5, 1.0, 0.9], CHAIR);
    let mut m = Mapper::new(MapParams::default()).unwrap();
    let p = level();
    let s = m.update(&scene.render(&k, &p).frame(), &p).unwrap().clone();
    // one frame is not yet "seen" (the label share's prior): three consistent ones are
    assert!(s.seen().next().is_none());
    m.update(&scene.render(&k, &p).frame(), &p).unwrap();
    let s = m.update(&scene.render(&k, &p).frame(), &p).unwrap().clone();
    let ch = object_channel(&m, CHAIR);
    let hits = cells(&m, ch, 1);
    assert!(!hits.is_empty());
    let (r_lo, c_lo) = m.world_to_cell(2.0, 0.5).unwrap();
    let (r_hi, c_hi) = m.world_to_cell(2.5, 1.0).unwrap();
    for &(r, c) in &hits {
        assert!(
            r + 1 >= r_lo && r <= r_hi + 1 && c + 1 >= c_lo && c <= c_hi + 1,
            "chair cell {r},{c}"
        );
    }
    let chair = s.categories.iter().find(|c| c.category == CHAIR).unwrap();
    assert!(chair.cells > 0);
    assert!(s.seen().all(|c| c.category == CHAIR));
    assert!(cells(&m, object_channel(&m, TABLE), 1).is_empty());
    // low-confidence pixels add no evidence
    let mut f = scene.render(&k, &p);
    f.confidence.fill(100);
    let mut m2 = Mapper::new(MapParams::default()).unwrap();
    m2.update(&f.frame(), &p).unwrap();
    assert!(cells(&m2, ch, 1).is_empty());
    assert!(!cells(&m2, OBSTACLE, 1).is_empty());
}

#[test]
fn pitched_floor_is_explored_not_obstacle_and_ceiling_is_not_obstacle() {
    let k = Intrinsics::default();
    let mut scene = Scene::default();
    scene.floor(0.0).ceiling(2.6);
    for pitch in [-30.0, 30.0, 0.0] {
        let mut m = Mapper::new(MapParams::default()).unwrap();
        let p = pose(0.0, 0.0, 0.88, 45.0, pitch);
        let s = m.update(&scene.render(&k, &p).frame(), &p).unwrap().clone();
        assert!(
            cells(&m, OBSTACLE, 1).is_empty(),
            "pitch {pitch}: floor/ceiling became obstacle"
        );
        if pitch <= 0.0 {
            assert!(
                s.explored_area_m2 > 2.0,
                "pitch {pitch}: explored {}",
                s.explored_area_m2
            );
            // a floor point 2 m ahead along the heading is explored
            let (r, c) = m
                .world_to_cell(
                    2.0 * std::f32::consts::FRAC_1_SQRT_2,
                    2.0 * std::f32::consts::FRAC_1_SQRT_2,
                )
                .unwrap();
            let f = m.floor(0).unwrap();
            assert_eq!(f.plane(EXPLORED)[r * f.cells() + c], 255, "pitch {pitch}");
        }
    }
}

#[test]
fn stairs_are_mapped_as_stairs_not_obstacles() {
    let k = Intrinsics::default();
    let mut scene = Scene::default();
    scene.floor(0.0);
    for s in 0..8 {
        let x0 = 2.0 + 0.25 * s as f32;
        scene.push([x0, -0.5, 0.0], [4.5, 0.5, 0.17 * (s + 1) as f32], STAIRS);
    }
    let mut m = Mapper::new(MapParams::default()).unwrap();
    let p = level();
    let s = m.update(&scene.render(&k, &p).frame(), &p).unwrap().clone();
    assert!(cells(&m, OBSTACLE, 1).is_empty());
    let stairs_ch = m.num_channels() - 3;
    assert_eq!(m.channels()[stairs_ch].category, STAIRS);
    assert!(!cells(&m, stairs_ch, 1).is_empty());
    let loc = s.stairs.expect("stair region");
    assert!(loc.cells > 10 && s.stairs_cells >= loc.cells);
    assert!(
        (2.0..4.6).contains(&loc.centroid_x_m) && loc.centroid_y_m.abs() < 0.6,
        "{loc:?}"
    );
}

#[test]
fn bad_depth_and_pose_are_ignored() {
    let k = Intrinsics::default();
    let mut scene = Scene::default();
    scene
        .floor(0.0)
        .push([3.0, -6.0, 0.0], [3.1, 6.0, 2.5], category::WALL);
    let p = level();
    let mut f = scene.render(&k, &p);
    let n = f.depth_m.len();
    for (i, d) in f.depth_m.iter_mut().enumerate() {
        match i % 4 {
            0 => *d = f32::NAN,
            1 => *d = f32::INFINITY,
            2 => *d = -1.0,
            _ => {}
        }
    }
    let mut m = Mapper::new(MapParams::default()).unwrap();
    let s = m.update(&f.frame(), &p).unwrap().clone();
    assert_eq!(s.pixels.invalid as usize, 3 * n / 4);
    let wall_col = col_of(&m, 3.0);
    assert!(cells(&m, OBSTACLE, 1)
        .iter()
        .all(|&(_, c)| (c as f32 - wall_col).abs() <= 1.0));

    // an all-NaN frame changes nothing but the agent marks
    let before = m.floor(0).unwrap().plane(OBSTACLE).to_vec();
    let explored = m.summary().explored_cells;
    f.depth_m.fill(f32::NAN);
    m.update(&f.frame(), &p).unwrap();
    assert_eq!(m.floor(0).unwrap().plane(OBSTACLE), &before[..]);
    assert_eq!(m.summary().explored_cells, explored);

    // NaN pose: error, counted, map untouched
    let bad = CameraPose { x: f32::NAN, ..p };
    assert_eq!(
        m.update(&f.frame(), &bad).unwrap_err(),
        MapError::NonFinitePose
    );
    assert_eq!(m.rejected_poses(), 1);

    // wrong frame size: error
    let short = mfnp_mapper::Frame {
        depth_m: &f.depth_m[1..],
        ..f.frame()
    };
    assert!(matches!(
        m.update(&short, &p),
        Err(MapError::FrameSize { .. })
    ));
}

#[test]
fn max_range_marks_nothing_by_default() {
    let k = Intrinsics::default();
    let f = Scene::default().render(&k, &level());
    assert!(f.depth_m.iter().all(|&d| d == k.max_depth_m));
    let mut m = Mapper::new(MapParams::default()).unwrap();
    let s = m.update(&f.frame(), &level()).unwrap().clone();
    assert_eq!(s.pixels.max_range as usize, k.pixels());
    assert!(cells(&m, OBSTACLE, 1).is_empty());
    assert_eq!(s.explored_cells, 25, "only the agent block");
    let mut m = Mapper::new(MapParams {
        max_range_carves: true,
        ..MapParams::default()
    })
    .unwrap();
    let s = m.update(&f.frame(), &level()).unwrap().clone();
    assert!(s.explored_cells > 25);
    assert!(cells(&m, OBSTACLE, 1).is_empty());
}

#[test]
fn floor_switch_keeps_maps_and_switching_back_restores() {
    let k = Intrinsics::default();
    let mut ground = Scene::default();
    ground
        .floor(0.0)
        .push([3.0, -6.0, 0.0], [3.1, 6.0, 2.5], category::WALL)
        .push([1.5, 1.0, 0.0], [2.0, 1.5, 0.8], TABLE);
    let mut upper = Scene::default();
    upper
        .floor(3.0)
        .push([-3.1, -6.0, 3.0], [-3.0, 6.0, 5.5], category::WALL);
    let mut m = Mapper::new(MapParams::default()).unwrap();
    for yaw in [0.0, 20.0, -20.0] {
        let p = pose(0.0, 0.0, 0.88, yaw, 0.0);
        m.update(&ground.render(&k, &p).frame(), &p).unwrap();
    }
    assert_eq!(m.current_floor(), Some(0));
    // climb: blind frames on the stairs, then the upper floor
    let blind = {
        let mut f = ground.render(&k, &level());
        f.depth_m.fill(f32::NAN);
        f
    };
    let mut switched_at = None;
    for (i, z) in [1.2f32, 1.8, 2.4, 3.0, 3.6, 3.88, 3.88].iter().enumerate() {
        let p = pose(1.0, 0.0, *z, 180.0, 0.0);
        let s = m.update(&blind.frame(), &p).unwrap();
        if s.floor_changed && switched_at.is_none() {
            switched_at = Some(i);
        }
    }
    assert_eq!(m.current_floor(), Some(1));
    assert!(
        switched_at.unwrap() >= 3,
        "hysteresis: switched at update {switched_at:?}"
    );
    let snapshot = m.floor(0).unwrap().data().to_vec();
    for yaw in [180.0, 160.0, 200.0] {
        let p = pose(1.0, 0.0, 3.88, yaw, 0.0);
        m.update(&upper.render(&k, &p).frame(), &p).unwrap();
    }
    assert_eq!(m.summary().floor_count, 2);
    assert!(
        (m.floor(1).unwrap().height_m() - 3.0).abs() < 0.05,
        "{}",
        m.floor(1).unwrap().height_m()
    );
    assert!(
        m.floor(0).unwrap().data() == &snapshot[..],
        "floor 0 changed while on floor 1"
    );
    let f1 = m.floor(1).unwrap();
    assert!(f1.plane(OBSTACLE).iter().any(|&v| v > 0));
    // the upper wall is at x = -3.0
    let wall_col = col_of(&m, -3.0);
    assert!(cells(&m, OBSTACLE, 1)
        .iter()
        .all(|&(_, c)| (c as f32 - wall_col).abs() <= 1.0));
    // back down: the ground floor is found again (not a third floor) and its map is intact
    for z in [2.4f32, 1.8, 1.2, 0.88, 0.88, 0.88] {
        m.update(&blind.frame(), &pose(1.0, 0.0, z, 0.0, 0.0))
            .unwrap();
    }
    assert_eq!(m.current_floor(), Some(0));
    assert_eq!(m.summary().floor_count, 2);
    let f0 = m.floor(0).unwrap();
    let nn = f0.cells() * f0.cells();
    for ch in 0..f0.channels() {
        if ch == 2 || ch == PAST_POSITIONS {
            continue; // agent marks
        }
        assert!(
            f0.plane(ch) == &snapshot[ch * nn..(ch + 1) * nn],
            "channel {ch} changed"
        );
    }
}

#[test]
fn window_copy_matches_the_full_map_and_recentres() {
    let k = Intrinsics::default();
    let scene = Scene::bench_room();
    let mut m = Mapper::new(MapParams::default()).unwrap();
    let mut buf = vec![0u8; m.window_len()];
    assert_eq!(m.copy_window(&mut buf).unwrap_err(), MapError::NotStarted);
    let p = level();
    m.update(&scene.render(&k, &p).frame(), &p).unwrap();
    assert!(matches!(
        m.copy_window(&mut buf[1..]),
        Err(MapError::BufferSize { .. })
    ));
    let h = m.copy_window(&mut buf).unwrap();
    assert_eq!(
        (h.rows, h.cols, h.channels as usize),
        (480, 480, m.num_channels())
    );
    let f = m.floor(0).unwrap();
    let (n, w) = (f.cells(), 480usize);
    for ch in [OBSTACLE, EXPLORED, FIRST_OBJECT] {
        for r in [0, 123, 479] {
            let src = &f.plane(ch)[(h.full_row0 as usize + r) * n + h.full_col0 as usize..][..w];
            assert_eq!(&buf[(ch * w + r) * w..][..w], src);
        }
    }
    // window origin and agent position agree with the world
    assert!((h.origin_x_m + h.agent_col * h.resolution_m - p.x).abs() < 1e-3);
    assert!((h.origin_y_m + h.agent_row * h.resolution_m - p.y).abs() < 1e-3);
    // walk 10 m east: the window follows, clamped to the map
    let far = pose(10.0, 0.0, 0.88, 0.0, 0.0);
    m.update(&scene.render(&k, &far).frame(), &far).unwrap();
    let h2 = m.window_header().unwrap();
    assert!(h2.full_col0 > h.full_col0);
    assert!(
        h2.agent_col >= 120.0 && h2.agent_col <= 360.0,
        "{}",
        h2.agent_col
    );
    let edge = pose(23.9, 0.0, 0.88, 0.0, 0.0);
    m.update(&scene.render(&k, &edge).frame(), &edge).unwrap();
    assert_eq!(m.window_header().unwrap().full_col0, 480);
}

#[test]
fn explored_growth_is_proportional() {
    let k = Intrinsics::default();
    let mut scene = Scene::default();
    scene.floor(0.0);
    let mut m = Mapper::new(MapParams {
        growth_window: 2,
        ..MapParams::default()
    })
    .unwrap();
    let mut areas = Vec::new();
    for yaw in [0.0, 90.0, 180.0, 270.0] {
        let p = pose(0.0, 0.0, 0.88, yaw, -30.0);
        let s = m.update(&scene.render(&k, &p).frame(), &p).unwrap();
        areas.push(s.explored_cells as f32);
        if areas.len() >= 3 {
            let base = areas[areas.len() - 3];
            let g = s.explored_growth.unwrap();
            assert!((g - (s.explored_cells as f32 - base) / base).abs() < 1e-5);
            assert_eq!(s.growth_span, 2);
        }
    }
    assert!(areas.windows(2).all(|w| w[1] > w[0]));
}

#[test]
fn channel_table_layout() {
    let m = Mapper::new(MapParams::default()).unwrap();
    let t = m.channels();
    assert_eq!(t.len(), 4 + category::NUM_OBJECTS + 3);
    assert_eq!(t[FIRST_OBJECT].category, CHAIR);
    assert_eq!(t[t.len() - 3].category, STAIRS);
    assert_eq!(t[t.len() - 2].kind, ChannelKind::ObjectFrames);
    assert_eq!(t.last().unwrap().kind, ChannelKind::StairHeight);
    assert_eq!(m.window_len(), t.len() * 480 * 480);
    let few = Mapper::new(MapParams {
        categories: vec![TABLE],
        ..MapParams::default()
    })
    .unwrap();
    assert_eq!(few.num_channels(), 8);
    assert!(Mapper::new(MapParams {
        categories: vec![STAIRS],
        ..MapParams::default()
    })
    .is_err());
}

#[test]
fn bench_cli_reads_a_semexp_dump() {
    let dir = std::env::temp_dir().join(format!("mfnp_mapper_dump_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (w, h) = (64usize, 48usize);
    let write = |name: &str, v: &[f32]| {
        let bytes: Vec<u8> = v.iter().flat_map(|x| x.to_le_bytes()).collect();
        std::fs::write(dir.join(name), bytes).unwrap();
    };
    write("t.depth_cm.f32", &vec![250.0; w * h]);
    let mut sem = vec![0.0f32; 16 * w * h];
    sem[..w * h].fill(1.0); // channel 0 = chair everywhere
    write("t.sem.f32", &sem);
    let header = format!(
        r#"{{"name":"t","frame_w":{w},"frame_h":{h},"hfov_deg":79.0,"camera_height_m":0.88,
        "pose_after_m_m_deg":[12.0,12.0,30.0],
        "files":{{"depth_cm":{{"file":"t.depth_cm.f32","shape":[{h},{w}]}},
                  "sem":{{"file":"t.sem.f32","shape":[16,{h},{w}]}}}}}}"#
    );
    std::fs::write(dir.join("t.json"), header).unwrap();
    let f = mfnp_mapper::bench::load_semexp_dump(&dir.join("t.json")).unwrap();
    assert!(f.category.iter().all(|&c| c == CHAIR) && f.depth_m.iter().all(|&d| d == 2.5));
    let args: Vec<String> = [
        "--frame",
        dir.join("t.json").to_str().unwrap(),
        "--repeat",
        "3",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    let line = mfnp_mapper::bench_cli(&args).unwrap();
    let v: serde_json::Value = serde_json::from_str(&line).unwrap();
    assert_eq!(v["frame"], "t");
    assert_eq!(v["width"], 64);
    assert_eq!(v["repeat"], 3);
    assert!(
        v["median_ms"].as_f64().unwrap() > 0.0
            && v["p99_ms"].as_f64().unwrap() >= v["median_ms"].as_f64().unwrap()
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Built from the camera model alone (no shared pose code): image rows below the centre look
/// down, so a floor fills the lower half and the upper half of a wall is above the camera.
#[test]
fn hand_built_frames_follow_the_camera_convention() {
    let k = Intrinsics::default();
    let (w, h) = (k.width as usize, k.height as usize);
    let p = level();
    // floor: z-depth 0.88 / yv below the horizon, max range above
    let mut depth = vec![k.max_depth_m; w * h];
    for v in 0..h {
        let yv = k.ray(0, v as u32)[1];
        if yv > 0.0 {
            depth[v * w..(v + 1) * w].fill((0.88 / yv).min(k.max_depth_m));
        }
    }
    let cat = vec![category::FLOOR; w * h];
    let conf = vec![255u8; w * h];
    let mut m = Mapper::new(MapParams::default()).unwrap();
    let f = mfnp_mapper::Frame {
        depth_m: &depth,
        category: &cat,
        confidence: &conf,
        intrinsics: k,
    };
    let s = m.update(&f, &p).unwrap().clone();
    assert!(cells(&m, OBSTACLE, 1).is_empty());
    assert!(s.explored_area_m2 > 3.0, "{}", s.explored_area_m2);
    let (r, c) = m.world_to_cell(2.0, 0.0).unwrap();
    assert_eq!(m.floor(0).unwrap().plane(EXPLORED)[r * 960 + c], 255);
    // wall 3 m ahead (z-depth 3 everywhere), chair label on the upper half only
    let depth = vec![3.0f32; w * h];
    let mut cat = vec![CHAIR; w * h];
    cat[w * h / 2..].fill(category::WALL);
    let params = MapParams {
        object_min_h_m: 1.0,
        ..MapParams::default()
    };
    let mut m = Mapper::new(params).unwrap();
    let f = mfnp_mapper::Frame {
        depth_m: &depth,
        category: &cat,
        confidence: &conf,
        intrinsics: k,
    };
    m.update(&f, &p).unwrap();
    let chair = cells(&m, object_channel(&m, CHAIR), 1);
    assert!(
        !chair.is_empty(),
        "upper image half must be above the camera"
    );
    let wall_col = col_of(&m, 3.0);
    assert!(chair
        .iter()
        .chain(&cells(&m, OBSTACLE, 1))
        .all(|&(_, c)| (c as f32 - wall_col).abs() <= 1.0));
}

/// Mean stair height (metres above the map's floor) over the stair cells in a band of x.
fn mean_stair_height(m: &Mapper, x0: f32, x1: f32) -> Option<f32> {
    use mfnp_shared::msg::stair_height_m;
    let f = m.floor(m.current_floor().unwrap()).unwrap();
    let n = f.cells();
    let plane = f.plane(m.num_channels() - 1);
    let (c0, c1) = (col_of(m, x0), col_of(m, x1));
    let hs: Vec<f32> = plane
        .iter()
        .enumerate()
        .filter(|&(i, _)| ((i % n) as f32) >= c0 && ((i % n) as f32) < c1)
        .filter_map(|(_, &v)| stair_height_m(v))
        .collect();
    (!hs.is_empty()).then(|| hs.iter().sum::<f32>() / hs.len() as f32)
}

/// Eight steps of 0.17 m rising along +x from x = `x0`, on a floor at z = `base`.
fn flight(scene: &mut Scene, x0: f32, base: f32) {
    for s in 0..8 {
        let x = x0 + 0.25 * s as f32;
        scene.push(
            [x, -0.5, base],
            [x0 + 2.0, 0.5, base + 0.17 * (s + 1) as f32],
            STAIRS,
        );
    }
}

#[test]
fn stair_height_tells_the_foot_of_a_flight_from_its_head_seen_from_below() {
    let k = Intrinsics::default();
    let mut scene = Scene::default();
    scene.floor(0.0);
    flight(&mut scene, 2.0, 0.0);
    let mut m = Mapper::new(MapParams::default()).unwrap();
    let p = level();
    m.update(&scene.render(&k, &p).frame(), &p).unwrap();
    let foot = mean_stair_height(&m, 2.0, 2.5).expect("foot seen");
    let head = mean_stair_height(&m, 3.5, 4.0).expect("head seen");
    assert!(foot < 0.5, "foot {foot}");
    assert!(head > 0.9, "head {head}");
    assert!(foot >= 0.0 && head <= 1.4, "foot {foot} head {head}");
}

#[test]
fn stair_height_is_negative_for_a_flight_going_down() {
    // The agent stands on an upper floor (z = 1.36) east of the head of a flight, looking down it:
    // the head (x = 4) is level with this floor, the foot (x = 2) 1.2 m below it.
    let k = Intrinsics::default();
    let mut scene = Scene::default();
    scene.push([4.0, -3.0, 1.26], [9.0, 3.0, 1.36], category::FLOOR);
    scene.floor(0.0);
    flight(&mut scene, 2.0, 0.0);
    let mut m = Mapper::new(MapParams::default()).unwrap();
    let p = pose(4.6, 0.0, 1.36 + 0.88, 180.0, -40.0);
    m.update(&scene.render(&k, &p).frame(), &p).unwrap();
    let foot = mean_stair_height(&m, 2.0, 2.5).expect("foot seen");
    let head = mean_stair_height(&m, 3.5, 4.0).expect("head seen");
    assert!(foot < -0.8, "foot {foot}");
    assert!(head > -0.5 && head <= 0.05, "head {head}");
}

/// Sixteen steps of 0.17 m rising along +x from x = 2 (top at 2.72 m, x = 6), then the landing
/// of the floor above, 1.5 m deep, and its far wall.
fn climb_scene() -> Scene {
    let mut scene = Scene::default();
    scene.floor(0.0);
    for s in 0..16 {
        let x = 2.0 + 0.25 * s as f32;
        scene.push([x, -0.6, 0.0], [6.0, 0.6, 0.17 * (s + 1) as f32], STAIRS);
    }
    scene
        .push([6.0, -3.0, 2.62], [9.0, 3.0, 2.72], category::FLOOR)
        .push([7.5, -3.0, 2.72], [7.6, 3.0, 5.3], category::WALL);
    scene
}

#[test]
fn the_landing_at_the_top_of_a_flight_is_not_a_wall_seen_from_the_last_steps() {
    let k = Intrinsics::default();
    let scene = climb_scene();
    let mut m = Mapper::new(MapParams::default()).unwrap();
    let p0 = level();
    m.update(&scene.render(&k, &p0).frame(), &p0).unwrap();
    // Up the flight with a pause on each step (a lockstep agent turns on the spot there, so
    // its ground holds still as if it had arrived), then stopped on the 14th step (ground
    // 2.38 m, the landing 0.34 m above).
    let mut last = p0;
    for s in (0..14).flat_map(|s| [s; 4]) {
        last = pose(
            2.1 + 0.25 * s as f32,
            0.0,
            0.17 * (s + 1) as f32 + 0.88,
            0.0,
            0.0,
        );
        m.update(&scene.render(&k, &last).frame(), &last).unwrap();
    }
    assert_eq!(m.current_floor(), Some(1), "a new floor while climbing");
    let obstacles = cells(&m, OBSTACLE, 1);
    let (landing, wall) = (col_of(&m, 6.0), col_of(&m, 7.5));
    let on_landing: Vec<_> = obstacles
        .iter()
        .filter(|&&(_, c)| (c as f32) >= landing && (c as f32) < wall - 1.0)
        .collect();
    assert!(
        on_landing.is_empty(),
        "the landing marked as obstacle from {last:?}: {} cells",
        on_landing.len()
    );
    assert!(
        obstacles
            .iter()
            .any(|&(_, c)| (c as f32 - wall).abs() <= 2.0),
        "the landing's far wall is still an obstacle"
    );
}
