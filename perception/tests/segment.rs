//! The segmentation backends end to end: the real ONNX loading and inference path on the tiny
//! fixed-weight model the repo generates, the class map, startup errors, backend selection, and
//! the ground-truth backend with its noise.

use std::path::PathBuf;

use mfnp_perception::frame_box::zeroed_frame;
use mfnp_perception::segment::{
    self, tiny_model, GroundTruth, GroundTruthSegmenter, OnnxSegmenter, Segmenter,
};
use mfnp_shared::category as cat;
use mfnp_shared::config::{
    Config, OnnxConfig, PerceptionConfig, SegmentationKind, SegmentationNoise,
};
use mfnp_shared::msg::{CameraFrame, FrameHeader};

/// A fresh directory per test under the system temp dir.
fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mfnp_seg_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Writes the tiny model into a temp dir and returns its path.
fn tiny_model_file(name: &str) -> String {
    let p = temp_dir(name).join("tiny_seg.onnx");
    std::fs::write(&p, tiny_model::model_bytes()).unwrap();
    p.to_str().unwrap().to_string()
}

fn onnx_cfg(path: &str, classes: &[&str]) -> OnnxConfig {
    OnnxConfig {
        model_path: path.into(),
        class_names: classes.iter().map(|s| s.to_string()).collect(),
        // the tiny model's weights are chosen for inputs in 0..1
        mean: [0.0; 3],
        std: [1.0; 3],
        ..OnnxConfig::default()
    }
}

const RED: [u8; 3] = [220, 20, 30];
const GREEN: [u8; 3] = [10, 230, 40];
const BLUE: [u8; 3] = [25, 15, 240];
const GREY: [u8; 3] = [128, 128, 128];

/// Four vertical bands (red, green, blue, grey) of equal width over the whole frame.
fn banded_frame(w: u32, h: u32) -> Box<CameraFrame> {
    let mut f = zeroed_frame();
    f.header = FrameHeader {
        seq: 1,
        stamp_ns: 1,
        width: w,
        height: h,
        ..FrameHeader::default()
    };
    for v in 0..h as usize {
        for u in 0..w as usize {
            let i = v * w as usize + u;
            let band = [RED, GREEN, BLUE, GREY][u * 4 / w as usize];
            f.rgb[3 * i..3 * i + 3].copy_from_slice(&band);
            f.category[i] = 77; // garbage the backend must overwrite
        }
    }
    f
}

/// Category and confidence at the centre row of band `b` (away from band edges).
fn band_centre(f: &CameraFrame, b: usize) -> (u8, u8) {
    let (w, h) = (f.header.width as usize, f.header.height as usize);
    let i = (h / 2) * w + (2 * b + 1) * w / 8;
    (f.category[i], f.confidence[i])
}

#[test]
fn coloured_regions_yield_the_mapped_categories() {
    let path = tiny_model_file("regions");
    let mut seg =
        OnnxSegmenter::load(&onnx_cfg(&path, &["bed", "plant", "floor", "wall"])).unwrap();
    assert_eq!(seg.num_classes(), tiny_model::CLASSES);
    assert_eq!(seg.input_size(), (160, 120));
    assert_eq!(seg.output_size(), (160, 120));
    let mut f = banded_frame(640, 480);
    seg.segment(&mut f, None).unwrap();
    let expect = [cat::BED, cat::PLANT, cat::FLOOR, cat::WALL];
    for (b, &want) in expect.iter().enumerate() {
        let (c, q) = band_centre(&f, b);
        assert_eq!(c, want, "band {b}");
        // saturated colours: ~0.99; grey: the neutral class at ~0.87
        assert!(
            q >= if b < 3 { 240 } else { 200 },
            "band {b}: confidence {q}"
        );
    }
    // every pixel of the frame was written; well inside each band the label is uniform
    let n = f.pixels();
    assert!(f.category[..n].iter().all(|&c| c != 77));
    for v in 0..480usize {
        for u in 0..640usize {
            let b = u * 4 / 640;
            let edge = (u % 160).min(160 - u % 160);
            if edge > 12 {
                assert_eq!(f.category[v * 640 + u], expect[b], "pixel ({u}, {v})");
            }
        }
    }
    let t = seg.last;
    assert!(t.inference > std::time::Duration::ZERO);
}

#[test]
fn unmapped_classes_and_low_confidence_are_void() {
    let path = tiny_model_file("void");
    // only classes 0 and 1 mapped: blue and grey pixels are void
    let mut seg = OnnxSegmenter::load(&onnx_cfg(&path, &["chair", "sofa"])).unwrap();
    let mut f = banded_frame(640, 480);
    seg.segment(&mut f, None).unwrap();
    assert_eq!(band_centre(&f, 0).0, cat::CHAIR);
    assert_eq!(band_centre(&f, 1).0, cat::SOFA);
    assert_eq!(band_centre(&f, 2).0, cat::VOID);
    assert_eq!(band_centre(&f, 3).0, cat::VOID);
    // "void" in the class map is void too; min_confidence voids the unsure grey band
    let mut cfg = onnx_cfg(&path, &["void", "sofa", "floor", "wall"]);
    cfg.min_confidence = 0.95;
    let mut seg = OnnxSegmenter::load(&cfg).unwrap();
    seg.segment(&mut f, None).unwrap();
    assert_eq!(band_centre(&f, 0), (cat::VOID, band_centre(&f, 0).1));
    assert_eq!(band_centre(&f, 1).0, cat::SOFA);
    assert_eq!(band_centre(&f, 2).0, cat::FLOOR);
    assert_eq!(band_centre(&f, 3), (cat::VOID, 0), "grey is below 0.95");
}

#[test]
fn any_model_input_and_frame_size_work() {
    let path = tiny_model_file("sizes");
    for ((iw, ih), (fw, fh)) in [
        ((640, 480), (640, 480)),
        ((97, 61), (320, 240)),
        ((8, 8), (64, 48)),
    ] {
        let mut cfg = onnx_cfg(&path, &["bed", "plant", "floor", "wall"]);
        (cfg.input_width, cfg.input_height) = (iw, ih);
        let mut seg = OnnxSegmenter::load(&cfg).unwrap();
        assert_eq!(seg.output_size(), (iw as usize, ih as usize));
        let mut f = banded_frame(fw, fh);
        seg.segment(&mut f, None).unwrap();
        if iw >= 64 {
            for (b, want) in [cat::BED, cat::PLANT, cat::FLOOR, cat::WALL]
                .into_iter()
                .enumerate()
            {
                assert_eq!(
                    band_centre(&f, b).0,
                    want,
                    "input {iw}x{ih}, frame {fw}x{fh}"
                );
            }
        }
    }
}

#[test]
fn imagenet_normalisation_still_separates_saturated_colours() {
    let path = tiny_model_file("imagenet");
    let mut cfg = onnx_cfg(&path, &["bed", "plant", "floor", "wall"]);
    cfg.mean = OnnxConfig::default().mean;
    cfg.std = OnnxConfig::default().std;
    let mut seg = OnnxSegmenter::load(&cfg).unwrap();
    let mut f = banded_frame(640, 480);
    seg.segment(&mut f, None).unwrap();
    for (b, want) in [cat::BED, cat::PLANT, cat::FLOOR].into_iter().enumerate() {
        assert_eq!(band_centre(&f, b).0, want);
    }
}

#[test]
fn the_committed_tiny_model_matches_the_generator() {
    let committed = concat!(env!("CARGO_MANIFEST_DIR"), "/testdata/tiny_seg.onnx");
    let bytes = std::fs::read(committed).expect("perception/testdata/tiny_seg.onnx");
    assert_eq!(
        bytes,
        tiny_model::model_bytes(),
        "regenerate with `cargo run --release -p mfnp-perception --bin make_tiny_model`"
    );
    assert!(bytes.len() < 4096, "a few KB: {}", bytes.len());
    // and it loads from the repository path
    let mut seg = OnnxSegmenter::load(&onnx_cfg(committed, &["bed"])).unwrap();
    let mut f = banded_frame(160, 120);
    seg.segment(&mut f, None).unwrap();
    assert_eq!(band_centre(&f, 0).0, cat::BED);
}

fn load_err(cfg: &OnnxConfig) -> String {
    match OnnxSegmenter::load(cfg) {
        Ok(_) => panic!("loaded {:?}", cfg.model_path),
        Err(e) => e,
    }
}

#[test]
fn a_missing_model_is_a_clear_error() {
    let path = temp_dir("missing").join("no_such_model.onnx");
    let path = path.to_str().unwrap();
    let e = load_err(&onnx_cfg(path, &["bed"]));
    assert!(
        e.contains("perception.onnx.model_path") && e.contains(path),
        "{e}"
    );
    assert!(e.contains("cannot read"), "{e}");
    let e = load_err(&onnx_cfg("", &["bed"]));
    assert!(e.contains("perception.onnx.model_path is empty"), "{e}");
}

#[test]
fn corrupt_models_are_clear_errors() {
    let dir = temp_dir("corrupt");
    let good = tiny_model::model_bytes();
    let mut x = 0x2545_F491_4F6C_DD1Du64;
    let random: Vec<u8> = (0..4096)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 24) as u8
        })
        .collect();
    let mut flipped = good.clone();
    for b in flipped.iter_mut().skip(20).step_by(7) {
        *b ^= 0xA5;
    }
    let cases: [(&str, Vec<u8>); 5] = [
        ("empty", Vec::new()),
        ("random", random),
        ("truncated_half", good[..good.len() / 2].to_vec()),
        ("truncated_last_byte", good[..good.len() - 1].to_vec()),
        ("bit_flipped", flipped),
    ];
    for (name, bytes) in cases {
        let p = dir.join(format!("{name}.onnx"));
        std::fs::write(&p, &bytes).unwrap();
        let p = p.to_str().unwrap();
        let e = load_err(&onnx_cfg(p, &["bed"]));
        assert!(
            e.contains("perception.onnx.model_path") && e.contains(p),
            "{name}: {e}"
        );
        assert!(!e.contains("panicked"), "{name}: {e}");
    }
    // a valid ONNX file that is not a segmentation model: one class score per pixel
    let p = dir.join("one_class.onnx");
    std::fs::write(&p, tiny_model::conv_stack_bytes(1, 4, 1)).unwrap();
    let e = load_err(&onnx_cfg(p.to_str().unwrap(), &["bed"]));
    assert!(e.contains("at least 2"), "{e}");
}

#[test]
fn the_class_map_is_checked() {
    let path = tiny_model_file("classmap");
    // an unknown category: the loader names the key and index
    let e = load_err(&onnx_cfg(&path, &["bed", "sofa_bed"]));
    assert!(
        e.contains("perception.onnx.class_names[1]") && e.contains("sofa_bed"),
        "{e}"
    );
    // more names than the model has classes
    let e = load_err(&onnx_cfg(&path, &["bed", "sofa", "floor", "wall", "chair"]));
    assert!(e.contains("5 entries") && e.contains("only 4"), "{e}");
    // and config validation rejects the unknown name before anything is loaded
    let text = format!(
        "[perception]\nsegmentation = \"onnx\"\n[perception.onnx]\nmodel_path = {path:?}\n\
         class_names = [\"bed\", \"sofa_bed\"]\n"
    );
    let e = Config::parse(&text, "test").unwrap_err().to_string();
    assert!(
        e.contains("perception.onnx.class_names[1]") && e.contains("sofa_bed"),
        "{e}"
    );
    // onnx without a model path or class map is a config error
    let e = Config::parse("[perception]\nsegmentation = \"onnx\"\n", "test")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("perception.onnx.model_path") && e.contains("perception.onnx.class_names"),
        "{e}"
    );
    // bad normalisation values too
    let e = Config::parse(
        "[perception.onnx]\nstd = [0.2, 0.0, 0.2]\nmin_confidence = 2.0\n",
        "t",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("perception.onnx.std[1]") && e.contains("perception.onnx.min_confidence"),
        "{e}"
    );
    // a valid onnx config parses
    let text = format!(
        "[perception]\nsegmentation = \"onnx\"\n[perception.onnx]\nmodel_path = {path:?}\n\
         class_names = [\"stairs\", \"sink\", \"floor\", \"void\"]\nmean = [0.0, 0.0, 0.0]\n\
         std = [1.0, 1.0, 1.0]\nmin_confidence = 0.5\n"
    );
    let cfg = Config::parse(&text, "test").unwrap();
    assert_eq!(cfg.perception.segmentation, SegmentationKind::Onnx);
    assert_eq!(
        segment::from_config(&cfg.perception).unwrap().name(),
        "onnx"
    );
}

#[test]
fn the_backend_is_selected_from_config() {
    let gt = segment::from_config(&PerceptionConfig::default()).unwrap();
    assert_eq!(gt.name(), "ground_truth");
    let cfg = PerceptionConfig {
        segmentation: SegmentationKind::Onnx,
        onnx: onnx_cfg(
            &tiny_model_file("select"),
            &["bed", "plant", "floor", "wall"],
        ),
        ..PerceptionConfig::default()
    };
    let mut s = segment::from_config(&cfg).unwrap();
    assert_eq!(s.name(), "onnx");
    // the model's labels replace what the source wrote, ground truth or not
    let mut f = banded_frame(640, 480);
    let instance = vec![0u16; 640 * 480];
    s.segment(
        &mut f,
        Some(&GroundTruth {
            instance: &instance,
        }),
    )
    .unwrap();
    assert_eq!(band_centre(&f, 0).0, cat::BED);
    let bad = PerceptionConfig {
        segmentation: SegmentationKind::Onnx,
        onnx: onnx_cfg("/nonexistent/model.onnx", &["bed"]),
        ..PerceptionConfig::default()
    };
    let e = segment::from_config(&bad).err().expect("missing model");
    assert!(e.contains("/nonexistent/model.onnx"), "{e}");
}

#[test]
fn the_process_refuses_to_start_with_a_bad_model() {
    let dir = temp_dir("process");
    let cfg = dir.join("bad_model.toml");
    let model = dir.join("garbage.onnx");
    std::fs::write(&model, b"this is not an onnx model").unwrap();
    std::fs::write(
        &cfg,
        format!(
            "[graph]\nmode = \"realtime\"\nprefix = \"mfnp_segtest_{}_\"\n[perception]\n\
             source = \"test_pattern\"\nsegmentation = \"onnx\"\n[perception.onnx]\n\
             model_path = {:?}\nclass_names = [\"bed\"]\n",
            std::process::id(),
            model.to_str().unwrap()
        ),
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_perception"))
        .arg("--config")
        .arg(&cfg)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!out.status.success(), "{text}");
    assert!(
        text.contains("perception.onnx.model_path") && text.contains("garbage.onnx"),
        "{text}"
    );
    assert!(!text.contains("panicked"), "{text}");
}

fn gt_frame() -> (Box<CameraFrame>, Vec<u16>) {
    let (w, h) = (64u32, 48u32);
    let mut f = zeroed_frame();
    f.header = FrameHeader {
        seq: 5,
        width: w,
        height: h,
        ..FrameHeader::default()
    };
    let n = (w * h) as usize;
    // 12 objects of 256 pixels each, alternating chair and sofa
    let instance: Vec<u16> = (0..n).map(|i| (i / 256) as u16 + 1).collect();
    for (i, &id) in instance.iter().enumerate() {
        f.category[i] = if id % 2 == 1 { cat::CHAIR } else { cat::SOFA };
    }
    f.confidence[..n].fill(9);
    (f, instance)
}

#[test]
fn ground_truth_backend_keeps_labels_and_applies_seeded_noise() {
    // without noise: labels kept, confidence 255
    let (mut f, instance) = gt_frame();
    let labels: Vec<u8> = f.category[..f.pixels()].to_vec();
    let mut clean = GroundTruthSegmenter::new(&SegmentationNoise::default());
    clean
        .segment(
            &mut f,
            Some(&GroundTruth {
                instance: &instance,
            }),
        )
        .unwrap();
    assert_eq!(&f.category[..f.pixels()], &labels[..]);
    assert!(f.confidence[..f.pixels()].iter().all(|&c| c == 255));
    // without ground truth (a test pattern, a recording): untouched
    let (mut f, _) = gt_frame();
    clean.segment(&mut f, None).unwrap();
    assert!(f.confidence[..f.pixels()].iter().all(|&c| c == 9));
    // with noise: whole instances change, the same way for the same seed and frame
    let noise = SegmentationNoise {
        enabled: true,
        miss_rate: 0.5,
        confusion_rate: 0.5,
        ..SegmentationNoise::default()
    };
    let run = || {
        let (mut f, instance) = gt_frame();
        GroundTruthSegmenter::new(&noise)
            .segment(
                &mut f,
                Some(&GroundTruth {
                    instance: &instance,
                }),
            )
            .unwrap();
        (
            f.category[..f.pixels()].to_vec(),
            f.confidence[..f.pixels()].to_vec(),
        )
    };
    let (a, qa) = run();
    assert_eq!((a.clone(), qa.clone()), run());
    assert_ne!(a, labels, "some instance was missed or confused");
    for k in 0..12 {
        let obj = &a[k * 256..(k + 1) * 256];
        assert!(
            obj.iter().all(|&c| c == obj[0]),
            "instance {k} changed as a whole"
        );
        if obj[0] == cat::VOID {
            assert!(qa[k * 256..(k + 1) * 256].iter().all(|&q| q == 0));
        }
    }
    // too few instance ids for the frame is an error, not a panic
    let (mut f, instance) = gt_frame();
    let e = GroundTruthSegmenter::new(&noise)
        .segment(
            &mut f,
            Some(&GroundTruth {
                instance: &instance[..10],
            }),
        )
        .unwrap_err();
    assert!(e.contains("instance"), "{e}");
}
