//! `mfnp record`, `mfnp replay` and `mfnp recording info`.
//!
//! - `mfnp record [--config FILE] [--out FILE] [--prefix P]`: the graph of `mfnp run` plus the
//!   recorder, which is started first; the other processes start once its file exists (every
//!   subscriber is in place, so no frame is missed). Ctrl-C stops everything and the recorder
//!   finishes the file.
//! - `mfnp replay --recording FILE [--config FILE] [--record OUT] [--pace mapper|recorded]
//!   [--prefix P]`: perception replays the recording into the mapper (or into
//!   `launcher.processes`); with `--record` the recorder records the replay. Ends when the
//!   recording has been played.
//! - `mfnp recording info FILE`: checks a recording and prints its topics and message counts.

use std::path::PathBuf;

use mfnp_shared::config::{Config, FrameSourceKind, ReplayPace};
use mfnp_shared::runtime::{init_tracing, Shutdown};

use crate::supervisor::{default_processes, run_graph};

fn load(config: &Option<PathBuf>) -> Result<Config, String> {
    match config {
        Some(p) => Config::load(p).map_err(|e| e.to_string()),
        None => Ok(Config::default()),
    }
}

fn with_recorder(mut v: Vec<String>) -> Vec<String> {
    v.retain(|p| p != "recorder");
    v.insert(0, "recorder".into());
    v
}

pub fn record_command(args: &[String]) -> Result<(), String> {
    let (mut config, mut out, mut prefix) = (None, None, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut v = || it.next().cloned().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--config" | "-c" => config = Some(PathBuf::from(v()?)),
            "--out" | "-o" => out = Some(v()?),
            "--prefix" => prefix = Some(v()?),
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    let mut cfg = load(&config)?;
    if let Some(p) = prefix {
        cfg.graph.prefix = p;
    }
    if let Some(o) = out {
        cfg.record.path = o;
    }
    let procs = if cfg.launcher.processes.is_empty() {
        default_processes(&cfg)
    } else {
        cfg.launcher.processes.clone()
    };
    cfg.launcher.processes = with_recorder(procs);
    init_tracing("mfnp", &cfg.graph.log);
    let path = mfnp_recorder::output_path(&cfg);
    cfg.record.path = path.display().to_string();
    eprintln!("mfnp: recording to {}", path.display());
    let status = run_graph(&cfg, Shutdown::install())?;
    print_info(&path)?;
    if status.source_failed {
        return Err("the frame source failed".into());
    }
    Ok(())
}

pub fn replay_command(args: &[String]) -> Result<(), String> {
    let (mut config, mut recording, mut record, mut prefix, mut pace) =
        (None, None, None, None, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut v = || it.next().cloned().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--config" | "-c" => config = Some(PathBuf::from(v()?)),
            "--recording" | "-r" => recording = Some(v()?),
            "--record" => record = Some(v()?),
            "--prefix" => prefix = Some(v()?),
            "--pace" => {
                pace = Some(match v()?.as_str() {
                    "mapper" => ReplayPace::Mapper,
                    "recorded" => ReplayPace::Recorded,
                    other => return Err(format!("--pace: {other:?} is not mapper or recorded")),
                })
            }
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    let recording = recording.ok_or("replay needs --recording FILE")?;
    let mut cfg = load(&config)?;
    if let Some(p) = prefix {
        cfg.graph.prefix = p;
    }
    cfg.perception.source = FrameSourceKind::Replay;
    cfg.perception.replay_path = recording.clone();
    if let Some(p) = pace {
        cfg.replay.pace = p;
    }
    init_tracing("mfnp", &cfg.graph.log);
    // Fail here, with the reason, rather than in a restarting child.
    let scan = mfnp_recorder::scan(std::path::Path::new(&recording))?;
    eprintln!(
        "mfnp: replaying {recording}: {} frames over {:.1} s, pace {:?}",
        scan.raw_count(mfnp_recorder::Kind::Frame),
        (scan.last_log_ns - scan.first_log_ns) as f64 / 1e9,
        cfg.replay.pace
    );
    let mut procs = if cfg.launcher.processes.is_empty() {
        vec!["perception".to_string(), "mapper".to_string()]
    } else {
        cfg.launcher.processes.clone()
    };
    if let Some(out) = &record {
        cfg.record.path = out.clone();
        procs = with_recorder(procs);
    }
    cfg.launcher.processes = procs;
    let status = run_graph(&cfg, Shutdown::install())?;
    if let Some(out) = &record {
        print_info(std::path::Path::new(out))?;
    }
    if status.source_failed {
        return Err("the replay source failed".into());
    }
    Ok(())
}

pub fn recording_command(args: &[String]) -> Result<(), String> {
    match (args.first().map(String::as_str), args.get(1)) {
        (Some("info"), Some(path)) => print_info(std::path::Path::new(path)),
        _ => Err("usage: mfnp recording info FILE".into()),
    }
}

fn print_info(path: &std::path::Path) -> Result<(), String> {
    let s = mfnp_recorder::scan(path)?;
    let secs = (s.last_log_ns.saturating_sub(s.first_log_ns)) as f64 / 1e9;
    println!(
        "{}: {:.1} MB, {:.1} s, {:.1} MB/min",
        path.display(),
        s.bytes as f64 / 1e6,
        secs,
        if secs > 0.0 {
            s.bytes as f64 / 1e6 / secs * 60.0
        } else {
            0.0
        }
    );
    println!("  {:<24} {:>8}  schema", "topic", "messages");
    for (topic, n) in &s.topics {
        println!(
            "  {:<24} {:>8}  {}",
            topic,
            n,
            s.schemas.get(topic).map_or("", String::as_str)
        );
    }
    Ok(())
}
