//! The ONNX backend: a semantic-segmentation model run on the CPU by tract (pure Rust).
//!
//! Per frame: resize the RGB to the model input (bilinear at pixel centres) into an NCHW float
//! tensor normalised per channel, run the model, take per output pixel the argmax class and its
//! softmax probability, map the class through the config's class map (unmapped -> void; below
//! `min_confidence` -> void with confidence 0), and upsample nearest to the frame.

use std::path::Path;
use std::sync::Arc;
use std::time::{Duration, Instant};

use mfnp_shared::category;
use mfnp_shared::config::OnnxConfig;
use mfnp_shared::msg::CameraFrame;
use tract_onnx::prelude::*;

use super::{GroundTruth, Segmenter};

type Plan = Arc<TypedRunnableModel>;
type PlanState = TypedSimpleState;

/// Wall time of the stages of the last `segment` call.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct StageTimes {
    /// Resize + normalise into the input tensor.
    pub preprocess: Duration,
    /// The model run (tract).
    pub inference: Duration,
    /// Argmax, softmax, class map, nearest upsampling into the frame planes.
    pub postprocess: Duration,
}

pub struct OnnxSegmenter {
    state: PlanState,
    /// Keeps the plan alive (the state refers to it).
    _plan: Plan,
    in_w: usize,
    in_h: usize,
    /// Per channel: `v * scale + offset` maps a 0..=255 value to `(v / 255 - mean) / std`.
    scale: [f32; 3],
    offset: [f32; 3],
    /// Model class index -> category id.
    lut: Vec<u8>,
    num_classes: usize,
    out_w: usize,
    out_h: usize,
    apply_softmax: bool,
    min_confidence: f32,
    /// Output-resolution labels and confidences of the last frame.
    labels: Vec<u8>,
    conf: Vec<u8>,
    /// Per output pixel: best score, best class, softmax denominator.
    max_buf: Vec<f32>,
    best_buf: Vec<u16>,
    sum_buf: Vec<f32>,
    /// Resize tables for the frame size they were built for.
    tables: Option<Tables>,
    pub last: StageTimes,
}

/// Index tables for one frame size.
struct Tables {
    frame: (usize, usize),
    /// Bilinear taps along x and y for the model input: (i0, i1, weight of i1).
    in_x: Vec<(u32, u32, f32)>,
    in_y: Vec<(u32, u32, f32)>,
    /// Nearest output column / row for each frame column / row.
    out_x: Vec<u32>,
    out_y: Vec<u32>,
}

fn taps(dst: usize, src: usize) -> Vec<(u32, u32, f32)> {
    let s = src as f32 / dst as f32;
    (0..dst)
        .map(|i| {
            let x = ((i as f32 + 0.5) * s - 0.5).clamp(0.0, (src - 1) as f32);
            let x0 = x.floor() as usize;
            let x1 = (x0 + 1).min(src - 1);
            (x0 as u32, x1 as u32, x - x0 as f32)
        })
        .collect()
}

/// Scores of class `c` (class-major `[K, H, W]`).
fn class_plane(scores: &[f32], c: usize, plane: usize) -> &[f32] {
    &scores[c * plane..(c + 1) * plane]
}

/// `e^x` for `x <= 0` (a score minus the pixel's maximum), branch-free so that the softmax pass
/// vectorises: `2^t = 2^i 2^f` with `i` the nearest integer and a degree-5 polynomial for `2^f`
/// on [-0.5, 0.5]. Relative error below 1e-5, far below one step of the 0..=255 confidence.
#[inline]
fn exp_neg(x: f32) -> f32 {
    // Taylor coefficients ln(2)^k / k! of 2^f
    const C: [f32; 5] = [
        std::f32::consts::LN_2,
        0.240_226_5,
        0.055_504_11,
        0.009_618_129,
        0.001_333_356,
    ];
    /// 1.5 * 2^23: adding it rounds a float of magnitude < 2^22 to an integer in the low bits.
    const ROUND: f32 = 12_582_912.0;
    // a select, not `clamp`/`max`, so that it vectorises; x <= 0 by construction, NaN stays NaN
    let x = if x < -87.0 { -87.0 } else { x };
    let t = x * std::f32::consts::LOG2_E;
    let k = t + ROUND;
    let i = k.to_bits() as i32 - ROUND.to_bits() as i32; // round(t), no float->int cast
    let f = t - (k - ROUND); // in [-0.5, 0.5]
    let p = 1.0 + f * (C[0] + f * (C[1] + f * (C[2] + f * (C[3] + f * C[4]))));
    p * f32::from_bits(((i + 127) as u32) << 23)
}

fn nearest(dst: usize, src: usize) -> Vec<u32> {
    (0..dst)
        .map(|i| (((2 * i + 1) * src) / (2 * dst)).min(src - 1) as u32)
        .collect()
}

/// The class map as category ids, or an error naming the key of the first unknown name.
pub fn class_lut(names: &[String]) -> Result<Vec<u8>, String> {
    names
        .iter()
        .enumerate()
        .map(|(i, name)| {
            category::id_of(name).ok_or_else(|| {
                format!(
                    "perception.onnx.class_names[{i}] = {name:?}: unknown category (known: {})",
                    (0..category::NUM_IDS as u8)
                        .map(category::name)
                        .filter(|n| *n != "unknown")
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })
        })
        .collect()
}

fn build_plan(bytes: &[u8], in_w: usize, in_h: usize) -> TractResult<Plan> {
    let model = tract_onnx::onnx().model_for_read(&mut &bytes[..])?;
    if model.inputs.len() != 1 {
        return Err(TractError::msg(format!(
            "the model has {} inputs, expected 1 (the RGB image)",
            model.inputs.len()
        )));
    }
    if model.outputs.is_empty() {
        return Err(TractError::msg("the model has no output"));
    }
    model
        .with_input_fact(0, f32::fact([1, 3, in_h, in_w]).into())?
        .into_optimized()?
        .into_runnable()
}

impl OnnxSegmenter {
    /// Loads, optimises and test-runs the model `cfg.model_path`. Every failure is an `Err`
    /// naming the key and the path; a panic inside the runtime is caught and reported the same.
    pub fn load(cfg: &OnnxConfig) -> Result<Self, String> {
        let lut = class_lut(&cfg.class_names)?;
        if cfg.model_path.is_empty() {
            return Err(
                "perception.onnx.model_path is empty: set it to an ONNX segmentation model".into(),
            );
        }
        let path = Path::new(&cfg.model_path);
        let key = format!("perception.onnx.model_path = {:?}", cfg.model_path);
        let bytes =
            std::fs::read(path).map_err(|e| format!("{key}: cannot read the model: {e}"))?;
        if bytes.is_empty() {
            return Err(format!("{key}: the file is empty, not an ONNX model"));
        }
        let (in_w, in_h) = (cfg.input_width as usize, cfg.input_height as usize);
        if in_w == 0 || in_h == 0 {
            return Err("perception.onnx.input_width/input_height must be positive".into());
        }
        let plan = std::panic::catch_unwind(|| build_plan(&bytes, in_w, in_h))
            .map_err(|_| format!("{key}: the ONNX runtime panicked while loading the model"))?
            .map_err(|e| {
                format!(
                    "{key}: not a usable ONNX model for a [1, 3, {in_h}, {in_w}] float input \
                     (perception.onnx.input_width/input_height): {e:#}"
                )
            })?;
        let state = plan
            .spawn()
            .map_err(|e| format!("{key}: cannot prepare the model: {e:#}"))?;
        let mut me = Self {
            state,
            _plan: plan,
            in_w,
            in_h,
            scale: std::array::from_fn(|c| 1.0 / (255.0 * cfg.std[c])),
            offset: std::array::from_fn(|c| -cfg.mean[c] / cfg.std[c]),
            lut,
            num_classes: 0,
            out_w: 0,
            out_h: 0,
            apply_softmax: cfg.apply_softmax,
            min_confidence: cfg.min_confidence,
            labels: Vec::new(),
            conf: Vec::new(),
            max_buf: Vec::new(),
            best_buf: Vec::new(),
            sum_buf: Vec::new(),
            tables: None,
            last: StageTimes::default(),
        };
        // One run on a blank image fixes and checks the output shape.
        let input = Tensor::zero::<f32>(&[1, 3, in_h, in_w]).map_err(|e| e.to_string())?;
        let (k, oh, ow) = me
            .infer(input)
            .and_then(|out| me.decode(&out))
            .map_err(|e| format!("{key}: the model does not run: {e}"))?;
        if k < 2 {
            return Err(format!(
                "{key}: the model outputs {k} class score(s) per pixel; a segmentation model \
                 needs at least 2"
            ));
        }
        if oh == 0 || ow == 0 {
            return Err(format!(
                "{key}: the model's output is empty ({ow}x{oh} pixels)"
            ));
        }
        if me.lut.len() > k {
            return Err(format!(
                "perception.onnx.class_names has {} entries but the model {:?} outputs only {k} \
                 classes",
                me.lut.len(),
                cfg.model_path
            ));
        }
        me.lut.resize(k, category::VOID);
        (me.num_classes, me.out_h, me.out_w) = (k, oh, ow);
        Ok(me)
    }

    pub fn num_classes(&self) -> usize {
        self.num_classes
    }

    /// Model input (width, height).
    pub fn input_size(&self) -> (usize, usize) {
        (self.in_w, self.in_h)
    }

    /// Model output (width, height).
    pub fn output_size(&self) -> (usize, usize) {
        (self.out_w, self.out_h)
    }

    /// Runs the model on `input`.
    fn infer(&mut self, input: Tensor) -> Result<TVec<TValue>, String> {
        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            self.state.run(tvec!(input.into_tvalue()))
        }))
        .map_err(|_| "the ONNX runtime panicked".to_string())?
        .map_err(|e| format!("{e:#}"))
    }

    /// Argmax, confidence and class map of the model's output 0, at output resolution, into
    /// `labels` / `conf`. Returns (classes, out_h, out_w).
    fn decode(&mut self, outputs: &[TValue]) -> Result<(usize, usize, usize), String> {
        let out = outputs.first().ok_or("the model gave no output")?;
        let shape = out.shape().to_vec();
        let (k, oh, ow) = match shape[..] {
            [1, k, h, w] | [k, h, w] => (k, h, w),
            _ => {
                return Err(format!(
                    "output 0 has shape {shape:?}; expected per-class scores [1, K, H, W]"
                ))
            }
        };
        if out.datum_type() != f32::datum_type() {
            return Err(format!(
                "output 0 is {:?}; expected f32 class scores",
                out.datum_type()
            ));
        }
        let scores = out
            .try_as_plain_ram()
            .and_then(|v| v.as_slice::<f32>())
            .map_err(|e| format!("{e:#}"))?;
        let plane = oh * ow;
        if self.num_classes != 0 && (k, oh, ow) != (self.num_classes, self.out_h, self.out_w) {
            return Err(format!(
                "output shape changed to [{k}, {oh}, {ow}] from [{}, {}, {}]",
                self.num_classes, self.out_h, self.out_w
            ));
        }
        if k > u16::MAX as usize {
            return Err(format!(
                "the model outputs {k} classes; at most 65535 are supported"
            ));
        }
        self.labels.resize(plane, category::VOID);
        self.conf.resize(plane, 0);
        self.max_buf.resize(plane, 0.0);
        self.best_buf.resize(plane, 0);
        self.sum_buf.resize(plane, 0.0);
        // Plane-wise passes over the class-major scores (contiguous, vectorisable).
        let (mx, best, sum) = (
            &mut self.max_buf[..plane],
            &mut self.best_buf[..plane],
            &mut self.sum_buf[..plane],
        );
        mx.copy_from_slice(&scores[..plane]);
        best.fill(0);
        for c in 1..k {
            let cc = c as u16;
            for ((m, b), &v) in mx
                .iter_mut()
                .zip(best.iter_mut())
                .zip(class_plane(scores, c, plane))
            {
                let gt = v > *m;
                *m = if gt { v } else { *m };
                *b = if gt { cc } else { *b };
            }
        }
        if self.apply_softmax {
            sum.fill(0.0);
            for c in 0..k {
                for ((acc, &m), &v) in sum
                    .iter_mut()
                    .zip(mx.iter())
                    .zip(class_plane(scores, c, plane))
                {
                    *acc += exp_neg(v - m);
                }
            }
        }
        let (min_conf, softmax, lut) = (self.min_confidence, self.apply_softmax, &self.lut);
        let out = self.labels.iter_mut().zip(self.conf.iter_mut());
        for (p, (label, conf)) in out.enumerate() {
            let prob = if softmax { 1.0 / sum[p] } else { mx[p] };
            // NaN scores (a broken model) fail `is_finite` and are void too
            if !prob.is_finite() || prob < min_conf {
                (*label, *conf) = (category::VOID, 0);
            } else {
                *label = lut.get(best[p] as usize).copied().unwrap_or(category::VOID);
                // prob >= 0: adding 0.5 and truncating rounds (no libm call)
                *conf = (prob.min(1.0) * 255.0 + 0.5) as u8;
            }
        }
        Ok((k, oh, ow))
    }

    fn tables(&mut self, w: usize, h: usize) -> &Tables {
        if self.tables.as_ref().is_none_or(|t| t.frame != (w, h)) {
            self.tables = Some(Tables {
                frame: (w, h),
                in_x: taps(self.in_w, w),
                in_y: taps(self.in_h, h),
                out_x: nearest(w, self.out_w),
                out_y: nearest(h, self.out_h),
            });
        }
        self.tables.as_ref().expect("set above")
    }
}

impl Segmenter for OnnxSegmenter {
    fn segment(&mut self, frame: &mut CameraFrame, _: Option<&GroundTruth>) -> Result<(), String> {
        let (w, h) = (frame.header.width as usize, frame.header.height as usize);
        let n = frame.pixels();
        if w == 0 || h == 0 || w * h != n {
            return Err(format!("cannot segment a {w}x{h} frame"));
        }
        let t0 = Instant::now();
        let (in_w, in_h) = (self.in_w, self.in_h);
        let (scale, offset) = (self.scale, self.offset);
        let mut input = Tensor::zero::<f32>(&[1, 3, in_h, in_w]).map_err(|e| e.to_string())?;
        {
            let tables = self.tables(w, h);
            let mut view = input.try_as_plain_ram_mut().map_err(|e| e.to_string())?;
            let data = view.as_slice_mut::<f32>().map_err(|e| e.to_string())?;
            let rgb = &frame.rgb[..3 * n];
            let plane = in_w * in_h;
            let (r, rest) = data.split_at_mut(plane);
            let (g, b) = rest.split_at_mut(plane);
            if (in_w, in_h) == (w, h) {
                for (i, px) in rgb.chunks_exact(3).enumerate() {
                    r[i] = px[0] as f32 * scale[0] + offset[0];
                    g[i] = px[1] as f32 * scale[1] + offset[1];
                    b[i] = px[2] as f32 * scale[2] + offset[2];
                }
            } else {
                for (y, &(y0, y1, fy)) in tables.in_y.iter().enumerate() {
                    let row0 = &rgb[3 * y0 as usize * w..3 * (y0 as usize + 1) * w];
                    let row1 = &rgb[3 * y1 as usize * w..3 * (y1 as usize + 1) * w];
                    for (x, &(x0, x1, fx)) in tables.in_x.iter().enumerate() {
                        let (a, c) = (3 * x0 as usize, 3 * x1 as usize);
                        let o = y * in_w + x;
                        let mut v = [0.0f32; 3];
                        for (ch, v) in v.iter_mut().enumerate() {
                            let top = row0[a + ch] as f32 * (1.0 - fx) + row0[c + ch] as f32 * fx;
                            let bot = row1[a + ch] as f32 * (1.0 - fx) + row1[c + ch] as f32 * fx;
                            *v = (top * (1.0 - fy) + bot * fy) * scale[ch] + offset[ch];
                        }
                        (r[o], g[o], b[o]) = (v[0], v[1], v[2]);
                    }
                }
            }
        }
        let t1 = Instant::now();
        let outputs = self.infer(input)?;
        let t2 = Instant::now();
        self.decode(&outputs)?;
        let tables = self.tables.as_ref().expect("built above");
        let ow = self.out_w;
        let mut prev = None;
        for (v, &sy) in tables.out_y.iter().enumerate() {
            let dst = v * w;
            if prev == Some(sy) {
                // the same output row as the frame row above: copy it
                frame.category.copy_within(dst - w..dst, dst);
                frame.confidence.copy_within(dst - w..dst, dst);
                continue;
            }
            prev = Some(sy);
            let src = sy as usize * ow;
            let (labels, conf) = (&self.labels[src..src + ow], &self.conf[src..src + ow]);
            let cat_row = &mut frame.category[dst..dst + w];
            let conf_row = &mut frame.confidence[dst..dst + w];
            for ((c, q), &sx) in cat_row.iter_mut().zip(conf_row).zip(&tables.out_x) {
                *c = labels[sx as usize];
                *q = conf[sx as usize];
            }
        }
        self.last = StageTimes {
            preprocess: t1 - t0,
            inference: t2 - t1,
            postprocess: t2.elapsed(),
        };
        Ok(())
    }

    fn name(&self) -> &'static str {
        "onnx"
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_neg_is_accurate_on_the_softmax_range() {
        let mut worst = 0.0f32;
        for i in 0..=200_000 {
            let x = -(i as f32) * 80.0 / 200_000.0;
            let (got, want) = (exp_neg(x), x.exp());
            worst = worst.max(((got - want) / want).abs());
        }
        assert!(worst < 1e-5, "worst relative error {worst}");
        assert_eq!(exp_neg(0.0), 1.0);
        assert!(exp_neg(-1e9) >= 0.0 && exp_neg(-1e9) < 1e-37);
        // NaN propagates: the pixel's softmax sum is NaN and the pixel becomes void
        assert!(exp_neg(f32::NAN).is_nan());
    }

    #[test]
    fn resize_tables_stay_in_range() {
        for (dst, src) in [(160, 640), (640, 160), (7, 3), (3, 7), (1, 1), (640, 640)] {
            for (x0, x1, f) in taps(dst, src) {
                assert!(x0 <= x1 && (x1 as usize) < src && (0.0..=1.0).contains(&f));
            }
            assert!(nearest(dst, src).iter().all(|&x| (x as usize) < src));
        }
        assert_eq!(nearest(640, 160)[..8], [0, 0, 0, 0, 1, 1, 1, 1]);
        assert_eq!(
            taps(4, 4),
            vec![(0, 1, 0.0), (1, 2, 0.0), (2, 3, 0.0), (3, 3, 0.0)]
        );
    }
}
