//! The latency benches run and refuse bad arguments, so they do not rot between the rounds
//! that read them (`docs/bench/replan.md`).

use std::process::Command;

#[test]
fn replan_bench_runs_one_scenario_and_rejects_unknown_ones() {
    let bin = env!("CARGO_BIN_EXE_replan_bench");
    let ok = Command::new(bin)
        .args(["--runs", "1", "--scenario", "agent_walled_in"])
        .output()
        .unwrap();
    assert!(ok.status.success(), "{ok:?}");
    let text = String::from_utf8_lossy(&ok.stdout);
    let row = text
        .lines()
        .find(|l| l.starts_with("agent_walled_in"))
        .unwrap();
    // The field reached something: the room round the agent.
    let reached: usize = row
        .split('|')
        .nth(2)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(reached > 0, "{row}");
    assert_eq!(text.lines().count(), 2, "{text}");
    let bad = Command::new(bin)
        .args(["--scenario", "nope"])
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    let bad = Command::new(bin).args(["--runs"]).output().unwrap();
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn frontier_bench_reads_a_dump_and_reports_a_missing_dir() {
    let dir = std::env::temp_dir().join(format!("mfnp_frontier_bench_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // One dump as the decider writes it: rows, cols, agent row, agent col, then five planes.
    let (rows, cols) = (30usize, 40usize);
    let mut bytes = Vec::new();
    for v in [rows, cols, 10, 10] {
        bytes.extend_from_slice(&(v as u32).to_le_bytes());
    }
    let n = rows * cols;
    let obstacle = vec![0u8; n];
    let explored: Vec<u8> = (0..n).map(|i| u8::from(i % cols < 20)).collect();
    bytes.extend_from_slice(&obstacle);
    bytes.extend_from_slice(&explored);
    bytes.resize(bytes.len() + 3 * n, 0);
    std::fs::write(dir.join("ep0-floor0-step0010.bin"), &bytes).unwrap();
    std::fs::write(dir.join("truncated.bin"), &bytes[..100]).unwrap();
    let bin = env!("CARGO_BIN_EXE_frontier_bench");
    let out = Command::new(bin)
        .args(["--dir", dir.to_str().unwrap(), "--runs", "1"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{out:?}");
    assert!(text.starts_with("dumps 1 (skipped 1)"), "{text}");
    let missing = Command::new(bin)
        .args(["--dir", dir.join("none").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!missing.status.success());
    std::fs::remove_dir_all(&dir).unwrap();
}
