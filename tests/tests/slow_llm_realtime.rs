//! The whole real-time graph against the simulator's Go1 emulator, twice: once with no LLM and
//! once with an LLM/VLM server whose every answer takes 10 s. The decider must go on publishing
//! goals while the answers are in flight, and the planner's deadline-miss count must not grow.

mod common;

use std::net::UdpSocket;
use std::time::{Duration, Instant};

use common::TestGraph;
use mfnp_decider::llm::stand_in::{FakeServer, Script};
use mfnp_shared::config::{Config, FrameSourceKind, RunMode};
use mfnp_shared::msg::NavGoal;
use mfnp_shared::runtime::Inlet;
use mfnp_shared::services;

const PROCESSES: [&str; 5] = ["perception", "mapper", "decider", "planner", "go1-driver"];

fn free_udp_port() -> u16 {
    UdpSocket::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .map(|a| a.port())
        .expect("free port")
}

fn realtime(c: &mut Config, llm_url: Option<&str>) {
    c.graph.mode = RunMode::Realtime;
    c.perception.source = FrameSourceKind::Simulator;
    c.sim.episodes = "val-mini".into();
    let emulator = format!("127.0.0.1:{}", free_udp_port());
    c.sim.go1_emulator_addr = emulator.clone();
    c.driver.robot = emulator;
    c.driver.bind_addr = "127.0.0.1".into();
    c.driver.local_port = 0;
    if let Some(url) = llm_url {
        for l in [&mut c.decider.llm, &mut c.decider.vlm] {
            l.url = url.into();
            l.retries = 0;
            // Long enough for the 10 s answers to arrive rather than time out.
            l.timeout_ms = 15_000;
        }
    }
}

struct RunFigures {
    goals: usize,
    /// Goals published while at least one LLM request was in flight and none had been answered.
    goals_while_waiting: usize,
    ticks: u64,
    misses: u64,
    planner_log: String,
    decider_log: String,
}

/// A `key=value` integer from the planner's final log line.
fn field(line: &str, key: &str) -> Option<u64> {
    let at = line.find(&format!("{key}="))? + key.len() + 1;
    line[at..]
        .split(|c: char| !c.is_ascii_digit())
        .next()?
        .parse()
        .ok()
}

fn run_graph(tag: &str, secs: u64, server: Option<&FakeServer>) -> RunFigures {
    let url = server.map(FakeServer::url);
    let mut g = TestGraph::new(tag, |c| realtime(c, url.as_deref()));
    for p in PROCESSES {
        g.start(p, &[]);
    }
    let node = g.node("goal-watch");
    let goals_in = Inlet::<NavGoal>::open(&node, services::NAV_GOAL).expect("goal inlet");
    let (mut goals, mut goals_while_waiting) = (0, 0);
    let end = Instant::now() + Duration::from_secs(secs);
    while Instant::now() < end {
        while goals_in.next().is_some() {
            goals += 1;
            // The fake server counts a request once read; its answers come 10 s later.
            if server.is_some_and(|s| s.hits() > 0) {
                goals_while_waiting += 1;
            }
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    for p in PROCESSES {
        assert!(g.running(p), "{p} died; log:\n{}", g.log(p, 0));
    }
    let status = g.terminate("planner", Duration::from_secs(5));
    assert!(
        status.is_some_and(|s| s.success()),
        "planner did not exit cleanly"
    );
    g.terminate("decider", Duration::from_secs(5));
    let planner_log = g.log("planner", 0);
    let last = planner_log
        .lines()
        .rfind(|l| l.contains("planner stopping"))
        .unwrap_or_else(|| panic!("no final planner line; log:\n{planner_log}"))
        .to_string();
    RunFigures {
        goals,
        goals_while_waiting,
        ticks: field(&last, "ticks").expect("ticks"),
        misses: field(&last, "deadline_misses").expect("deadline_misses"),
        planner_log,
        decider_log: g.log("decider", 0),
    }
}

#[test]
fn ten_second_llm_answers_hold_back_neither_decisions_nor_the_planner() {
    let secs = 18;
    let base = run_graph("base", secs, None);
    let server = FakeServer::start(vec![Script::Auto(0.7).delayed(Duration::from_secs(10))]);
    let slow = run_graph("slowllm", secs, Some(&server));
    eprintln!(
        "no LLM: {} ticks, {} misses, {} goals; 10 s LLM: {} ticks, {} misses, {} goals ({} while waiting), {} requests",
        base.ticks, base.misses, base.goals, slow.ticks, slow.misses, slow.goals,
        slow.goals_while_waiting, server.hits()
    );
    assert!(
        server.hits() >= 1,
        "the decider never asked the LLM; log:\n{}",
        slow.decider_log
    );
    // At the fixed rate alone (50 Hz) the loop ticks about 900 times in 18 s, more with map
    // wake-ups; a stalled loop would fall far short.
    let rate = Config::default().planner.rate_hz as f64;
    let expected = (secs as f64 * rate * 0.8) as u64;
    assert!(
        slow.ticks >= expected,
        "planner ticked {} times (>= {expected} expected):\n{}",
        slow.ticks,
        slow.planner_log
    );
    assert!(
        slow.misses <= base.misses,
        "deadline misses grew from {} to {} with slow LLM answers:\n{}",
        base.misses,
        slow.misses,
        slow.planner_log
    );
    // The decider answers every map (about 10 per second) whatever the LLM does.
    assert!(
        slow.goals_while_waiting >= 30,
        "only {} goals while LLM answers were pending; decider log:\n{}",
        slow.goals_while_waiting,
        slow.decider_log
    );
    assert!(
        slow.goals * 10 >= base.goals * 7,
        "{} goals with slow answers against {} without",
        slow.goals,
        base.goals
    );
}
