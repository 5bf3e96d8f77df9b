//! A synthetic scene computed analytically (a floor, a wall ahead, a chair-labelled patch on it),
//! for wiring tests and for checking the graph without the simulator. Frames come at a fixed rate.

use mfnp_shared::camera::Intrinsics;
use mfnp_shared::category;
use mfnp_shared::msg::{CameraFrame, FrameHeader};

use crate::source::{FrameSource, Poll};

pub struct TestPattern {
    intr: Intrinsics,
    camera_height: f32,
    period_ns: u64,
    next_ns: u64,
    seq: u64,
    target: u8,
}

/// Distance of the wall in front of the camera.
const WALL_M: f32 = 3.0;

impl TestPattern {
    pub fn new(intr: Intrinsics, camera_height: f32, rate_hz: f32, target: u8) -> Self {
        Self {
            intr,
            camera_height,
            period_ns: (1e9 / rate_hz.max(0.1)) as u64,
            next_ns: 0,
            seq: 0,
            target,
        }
    }
}

impl FrameSource for TestPattern {
    fn next_frame(&mut self, now_ns: u64, frame: &mut CameraFrame) -> Result<Poll, String> {
        if now_ns < self.next_ns {
            return Ok(Poll::NotYet);
        }
        self.next_ns = now_ns.max(self.next_ns) + self.period_ns;
        self.seq += 1;
        let (w, h) = (self.intr.width, self.intr.height);
        frame.header = FrameHeader {
            seq: self.seq,
            stamp_ns: now_ns,
            width: w,
            height: h,
            hfov_rad: self.intr.hfov_rad,
            min_depth_m: self.intr.min_depth_m,
            max_depth_m: self.intr.max_depth_m,
            ..FrameHeader::default()
        };
        frame.header.episode.step = self.seq as u32;
        frame.header.episode.frame_seq = self.seq;
        frame.header.episode.target_category = self.target;
        frame.header.pose.z = self.camera_height;
        for v in 0..h {
            for u in 0..w {
                let i = (v * w + u) as usize;
                let r = self.intr.ray(u, v);
                // Camera level: y down. The floor is at camera_height below the optical centre.
                let t_floor = if r[1] > 1e-6 {
                    self.camera_height / r[1]
                } else {
                    f32::INFINITY
                };
                let (t, cat) = if t_floor < WALL_M {
                    (t_floor, category::FLOOR)
                } else {
                    let x = r[0] * WALL_M;
                    let up = -r[1] * WALL_M + self.camera_height;
                    let chair = x.abs() < 0.4 && up < 0.9;
                    (
                        WALL_M,
                        if chair {
                            category::CHAIR
                        } else {
                            category::WALL
                        },
                    )
                };
                let depth = if t <= self.intr.max_depth_m { t } else { 0.0 };
                frame.depth[i] = depth;
                frame.category[i] = cat;
                frame.confidence[i] = 255;
                let shade = (40 + cat as u32 * 9) as u8;
                frame.rgb[3 * i..3 * i + 3].copy_from_slice(&[shade, shade / 2, 255 - shade]);
            }
        }
        Ok(Poll::Frame)
    }

    fn name(&self) -> &'static str {
        "test_pattern"
    }
}
