//! `map_bench` (later `mapper bench`): times one 640x480 frame into the map and its window.
//!
//! * no `--frame`: analytic room (level and pitched -30 deg), prints a table;
//! * `--frame NAME.json`: a frame written by `semexp_map_bench.py dump`, prints one JSON line.
//!
//! Dumped frame conversion: depth cm / 100 -> metres (the dump carries SemExp's depth scale,
//! `min_d*100 + d*max_d*100`; it is not undone, geometry only matters for the timing). Category =
//! the argmax of the 16 semantic channels where that maximum is > 0, mapped by
//! [`SEMEXP_CATEGORY_IDS`]; confidence = round(max * 255). Pose = `pose_after_m_m_deg`
//! (x m, y m, yaw deg), camera at `camera_height_m`, pitch 0.

use crate::mapper::{Frame, Mapper};
use crate::params::MapParams;
use crate::synth::Scene;
use mfnp_shared::camera::Intrinsics;
use mfnp_shared::category::{self as cat, VOID};
use mfnp_shared::pose::CameraPose;
use std::path::Path;
use std::time::Instant;

/// SemExp/Gibson semantic channel -> our category id (constants.py order: chair, couch, potted
/// plant, bed, toilet, tv, dining-table, oven, sink, refrigerator, book, clock, vase, cup, bottle,
/// 16th unused). Classes without an id here map to VOID (geometry only).
pub const SEMEXP_CATEGORY_IDS: [u8; 16] = [
    cat::CHAIR,
    cat::SOFA,
    cat::PLANT,
    cat::BED,
    cat::TOILET,
    cat::TV_MONITOR,
    cat::TABLE,
    cat::OVEN,
    cat::SINK,
    cat::REFRIGERATOR,
    VOID,
    VOID,
    VOID,
    VOID,
    VOID,
    VOID,
];

/// An owned frame plus the pose it was seen from.
pub struct BenchFrame {
    pub name: String,
    pub depth_m: Vec<f32>,
    pub category: Vec<u8>,
    pub confidence: Vec<u8>,
    pub intrinsics: Intrinsics,
    pub pose: CameraPose,
}

impl BenchFrame {
    pub fn frame(&self) -> Frame<'_> {
        Frame {
            depth_m: &self.depth_m,
            category: &self.category,
            confidence: &self.confidence,
            intrinsics: self.intrinsics,
        }
    }
}

fn read_f32(path: &Path, n: usize) -> Result<Vec<f32>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))?;
    if bytes.len() != 4 * n {
        return Err(format!(
            "{}: {} bytes, expected {}",
            path.display(),
            bytes.len(),
            4 * n
        ));
    }
    Ok(bytes
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect())
}

/// Loads a `semexp_map_bench.py dump` frame from its JSON header.
pub fn load_semexp_dump(json_path: &Path) -> Result<BenchFrame, String> {
    let text =
        std::fs::read_to_string(json_path).map_err(|e| format!("{}: {e}", json_path.display()))?;
    let h: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", json_path.display()))?;
    let num = |v: &serde_json::Value, what: &str| {
        v.as_f64().ok_or(format!("header field {what} missing"))
    };
    let w = num(&h["frame_w"], "frame_w")? as usize;
    let hh = num(&h["frame_h"], "frame_h")? as usize;
    let dir = json_path.parent().unwrap_or(Path::new("."));
    let file = |key: &str| -> Result<std::path::PathBuf, String> {
        let f = h["files"][key]["file"]
            .as_str()
            .ok_or(format!("header files.{key} missing"))?;
        Ok(dir.join(f))
    };
    let depth_cm = read_f32(&file("depth_cm")?, w * hh)?;
    let nsem = h["files"]["sem"]["shape"][0].as_u64().unwrap_or(16) as usize;
    let sem = read_f32(&file("sem")?, nsem * w * hh)?;
    let px = w * hh;
    let mut category = vec![VOID; px];
    let mut confidence = vec![0u8; px];
    for i in 0..px {
        let (mut best, mut arg) = (0.0f32, usize::MAX);
        for c in 0..nsem {
            let v = sem[c * px + i];
            if v > best {
                (best, arg) = (v, c);
            }
        }
        if arg != usize::MAX {
            category[i] = SEMEXP_CATEGORY_IDS.get(arg).copied().unwrap_or(VOID);
            confidence[i] = (best.min(1.0) * 255.0).round() as u8;
        }
    }
    let pose = &h["pose_after_m_m_deg"];
    let mut intrinsics =
        Intrinsics::new(w as u32, hh as u32, num(&h["hfov_deg"], "hfov_deg")? as f32);
    intrinsics.max_depth_m = 5.0;
    Ok(BenchFrame {
        name: h["name"].as_str().unwrap_or("frame").to_string(),
        depth_m: depth_cm.iter().map(|d| d / 100.0).collect(),
        category,
        confidence,
        intrinsics,
        pose: CameraPose {
            x: num(&pose[0], "pose x")? as f32,
            y: num(&pose[1], "pose y")? as f32,
            z: num(&h["camera_height_m"], "camera_height_m")? as f32,
            yaw: (num(&pose[2], "pose yaw")? as f32).to_radians(),
            pitch: 0.0,
        },
    })
}

/// Median and p99 (nearest rank) of per-iteration milliseconds.
#[derive(Debug, Clone, Copy)]
pub struct Timing {
    pub median_ms: f64,
    pub p99_ms: f64,
    pub min_ms: f64,
}

fn timing(mut xs: Vec<f64>) -> Timing {
    xs.sort_by(f64::total_cmp);
    let at = |q: f64| xs[((q * xs.len() as f64).ceil() as usize).clamp(1, xs.len()) - 1];
    Timing {
        median_ms: at(0.5),
        p99_ms: at(0.99),
        min_ms: xs[0],
    }
}

/// A clock for one iteration: this thread's CPU time on Linux (the machine is shared: CPU time
/// leaves out preemption, as the reference benchmarks quote), wall time elsewhere.
fn now_ms() -> f64 {
    #[cfg(target_os = "linux")]
    {
        #[repr(C)]
        struct Timespec {
            sec: i64,
            nsec: i64,
        }
        extern "C" {
            fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
        }
        const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
        let mut ts = Timespec { sec: 0, nsec: 0 };
        // SAFETY: a valid out pointer; the call only writes the struct.
        if unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) } == 0 {
            return ts.sec as f64 * 1e3 + ts.nsec as f64 * 1e-6;
        }
    }
    use std::sync::OnceLock;
    static T0: OnceLock<Instant> = OnceLock::new();
    T0.get_or_init(Instant::now).elapsed().as_secs_f64() * 1e3
}

/// Times `repeat` updates of one frame, each followed by a window copy (what a process does per
/// frame); returns (update, copy, update + copy) in thread CPU milliseconds.
pub fn time_frame(
    f: &BenchFrame,
    params: &MapParams,
    repeat: usize,
    warmup: usize,
) -> Result<[Timing; 3], String> {
    let mut m = Mapper::new(params.clone())?;
    let mut buf = vec![0u8; m.window_len()];
    let (mut up, mut cp, mut tot) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..warmup + repeat.max(1) {
        let t0 = now_ms();
        m.update(&f.frame(), &f.pose).map_err(|e| e.to_string())?;
        let t1 = now_ms();
        m.copy_window(&mut buf).map_err(|e| e.to_string())?;
        let t2 = now_ms();
        if i >= warmup {
            up.push(t1 - t0);
            cp.push(t2 - t1);
            tot.push(t2 - t0);
        }
    }
    Ok([timing(up), timing(cp), timing(tot)])
}

/// Parses `[--frame NAME.json] [--repeat N] [--warmup W]` and runs the benchmark.
pub fn bench_cli(args: &[String]) -> Result<String, String> {
    let (mut frame, mut repeat, mut warmup) = (None, 200usize, 5usize);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut val = || it.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--frame" => frame = Some(val()?.clone()),
            "--repeat" => repeat = val()?.parse().map_err(|e| format!("--repeat: {e}"))?,
            "--warmup" => warmup = val()?.parse().map_err(|e| format!("--warmup: {e}"))?,
            "-h" | "--help" => {
                return Ok("usage: map_bench [--frame NAME.json] [--repeat N] [--warmup W]".into())
            }
            other => return Err(format!("unknown argument {other}")),
        }
    }
    let params = MapParams::default();
    if let Some(path) = frame {
        let f = load_semexp_dump(Path::new(&path))?;
        let [_, _, total] = time_frame(&f, &params, repeat, warmup)?;
        return Ok(format!(
            "{{\"frame\":{:?},\"width\":{},\"height\":{},\"median_ms\":{:.4},\"p99_ms\":{:.4},\"repeat\":{}}}",
            f.name, f.intrinsics.width, f.intrinsics.height, total.median_ms, total.p99_ms, repeat
        ));
    }
    let k = Intrinsics::default();
    let scene = Scene::bench_room();
    let mut out = String::from(
        "scene            stage         median_ms  p99_ms  min_ms   (thread CPU time per frame)\n",
    );
    for (name, pitch) in [
        ("room level", 0.0f32),
        ("room pitch -30", -30f32.to_radians()),
    ] {
        let pose = CameraPose {
            x: 0.0,
            y: 0.0,
            z: 0.88,
            yaw: 0.0,
            pitch,
        };
        let r = scene.render(&k, &pose);
        let f = BenchFrame {
            name: name.into(),
            depth_m: r.depth_m,
            category: r.category,
            confidence: r.confidence,
            intrinsics: k,
            pose,
        };
        let t = time_frame(&f, &params, repeat, warmup)?;
        for (stage, x) in ["update", "window copy", "update+copy"].iter().zip(t) {
            out += &format!(
                "{name:<16} {stage:<13} {:>9.3} {:>7.3} {:>7.3}\n",
                x.median_ms, x.p99_ms, x.min_ms
            );
        }
    }
    let m = Mapper::new(params.clone())?;
    out += &format!(
        "map {}x{} cells, {} channels: {} bytes per floor; window {}x{}: {} bytes; {} repeats, {} k x {} px frame\n",
        params.full_cells,
        params.full_cells,
        m.num_channels(),
        m.floor_memory_bytes(),
        params.window_cells,
        params.window_cells,
        m.window_len(),
        repeat,
        k.width,
        k.height
    );
    Ok(out)
}
