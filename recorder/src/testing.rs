//! Synthetic recordings for tests (no graph needed): frames of a simple scene at 10 Hz, each
//! followed by a robot state.

use std::collections::BTreeMap;
use std::path::Path;

use mfnp_shared::config::RecordConfig;
use mfnp_shared::msg::{CameraFrame, RobotState, FRAME_FLAG_EPISODE_START};

use crate::raw::{self, Kind};
use crate::recording::{Recording, WriteError};

/// Writes `frames` 640x480 frames (floor below, a wall ahead, the camera turning a little each
/// frame) with a robot state after each; returns the number of frames.
pub fn write_test_recording(path: &Path, frames: u64) -> Result<u64, String> {
    let cfg = RecordConfig {
        path: path.display().to_string(),
        overwrite: true,
        ..RecordConfig::default()
    };
    let mut rec = Recording::create(path, &cfg, BTreeMap::new())?;
    let mut frame: Box<CameraFrame> = crate::process::zeroed_box();
    let mut scratch: Box<CameraFrame> = crate::process::zeroed_box();
    let fail = |e: WriteError| match e {
        WriteError::Fatal(s) | WriteError::BadMessage(s) => s,
    };
    let (w, h) = (640u32, 480u32);
    let t0 = 1_000_000_000u64;
    let mut buf = Vec::new();
    for k in 1..=frames {
        let stamp = t0 + k * 100_000_000;
        let f = &mut *frame;
        f.header.seq = k;
        f.header.stamp_ns = stamp;
        f.header.episode.episode_id = 1;
        f.header.episode.step = (k - 1) as u32;
        f.header.episode.frame_seq = k;
        f.header.width = w;
        f.header.height = h;
        f.header.hfov_rad = 79f32.to_radians();
        f.header.min_depth_m = 0.5;
        f.header.max_depth_m = 5.0;
        f.header.pose.z = 0.88;
        f.header.pose.yaw = 0.05 * k as f32;
        f.header.flags = if k == 1 { FRAME_FLAG_EPISODE_START } else { 0 };
        for v in 0..h as usize {
            for u in 0..w as usize {
                let i = v * w as usize + u;
                let floor = v > h as usize / 2;
                f.depth[i] = if floor {
                    0.88 * 240.0 / (v as f32 - 239.5) * 1.2
                } else {
                    3.0
                };
                f.category[i] = if floor { 1 } else { 2 };
                f.confidence[i] = 255;
                f.rgb[3 * i..3 * i + 3].copy_from_slice(&[
                    (u % 256) as u8,
                    (v % 256) as u8,
                    k as u8,
                ]);
            }
        }
        buf.clear();
        raw::encode_frame(f, &mut buf);
        rec.write(Kind::Frame, stamp + 1000, &buf, &mut scratch)
            .map_err(fail)?;
        let state = RobotState {
            seq: k,
            stamp_ns: stamp,
            ..RobotState::default()
        };
        rec.write(
            Kind::RobotState,
            stamp + 2000,
            raw::bytes_of(&state),
            &mut scratch,
        )
        .map_err(fail)?;
    }
    rec.finish()?;
    Ok(frames)
}
