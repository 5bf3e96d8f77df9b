//! Objects count frames: an object channel counts the frames that labelled a cell with its
//! class, however many points each frame put there, and the object frames channel counts the
//! frames with any object label, so that a class a detector reads in one frame of five shows
//! as a share of 1/5.

use mfnp_mapper::synth::Scene;
use mfnp_mapper::{ChannelKind, MapParams, MapSummary, Mapper};
use mfnp_shared::camera::Intrinsics;
use mfnp_shared::category::{CHAIR, SOFA};
use mfnp_shared::label_share::LabelShare;
use mfnp_shared::pose::CameraPose;

fn level() -> CameraPose {
    CameraPose {
        x: 0.0,
        y: 0.0,
        z: 0.88,
        yaw: 0.0,
        pitch: 0.0,
    }
}

fn channel(m: &Mapper, kind: ChannelKind, id: u8) -> usize {
    m.channels()
        .iter()
        .find(|c| c.kind == kind && c.category == id)
        .unwrap()
        .index
}

#[test]
fn a_confused_frame_shows_as_a_share() {
    let k = Intrinsics::default();
    let mut scene = Scene::default();
    scene
        .floor(0.0)
        .push([2.0, 0.5, 0.0], [2.5, 1.0, 0.9], CHAIR);
    let mut m = Mapper::new(MapParams::default()).unwrap();
    let p = level();
    for frame in 0..5 {
        let mut f = scene.render(&k, &p);
        if frame == 2 {
            for c in f.category.iter_mut().filter(|c| **c == CHAIR) {
                *c = SOFA;
            }
        }
        m.update(&f.frame(), &p).unwrap();
    }
    let frames_ch = channel(&m, ChannelKind::ObjectFrames, 0);
    let chair = channel(&m, ChannelKind::Object, CHAIR);
    let sofa = channel(&m, ChannelKind::Object, SOFA);
    let f = m.floor(0).unwrap();
    let hits: Vec<usize> = (0..f.plane(chair).len())
        .filter(|&i| f.plane(chair)[i] > 0)
        .collect();
    assert!(hits.len() >= 10, "{} chair cells", hits.len());
    for &i in &hits {
        // hundreds of points per cell and frame, one count per frame
        assert_eq!(f.plane(frames_ch)[i], 5, "cell {i}");
        assert_eq!(f.plane(chair)[i], 4, "cell {i}");
        assert_eq!(f.plane(sofa)[i], 1, "cell {i}");
    }
    // "Seen on this floor" takes the decider's label share (0.6 with a prior of 2 frames):
    // 4 chair frames of 5 are 4 / 7, not yet; the sixth makes it 5 / 8, and the sofa frame
    // never puts a sofa on the floor.
    let s = m.update(&scene.render(&k, &p).frame(), &p).unwrap();
    assert_eq!(cells_of(s, CHAIR), hits.len() as u32);
    assert_eq!(cells_of(s, SOFA), 0);
}

#[test]
fn without_the_share_one_confused_frame_puts_the_object_on_the_floor() {
    let k = Intrinsics::default();
    let mut scene = Scene::default();
    scene
        .floor(0.0)
        .push([2.0, 0.5, 0.0], [2.5, 1.0, 0.9], CHAIR);
    let mut m = Mapper::new(MapParams {
        label_share: LabelShare::ANY,
        ..MapParams::default()
    })
    .unwrap();
    let p = level();
    let mut f = scene.render(&k, &p);
    m.update(&f.frame(), &p).unwrap();
    for c in f.category.iter_mut().filter(|c| **c == CHAIR) {
        *c = SOFA;
    }
    let s = m.update(&f.frame(), &p).unwrap();
    assert!(cells_of(s, CHAIR) >= 10);
    assert_eq!(cells_of(s, SOFA), cells_of(s, CHAIR));
}

fn cells_of(s: &MapSummary, id: u8) -> u32 {
    s.categories
        .iter()
        .find(|c| c.category == id)
        .unwrap()
        .cells
}
