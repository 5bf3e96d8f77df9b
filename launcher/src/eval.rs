//! `mfnp eval --set SET --policy NAME --out DIR [--config FILE] [--jobs N] [--limit N] [--noisy]
//! [--realtime]`
//!
//! Reference policies (`oracle`, `random`) run in-process in the simulator. Every other policy is
//! the real process graph in lockstep mode: `mfnp` (the full policy), `single-floor` (stair policy
//! off, L3MVN-like), and the ablations `mfnp-no-time`, `mfnp-no-objects`, `mfnp-no-explored`,
//! `mfnp-no-llm`. With `--jobs N` the set is split over N graphs under different prefixes (episode
//! i goes to graph i mod N). Results are per-episode JSON lines (`DIR/results.jsonl`) and
//! `DIR/summary.json` (sr, spl, dtg overall and per split). An interrupted run resumes: finished
//! episodes are not run again. `--realtime` runs the graph in real time instead, one episode
//! after another (`eval_realtime.rs`).

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use mfnp_shared::config::{Config, RunMode};
use mfnp_shared::runtime::{init_tracing, Shutdown};
use mfnp_sim::{episode, metrics, policy, run_episodes, EpisodeResult};

use crate::eval_realtime::run_realtime;
use crate::supervisor::run_graph;

pub const POLICIES: [&str; 8] = [
    "oracle",
    "random",
    "mfnp",
    "single-floor",
    "mfnp-no-time",
    "mfnp-no-objects",
    "mfnp-no-explored",
    "mfnp-no-llm",
];

struct Args {
    set: String,
    policy: String,
    out: PathBuf,
    config: Option<PathBuf>,
    jobs: usize,
    limit: u32,
    noisy: bool,
    realtime: bool,
}

fn parse(args: &[String]) -> Result<Args, String> {
    let mut a = Args {
        set: String::new(),
        policy: String::new(),
        out: PathBuf::new(),
        config: None,
        jobs: 2,
        limit: 0,
        noisy: false,
        realtime: false,
    };
    let mut it = args.iter();
    while let Some(k) = it.next() {
        let mut v = || it.next().cloned().ok_or(format!("{k} needs a value"));
        match k.as_str() {
            "--set" => a.set = v()?,
            "--policy" => a.policy = v()?,
            "--out" => a.out = PathBuf::from(v()?),
            "--config" | "-c" => a.config = Some(PathBuf::from(v()?)),
            "--jobs" => a.jobs = v()?.parse().map_err(|e| format!("--jobs: {e}"))?,
            "--limit" => a.limit = v()?.parse().map_err(|e| format!("--limit: {e}"))?,
            "--noisy" => a.noisy = true,
            "--realtime" => a.realtime = true,
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    if a.set.is_empty() || a.policy.is_empty() || a.out.as_os_str().is_empty() {
        return Err("eval needs --set, --policy and --out".into());
    }
    if a.realtime && (a.policy == "oracle" || a.policy == "random") {
        return Err(format!(
            "--realtime runs the process graph; {:?} runs in the simulator alone",
            a.policy
        ));
    }
    if !POLICIES.contains(&a.policy.as_str()) {
        return Err(format!(
            "unknown policy {:?}; one of {}",
            a.policy,
            POLICIES.join(", ")
        ));
    }
    a.jobs = a.jobs.clamp(1, 8);
    Ok(a)
}

/// The config a policy name stands for.
pub fn policy_config(base: &Config, policy: &str) -> Config {
    let mut c = base.clone();
    let s = &mut c.decider.stair;
    match policy {
        "single-floor" => c.decider.stair_policy = false,
        "mfnp-no-time" => s.w_time = 0.0,
        "mfnp-no-objects" => s.w_objects = 0.0,
        "mfnp-no-explored" => s.w_explored = 0.0,
        "mfnp-no-llm" => {
            s.w_llm = 0.0;
            c.decider.llm.url.clear();
        }
        _ => {}
    }
    c
}

pub(crate) fn read_results(path: &Path) -> Vec<EpisodeResult> {
    std::fs::read_to_string(path)
        .unwrap_or_default()
        .lines()
        .filter_map(|l| serde_json::from_str(l).ok())
        .collect()
}

fn write_outputs(out: &Path, results: &[EpisodeResult]) -> Result<metrics::SplitSummary, String> {
    let mut text = String::new();
    for r in results {
        text.push_str(&serde_json::to_string(r).map_err(|e| e.to_string())?);
        text.push('\n');
    }
    std::fs::write(out.join("results.jsonl"), text).map_err(|e| e.to_string())?;
    let s = metrics::summarize(results);
    std::fs::write(
        out.join("summary.json"),
        serde_json::to_string_pretty(&s).map_err(|e| e.to_string())?,
    )
    .map_err(|e| e.to_string())?;
    Ok(s)
}

fn print_summary(policy: &str, set: &str, s: &metrics::SplitSummary, secs: f64) {
    println!("policy {policy} on {set}: {} episodes in {secs:.0} s", s.n);
    println!("| split | n | SR | SPL | DTG (m) |");
    println!("|---|---:|---:|---:|---:|");
    println!(
        "| all | {} | {:.3} | {:.3} | {:.2} |",
        s.n, s.sr, s.spl, s.dtg
    );
    println!(
        "| same floor | {} | {:.3} | {:.3} | {:.2} |",
        s.same_floor.n, s.same_floor.sr, s.same_floor.spl, s.same_floor.dtg
    );
    println!(
        "| other floor | {} | {:.3} | {:.3} | {:.2} |",
        s.other_floor.n, s.other_floor.sr, s.other_floor.spl, s.other_floor.dtg
    );
}

pub fn eval_command(args: &[String]) -> Result<(), String> {
    let a = parse(args)?;
    let mut base = match &a.config {
        Some(p) => Config::load(p).map_err(|e| e.to_string())?,
        None => Config::default(),
    };
    init_tracing("mfnp", &base.graph.log);
    std::fs::create_dir_all(&a.out).map_err(|e| format!("{}: {e}", a.out.display()))?;
    let mut set = episode::named_set(&a.set).ok_or(format!("unknown episode set {:?}", a.set))?;
    if a.limit > 0 {
        set.episodes.truncate(a.limit as usize);
    }
    let t0 = Instant::now();
    if a.policy == "oracle" || a.policy == "random" {
        let report = if a.policy == "oracle" {
            run_episodes(&set.episodes, |_| policy::oracle, false)
        } else {
            run_episodes(
                &set.episodes,
                |ep| policy::random(policy::episode_seed(&ep.episode_id)),
                false,
            )
        };
        let s = write_outputs(&a.out, &report.results)?;
        print_summary(&a.policy, &a.set, &s, t0.elapsed().as_secs_f64());
        return Ok(());
    }
    base.sim.episodes = a.set.clone();
    base.sim.limit = 0;
    base.graph.mode = RunMode::Lockstep;
    base.perception.noise.enabled |= a.noisy;
    let cfg = policy_config(&base, &a.policy);
    let shutdown = Shutdown::install();
    if a.realtime {
        let results = run_realtime(&cfg, &set.episodes, &a.set, &a.out, shutdown)?;
        let s = write_outputs(&a.out, &results)?;
        print_summary(&a.policy, &a.set, &s, t0.elapsed().as_secs_f64());
        return finished(shutdown, results.len(), set.episodes.len());
    }
    let total = set.episodes.len();
    let jobs = a.jobs.min(total.max(1));
    let job_dirs: Vec<PathBuf> = (0..jobs).map(|j| a.out.join(format!("job{j}"))).collect();
    let handles: Vec<_> = (0..jobs)
        .map(|j| {
            let mut c = cfg.clone();
            c.graph.prefix = format!(
                "{}e{}j{j}_",
                cfg.graph.prefix.trim_end_matches('_'),
                std::process::id()
            );
            c.graph.root_path = format!("/tmp/mfnp-e{}j{j}/", std::process::id());
            c.sim.offset = j as u32;
            c.sim.stride = jobs as u32;
            c.sim.limit = if a.limit > 0 {
                a.limit.div_ceil(jobs as u32)
            } else {
                0
            };
            c.sim.out_dir = job_dirs[j].display().to_string();
            std::thread::spawn(move || run_graph(&c, shutdown))
        })
        .collect();
    let mut last = usize::MAX;
    while handles.iter().any(|h| !h.is_finished()) {
        let done: usize = job_dirs
            .iter()
            .map(|d| read_results(&d.join("results.jsonl")).len())
            .sum();
        if done != last {
            let secs = t0.elapsed().as_secs_f64();
            let eta = if done > 0 {
                secs / done as f64 * (total - done.min(total)) as f64
            } else {
                0.0
            };
            eprintln!("mfnp eval: {done}/{total} episodes, {secs:.0} s elapsed, ~{eta:.0} s left");
            last = done;
        }
        std::thread::sleep(Duration::from_millis(500));
    }
    let mut failed = Vec::new();
    for (j, h) in handles.into_iter().enumerate() {
        match h.join() {
            Ok(Ok(st)) if !st.source_failed => {}
            Ok(Ok(_)) => failed.push(format!("graph {j}: the simulator source failed")),
            Ok(Err(e)) => failed.push(format!("graph {j}: {e}")),
            Err(_) => failed.push(format!("graph {j}: panicked")),
        }
    }
    let mut results: Vec<EpisodeResult> = job_dirs
        .iter()
        .flat_map(|d| read_results(&d.join("results.jsonl")))
        .collect();
    // Set order, so the merged file is the same whatever the number of jobs.
    let order: Vec<&str> = set.episodes.iter().map(|e| e.episode_id.as_str()).collect();
    results.sort_by_key(|r| {
        order
            .iter()
            .position(|&id| id == r.episode_id)
            .unwrap_or(usize::MAX)
    });
    let s = write_outputs(&a.out, &results)?;
    print_summary(&a.policy, &a.set, &s, t0.elapsed().as_secs_f64());
    if !failed.is_empty() {
        return Err(failed.join("; "));
    }
    finished(shutdown, results.len(), set.episodes.len())
}

/// Ok when all `total` episodes (the set after `--limit`) have a result.
fn finished(shutdown: Shutdown, done: usize, total: usize) -> Result<(), String> {
    if shutdown.requested() {
        return Err(format!(
            "interrupted after {done}/{total} episodes; run the same command again to resume"
        ));
    }
    if done < total {
        return Err(format!("only {done}/{total} episodes finished"));
    }
    Ok(())
}
