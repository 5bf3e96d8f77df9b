//! A tiny segmentation model with fixed, hand-chosen weights, built as an ONNX `ModelProto` in
//! code: it exercises the real loading and inference path without shipping a trained network.
//! `cargo run --release -p mfnp-perception --bin make_tiny_model` writes it to
//! `perception/testdata/tiny_seg.onnx` (a test checks that file matches this code).
//!
//! The graph is one 3x3 convolution (pads 1) from the RGB input `[1, 3, H, W]` to 4 class logits
//! `[1, 4, H, W]`, H and W symbolic. Each class's kernel is a 3x3 box average of a colour
//! contrast: with inputs in 0..1 (`mean = 0`, `std = 1`)
//!
//! | class | logit | wins for |
//! |---|---|---|
//! | 0 | `4 (2R - G - B)` | red-dominant pixels |
//! | 1 | `4 (2G - R - B)` | green-dominant pixels |
//! | 2 | `4 (2B - R - G)` | blue-dominant pixels |
//! | 3 | `3` (bias only) | grey, black, white |
//!
//! A saturated colour scores 8 against 3: softmax confidence 0.993 (253/255); a grey pixel
//! scores 0 against 3: class 3 at 0.87.

use prost::Message;
use tract_onnx::pb;

/// Number of classes the tiny model outputs.
pub const CLASSES: usize = 4;
/// What each class stands for.
pub const CLASS_MEANING: [&str; CLASSES] = ["red", "green", "blue", "neutral"];
/// Input and output names.
pub const INPUT: &str = "rgb";
pub const OUTPUT: &str = "logits";
/// Multiply-accumulates per output pixel: 4 classes x 3 channels x 3 x 3 taps.
pub const MACS_PER_PIXEL: usize = CLASSES * 3 * 9;

/// The colour contrast per class (rows) and input channel (columns), and the biases.
const CONTRAST: [[f32; 3]; CLASSES] = [
    [8.0, -4.0, -4.0],
    [-4.0, 8.0, -4.0],
    [-4.0, -4.0, 8.0],
    [0.0, 0.0, 0.0],
];
const BIAS: [f32; CLASSES] = [0.0, 0.0, 0.0, 3.0];

fn float_tensor(name: &str, dims: &[i64], data: Vec<f32>) -> pb::TensorProto {
    pb::TensorProto {
        name: name.into(),
        dims: dims.to_vec(),
        data_type: pb::tensor_proto::DataType::Float as i32,
        float_data: data,
        ..Default::default()
    }
}

fn ints(name: &str, v: &[i64]) -> pb::AttributeProto {
    pb::AttributeProto {
        name: name.into(),
        r#type: pb::attribute_proto::AttributeType::Ints as i32,
        ints: v.to_vec(),
        ..Default::default()
    }
}

/// `[1, channels, "height", "width"]` float.
fn image_value(name: &str, channels: i64) -> pb::ValueInfoProto {
    use pb::tensor_shape_proto::{dimension::Value, Dimension};
    let dim = |v: Value| Dimension {
        value: Some(v),
        ..Default::default()
    };
    pb::ValueInfoProto {
        name: name.into(),
        r#type: Some(pb::TypeProto {
            value: Some(pb::type_proto::Value::TensorType(pb::type_proto::Tensor {
                elem_type: pb::tensor_proto::DataType::Float as i32,
                shape: Some(pb::TensorShapeProto {
                    dim: vec![
                        dim(Value::DimValue(1)),
                        dim(Value::DimValue(channels)),
                        dim(Value::DimParam("height".into())),
                        dim(Value::DimParam("width".into())),
                    ],
                }),
            })),
            ..Default::default()
        }),
        ..Default::default()
    }
}

/// The model as a protobuf message.
pub fn model_proto() -> pb::ModelProto {
    let mut weights = Vec::with_capacity(CLASSES * 3 * 9);
    for row in &CONTRAST {
        for &c in row {
            weights.extend(std::iter::repeat_n(c / 9.0, 9));
        }
    }
    let conv = pb::NodeProto {
        name: "classify".into(),
        op_type: "Conv".into(),
        input: vec![INPUT.into(), "W".into(), "B".into()],
        output: vec![OUTPUT.into()],
        attribute: vec![
            ints("kernel_shape", &[3, 3]),
            ints("pads", &[1, 1, 1, 1]),
            ints("strides", &[1, 1]),
        ],
        ..Default::default()
    };
    pb::ModelProto {
        ir_version: 8,
        producer_name: "mfnp-perception make_tiny_model".into(),
        opset_import: vec![pb::OperatorSetIdProto {
            domain: String::new(),
            version: 13,
        }],
        graph: Some(pb::GraphProto {
            name: "tiny_seg".into(),
            node: vec![conv],
            initializer: vec![
                float_tensor("W", &[CLASSES as i64, 3, 3, 3], weights),
                float_tensor("B", &[CLASSES as i64], BIAS.to_vec()),
            ],
            input: vec![image_value(INPUT, 3)],
            output: vec![image_value(OUTPUT, CLASSES as i64)],
            ..Default::default()
        }),
        ..Default::default()
    }
}

/// The encoded `.onnx` file (deterministic: the same bytes every time).
pub fn model_bytes() -> Vec<u8> {
    model_proto().encode_to_vec()
}

/// A heavier model of the same kind for throughput measurements: `layers` 3x3 convolutions
/// (pads 1) with `width` channels and Relu between them, then a 1x1 convolution to `classes`
/// logits. Weights are small fixed values (the output is meaningless, the cost is real).
/// Multiply-accumulates per pixel: `27 w + (layers - 1) 9 w^2 + w classes`.
pub fn conv_stack_bytes(layers: usize, width: usize, classes: usize) -> Vec<u8> {
    let layers = layers.max(1);
    let mut nodes = Vec::new();
    let mut init = Vec::new();
    let mut prev = INPUT.to_string();
    let mut cin = 3usize;
    for l in 0..layers {
        let (w, b, conv, relu) = (
            format!("w{l}"),
            format!("b{l}"),
            format!("conv{l}"),
            format!("relu{l}"),
        );
        let n = width * cin * 9;
        let data = (0..n)
            .map(|i| ((i * 7919 % 97) as f32 - 48.0) / (48.0 * n as f32).sqrt())
            .collect();
        init.push(float_tensor(&w, &[width as i64, cin as i64, 3, 3], data));
        init.push(float_tensor(&b, &[width as i64], vec![0.01; width]));
        nodes.push(pb::NodeProto {
            name: conv.clone(),
            op_type: "Conv".into(),
            input: vec![prev.clone(), w, b],
            output: vec![conv.clone()],
            attribute: vec![ints("kernel_shape", &[3, 3]), ints("pads", &[1, 1, 1, 1])],
            ..Default::default()
        });
        nodes.push(pb::NodeProto {
            name: relu.clone(),
            op_type: "Relu".into(),
            input: vec![conv],
            output: vec![relu.clone()],
            ..Default::default()
        });
        prev = relu;
        cin = width;
    }
    let n = classes * cin;
    init.push(float_tensor(
        "wh",
        &[classes as i64, cin as i64, 1, 1],
        (0..n).map(|i| ((i % 13) as f32 - 6.0) / 60.0).collect(),
    ));
    init.push(float_tensor("bh", &[classes as i64], vec![0.0; classes]));
    nodes.push(pb::NodeProto {
        name: "head".into(),
        op_type: "Conv".into(),
        input: vec![prev, "wh".into(), "bh".into()],
        output: vec![OUTPUT.into()],
        attribute: vec![ints("kernel_shape", &[1, 1])],
        ..Default::default()
    });
    pb::ModelProto {
        ir_version: 8,
        producer_name: "mfnp-perception conv_stack".into(),
        opset_import: vec![pb::OperatorSetIdProto {
            domain: String::new(),
            version: 13,
        }],
        graph: Some(pb::GraphProto {
            name: "conv_stack".into(),
            node: nodes,
            initializer: init,
            input: vec![image_value(INPUT, 3)],
            output: vec![image_value(OUTPUT, classes as i64)],
            ..Default::default()
        }),
        ..Default::default()
    }
    .encode_to_vec()
}

/// Multiply-accumulates per output pixel of `conv_stack_bytes(layers, width, classes)`.
pub fn conv_stack_macs_per_pixel(layers: usize, width: usize, classes: usize) -> usize {
    let layers = layers.max(1);
    27 * width + (layers - 1) * 9 * width * width + width * classes
}

/// A MobileNet-like stack for throughput measurements: a 3x3 stem convolution to `width`
/// channels, then `blocks` inverted residual blocks without the residual add (1x1 expansion to
/// `expand * width`, Relu, 3x3 depthwise convolution, Relu, 1x1 projection back to `width`), then
/// a 1x1 head to `classes` logits, all at the input resolution. Fixed small weights.
/// Multiply-accumulates per pixel: see [`mobile_stack_macs_per_pixel`].
pub fn mobile_stack_bytes(blocks: usize, width: usize, expand: usize, classes: usize) -> Vec<u8> {
    let hidden = width * expand;
    let mut g = Graph::default();
    let stem = g.conv("stem", INPUT, (3, width), 3, 1);
    let mut prev = g.relu(&stem);
    for b in 0..blocks {
        let e = g.conv(&format!("b{b}_expand"), &prev, (width, hidden), 1, 1);
        let e = g.relu(&e);
        let d = g.conv(&format!("b{b}_dw"), &e, (hidden, hidden), 3, hidden);
        let d = g.relu(&d);
        prev = g.conv(&format!("b{b}_project"), &d, (hidden, width), 1, 1);
    }
    g.conv(OUTPUT, &prev, (width, classes), 1, 1);
    pb::ModelProto {
        ir_version: 8,
        producer_name: "mfnp-perception mobile_stack".into(),
        opset_import: vec![pb::OperatorSetIdProto {
            domain: String::new(),
            version: 13,
        }],
        graph: Some(pb::GraphProto {
            name: "mobile_stack".into(),
            node: g.nodes,
            initializer: g.init,
            input: vec![image_value(INPUT, 3)],
            output: vec![image_value(OUTPUT, classes as i64)],
            ..Default::default()
        }),
        ..Default::default()
    }
    .encode_to_vec()
}

/// Nodes and initializers of a graph under construction.
#[derive(Default)]
struct Graph {
    nodes: Vec<pb::NodeProto>,
    init: Vec<pb::TensorProto>,
}

impl Graph {
    /// A `k x k` convolution (same padding) from `cin` to `cout` channels in `group` groups,
    /// output named `name`.
    fn conv(
        &mut self,
        name: &str,
        input: &str,
        (cin, cout): (usize, usize),
        k: usize,
        group: usize,
    ) -> String {
        let per_group = cin / group;
        let fan_in = per_group * k * k;
        let data = (0..cout * fan_in)
            .map(|i| ((i * 7919 % 97) as f32 - 48.0) / (48.0 * fan_in as f32))
            .collect();
        let (w, b) = (format!("{name}_w"), format!("{name}_b"));
        self.init.push(float_tensor(
            &w,
            &[cout as i64, per_group as i64, k as i64, k as i64],
            data,
        ));
        self.init
            .push(float_tensor(&b, &[cout as i64], vec![0.01; cout]));
        let pad = (k / 2) as i64;
        self.nodes.push(pb::NodeProto {
            name: name.into(),
            op_type: "Conv".into(),
            input: vec![input.into(), w, b],
            output: vec![name.into()],
            attribute: vec![
                ints("kernel_shape", &[k as i64, k as i64]),
                ints("pads", &[pad, pad, pad, pad]),
                pb::AttributeProto {
                    name: "group".into(),
                    r#type: pb::attribute_proto::AttributeType::Int as i32,
                    i: group as i64,
                    ..Default::default()
                },
            ],
            ..Default::default()
        });
        name.into()
    }

    fn relu(&mut self, input: &str) -> String {
        let out = format!("{input}_relu");
        self.nodes.push(pb::NodeProto {
            name: out.clone(),
            op_type: "Relu".into(),
            input: vec![input.into()],
            output: vec![out.clone()],
            ..Default::default()
        });
        out
    }
}

/// Multiply-accumulates per output pixel of `mobile_stack_bytes(blocks, width, expand, classes)`.
pub fn mobile_stack_macs_per_pixel(
    blocks: usize,
    width: usize,
    expand: usize,
    classes: usize,
) -> usize {
    let hidden = width * expand;
    27 * width + blocks * (2 * width * hidden + 9 * hidden) + width * classes
}
