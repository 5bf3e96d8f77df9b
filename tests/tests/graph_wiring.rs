//! The spine, end to end with the real binaries: a test-pattern frame source feeds the mapper,
//! the decider and planner turn the map into a command, and the go1-driver puts it on the wire to
//! a fake robot on loopback. Then the crash test: SIGKILL a process mid-run, start it again, and
//! the graph carries on with no manual step.

mod common;

use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use common::fake_robot::FakeRobot;
use common::{wait_for, TestGraph};
use mfnp_shared::config::{FrameSourceKind, RunMode};
use mfnp_shared::msg::{LocalMap, NavCmd, CH_EXPLORED, CMD_VELOCITY};
use mfnp_shared::runtime::{now_ns, Inlet};
use mfnp_shared::services;

fn realtime_graph(tag: &str, robot_port: u16) -> TestGraph {
    TestGraph::new(tag, |c| {
        c.graph.mode = RunMode::Realtime;
        c.perception.source = FrameSourceKind::TestPattern;
        c.task.target = "chair".into();
        c.sim.frame_rate_hz = 10.0;
        c.driver.robot = format!("127.0.0.1:{robot_port}");
        c.driver.bind_addr = "127.0.0.1".into();
        c.driver.local_port = 0;
    })
}

fn start_all(g: &mut TestGraph) {
    for p in ["go1-driver", "planner", "decider", "mapper", "perception"] {
        g.start(p, &[]);
    }
}

/// The newest map's (stamp, explored cells).
fn newest_map(maps: &Inlet<LocalMap>) -> Option<(u64, usize)> {
    let m = maps.latest()?;
    Some((
        m.header.stamp_ns,
        m.channel(CH_EXPLORED).iter().filter(|&&v| v > 0).count(),
    ))
}

#[test]
fn frame_reaches_the_mapper_and_a_command_reaches_the_robot() {
    let robot = FakeRobot::start();
    let mut g = realtime_graph("wire", robot.port);
    start_all(&mut g);
    let node = g.node("observer");
    let maps = Inlet::<LocalMap>::open(&node, services::MAP_SEMANTIC).unwrap();
    let cmds = Inlet::<NavCmd>::open(&node, services::NAV_CMD).unwrap();

    let (_, explored) = wait_for(Duration::from_secs(20), || {
        newest_map(&maps).filter(|m| m.1 > 0)
    })
    .unwrap_or_else(|| {
        panic!(
            "no map with explored cells; mapper log:\n{}",
            g.log("mapper", 0)
        )
    });
    assert!(
        explored > 1000,
        "the test pattern's floor should explore many cells, got {explored}"
    );

    // The driver streams at 500 Hz whatever the planner does.
    let before = robot.cmds.load(Ordering::Relaxed);
    std::thread::sleep(Duration::from_secs(1));
    let per_second = robot.cmds.load(Ordering::Relaxed) - before;
    assert!(
        per_second > 350,
        "driver sent only {per_second} HighCmd in one second"
    );

    // The planner drives toward the chair; the command reaches the wire after the stand-up.
    let vel = wait_for(Duration::from_secs(20), || {
        cmds.latest()
            .filter(|c| c.kind == CMD_VELOCITY && c.vx > 0.0)
            .map(|c| c.vx)
    });
    assert!(
        vel.is_some(),
        "no forward velocity command; decider log:\n{}",
        g.log("decider", 0)
    );
    let on_wire = wait_for(Duration::from_secs(10), || {
        (robot.max_vx_mm.load(Ordering::Relaxed) > 20).then_some(())
    });
    assert!(
        on_wire.is_some(),
        "no walking HighCmd reached the robot; driver log:\n{}",
        g.log("go1-driver", 0)
    );

    // SIGTERM: every process exits cleanly (the driver after standing still for a moment).
    for p in ["perception", "mapper", "decider", "planner", "go1-driver"] {
        let status = g.terminate(p, Duration::from_secs(5));
        assert!(
            status.is_some_and(|s| s.success()),
            "{p} did not exit cleanly: {status:?}\n{}",
            g.log(p, 0)
        );
    }
}

#[test]
fn a_killed_process_restarts_and_the_graph_carries_on() {
    let robot = FakeRobot::start();
    let mut g = realtime_graph("crash", robot.port);
    start_all(&mut g);
    let t0 = Instant::now();
    let node = g.node("observer");
    let maps = Inlet::<LocalMap>::open(&node, services::MAP_SEMANTIC).unwrap();
    let cmds = Inlet::<NavCmd>::open(&node, services::NAV_CMD).unwrap();
    wait_for(Duration::from_secs(20), || newest_map(&maps)).expect("first map");

    for victim in ["mapper", "planner", "decider"] {
        g.kill(victim);
        std::thread::sleep(Duration::from_millis(300));
        let restarted_at = now_ns();
        g.start(victim, &[]);
        // Fresh output after the restart proves the restarted process opened its services
        // (dead-node cleanup of the killed one's ports) and the rest of the graph follows.
        let fresh = wait_for(Duration::from_secs(20), || {
            let m = newest_map(&maps).filter(|m| m.0 > restarted_at)?;
            let c = cmds.latest().filter(|c| c.stamp_ns > restarted_at)?;
            Some((m, c.seq))
        });
        assert!(
            fresh.is_some(),
            "graph did not carry on after restarting {victim}:\n{}",
            g.log(victim, 1)
        );
        assert!(
            g.running(victim),
            "restarted {victim} exited:\n{}",
            g.log(victim, 1)
        );
        let log = g.log(victim, 1);
        assert!(
            !log.contains("ERROR") && !log.contains("failed"),
            "restarted {victim} logged errors:\n{log}"
        );
    }
    // The driver was never restarted and kept its 500 Hz stream through all of it.
    let expected = 500.0 * t0.elapsed().as_secs_f64();
    let sent = robot.cmds.load(Ordering::Relaxed) as f64;
    assert!(
        sent > 0.7 * expected,
        "driver sent {sent} HighCmd, expected about {expected:.0}"
    );
}
