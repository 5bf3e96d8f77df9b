//! The driver is the only thing that moves the robot: when commands stop arriving it must be
//! standing within 100 ms of the last command's valid-until, measured on the wire.

mod common;

use std::time::Duration;

use common::fake_robot::FakeRobot;
use common::{wait_for, TestGraph};
use mfnp_shared::config::RunMode;
use mfnp_shared::msg::{NavCmd, CMD_VELOCITY, GAIT_TROT};
use mfnp_shared::runtime::{ms_to_ns, now_ns, Outlet};
use mfnp_shared::services;

#[test]
fn commands_that_stop_coming_stop_the_robot_within_100_ms() {
    let robot = FakeRobot::start();
    let mut g = TestGraph::new("deadman", |c| {
        c.graph.mode = RunMode::Realtime;
        c.driver.robot = format!("127.0.0.1:{}", robot.port);
        c.driver.bind_addr = "127.0.0.1".into();
        c.driver.local_port = 0;
    });
    g.start("go1-driver", &[]);
    let node = g.node("fake-planner");
    let mut cmds = Outlet::<NavCmd>::open(&node, services::NAV_CMD).unwrap();
    // Stand-up takes about 2 s; walking commands are held at zero until then.
    let mut last_valid_until = 0;
    let mut seq = 0;
    let walking = wait_for(Duration::from_secs(15), || {
        seq += 1;
        let now = now_ns();
        last_valid_until = now + ms_to_ns(150);
        cmds.publish(NavCmd {
            seq,
            stamp_ns: now,
            valid_until_ns: last_valid_until,
            kind: CMD_VELOCITY,
            gait: GAIT_TROT,
            vx: 0.5,
            ..NavCmd::default()
        });
        std::thread::sleep(Duration::from_millis(40));
        (robot.max_vx_mm.load(std::sync::atomic::Ordering::Relaxed) >= 400).then_some(())
    });
    assert!(
        walking.is_some(),
        "the driver never walked; log:\n{}",
        g.log("go1-driver", 0)
    );
    // Commands stop here. The robot must be commanded to stand within 100 ms of valid-until.
    std::thread::sleep(Duration::from_millis(600));
    let log = robot.log.lock().unwrap().clone();
    let first_still = log
        .iter()
        .find(|&&(t, vx)| t > last_valid_until && vx == 0.0)
        .map(|&(t, _)| t)
        .expect("no stand-still command after the commands stopped");
    let late_ms = (first_still - last_valid_until) as f64 / 1e6;
    let moving_after: Vec<_> = log
        .iter()
        .filter(|&&(t, vx)| t > first_still && vx != 0.0)
        .collect();
    assert!(
        late_ms <= 100.0,
        "stood still {late_ms:.1} ms after valid-until (limit 100 ms)"
    );
    assert!(
        moving_after.is_empty(),
        "motion resumed without commands: {moving_after:?}"
    );
    // It kept streaming throughout (stand-still commands, not silence).
    let after: Vec<_> = log.iter().filter(|&&(t, _)| t > last_valid_until).collect();
    assert!(
        after.len() > 200,
        "only {} datagrams in the 600 ms after the commands stopped",
        after.len()
    );
}
