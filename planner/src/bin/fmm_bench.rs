//! Side-by-side FMM benchmark: ours vs scikit-fmm (order 2) on the grids `fmm_bench.py dump`
//! writes, in one run, with the accuracy from `fmm_bench.py compare`. A breadth-first flood of
//! the same cells from the goal (`reach`) is timed too: what visiting them in a plain queue
//! costs, so "ours / flood" says how far the march is from the cost of reaching every cell.
//!
//! cargo run --release -p mfnp-planner --bin fmm_bench -- [--sizes 480,960,2400] [--runs N]
//!     [--dir /tmp/mfnp_fmm_bench] [--anchor /work/shared/bench]

use mfnp_planner::fmm::{FastMarcher, SolveOptions};
use mfnp_planner::fmm_cli::{load_dump, median, time_solves, write_f32, DumpedGrid};
use mfnp_planner::reach::Reach;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

struct Args {
    sizes: String,
    runs: usize,
    dir: PathBuf,
    anchor: PathBuf,
}

fn parse() -> Result<Args, String> {
    let mut a = Args {
        sizes: "480,960,2400".into(),
        runs: 0,
        dir: PathBuf::from("/tmp/mfnp_fmm_bench"),
        anchor: PathBuf::from("/work/shared/bench"),
    };
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let v = it.next().ok_or(format!("{k} needs a value"))?;
        match k.as_str() {
            "--sizes" => a.sizes = v,
            "--runs" => a.runs = v.parse().map_err(|_| format!("bad --runs {v}"))?,
            "--dir" => a.dir = v.into(),
            "--anchor" => a.anchor = v.into(),
            _ => return Err(format!("unknown argument {k}")),
        }
    }
    Ok(a)
}

/// Run an anchor subcommand through its venv wrapper; stdout on success.
fn anchor(a: &Args, args: &[&str]) -> Result<String, String> {
    let out = Command::new("bash")
        .arg(a.anchor.join("run.sh"))
        .arg("fmm_bench.py")
        .args(args)
        .output()
        .map_err(|e| format!("cannot run the anchor: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "anchor {args:?} failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Median ms of `runs` floods from the first goal cell over the free cells (NaN without a goal).
fn time_flood(g: &DumpedGrid, runs: usize) -> f64 {
    let Some(goal) = g.codes.iter().position(|&c| c == 2) else {
        return f64::NAN;
    };
    let start = (goal / g.cols, goal % g.cols);
    let mut reach = Reach::default();
    let mut ms: Vec<f64> = (0..runs.max(1))
        .map(|_| {
            let t0 = Instant::now();
            // Without sources it floods every cell connected to the start.
            let _ = reach.flood(&g.codes, g.rows, g.cols, start, None);
            t0.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    median(&mut ms)
}

fn default_runs(n: usize) -> usize {
    match n {
        0..=480 => 21,
        481..=960 => 11,
        _ => 5,
    }
}

fn run() -> Result<(), String> {
    let a = parse()?;
    std::fs::create_dir_all(&a.dir).map_err(|e| e.to_string())?;
    let sizes: Vec<usize> = a
        .sizes
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let names: Vec<String> = sizes
        .iter()
        .flat_map(|n| ["free", "obst"].map(|k| format!("{k}_{n}")))
        .collect();
    let dir = a.dir.to_string_lossy().into_owned();
    if names
        .iter()
        .any(|n| !a.dir.join(format!("{n}.json")).exists())
    {
        eprintln!("# dumping grids into {dir} (first run creates the anchor venv)");
        anchor(&a, &["dump", "--out", &dir, "--sizes", &a.sizes])?;
    }
    eprintln!("# timing scikit-fmm (order 2)");
    let json = a.dir.join("skfmm_bench.json");
    let js = json.to_string_lossy().into_owned();
    let runs = a.runs.to_string();
    let mut bargs = vec!["bench", "--sizes", &a.sizes, "--orders", "2", "--json", &js];
    if a.runs > 0 {
        bargs.extend(["--runs", &runs]);
    }
    anchor(&a, &bargs)?;
    let text = std::fs::read_to_string(&json).map_err(|e| e.to_string())?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    let rows = v["rows"].as_array().cloned().unwrap_or_default();
    let sk = |name: &str, kind: &str| {
        rows.iter()
            .find(|r| r["grid"] == name && r["order"] == 2)
            .and_then(|r| r["skfmm_distance"][kind]["median_ms"].as_f64())
            .unwrap_or(f64::NAN)
    };
    println!(
        "{:<10} {:>5} | {:>9} {:>9} {:>9} | {:>10} {:>10} | {:>9} {:>9} | {:>8} {:>10} | {:>8} {:>9}",
        "grid",
        "runs",
        "ours wall",
        "ours min",
        "ours cpu",
        "skfmm wall",
        "skfmm cpu",
        "x (wall)",
        "x (cpu)",
        "flood",
        "ours/flood",
        "max err",
        "mean err"
    );
    let mut fm = FastMarcher::new();
    for name in &names {
        let header = a.dir.join(format!("{name}.json"));
        let g = load_dump(&header).map_err(|e| e.0)?;
        let runs = if a.runs > 0 {
            a.runs
        } else {
            default_runs(g.rows.max(g.cols))
        };
        let opts = SolveOptions::default();
        let t = time_solves(&mut fm, &g, &opts, runs).map_err(|e| e.0)?;
        let mut field = vec![0f32; g.rows * g.cols];
        fm.write_field(&mut field, f32::NAN)
            .map_err(|e| e.to_string())?;
        let cand = a.dir.join(format!("{name}.ours.f32"));
        write_f32(&cand, &field).map_err(|e| e.0)?;
        let cmp = anchor(
            &a,
            &[
                "compare",
                "--header",
                &header.to_string_lossy(),
                "--candidate",
                &cand.to_string_lossy(),
            ],
        )?;
        let c: serde_json::Value = serde_json::from_str(&cmp).map_err(|e| e.to_string())?;
        let (wall, cpu) = (sk(name, "wall"), sk(name, "cpu"));
        let ours_cpu = t.cpu_mean_ms.unwrap_or(f64::NAN);
        let flood = time_flood(&g, runs);
        println!(
            "{:<10} {:>5} | {:>9.2} {:>9.2} {:>9.2} | {:>10.2} {:>10.2} | {:>8.1}x {:>8.1}x | {:>8.2} {:>9.1}x | {:>8.4} {:>9.5}",
            name,
            runs,
            t.median_ms,
            t.min_ms,
            ours_cpu,
            wall,
            cpu,
            wall / t.median_ms,
            cpu / ours_cpu,
            flood,
            t.median_ms / flood,
            c["max_abs_err"].as_f64().unwrap_or(f64::NAN),
            c["mean_abs_err"].as_f64().unwrap_or(f64::NAN),
        );
    }
    println!(
        "# ms, one thread: wall = median of runs; ours cpu = mean thread CPU; skfmm cpu = median thread CPU; x = skfmm / ours; flood = median wall of a breadth-first flood of the same cells"
    );
    println!(
        "# errors vs scikit-fmm order 2 on reachable cells, in cells; files in {}",
        Path::new(&dir).display()
    );
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmm_bench: {e}");
            ExitCode::from(2)
        }
    }
}
