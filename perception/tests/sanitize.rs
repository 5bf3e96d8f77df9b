//! Bad input from a source is repaired or dropped, counted, and never a panic.

use mfnp_perception::frame_box::zeroed_frame;
use mfnp_perception::sanitize::{Drop, SanitizeStats, Sanitizer};
use mfnp_shared::msg::{CameraFrame, FrameHeader, FRAME_MAX_PIXELS};

const SIZE: (u32, u32) = (64, 48);

fn frame(stamp_ns: u64) -> Box<CameraFrame> {
    let mut f = zeroed_frame();
    f.header = FrameHeader {
        seq: 1,
        stamp_ns,
        width: SIZE.0,
        height: SIZE.1,
        ..FrameHeader::default()
    };
    let n = f.pixels();
    f.depth[..n].fill(2.0);
    f
}

#[test]
fn nan_inf_and_negative_depth_become_no_reading() {
    let mut s = Sanitizer::default();
    let mut f = frame(10);
    let bad = [
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        -0.5,
        -f32::MIN_POSITIVE,
    ];
    for (i, &d) in bad.iter().enumerate() {
        f.depth[i * 100] = d;
    }
    f.depth[7] = 0.0; // already "no reading": fine, not counted
    f.depth[8] = f32::MAX; // finite, kept
                           // the tail past width * height is not part of the frame and is not looked at
    f.depth[FRAME_MAX_PIXELS - 1] = f32::NAN;
    assert_eq!(s.check(&mut f, SIZE), Ok(()));
    for i in 0..bad.len() {
        assert_eq!(f.depth[i * 100], 0.0, "pixel {}", i * 100);
    }
    assert_eq!((f.depth[7], f.depth[8], f.depth[9]), (0.0, f32::MAX, 2.0));
    assert!(f.depth[FRAME_MAX_PIXELS - 1].is_nan());
    assert_eq!(
        s.stats,
        SanitizeStats {
            frames_ok: 1,
            depth_pixels_fixed: bad.len() as u64,
            ..SanitizeStats::default()
        }
    );
}

#[test]
fn wrong_sizes_are_dropped() {
    let mut s = Sanitizer::default();
    for (w, h) in [
        (32, 48),
        (64, 24),
        (0, 0),
        (640, 480),
        (641, 480),
        (u32::MAX, u32::MAX),
    ] {
        let mut f = frame(10);
        f.header.width = w;
        f.header.height = h;
        assert_eq!(s.check(&mut f, SIZE), Err(Drop::BadSize), "{w}x{h}");
    }
    // even when configured, a frame larger than the message's planes is refused
    let mut f = frame(10);
    (f.header.width, f.header.height) = (1280, 720);
    assert_eq!(s.check(&mut f, (1280, 720)), Err(Drop::BadSize));
    assert_eq!(s.stats.dropped_bad_size, 7);
    assert_eq!(s.stats.frames_ok, 0);
}

#[test]
fn time_going_backwards_is_dropped_and_reset_clock_allows_it() {
    let mut s = Sanitizer::default();
    assert_eq!(s.check(&mut frame(1_000), SIZE), Ok(()));
    assert_eq!(
        s.check(&mut frame(1_000), SIZE),
        Ok(()),
        "equal stamps are fine"
    );
    assert_eq!(s.check(&mut frame(999), SIZE), Err(Drop::TimeBackwards));
    // a dropped frame does not move the clock back
    assert_eq!(s.check(&mut frame(500), SIZE), Err(Drop::TimeBackwards));
    assert_eq!(s.check(&mut frame(2_000), SIZE), Ok(()));
    s.reset_clock();
    assert_eq!(
        s.check(&mut frame(5), SIZE),
        Ok(()),
        "a new episode restarts the clock"
    );
    assert_eq!(s.stats.dropped_time_backwards, 2);
    assert_eq!(s.stats.frames_ok, 4);
}

#[test]
fn non_finite_poses_are_dropped() {
    let mut s = Sanitizer::default();
    for v in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        for field in 0..5 {
            let mut f = frame(10);
            let p = &mut f.header.pose;
            *[&mut p.x, &mut p.y, &mut p.z, &mut p.yaw, &mut p.pitch][field] = v;
            assert_eq!(s.check(&mut f, SIZE), Err(Drop::BadPose));
        }
    }
    assert_eq!(s.stats.dropped_bad_pose, 15);
    // a bad-pose frame does not advance the clock either
    assert_eq!(s.check(&mut frame(10), SIZE), Ok(()));
}
