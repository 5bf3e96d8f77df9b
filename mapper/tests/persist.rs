//! A mapper restart loses no floor map: the snapshot restores every floor byte for byte, and a
//! damaged snapshot is an error, not a panic.

use mfnp_mapper::persist::{self, Persistence};
use mfnp_mapper::synth::Scene;
use mfnp_mapper::{MapParams, Mapper};
use mfnp_shared::camera::Intrinsics;
use mfnp_shared::category;
use mfnp_shared::label_share::LabelShare;
use mfnp_shared::pose::CameraPose;

fn scene() -> Scene {
    let mut scene = Scene::default();
    scene
        .floor(0.0)
        .push([3.0, -6.0, 0.0], [3.1, 6.0, 2.5], category::WALL)
        .push([1.5, -0.5, 0.0], [2.0, 0.5, 0.8], category::BED)
        .push([-2.0, 1.0, 0.0], [-1.0, 2.0, 0.3], category::STAIRS);
    scene
}

fn mapped() -> Mapper {
    mapped_with(MapParams::default())
}

fn mapped_with(params: MapParams) -> Mapper {
    let k = Intrinsics::default();
    let scene = scene();
    let mut m = Mapper::new(params).unwrap();
    for yaw in [0.0f32, 90.0, 180.0, 270.0] {
        let p = facing(yaw);
        m.update(&scene.render(&k, &p).frame(), &p).unwrap();
    }
    m
}

/// The camera at the mapping spot, turned `yaw_deg`.
fn facing(yaw_deg: f32) -> CameraPose {
    CameraPose {
        x: 0.2,
        y: -0.1,
        z: 0.88,
        yaw: yaw_deg.to_radians(),
        pitch: -0.2,
    }
}

fn geometry(m: &Mapper) -> (usize, usize, usize) {
    let p = m.params();
    (p.full_cells, m.num_channels(), p.window_cells)
}

#[test]
fn a_snapshot_restores_every_floor_byte_for_byte() {
    let m = mapped();
    let bytes = persist::encode(&m, 7);
    let full = m.floors()[0].data().len();
    assert!(
        bytes.len() * 10 < full,
        "snapshot {} B for a {full} B floor",
        bytes.len()
    );
    let (n, ch, w) = geometry(&m);
    let r = persist::decode(&bytes, n, ch, w).unwrap();
    assert_eq!(r.episode, 7);
    let mut back = Mapper::new(MapParams::default()).unwrap();
    back.restore(r);
    assert_eq!(back.origin(), m.origin());
    assert_eq!(back.current_floor(), m.current_floor());
    assert_eq!(back.floors().len(), m.floors().len());
    for (a, b) in m.floors().iter().zip(back.floors()) {
        assert!(a.data() == b.data(), "floor {} differs", a.id());
        assert_eq!(a.explored_cells(), b.explored_cells());
        assert_eq!(a.height_m(), b.height_m());
        assert_eq!(a.window_offset(), b.window_offset());
    }
    assert!(m.floors()[0].explored_cells() > 1000);
    // The summary's object counts are recounted from the planes, so the restored mapper goes on
    // counting as the one that never stopped.
    let (mut m, k) = (m, Intrinsics::default());
    let p = facing(0.0);
    for _ in 0..3 {
        let f = scene().render(&k, &p);
        let a = m.update(&f.frame(), &p).unwrap().categories.clone();
        let b = back.update(&f.frame(), &p).unwrap().categories.clone();
        assert_eq!(a, b);
    }
    let bed = |m: &Mapper| {
        m.summary()
            .categories
            .iter()
            .find(|c| c.category == category::BED)
            .unwrap()
            .cells
    };
    assert!(bed(&m) > 0);
    assert_eq!(bed(&m), bed(&back));
}

#[test]
fn a_restore_counts_objects_under_the_restoring_mappers_rule() {
    let any = MapParams {
        label_share: LabelShare::ANY,
        ..MapParams::default()
    };
    let (strict, loose) = (mapped(), mapped_with(any.clone()));
    let (n, ch, w) = geometry(&strict);
    let mut back = Mapper::new(any).unwrap();
    back.restore(persist::decode(&persist::encode(&strict, 1), n, ch, w).unwrap());
    let k = Intrinsics::default();
    let p = facing(0.0);
    let f = scene().render(&k, &p);
    let (mut strict, mut loose) = (strict, loose);
    let a = strict.update(&f.frame(), &p).unwrap().categories.clone();
    let b = loose.update(&f.frame(), &p).unwrap().categories.clone();
    let c = back.update(&f.frame(), &p).unwrap().categories.clone();
    assert_ne!(a, b, "the two rules count differently here");
    assert_eq!(b, c);
}

#[test]
fn damaged_snapshots_are_errors() {
    let m = mapped();
    let (n, ch, w) = geometry(&m);
    let bytes = persist::encode(&m, 1);
    for cut in [0, 4, 20, bytes.len() / 2, bytes.len() - 1] {
        assert!(
            persist::decode(&bytes[..cut], n, ch, w).is_err(),
            "cut {cut}"
        );
    }
    let mut bad = bytes.clone();
    bad[0] ^= 1;
    assert!(persist::decode(&bad, n, ch, w)
        .err()
        .unwrap()
        .contains("magic"));
    let mut longer = bytes.clone();
    longer.push(0);
    assert!(persist::decode(&longer, n, ch, w).is_err());
    assert!(
        persist::decode(&bytes, n / 2, ch, w).is_err(),
        "other geometry"
    );
    // Arbitrary bytes after a valid header never panic.
    for seed in 0..200u32 {
        let mut b = bytes[..40.min(bytes.len())].to_vec();
        let mut x = seed.wrapping_mul(2_654_435_761) | 1;
        for _ in 0..(seed as usize * 7) {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            b.push(x as u8);
        }
        let _ = persist::decode(&b, n, ch, w);
    }
}

#[test]
fn the_process_side_restores_only_its_own_episode_and_sets_aside_garbage() {
    let dir = std::env::temp_dir().join(format!("mfnp-persist-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let m = mapped();
    let (n, ch, w) = geometry(&m);
    persist::save(&dir, &m, 3).unwrap();
    let d = dir.to_str().unwrap();

    let mut other = Mapper::new(MapParams::default()).unwrap();
    Persistence::open(d, 1000, n, ch, w).on_new_mapper(&mut other, 4);
    assert!(
        other.floors().is_empty(),
        "another episode's floors restored"
    );

    let mut same = Mapper::new(MapParams::default()).unwrap();
    Persistence::open(d, 1000, n, ch, w).on_new_mapper(&mut same, 3);
    assert_eq!(same.floors().len(), 1);
    assert!(same.floors()[0].data() == m.floors()[0].data());

    std::fs::write(persist::snapshot_path(&dir), b"garbage").unwrap();
    let mut fresh = Mapper::new(MapParams::default()).unwrap();
    Persistence::open(d, 1000, n, ch, w).on_new_mapper(&mut fresh, 3);
    assert!(fresh.floors().is_empty());
    assert!(persist::snapshot_path(&dir).with_extension("bad").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_writer_thread_leaves_a_snapshot_that_restores() {
    let dir = std::env::temp_dir().join(format!("mfnp-persist-w-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let m = mapped();
    let (n, ch, w) = geometry(&m);
    let mut p = Persistence::open(dir.to_str().unwrap(), 1000, n, ch, w);
    p.after_update(5_000_000_000, &m, 9);
    assert_eq!(p.finish(&m, 9), 0, "no failed writes");
    assert_eq!(p.saves, 1, "nothing changed after the first snapshot");
    let r = persist::decode(
        &std::fs::read(persist::snapshot_path(&dir)).unwrap(),
        n,
        ch,
        w,
    )
    .unwrap();
    assert_eq!(r.episode, 9);
    assert!(r.floors[0].data() == m.floors()[0].data());
    let _ = std::fs::remove_dir_all(&dir);
}
