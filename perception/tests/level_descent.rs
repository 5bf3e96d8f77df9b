//! The Go1's camera is level and its frames come at 10 Hz, so a walk down a flight gives the
//! mapper many frames a few centimetres of height apart, none of them showing the steps under
//! the dog. Lockstep (0.25 m a step, the camera tilted down) hides rules that only hold for big
//! steps: in real time the dog walked down the flight of val-mini 00026 and found the floor
//! below it walled off (the slab of the floor above, seen over the lower room, was mapped as an
//! obstacle with the band lifted for a climb) and the new floor's height stuck mid-flight.

use mfnp_mapper::process::params_from_config;
use mfnp_mapper::{Frame, Mapper};
use mfnp_shared::config::Config;
use mfnp_sim::{AgentState, FrameBuf, Renderer, World};

/// val-mini 00026's building: one straight flight from the head at (8.55, y) on the floor at
/// z 2.79 west to its foot near x 3.85 on the floor at z 0, a room west of the foot.
const SEED: u64 = 200_008;
/// Open floor of the lower room west of the foot (x, y ranges), checked against the world.
const ROOM: ([f32; 2], [f32; 2]) = ([2.8, 3.6], [0.3, 1.3]);

struct Walk {
    world: World,
    mapper: Mapper,
    renderer: Renderer,
    frame: FrameBuf,
    confidence: Vec<u8>,
    intrinsics: mfnp_shared::camera::Intrinsics,
    agent: AgentState,
    frames: u32,
}

impl Walk {
    fn new() -> Self {
        let cfg = Config::default();
        let k = cfg.camera.intrinsics();
        let world = World::generate(SEED);
        // North of the head on the floor above, facing south (as the dog came to it).
        let agent = world
            .nav
            .place(8.9, 2.6, 3.0, -std::f32::consts::FRAC_PI_2)
            .expect("the floor above");
        assert!(!world.nav.on_stairs(&agent) && agent.z > 2.5);
        Self {
            mapper: Mapper::new(params_from_config(&cfg)).unwrap(),
            renderer: Renderer::new(k).unwrap(),
            frame: FrameBuf::new(&k),
            confidence: vec![255; k.pixels()],
            intrinsics: k,
            world,
            agent,
            frames: 0,
        }
    }

    /// One 10 Hz frame, then `vx` m/s (forward, level camera) for its 0.1 s.
    fn frame(&mut self, vx: f32) {
        self.frame_turning(vx, 0.0);
    }

    fn frame_turning(&mut self, vx: f32, yaw_rate: f32) {
        self.frames += 1;
        assert!(self.frames < 2000, "stuck at {:?}", self.agent);
        let pose = self.agent.camera_pose();
        self.renderer
            .render(&self.world.scene, &pose, &mut self.frame.as_mut())
            .unwrap();
        let f = Frame {
            depth_m: &self.frame.depth,
            category: &self.frame.category,
            confidence: &self.confidence,
            intrinsics: self.intrinsics,
        };
        self.mapper.update(&f, &pose).unwrap();
        self.world
            .nav
            .integrate(&mut self.agent, vx, 0.0, yaw_rate, 0.1)
            .unwrap();
    }

    /// Share of the room's cells the current floor's map marks as obstacle.
    fn room_obstacle_share(&self) -> f32 {
        let m = &self.mapper;
        let f = m.floor(m.current_floor().unwrap()).unwrap();
        let (mut cells, mut marked) = (0, 0);
        let mut x = ROOM.0[0];
        while x < ROOM.0[1] {
            let mut y = ROOM.1[0];
            while y < ROOM.1[1] {
                assert_eq!(self.world.nav.surface(0, x, y), Some(0.0), "open floor");
                let (r, c) = m.world_to_cell(x, y).unwrap();
                cells += 1;
                marked += usize::from(f.plane(0)[r * f.cells() + c] > 0);
                y += 0.05;
            }
            x += 0.05;
        }
        marked as f32 / cells as f32
    }

    fn floor_height(&self) -> f32 {
        let m = &self.mapper;
        m.floor(m.current_floor().unwrap()).unwrap().height_m()
    }
}

#[test]
fn a_level_camera_walking_down_a_flight_at_10_hz_maps_the_floor_below_as_open() {
    let mut w = Walk::new();
    // To the head, seeing the flight up to the next floor beside it, and round to face down.
    while w.agent.y > 1.0 {
        w.frame(0.25);
    }
    while w.agent.yaw.abs() < 3.1 {
        w.frame_turning(0.0, -0.7);
    }
    assert!(w.world.nav.on_stairs(&w.agent) || w.agent.x > 8.5);
    // Down the flight at the stair gait's 0.25 m/s (2.5 cm a frame), pausing half-way as the
    // pursuit does when its goal moves, then onto the floor below.
    while w.agent.x > 5.0 {
        w.frame(0.25);
    }
    for _ in 0..30 {
        w.frame(0.0);
    }
    let (z, share) = (w.agent.z, w.room_obstacle_share());
    assert!(
        share < 0.05,
        "half-way down (ground {z:.2} m) {:.0} % of the open room below is obstacle",
        100.0 * share
    );
    while w.agent.x > 3.2 {
        w.frame(0.25);
    }
    for _ in 0..10 {
        w.frame(0.0);
    }
    assert!(!w.world.nav.on_stairs(&w.agent) && w.agent.z.abs() < 1e-3);
    let h = w.floor_height();
    assert!(
        h.abs() < 0.1,
        "the new floor's height {h} m, the floor is at 0"
    );
    let share = w.room_obstacle_share();
    assert!(
        share < 0.05,
        "{:.0} % of the open room is obstacle",
        100.0 * share
    );
}
