//! The benchmark binary runs and prints its tables (a few iterations only).

#[test]
fn perception_bench_runs() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_perception_bench"))
        .args([
            "--iterations",
            "3",
            "--model-iterations",
            "2",
            "--skip-stack",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("**total, noise on**") && text.contains("| tiny_seg | 160x120 |"),
        "{text}"
    );
    assert!(!text.contains("load failed"), "{text}");
}
