//! The common start of every process binary: arguments, config, tracing, signals.

use std::path::PathBuf;

use crate::config::Config;

use super::Shutdown;

/// What a process binary was started with.
pub struct ProcessArgs {
    pub config: Config,
    pub config_path: Option<PathBuf>,
    /// Arguments after the known ones, for process-specific flags.
    pub rest: Vec<String>,
}

impl ProcessArgs {
    /// For processes that take no flags of their own: anything left over is a mistake.
    pub fn no_extra(&self) -> Result<(), String> {
        match self.rest.first() {
            None => Ok(()),
            Some(a) => Err(format!("unknown argument {a:?} (usage: --config FILE)")),
        }
    }
}

/// Parses `--config PATH` (optional: without it every key takes its default) and returns the
/// remaining arguments. Errors are printed by the caller.
pub fn parse_args(args: impl IntoIterator<Item = String>) -> Result<ProcessArgs, String> {
    let mut config_path = None;
    let mut rest = Vec::new();
    let mut it = args.into_iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--config" | "-c" => {
                config_path = Some(PathBuf::from(it.next().ok_or("--config needs a path")?));
            }
            _ => rest.push(a),
        }
    }
    let config = match &config_path {
        Some(p) => Config::load(p).map_err(|e| e.to_string())?,
        None => Config::default(),
    };
    Ok(ProcessArgs {
        config,
        config_path,
        rest,
    })
}

/// Runs a process that takes `--config FILE` only: see [`process_main_with_flags`].
pub fn process_main<F>(name: &str, body: F) -> std::process::ExitCode
where
    F: FnOnce(ProcessArgs, Shutdown) -> Result<(), Box<dyn std::error::Error>>,
{
    run_process(name, false, body)
}

/// Runs a process: parses arguments, sets up tracing and signal handling, calls `body`, and maps
/// its result to the exit code (0 ok, 1 runtime failure, 2 bad arguments or config). The process's
/// own flags are in `ProcessArgs::rest`.
pub fn process_main_with_flags<F>(name: &str, body: F) -> std::process::ExitCode
where
    F: FnOnce(ProcessArgs, Shutdown) -> Result<(), Box<dyn std::error::Error>>,
{
    run_process(name, true, body)
}

fn run_process<F>(name: &str, accepts_flags: bool, body: F) -> std::process::ExitCode
where
    F: FnOnce(ProcessArgs, Shutdown) -> Result<(), Box<dyn std::error::Error>>,
{
    let args = match parse_args(std::env::args().skip(1)) {
        Ok(a) if !accepts_flags && !a.rest.is_empty() => {
            eprintln!("{name}: {}", a.no_extra().err().unwrap_or_default());
            return std::process::ExitCode::from(2);
        }
        Ok(a) => a,
        Err(e) => {
            eprintln!("{name}: {e}");
            return std::process::ExitCode::from(2);
        }
    };
    super::init_tracing(name, &args.config.graph.log);
    let shutdown = Shutdown::install();
    tracing::info!(
        process = name,
        pid = std::process::id(),
        config = %args.config_path.as_ref().map_or("<defaults>".into(), |p| p.display().to_string()),
        prefix = %args.config.graph.prefix,
        "starting"
    );
    match body(args, shutdown) {
        Ok(()) => {
            tracing::info!(process = name, "stopped cleanly");
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            tracing::error!(process = name, error = %e, "failed");
            eprintln!("{name}: {e}");
            std::process::ExitCode::from(1)
        }
    }
}
