//! Recording and replay with the real binaries: a short lockstep session (the simulator drives
//! perception, mapper, decider and planner) is recorded to MCAP; the file is checked (schemas,
//! channels, counts); then it is replayed twice through perception and the mapper alone, and the
//! final map must be byte-identical across the replays and to the original run's. A truncated or
//! corrupt recording must make the replay source fail with a clear message, not a panic.

mod common;

use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use common::{wait_for, TestGraph};
use mfnp_recorder::raw::{self, Kind};
use mfnp_recorder::RawReader;
use mfnp_shared::config::{Config, FrameSourceKind, RunMode};
use mfnp_shared::msg::{LocalMap, MapHeader, MapSummary};
use mfnp_shared::runtime::Inlet;
use mfnp_shared::services;

/// Frames of the original session.
const FRAMES: u32 = 25;

/// A map's identity: its geometry and every cell byte (not the stamps or the mapper's counter).
fn map_hash(h: &MapHeader, cells: &[u8]) -> u64 {
    let mut s = std::collections::hash_map::DefaultHasher::new();
    (h.floor, h.num_floors, h.rows, h.cols, h.channels).hash(&mut s);
    (
        h.origin_x.to_bits(),
        h.origin_y.to_bits(),
        h.floor_z.to_bits(),
    )
        .hash(&mut s);
    h.channel_ids.hash(&mut s);
    cells.hash(&mut s);
    s.finish()
}

fn local_map_hash(m: &LocalMap) -> (u64, u32) {
    let n = (m.header.channels as usize * m.header.plane()).min(m.cells.len());
    (map_hash(&m.header, &m.cells[..n]), m.header.episode.step)
}

fn rewrite(g: &mut TestGraph, f: impl FnOnce(&mut Config, &Path)) {
    let dir = g.dir.clone();
    f(&mut g.config, &dir);
    std::fs::write(&g.config_path, g.config.to_toml()).expect("rewrite config");
}

fn stop_ok(g: &mut TestGraph, name: &str) {
    let status = g.terminate(name, Duration::from_secs(10));
    assert!(
        status.is_some_and(|s| s.success()),
        "{name} did not exit cleanly: {status:?}\n{}",
        g.log(name, 0)
    );
}

/// Records a lockstep session of about `FRAMES` frames; returns the recording (kept outside the
/// graph's directory) and the hash and step of the mapper's last local map.
fn record_session(out: &Path) -> (u64, u32) {
    let mut g = TestGraph::new("rec", |c| {
        c.graph.mode = RunMode::Lockstep;
        c.perception.source = FrameSourceKind::Simulator;
        c.sim.episodes = "val-mini".into();
        c.sim.limit = 1;
        c.record.image_hz = 2.0;
        c.record.depth = true;
    });
    rewrite(&mut g, |c, dir| {
        c.sim.out_dir = dir.join("out").display().to_string();
        c.record.path = out.display().to_string();
    });
    g.start("recorder", &[]);
    wait_for(Duration::from_secs(20), || out.exists().then_some(()))
        .unwrap_or_else(|| panic!("no recording file; recorder log:\n{}", g.log("recorder", 0)));
    let node = g.node("observer");
    let maps = Inlet::<LocalMap>::open(&node, services::MAP_SEMANTIC).unwrap();
    let summaries = Inlet::<MapSummary>::open(&node, services::MAP_SUMMARY).unwrap();
    for p in ["mapper", "decider", "planner", "perception"] {
        g.start(p, &[]);
    }
    let mut step = 0;
    let reached = wait_for(Duration::from_secs(120), || {
        while let Some(s) = summaries.next() {
            step = step.max(s.episode.step);
        }
        (step + 1 >= FRAMES).then_some(())
    });
    assert!(
        reached.is_some(),
        "the lockstep session stalled at step {step}; perception log:\n{}\nmapper log:\n{}",
        g.log("perception", 0),
        g.log("mapper", 0)
    );
    stop_ok(&mut g, "perception");
    // The frame perception sent last is mapped within milliseconds; give it ample time.
    std::thread::sleep(Duration::from_millis(500));
    let last = maps.latest().map(|m| local_map_hash(&m)).expect("a map");
    for p in ["recorder", "planner", "decider", "mapper"] {
        stop_ok(&mut g, p);
    }
    let log = g.log("recorder", 0);
    assert!(log.contains("recording finished"), "{log}");
    last
}

/// Replays `rec` through perception and the mapper; the hash and step of the final local map.
fn replay(rec: &Path, tag: &str) -> (u64, u32) {
    let mut g = TestGraph::new(tag, |c| {
        c.graph.mode = RunMode::Lockstep;
        c.perception.source = FrameSourceKind::Replay;
        c.perception.replay_path = rec.display().to_string();
    });
    let node = g.node("observer");
    let maps = Inlet::<LocalMap>::open(&node, services::MAP_SEMANTIC).unwrap();
    g.start("mapper", &[]);
    g.start("perception", &[]);
    let t0 = Instant::now();
    while g.running("perception") {
        assert!(
            t0.elapsed() < Duration::from_secs(120),
            "replay did not finish; perception log:\n{}",
            g.log("perception", 0)
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let status = g.terminate("perception", Duration::from_secs(1));
    assert!(
        status.is_some_and(|s| s.success()),
        "replay failed: {status:?}\n{}",
        g.log("perception", 0)
    );
    let log = g.log("perception", 0);
    assert!(log.contains("recording replayed"), "{log}");
    let last = wait_for(Duration::from_secs(5), || {
        maps.latest().map(|m| local_map_hash(&m))
    })
    .expect("a map from the replay");
    stop_ok(&mut g, "mapper");
    last
}

fn temp_file(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("mfnp-rr-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn a_recording_is_valid_mcap_and_replays_to_the_same_map() {
    let rec = temp_file("session.mcap");
    let _ = std::fs::remove_file(&rec);
    let original = record_session(&rec);

    // The file: complete, CRCs good, the Foxglove and the raw channels there, with data.
    let scan = mfnp_recorder::scan(&rec).expect("a valid recording");
    for (topic, schema) in [
        ("/camera/rgb", "foxglove.RawImage"),
        ("/camera/depth", "foxglove.RawImage"),
        ("/camera/calibration", "foxglove.CameraCalibration"),
        ("/tf", "foxglove.FrameTransform"),
        ("/robot/pose", "foxglove.PoseInFrame"),
        ("/map/local", "foxglove.Grid"),
        ("/map/summary", "mfnp.MapSummary"),
        ("/nav/goal", "mfnp.NavGoal"),
        ("/nav/cmd", "mfnp.NavCmd"),
        ("/mfnp/camera/frame", Kind::Frame.type_name()),
        ("/mfnp/robot/state", Kind::RobotState.type_name()),
        ("/mfnp/map/semantic", Kind::LocalMap.type_name()),
        ("/mfnp/nav/cmd", Kind::Cmd.type_name()),
    ] {
        assert_eq!(
            scan.schemas.get(topic).map(String::as_str),
            Some(schema),
            "{topic} in {scan:?}"
        );
        assert!(scan.topics.get(topic).copied().unwrap_or(0) > 0, "{topic}");
    }
    let frames = scan.raw_count(Kind::Frame);
    assert!(frames >= FRAMES as u64, "{frames} raw frames");
    assert_eq!(
        scan.topics["/mfnp/map/summary"], scan.topics["/map/summary"],
        "a summary per raw summary"
    );
    eprintln!(
        "recording: {frames} frames, {:.1} MB, {:.2} s",
        scan.bytes as f64 / 1e6,
        (scan.last_log_ns - scan.first_log_ns) as f64 / 1e9
    );

    // The recording ends with the mapper's final map.
    let mut r = RawReader::open(&rec, &[Kind::LocalMap]).unwrap();
    let mut buf = Vec::new();
    let mut last_map = None;
    while r.next_into(&mut buf).unwrap().is_some() {
        let (h, cells) = raw::decode_map(&buf).unwrap();
        last_map = Some((map_hash(&h, cells), h.episode.step));
    }
    assert_eq!(last_map, Some(original), "the recording's last map");

    // Replays: every frame mapped in order, the same bytes each time and as live.
    let first = replay(&rec, "rp1");
    let second = replay(&rec, "rp2");
    eprintln!("final map (hash, step): original {original:?}, replays {first:?} {second:?}");
    assert_eq!(first, second, "two replays of one recording differ");
    assert_eq!(
        first, original,
        "the replay's map differs from the original run's"
    );
    let _ = std::fs::remove_file(&rec);
}

/// Runs perception alone on a bad recording: it must exit 1 with `expect` in its message.
fn replay_fails(file: &Path, tag: &str, expect: &str) {
    let mut g = TestGraph::new(tag, |c| {
        c.perception.source = FrameSourceKind::Replay;
        c.perception.replay_path = file.display().to_string();
    });
    g.start("perception", &[]);
    let t0 = Instant::now();
    while g.running("perception") {
        assert!(
            t0.elapsed() < Duration::from_secs(20),
            "perception kept running on {tag}"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let status = g.terminate("perception", Duration::from_secs(1)).unwrap();
    let log = g.log("perception", 0);
    assert_eq!(status.code(), Some(1), "{tag}: {log}");
    assert!(log.contains(expect), "{tag}: expected {expect:?} in\n{log}");
    assert!(!log.contains("panicked"), "{tag}: {log}");
}

#[test]
fn a_truncated_or_corrupt_recording_is_a_clear_error() {
    let good = temp_file("small.mcap");
    let frames = mfnp_recorder::testing::write_test_recording(&good, 4).expect("write");
    let scan = mfnp_recorder::scan(&good).expect("the test recording is valid");
    assert_eq!(scan.raw_count(Kind::Frame), frames);

    let bytes = std::fs::read(&good).unwrap();
    let truncated = temp_file("truncated.mcap");
    std::fs::write(&truncated, &bytes[..bytes.len() * 3 / 5]).unwrap();
    replay_fails(&truncated, "trunc", "truncated");

    let mut flipped = bytes.clone();
    let mid = flipped.len() / 2;
    for b in &mut flipped[mid..mid + 64] {
        *b ^= 0x5a;
    }
    let corrupt = temp_file("corrupt.mcap");
    std::fs::write(&corrupt, &flipped).unwrap();
    replay_fails(&corrupt, "corrupt", "corrupt");

    let garbage = temp_file("garbage.mcap");
    std::fs::write(
        &garbage,
        b"this is not a recording at all, just some text\n",
    )
    .unwrap();
    replay_fails(&garbage, "garbage", "not an MCAP file");

    replay_fails(&temp_file("missing.mcap"), "missing", "missing.mcap");
    for f in [good, truncated, corrupt, garbage] {
        let _ = std::fs::remove_file(f);
    }
}
