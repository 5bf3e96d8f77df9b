//! Stairs are category `STAIRS` (id 4) from perception to the mapper's stair channel. The anchor
//! code's "stairs" channel was fed by the *sink* label (an off-by-one in its class table); here a
//! STAIRS pixel lands in the stair channel and a SINK pixel does not, whether the label comes
//! from ground truth or from a model through the class map.

use mfnp_mapper::synth::Scene;
use mfnp_mapper::{Frame, MapParams, Mapper};
use mfnp_perception::frame_box::zeroed_frame;
use mfnp_perception::segment::{tiny_model, OnnxSegmenter, Segmenter};
use mfnp_shared::camera::Intrinsics;
use mfnp_shared::category::{self as cat, SINK, STAIRS};
use mfnp_shared::config::OnnxConfig;
use mfnp_shared::msg::{CameraFrame, FrameHeader};
use mfnp_shared::pose::CameraPose;

#[test]
fn stairs_is_id_4_and_not_sink() {
    assert_eq!(STAIRS, 4);
    assert_eq!(cat::id_of("stairs"), Some(STAIRS));
    assert_ne!(STAIRS, SINK);
    assert_eq!(cat::name(SINK), "sink");
    assert_eq!(cat::object_index(STAIRS), None, "stairs is no object class");
}

fn level() -> CameraPose {
    CameraPose {
        x: 0.0,
        y: 0.0,
        z: 0.88,
        yaw: 0.0,
        pitch: 0.0,
    }
}

/// A flight of 8 steps 2 m ahead on a floor, rendered into a heap frame with ground-truth
/// labels; the RGB paints stair pixels red and the floor blue so the tiny model can label them.
fn stair_frame(k: &Intrinsics) -> Box<CameraFrame> {
    let mut scene = Scene::default();
    scene.floor(0.0);
    for s in 0..8 {
        let x0 = 2.0 + 0.25 * s as f32;
        scene.push([x0, -0.5, 0.0], [4.5, 0.5, 0.17 * (s + 1) as f32], STAIRS);
    }
    let r = scene.render(k, &level());
    let n = k.pixels();
    let mut f = zeroed_frame();
    f.header = FrameHeader {
        seq: 1,
        stamp_ns: 1,
        width: k.width,
        height: k.height,
        hfov_rad: k.hfov_rad,
        min_depth_m: k.min_depth_m,
        max_depth_m: k.max_depth_m,
        ..FrameHeader::default()
    };
    f.depth[..n].copy_from_slice(&r.depth_m);
    f.category[..n].copy_from_slice(&r.category);
    f.confidence[..n].copy_from_slice(&r.confidence);
    for i in 0..n {
        let rgb = match r.category[i] {
            STAIRS => [230, 20, 20],
            cat::FLOOR => [20, 20, 230],
            _ => [120, 120, 120],
        };
        f.rgb[3 * i..3 * i + 3].copy_from_slice(&rgb);
    }
    f
}

/// Maps one frame; returns the number of cells with evidence in the stair channel and in the
/// sink channel.
fn map(f: &CameraFrame, k: &Intrinsics) -> (usize, usize) {
    let n = k.pixels();
    let mut m = Mapper::new(MapParams::default()).unwrap();
    let frame = Frame {
        depth_m: &f.depth[..n],
        category: &f.category[..n],
        confidence: &f.confidence[..n],
        intrinsics: *k,
    };
    m.update(&frame, &level()).unwrap();
    let channel = |id: u8| {
        m.channels()
            .iter()
            .find(|c| c.category == id && c.name == cat::name(id))
            .unwrap()
            .index
    };
    let stairs = m.num_channels() - 3;
    assert_eq!(
        channel(STAIRS),
        stairs,
        "stairs come before the object frames and stair height channels"
    );
    let floor = m.floor(m.current_floor().unwrap()).unwrap();
    let count = |ch: usize| floor.plane(ch).iter().filter(|&&v| v > 0).count();
    (count(stairs), count(channel(SINK)))
}

#[test]
fn ground_truth_stairs_land_in_the_stair_channel_and_sink_does_not() {
    let k = Intrinsics::default();
    let mut f = stair_frame(&k);
    let (stairs, sink) = map(&f, &k);
    assert!(stairs > 10, "stair cells {stairs}");
    assert_eq!(sink, 0);
    // the same pixels labelled sink: object evidence, no stair evidence
    let n = k.pixels();
    for c in &mut f.category[..n] {
        if *c == STAIRS {
            *c = SINK;
        }
    }
    let (stairs, sink) = map(&f, &k);
    assert_eq!(stairs, 0, "a sink label must never feed the stair channel");
    assert!(sink > 0);
}

#[test]
fn model_stairs_go_through_the_class_map_to_the_stair_channel() {
    let k = Intrinsics::default();
    let dir = std::env::temp_dir().join(format!("mfnp_stairs_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("tiny_seg.onnx");
    std::fs::write(&path, tiny_model::model_bytes()).unwrap();
    let cfg = |classes: [&str; 4]| OnnxConfig {
        model_path: path.to_str().unwrap().into(),
        class_names: classes.iter().map(|s| s.to_string()).collect(),
        mean: [0.0; 3],
        std: [1.0; 3],
        ..OnnxConfig::default()
    };
    // red (class 0) -> stairs: the flight is mapped as stairs
    let mut seg = OnnxSegmenter::load(&cfg(["stairs", "void", "floor", "wall"])).unwrap();
    let mut f = stair_frame(&k);
    f.category.fill(0);
    seg.segment(&mut f, None).unwrap();
    let n = k.pixels();
    let labelled = f.category[..n].iter().filter(|&&c| c == STAIRS).count();
    assert!(labelled > 1000, "{labelled} stair pixels");
    let (stairs, sink) = map(&f, &k);
    assert!(stairs > 10 && sink == 0, "stairs {stairs}, sink {sink}");
    // a class map that calls the red class "sink" (the anchor's mistake, made explicit) puts
    // nothing into the stair channel
    let mut seg = OnnxSegmenter::load(&cfg(["sink", "void", "floor", "wall"])).unwrap();
    seg.segment(&mut f, None).unwrap();
    let (stairs, sink) = map(&f, &k);
    assert!(stairs == 0 && sink > 0, "stairs {stairs}, sink {sink}");
}
