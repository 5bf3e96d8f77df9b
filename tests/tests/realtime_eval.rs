//! `mfnp eval --realtime`: the whole graph in real time against the simulator (the Go1 emulator
//! under the go1-driver's UDP commands) ends a scored episode by itself, on the planner's stand
//! at the target or at the step budget, writes its result once, and resumes.

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::{bin_dir, TestGraph};
use mfnp_sim::EpisodeResult;

/// Runs `mfnp eval --realtime` on `set`; whether it succeeded and how long it took.
fn eval(set: &str, config: &Path, out: &Path, log: &Path) -> (bool, Duration) {
    let t0 = Instant::now();
    let mut child = Command::new(bin_dir().join("mfnp"))
        .args(["eval", "--realtime", "--set", set, "--policy", "mfnp"])
        .arg("--out")
        .arg(out)
        .arg("--config")
        .arg(config)
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(log).expect("log file"))
        .spawn()
        .expect("start mfnp (build the workspace binaries first)");
    while t0.elapsed() < Duration::from_secs(300) {
        if let Ok(Some(status)) = child.try_wait() {
            return (status.success(), t0.elapsed());
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let _ = child.kill();
    let _ = child.wait();
    panic!(
        "mfnp eval --realtime did not end within 300 s; log:\n{}",
        std::fs::read_to_string(log).unwrap_or_default()
    );
}

fn results(out: &Path) -> Vec<EpisodeResult> {
    std::fs::read_to_string(out.join("results.jsonl"))
        .unwrap_or_default()
        .lines()
        .map(|l| serde_json::from_str(l).expect("a result line"))
        .collect()
}

/// Runs `set` (one episode) in real time under graph `g`; its one result and the run's log.
fn run_one(g: &TestGraph, set: &str) -> (EpisodeResult, String) {
    let out = g.dir.join("eval");
    let log = g.dir.join("eval.log");
    let (ok, _) = eval(set, &g.config_path, &out, &log);
    let text = std::fs::read_to_string(&log).unwrap_or_default();
    assert!(ok, "mfnp eval --realtime failed; log:\n{text}");
    let mut rows = results(&out);
    assert_eq!(rows.len(), 1, "one episode, one result; log:\n{text}");
    (rows.remove(0), text)
}

/// Decision steps of 10 ms make the 500-step budget 5 s of wall time, too short to reach the
/// target 8.7 m away: the run's end and bookkeeping, not the navigation.
#[test]
fn a_realtime_episode_ends_at_its_budget_and_is_scored_once() {
    let g = TestGraph::new("rteval", |c| c.task.realtime_step_ms = 10);
    let (r, text) = run_one(&g, "val-mini:3");
    let out = g.dir.join("eval");
    assert_eq!(r.episode_id, "val-mini-v1/00003");
    assert_eq!(r.steps, 500, "ended by the budget: {r:?}");
    assert!(!r.stopped && !r.success, "{r:?}");
    assert!(r.geodesic_distance > 1.0 && r.dtg.is_finite(), "{r:?}");
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
    )
    .expect("summary JSON");
    assert_eq!(summary["n"], 1);
    assert_eq!(summary["sr"], 0.0);
    // The real-time graph really drove the emulated dog through the driver.
    assert!(
        text.contains("go1-driver stopped"),
        "no driver in the graph; log:\n{text}"
    );

    // Run again: the episode is there, so nothing starts and the file keeps one line.
    let (ok, took) = eval("val-mini:3", &g.config_path, &out, &g.dir.join("eval2.log"));
    assert!(ok, "the resumed run failed");
    assert_eq!(results(&out).len(), 1);
    assert!(took < Duration::from_secs(5), "resumed run took {took:?}");
}

/// val 00149: a chair 1.15 m (geodesic) from the start, 20 steps in lockstep. In real time the
/// planner must stand at it and say so (`CMD_FLAG_AT_TARGET`), which ends the episode a success
/// well inside its 200 s budget.
#[test]
fn the_realtime_graph_stands_at_a_chair_a_metre_away_and_scores_it() {
    let g = TestGraph::new("rtstop", |_| {});
    let (r, text) = run_one(&g, "val:149");
    assert!(r.stopped, "no stand at the target: {r:?}; log:\n{text}");
    assert!(r.success && r.spl > 0.0, "{r:?}");
    assert!(r.steps < 500, "{r:?}");
}
