//! Perception timings on this machine, printed as Markdown tables (`docs/bench/perception.md`):
//!
//! 1. per-frame handling of a 640x480 frame without model inference: header, sanitising
//!    (with some NaN/inf/negative depth to repair), ground-truth segmentation with and without
//!    the seeded noise;
//! 2. the ONNX backend with the tiny fixed-weight model: pre-processing, inference,
//!    post-processing, at the default 160x120 model input and at 640x480;
//! 3. the achieved convolution throughput of tract on a heavier conv stack, the basis of the
//!    FLOP-based estimate for a real segmentation network.
//!
//! `perception_bench [--iterations N] [--model-iterations M] [--skip-stack] [--model PATH
//! [--input WxH]]`; `--model` also times a real segmentation model (any class count; its labels
//! are not mapped, only the time matters).

use std::time::{Duration, Instant};

use mfnp_perception::frame_box::zeroed_frame;
use mfnp_perception::sanitize::Sanitizer;
use mfnp_perception::segment::{tiny_model, GroundTruth, OnnxSegmenter, Segmenter};
use mfnp_perception::segment::{GroundTruthSegmenter, StageTimes};
use mfnp_shared::category as cat;
use mfnp_shared::config::{OnnxConfig, SegmentationNoise};
use mfnp_shared::msg::{CameraFrame, FrameHeader};

const W: u32 = 640;
const H: u32 = 480;

struct Stats {
    median: Duration,
    p90: Duration,
    max: Duration,
}

fn stats(mut v: Vec<Duration>) -> Stats {
    v.sort();
    let at = |q: f64| v[((v.len() - 1) as f64 * q).round() as usize];
    Stats {
        median: at(0.5),
        p90: at(0.9),
        max: *v.last().expect("at least one sample"),
    }
}

fn ms(d: Duration) -> String {
    format!("{:.3}", d.as_secs_f64() * 1e3)
}

/// A synthetic 640x480 scene: wall above, floor below, a few objects with instance ids, RGB per
/// category, a depth ramp with 1 % invalid readings.
fn scene(frame: &mut CameraFrame, labels: &mut [u8], instance: &mut [u16]) {
    let (w, h) = (W as usize, H as usize);
    let objects: [(u8, [usize; 4]); 6] = [
        (cat::CHAIR, [40, 200, 160, 400]),
        (cat::BED, [200, 260, 420, 460]),
        (cat::SINK, [450, 180, 520, 300]),
        (cat::PICTURE, [300, 60, 380, 140]),
        (cat::SOFA, [540, 240, 630, 420]),
        (cat::STAIRS, [0, 300, 40, 480]),
    ];
    for v in 0..h {
        for u in 0..w {
            let i = v * w + u;
            let mut c = if v < h * 2 / 5 { cat::WALL } else { cat::FLOOR };
            let mut inst = 0u16;
            for (k, &(oc, [x0, y0, x1, y1])) in objects.iter().enumerate() {
                if (x0..x1).contains(&u) && (y0..y1).contains(&v) {
                    c = oc;
                    inst = k as u16 + 1;
                }
            }
            labels[i] = c;
            instance[i] = inst;
            let shade = (c as u32 * 11 % 256) as u8;
            frame.rgb[3 * i..3 * i + 3].copy_from_slice(&[shade, 255 - shade, shade / 2]);
            frame.depth[i] = match i % 100 {
                0 => f32::NAN,
                1 => f32::INFINITY,
                2 => -1.0,
                _ => 0.5 + 4.5 * v as f32 / h as f32,
            };
        }
    }
    frame.category[..w * h].copy_from_slice(labels);
}

fn header(seq: u64, stamp_ns: u64) -> FrameHeader {
    FrameHeader {
        seq,
        stamp_ns,
        width: W,
        height: H,
        hfov_rad: 79f32.to_radians(),
        min_depth_m: 0.5,
        max_depth_m: 5.0,
        ..FrameHeader::default()
    }
}

fn per_frame(iterations: usize) {
    let n = (W * H) as usize;
    let mut frame = zeroed_frame();
    let mut labels = vec![0u8; n];
    let mut instance = vec![0u16; n];
    scene(&mut frame, &mut labels, &mut instance);
    let depth0: Vec<f32> = frame.depth[..n].to_vec();
    println!("## Per-frame handling, 640x480, no model inference ({iterations} frames each)\n");
    println!("| pipeline | median ms | p90 ms | max ms |");
    println!("|---|---:|---:|---:|");
    for noise_on in [false, true] {
        let noise = SegmentationNoise {
            enabled: noise_on,
            // high rates so that most objects are changed: the worst case
            miss_rate: 0.3,
            confusion_rate: 0.3,
            false_positive_rate: 0.3,
            ..SegmentationNoise::default()
        };
        let mut seg = GroundTruthSegmenter::new(&noise);
        let mut san = Sanitizer::default();
        let (mut t_header, mut t_san, mut t_seg, mut t_all) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for it in 0..iterations {
            // what the renderer writes each frame: fresh labels and raw depth (not timed)
            frame.category[..n].copy_from_slice(&labels);
            frame.depth[..n].copy_from_slice(&depth0);
            let t0 = Instant::now();
            frame.header = header(it as u64 + 1, 1_000 + it as u64 * 100_000_000);
            let t1 = Instant::now();
            san.check(&mut frame, (W, H)).expect("valid frame");
            let t2 = Instant::now();
            seg.segment(
                &mut frame,
                Some(&GroundTruth {
                    instance: &instance,
                }),
            )
            .expect("segments");
            let t3 = Instant::now();
            t_header.push(t1 - t0);
            t_san.push(t2 - t1);
            t_seg.push(t3 - t2);
            t_all.push(t3 - t0);
        }
        assert_eq!(
            san.stats.depth_pixels_fixed,
            3 * (n / 100) as u64 * iterations as u64
        );
        let label = if noise_on { "noise on" } else { "noise off" };
        let rows = [
            ("header".to_string(), t_header),
            ("sanitize (3072 bad depth pixels repaired)".into(), t_san),
            (format!("ground-truth segmentation, {label}"), t_seg),
            (format!("**total, {label}**"), t_all),
        ];
        for (name, v) in rows {
            let s = stats(v);
            println!(
                "| {name} | {} | {} | {} |",
                ms(s.median),
                ms(s.p90),
                ms(s.max)
            );
        }
    }
    println!();
}

fn onnx_config(path: &str, in_w: u32, in_h: u32) -> OnnxConfig {
    OnnxConfig {
        model_path: path.into(),
        // the class map does not change the cost; none, so any model's class count fits
        class_names: Vec::new(),
        input_width: in_w,
        input_height: in_h,
        mean: [0.0; 3],
        std: [1.0; 3],
        ..OnnxConfig::default()
    }
}

fn run_model(
    name: &str,
    bytes: &[u8],
    in_w: u32,
    in_h: u32,
    iterations: usize,
    macs: f64,
) -> Option<Duration> {
    let tag: String = name
        .chars()
        .filter(char::is_ascii_alphanumeric)
        .take(40)
        .collect();
    let path = std::env::temp_dir().join(format!(
        "mfnp_perception_bench_{}_{tag}.onnx",
        std::process::id()
    ));
    std::fs::write(&path, bytes).expect("write the model");
    let load_start = Instant::now();
    let seg = OnnxSegmenter::load(&onnx_config(path.to_str().expect("utf-8 path"), in_w, in_h));
    let load = load_start.elapsed();
    let _ = std::fs::remove_file(&path);
    let mut seg = match seg {
        Ok(s) => s,
        Err(e) => {
            println!("| {name} | {in_w}x{in_h} | load failed: {e} |");
            return None;
        }
    };
    let n = (W * H) as usize;
    let mut frame = zeroed_frame();
    let mut labels = vec![0u8; n];
    let mut instance = vec![0u16; n];
    scene(&mut frame, &mut labels, &mut instance);
    frame.header = header(1, 1);
    let mut times: Vec<StageTimes> = Vec::new();
    let mut total = Vec::new();
    for _ in 0..iterations {
        let t = Instant::now();
        seg.segment(&mut frame, None).expect("segments");
        total.push(t.elapsed());
        times.push(seg.last);
    }
    let pre = stats(times.iter().map(|t| t.preprocess).collect());
    let inf = stats(times.iter().map(|t| t.inference).collect());
    let post = stats(times.iter().map(|t| t.postprocess).collect());
    let tot = stats(total);
    let flops = 2.0 * macs;
    let gflops_s = flops / inf.median.as_secs_f64() / 1e9;
    println!(
        "| {name} | {in_w}x{in_h} | {:.2} | {} | {} | {} | {} | {} | {:.1} | {} |",
        flops / 1e6,
        ms(load),
        ms(pre.median),
        ms(inf.median),
        ms(post.median),
        ms(tot.median),
        gflops_s,
        iterations
    );
    Some(inf.median)
}

fn arg(args: &[String], name: &str) -> Option<usize> {
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let iterations = arg(&args, "--iterations").unwrap_or(300).max(1);
    let model_iterations = arg(&args, "--model-iterations").unwrap_or(50).max(1);
    let skip_stack = args.iter().any(|a| a == "--skip-stack");
    // a real model to time: `--model PATH --input WxH` (FLOPs unknown: the GFLOP/s column is NaN)
    let user_model = args
        .iter()
        .position(|a| a == "--model")
        .and_then(|i| args.get(i + 1).cloned());
    let user_size = args
        .iter()
        .position(|a| a == "--input")
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.split_once('x'))
        .and_then(|(w, h)| Some((w.parse().ok()?, h.parse().ok()?)))
        .unwrap_or((640, 480));
    println!("# mfnp perception bench\n");
    per_frame(iterations);

    println!("## ONNX backend (tract), frame 640x480; medians, `--model-iterations {model_iterations}`\n");
    println!(
        "| model | model input | MFLOP | load+optimise ms | pre ms | inference ms | post ms | \
         total ms | inference GFLOP/s | runs |"
    );
    println!("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|");
    let tiny = tiny_model::model_bytes();
    for (w, h) in [(160u32, 120u32), (640, 480)] {
        let macs = (tiny_model::MACS_PER_PIXEL * (w * h) as usize) as f64;
        run_model("tiny_seg", &tiny, w, h, model_iterations, macs);
    }
    if !skip_stack {
        let (w, h) = (160u32, 120u32);
        let px = (w * h) as usize;
        let (layers, width, classes) = (4, 32, 8);
        let stack = tiny_model::conv_stack_bytes(layers, width, classes);
        let macs = (tiny_model::conv_stack_macs_per_pixel(layers, width, classes) * px) as f64;
        let name = format!("conv_stack {layers}x dense 3x3, {width} ch");
        run_model(&name, &stack, w, h, (model_iterations / 5).max(3), macs);
        let (blocks, width, expand) = (4, 32, 6);
        let mobile = tiny_model::mobile_stack_bytes(blocks, width, expand, classes);
        let macs =
            (tiny_model::mobile_stack_macs_per_pixel(blocks, width, expand, classes) * px) as f64;
        let name = format!("mobile_stack {blocks}x inverted residual, {width} ch x{expand}");
        run_model(&name, &mobile, w, h, (model_iterations / 5).max(3), macs);
    }
    if let Some(path) = user_model {
        let bytes = match std::fs::read(&path) {
            Ok(b) => b,
            Err(e) => {
                eprintln!("{path}: {e}");
                std::process::exit(1);
            }
        };
        let (w, h) = user_size;
        run_model(&path, &bytes, w, h, model_iterations, f64::NAN);
    }
    println!(
        "\nFLOP = 2 x multiply-accumulates of the convolutions (bias, Relu, softmax not counted)."
    );
}
