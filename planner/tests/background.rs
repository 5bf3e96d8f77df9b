//! Re-planning on the re-plan thread (`background`): the field it builds is the one the tick
//! would have built, a re-plan in flight leaves the tick the field in hand (and only for the
//! goal, floor and episode it was built for), and collision marks reach the next re-plan.

mod common;

use std::time::{Duration, Instant};

use mfnp_planner::background::{BackgroundPlanner, FieldFor};
use mfnp_planner::local_policy::VelocityLimits;
use mfnp_planner::navigate::{GoalSpec, MapView, NavParams, Navigator};
use mfnp_planner::replan_thread::JobTag;

const MS: u64 = 1_000_000;
const KIND_FRONTIER: u8 = 1;
const KIND_TRAVERSE: u8 = 3;

fn tag(map_seq: u64, epoch: u32, kind: u8, nav: &Navigator) -> JobTag {
    JobTag {
        goal: JobTag::goal_of(epoch, kind),
        marks_version: nav.marks_version(),
        map_seq,
        ..JobTag::default()
    }
}

/// One tick as the loop runs it when its sleep ends on a finished re-plan: wait for the job
/// in flight (at most 10 s), then step.
fn settle(
    bg: &mut BackgroundPlanner,
    nav: &mut Navigator,
    t: JobTag,
    map: &MapView,
    goal: &GoalSpec,
    agent: (f32, f32, f32),
) -> FieldFor {
    let deadline = Instant::now() + Duration::from_secs(10);
    loop {
        let got = bg.step(nav, t, map, goal, agent).unwrap();
        if !bg.busy() && nav.field_key() == Some(t.key()) {
            return got;
        }
        assert!(Instant::now() < deadline, "no field within 10 s");
        bg.wait_finished(Duration::from_secs(1)).unwrap();
    }
}

#[test]
fn the_threads_field_gives_the_command_the_tick_would_have_given() {
    let mut rng = common::Lcg(7);
    let (rows, cols) = (160, 160);
    let free = common::random_boxes(rows, cols, 25, 4, 14, &mut rng);
    // The mapper's obstacle channel: high where blocked.
    let obstacle: Vec<u8> = free.iter().map(|&f| if f > 0 { 0 } else { 255 }).collect();
    let map = common::open_map(&obstacle, rows, cols);
    let goal = common::goal_at(6.5, 6.0, 0.2);
    let lim = VelocityLimits::TROT;
    let mut compared = 0;
    for (x, y, yaw) in [
        (0.6, 0.6, 0.0),
        (1.5, 6.5, 1.0),
        (7.0, 1.2, -2.0),
        (4.0, 4.0, 3.0),
    ] {
        let (row, col) = ((y / 0.05) as usize, (x / 0.05) as usize);
        if free[row * cols + col] == 0 {
            continue;
        }
        let mut inline = Navigator::new(NavParams::default());
        let want = inline.plan_velocity(0, true, 1, &map, &goal, x, y, yaw, &lim);
        let mut nav = Navigator::new(NavParams::default());
        let mut bg = BackgroundPlanner::spawn(nav.params).unwrap();
        let t = tag(1, 1, KIND_FRONTIER, &nav);
        assert_eq!(
            settle(&mut bg, &mut nav, t, &map, &goal, (x, y, yaw)),
            FieldFor::ThisGoal
        );
        let got = nav.pursue(0, true, &goal, x, y, yaw, &lim);
        assert_eq!(got, want, "agent at ({x}, {y})");
        assert_eq!(inline.traversible(), nav.traversible());
        assert_eq!(bg.submitted, 1);
        compared += 1;
    }
    assert!(compared >= 3, "only {compared} poses were free");
}

#[test]
fn a_replan_in_flight_leaves_the_tick_the_field_in_hand() {
    // 960x960 open cells: a re-plan of tens of ms.
    let (rows, cols) = (960, 960);
    let obstacle = vec![0u8; rows * cols];
    let map = common::open_map(&obstacle, rows, cols);
    let goal = common::goal_at(45.0, 45.0, 0.2);
    let agent = (2.0, 2.0, 0.7);
    let lim = VelocityLimits::TROT;
    let mut nav = Navigator::new(NavParams::default());
    let mut bg = BackgroundPlanner::spawn(nav.params).unwrap();

    // A goal with no field yet: nothing to pursue until the first one is in.
    let first = tag(1, 1, KIND_FRONTIER, &nav);
    assert_eq!(
        bg.step(&mut nav, first, &map, &goal, agent).unwrap(),
        FieldFor::Nothing
    );
    assert!(bg.busy());
    // The loop sleeps on it and ticks once it is done; that tick installs it.
    assert!(bg.wait_finished(Duration::from_secs(10)).unwrap());
    assert_eq!(
        bg.step(&mut nav, first, &map, &goal, agent).unwrap(),
        FieldFor::ThisGoal
    );
    assert_eq!(nav.field_key(), Some(first.key()));
    let v = nav.pursue(0, true, &goal, agent.0, agent.1, agent.2, &lim);
    assert!(v.vx > 0.0 && !v.blocked, "{v:?}");

    // A newer map of the same goal: handed over, and the older map's field pursued meanwhile.
    let newer = tag(2, 1, KIND_FRONTIER, &nav);
    assert_eq!(
        bg.step(&mut nav, newer, &map, &goal, agent).unwrap(),
        FieldFor::ThisGoal
    );
    assert!(bg.busy());
    assert_eq!(
        nav.field_key(),
        Some(first.key()),
        "still the first map's field"
    );
    assert_eq!(bg.front().map(|f| f.map_seq), Some(1));
    assert_eq!(
        nav.pursue(0, true, &goal, agent.0, agent.1, agent.2, &lim),
        v
    );
    // The same goal on another floor or in another episode (epochs start again): not served.
    for other in [
        JobTag { floor: 1, ..newer },
        JobTag {
            episode: 1,
            ..newer
        },
    ] {
        assert_eq!(bg.field_for(&other, &goal), FieldFor::Nothing);
    }
    // A new goal: no field for it.
    let other = tag(2, 2, KIND_FRONTIER, &nav);
    assert_eq!(
        bg.step(&mut nav, other, &map, &goal, agent).unwrap(),
        FieldFor::Nothing
    );
    settle(&mut bg, &mut nav, other, &map, &goal, agent);

    // Along a flight the point ahead moves on: the field of the point just before is walked
    // on while the next is built, but not one from further back.
    let through = GoalSpec {
        pass_through: true,
        ..goal
    };
    let earlier = tag(3, 3, KIND_TRAVERSE, &nav);
    assert_eq!(
        settle(&mut bg, &mut nav, earlier, &map, &through, agent),
        FieldFor::ThisGoal
    );
    let along = tag(3, 4, KIND_TRAVERSE, &nav);
    assert_eq!(
        bg.step(&mut nav, along, &map, &through, agent).unwrap(),
        FieldFor::EarlierPoint
    );
    assert_eq!(
        bg.field_for(&tag(3, 5, KIND_TRAVERSE, &nav), &through),
        FieldFor::Nothing
    );
    assert_eq!(
        bg.field_for(&along, &goal),
        FieldFor::Nothing,
        "not a waypoint"
    );
    settle(&mut bg, &mut nav, along, &map, &through, agent);
}

/// The navigator on an open map, the pose pinned (an obstacle the map does not show): the
/// marks it makes must reach the re-plan the thread builds next.
#[test]
fn marks_made_while_pinned_reach_the_threads_next_field() {
    let (rows, cols) = (80, 80);
    let obstacle = vec![0u8; rows * cols];
    let map = common::open_map(&obstacle, rows, cols);
    let goal = common::goal_at(3.5, 2.0, 0.2);
    let (x, y, yaw) = (1.0, 2.0, 0.0);
    let lim = VelocityLimits::TROT;
    let mut nav = Navigator::new(NavParams::default());
    let mut bg = BackgroundPlanner::spawn(nav.params).unwrap();
    let mut t = 0;
    let mut free = Vec::new();
    for _ in 0..200 {
        t += 20 * MS;
        let jt = tag(1, 1, KIND_FRONTIER, &nav);
        assert_eq!(
            settle(&mut bg, &mut nav, jt, &map, &goal, (x, y, yaw)),
            FieldFor::ThisGoal
        );
        let _ = nav.pursue(t, true, &goal, x, y, yaw, &lim);
        free.push(nav.traversible().iter().filter(|&&v| v > 0).count());
    }
    assert_eq!(nav.stuck_detections(), 1);
    assert_eq!(bg.submitted, 2, "one field, then one with the marks");
    assert!(
        free.last() < free.first(),
        "{:?} -> {:?}",
        free.first(),
        free.last()
    );
    let (r, c) = ((y / 0.05) as usize, (x / 0.05) as usize + 5);
    assert_eq!(nav.traversible()[r * cols + c], 0);
}
