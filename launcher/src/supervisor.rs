//! `mfnp run`: starts the graph from one config, restarts a crashed process with a back-off, stops
//! everything on Ctrl-C or SIGTERM, and says what runs where.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use mfnp_shared::config::{Config, FrameSourceKind, RunMode};
use mfnp_shared::runtime::{init_tracing, Shutdown};

use crate::child::Supervised;

/// A process that has run this long without crashing gets its back-off reset.
const STABLE_AFTER: Duration = Duration::from_secs(60);

pub fn run_command(args: &[String]) -> Result<(), String> {
    let mut config_path = None;
    let mut prefix = None;
    let mut profile_dir = None;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--config" | "-c" => {
                config_path = Some(PathBuf::from(it.next().ok_or("--config needs a path")?))
            }
            "--prefix" => prefix = Some(it.next().ok_or("--prefix needs a value")?.clone()),
            "--profile" => {
                profile_dir = Some(it.next().ok_or("--profile needs a directory")?.clone())
            }
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    let mut cfg = match &config_path {
        Some(p) => Config::load(p).map_err(|e| e.to_string())?,
        None => Config::default(),
    };
    if let Some(p) = prefix {
        cfg.graph.prefix = p;
    }
    if let Some(d) = profile_dir {
        // Absolute, so that every child writes to the same place whatever its directory.
        let d = std::path::absolute(&d).map_err(|e| format!("--profile {d}: {e}"))?;
        cfg.profile.dir = d.display().to_string();
    }
    init_tracing("mfnp", &cfg.graph.log);
    let shutdown = Shutdown::install();
    let status = run_graph(&cfg, shutdown)?;
    if status.source_failed {
        return Err("the frame source failed".into());
    }
    Ok(())
}

/// Which processes a run needs when the config does not list them.
pub fn default_processes(cfg: &Config) -> Vec<String> {
    let mut v = vec!["perception", "mapper", "decider", "planner"];
    if cfg.graph.mode == RunMode::Realtime {
        v.push("go1-driver");
    }
    v.into_iter().map(String::from).collect()
}

/// The config every child gets: the user's, with the adjustments a run implies, written once.
pub fn effective_config(cfg: &Config) -> Config {
    let mut c = cfg.clone();
    if c.graph.mode == RunMode::Realtime && c.perception.source == FrameSourceKind::Simulator {
        // The simulated dog is the robot (or a fault proxy in front of it, in a soak).
        c.driver.robot = if c.sim.robot_proxy_addr.is_empty() {
            c.sim.go1_emulator_addr.clone()
        } else {
            c.sim.robot_proxy_addr.clone()
        };
    }
    if c.launcher.processes.iter().any(|p| p == "recorder") && c.record.path.is_empty() {
        // One name for the recorder and for the launcher that waits for the file.
        c.record.path = mfnp_recorder::output_path(&c).display().to_string();
    }
    c
}

/// Holds back the other processes until the recorder has created its file, which it does only
/// once every subscriber is in place: frames have no history, so a frame sent earlier is lost.
struct RecorderGate {
    path: PathBuf,
    since: std::time::SystemTime,
    started: Instant,
    open: bool,
}

impl RecorderGate {
    fn new(path: &str) -> Self {
        Self {
            path: PathBuf::from(path),
            // File times are coarse (kernel ticks): allow for a stamp slightly before now.
            since: std::time::SystemTime::now() - Duration::from_secs(1),
            started: Instant::now(),
            open: false,
        }
    }

    fn open(&mut self) -> bool {
        if !self.open {
            let fresh = std::fs::metadata(&self.path)
                .and_then(|m| m.modified())
                .is_ok_and(|t| t >= self.since);
            if fresh {
                self.open = true;
            } else if self.started.elapsed() > Duration::from_secs(10) {
                tracing::warn!(path = %self.path.display(), "the recorder has not created its file; starting the graph anyway");
                self.open = true;
            }
        }
        self.open
    }
}

pub fn bin_dir(cfg: &Config) -> Result<PathBuf, String> {
    if !cfg.launcher.bin_dir.is_empty() {
        return Ok(PathBuf::from(&cfg.launcher.bin_dir));
    }
    let exe = std::env::current_exe().map_err(|e| format!("cannot find own binary: {e}"))?;
    Ok(exe.parent().unwrap_or(Path::new(".")).to_path_buf())
}

pub struct GraphStatus {
    pub source_failed: bool,
}

/// Runs the graph until shutdown or until the frame source finishes (exit 0).
pub fn run_graph(cfg: &Config, shutdown: Shutdown) -> Result<GraphStatus, String> {
    let cfg = effective_config(cfg);
    let dir =
        std::env::temp_dir().join(format!("mfnp-{}-{}", cfg.graph.prefix, std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let cfg_file = dir.join("config.toml");
    std::fs::write(&cfg_file, cfg.to_toml()).map_err(|e| format!("{}: {e}", cfg_file.display()))?;
    let bins = bin_dir(&cfg)?;
    let names = if cfg.launcher.processes.is_empty() {
        default_processes(&cfg)
    } else {
        cfg.launcher.processes.clone()
    };
    let mut children: Vec<Supervised> = names
        .iter()
        .map(|n| Supervised::new(n, &bins, &cfg_file))
        .collect();
    for c in &children {
        if !c.binary.exists() {
            return Err(format!(
                "process binary {} not found (build with `cargo build --release`)",
                c.binary.display()
            ));
        }
    }
    let base = Duration::from_millis(cfg.launcher.restart_backoff_ms);
    let max = Duration::from_millis(cfg.launcher.max_backoff_ms);
    let mut printed = false;
    let mut source_failed = false;
    let mut source_done = false;
    let mut gate = names
        .iter()
        .any(|n| n == "recorder")
        .then(|| RecorderGate::new(&cfg.record.path));
    while !shutdown.requested() && !source_done {
        let now = Instant::now();
        let gate_open = gate.as_mut().is_none_or(RecorderGate::open);
        for c in children.iter_mut() {
            if let Some(child) = c.child.as_mut() {
                if let Ok(Some(status)) = child.try_wait() {
                    c.child = None;
                    if status.success() {
                        c.finished = true;
                        tracing::info!(process = %c.name, "finished");
                        if c.name == "perception" {
                            source_done = true;
                        }
                        continue;
                    }
                    if c.started_at.is_some_and(|t| t.elapsed() > STABLE_AFTER) {
                        c.backoff = Duration::ZERO;
                        c.restarts = 0;
                    }
                    c.backoff = if c.backoff.is_zero() {
                        base
                    } else {
                        (c.backoff * 2).min(max)
                    };
                    c.restarts += 1;
                    if c.restarts > cfg.launcher.max_restarts {
                        tracing::error!(process = %c.name, %status, "crashed too often, giving up");
                        c.gave_up = true;
                        if c.name == "perception" {
                            source_failed = true;
                            source_done = true;
                        }
                        continue;
                    }
                    tracing::warn!(process = %c.name, %status, backoff_ms = c.backoff.as_millis() as u64, restart = c.restarts, "exited; restarting");
                    c.next_start = Some(now + c.backoff);
                }
            }
            if c.child.is_none()
                && !c.finished
                && !c.gave_up
                && c.next_start.is_some_and(|t| now >= t)
                && (gate_open || c.name == "recorder")
            {
                match c.start() {
                    Ok(()) => {
                        if printed {
                            tracing::info!(process = %c.name, pid = c.pid().unwrap_or(0), "restarted");
                        }
                    }
                    Err(e) => {
                        tracing::error!(process = %c.name, error = %e, "cannot start");
                        c.next_start = Some(now + max);
                    }
                }
            }
        }
        if !printed && children.iter().all(|c| c.child.is_some()) {
            print_table(&children, &cfg, &cfg_file);
            printed = true;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    stop_all(
        &mut children,
        Duration::from_millis(cfg.launcher.stop_timeout_ms),
    );
    let _ = std::fs::remove_dir_all(&dir);
    Ok(GraphStatus { source_failed })
}

fn print_table(children: &[Supervised], cfg: &Config, cfg_file: &Path) {
    eprintln!(
        "mfnp: graph {:?} ({:?} mode), config {}",
        cfg.graph.prefix,
        cfg.graph.mode,
        cfg_file.display()
    );
    eprintln!("  {:<12} {:>8}  binary", "process", "pid");
    for c in children {
        eprintln!(
            "  {:<12} {:>8}  {}",
            c.name,
            c.pid().unwrap_or(0),
            c.binary.display()
        );
    }
}

/// SIGTERM to all, then SIGKILL whoever is still there after `timeout`.
fn stop_all(children: &mut [Supervised], timeout: Duration) {
    for c in children.iter() {
        c.signal(libc::SIGTERM);
    }
    let deadline = Instant::now() + timeout;
    loop {
        let mut alive = 0;
        for c in children.iter_mut() {
            if let Some(child) = c.child.as_mut() {
                match child.try_wait() {
                    Ok(Some(_)) | Err(_) => c.child = None,
                    Ok(None) => alive += 1,
                }
            }
        }
        if alive == 0 {
            return;
        }
        if Instant::now() >= deadline {
            for c in children.iter_mut() {
                if let Some(mut child) = c.child.take() {
                    tracing::warn!(process = %c.name, "did not stop in time; killing");
                    let _ = child.kill();
                    let _ = child.wait();
                }
            }
            return;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}
