//! Render benchmark: median and p99 frame time per resolution and pitch, one core.

use mfnp_shared::camera::{Intrinsics, DEFAULT_HFOV_DEG};
use mfnp_sim::render::{FrameBuf, Renderer};
use mfnp_sim::rng::Rng;
use mfnp_sim::World;
use std::time::Instant;

fn main() {
    let frames: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(200);
    let world = World::generate(100_000);
    // Random navigable poses on every floor.
    let mut rng = Rng::new(1);
    let nav = &world.nav;
    let mut poses = Vec::new();
    while poses.len() < frames {
        let n = rng.index(nav.nav.len());
        if nav.nav[n] {
            let c = nav.center(n);
            let s = nav
                .place(
                    c[0],
                    c[1],
                    c[2],
                    rng.range_f32(-std::f32::consts::PI, std::f32::consts::PI),
                )
                .expect("navigable");
            poses.push(s);
        }
    }
    println!(
        "building seed 100000: {} floors, {} frames per case",
        world.building.floors.len(),
        frames
    );
    for (w, h) in [(640u32, 480u32), (320, 240), (160, 120)] {
        let intr = Intrinsics::new(w, h, DEFAULT_HFOV_DEG);
        let mut r = Renderer::new(intr).expect("intrinsics");
        let mut fb = FrameBuf::new(&intr);
        for pitch_deg in [0.0f32, -30.0, 30.0] {
            let mut times = Vec::with_capacity(frames);
            for s in &poses {
                let mut p = s.camera_pose();
                p.pitch = pitch_deg.to_radians();
                let t = Instant::now();
                r.render(&world.scene, &p, &mut fb.as_mut())
                    .expect("render");
                times.push(t.elapsed().as_secs_f64() * 1e3);
            }
            times.sort_by(|a, b| a.total_cmp(b));
            let med = times[times.len() / 2];
            let p99 = times[(times.len() * 99 / 100).min(times.len() - 1)];
            println!("{w}x{h} pitch {pitch_deg:+4.0} deg: median {med:6.2} ms  p99 {p99:6.2} ms");
        }
    }
}
