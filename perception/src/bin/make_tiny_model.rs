//! Writes the tiny fixed-weight segmentation model (`mfnp_perception::segment::tiny_model`) as an
//! ONNX file: `make_tiny_model [PATH]`, default `perception/testdata/tiny_seg.onnx`.

use std::process::ExitCode;

use mfnp_perception::segment::tiny_model;

fn main() -> ExitCode {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/testdata/tiny_seg.onnx").to_string()
    });
    let bytes = tiny_model::model_bytes();
    match std::fs::write(&path, &bytes) {
        Ok(()) => {
            println!(
                "wrote {path}: {} bytes, {} classes ({})",
                bytes.len(),
                tiny_model::CLASSES,
                tiny_model::CLASS_MEANING.join(", ")
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("{path}: {e}");
            ExitCode::FAILURE
        }
    }
}
