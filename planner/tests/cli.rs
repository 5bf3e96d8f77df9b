//! `planner fmm` end to end: valid dump, and clear errors with exit code 2.

use std::process::Command;

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("mfnp_planner_cli_{name}_{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn planner(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_planner"))
        .args(args)
        .output()
        .unwrap()
}

fn write_dump(dir: &std::path::Path, rows: usize, cols: usize, grid: &[u8]) -> std::path::PathBuf {
    std::fs::write(dir.join("g.grid.u8"), grid).unwrap();
    let h = format!(
        r#"{{"name": "g", "rows": {rows}, "cols": {cols}, "files": {{"grid": "g.grid.u8"}}}}"#
    );
    let p = dir.join("g.json");
    std::fs::write(&p, h).unwrap();
    p
}

#[test]
fn solves_a_dump_and_reports_timing() {
    let d = tmpdir("ok");
    let (rows, cols) = (4, 5);
    let mut g = vec![1u8; rows * cols];
    g[0] = 2;
    g[7] = 0;
    let h = write_dump(&d, rows, cols, &g);
    let out = d.join("g.f32");
    let o = planner(&[
        "fmm",
        "--grid",
        h.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--repeat",
        "3",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(line["rows"], 4);
    assert_eq!(line["repeat"], 3);
    assert_eq!(line["order"], 2);
    assert!(line["median_ms"].as_f64().unwrap() >= 0.0);
    let bytes = std::fs::read(&out).unwrap();
    let f: Vec<f32> = bytes
        .chunks(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    assert_eq!(f.len(), rows * cols);
    assert_eq!(f[0], 0.0);
    assert!(f[7].is_nan());
    assert!((f[4] - 4.0).abs() < 1e-5);
}

#[test]
fn errors_exit_2() {
    let d = tmpdir("err");
    let missing = d.join("nope.json");
    let o = planner(&[
        "fmm",
        "--grid",
        missing.to_str().unwrap(),
        "--out",
        "/tmp/x.f32",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot read header"));

    let bad = d.join("bad.json");
    std::fs::write(&bad, "{not json").unwrap();
    let o = planner(&["fmm", "--grid", bad.to_str().unwrap(), "--repeat", "1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad JSON"));

    let h = write_dump(&d, 3, 3, &[1u8; 8]);
    let o = planner(&["fmm", "--grid", h.to_str().unwrap(), "--repeat", "1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bytes"));

    let o = planner(&["fmm", "--grid", h.to_str().unwrap(), "--order", "3"]);
    assert_eq!(o.status.code(), Some(2));
    let o = planner(&["bogus"]);
    assert_eq!(o.status.code(), Some(2));
    // Without a subcommand the binary is the planner process: a missing config is exit 2.
    let o = planner(&["--config", "/nonexistent/mfnp.toml"]);
    assert_eq!(o.status.code(), Some(2));
}
