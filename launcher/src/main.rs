//! `mfnp`: one command for the whole graph.
//!
//! - `mfnp run [--config FILE]`: start and supervise the process graph.
//! - `mfnp eval --set SET --policy NAME --out DIR [--config FILE] [--jobs N] [--realtime]`: run an
//!   episode set (in lockstep, or in real time).
//! - `mfnp soak [--duration SECS] [--out DIR] [--robot IP:PORT]`: faults on a schedule, checks.
//! - `mfnp record` / `mfnp replay` / `mfnp recording info`: MCAP recordings (docs/recording.md).
//! - `mfnp contract`: print the message contract (docs/contract.md).
//! - `mfnp profile DIR [--svg OUT.svg]`: latency percentiles from the processes' profile files.
//! - `mfnp config check FILE` / `mfnp config defaults`.

mod child;
mod eval;
mod eval_realtime;
mod profile;
mod record;
mod soak;
mod supervisor;

use std::process::ExitCode;

use mfnp_shared::config::Config;

const USAGE: &str = "usage:
  mfnp run [--config FILE] [--prefix P] [--profile DIR]
  mfnp eval --set val-mini|val|tune|START..END[:N,N...] --policy NAME --out DIR [--config FILE] [--jobs N] [--limit N] [--noisy] [--realtime]
    policies: oracle random mfnp single-floor mfnp-no-time mfnp-no-objects mfnp-no-explored mfnp-no-llm
  mfnp soak [--config FILE] [--duration SECS] [--out DIR] [--robot IP:PORT] [--seed N]
  mfnp record [--config FILE] [--out FILE.mcap] [--prefix P]
  mfnp replay --recording FILE.mcap [--config FILE] [--record OUT.mcap] [--pace mapper|recorded] [--prefix P]
  mfnp recording info FILE.mcap
  mfnp contract
  mfnp profile DIR [--svg OUT.svg] [--only SPAN,...]   (files from `mfnp run --profile DIR`)
  mfnp config check FILE | mfnp config defaults";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        Some("run") => supervisor::run_command(&args[1..]),
        Some("eval") => eval::eval_command(&args[1..]),
        Some("soak") => soak::soak_command(&args[1..]),
        Some("profile") => profile::profile_command(&args[1..]),
        Some("record") => record::record_command(&args[1..]),
        Some("replay") => record::replay_command(&args[1..]),
        Some("recording") => record::recording_command(&args[1..]),
        Some("contract") => {
            print!("{}", mfnp_shared::msg::layout::render_markdown());
            Ok(())
        }
        Some("config") => config_command(&args[1..]),
        _ => Err(USAGE.to_string()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mfnp: {e}");
            ExitCode::from(2)
        }
    }
}

fn config_command(args: &[String]) -> Result<(), String> {
    match args.first().map(String::as_str) {
        Some("defaults") => {
            print!("{}", Config::default().to_toml());
            Ok(())
        }
        Some("check") => {
            let path = args.get(1).ok_or("config check needs a FILE")?;
            Config::load(std::path::Path::new(path)).map_err(|e| e.to_string())?;
            println!("{path}: ok");
            Ok(())
        }
        _ => Err(USAGE.to_string()),
    }
}
