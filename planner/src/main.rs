//! `planner` binary: subcommand dispatch on plain std::env::args.

use std::process::ExitCode;

const USAGE: &str =
    "usage: planner <subcommand> [args]\n  fmm   solve a dumped grid (planner fmm --help)";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((cmd, rest)) = args.split_first() else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    match cmd.as_str() {
        "fmm" => match mfnp_planner::fmm_cli::run(rest) {
            Ok(line) => {
                if let Some(l) = line {
                    println!("{l}");
                }
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("planner fmm: {e}");
                ExitCode::from(2)
            }
        },
        "-h" | "--help" | "help" => {
            println!("{USAGE}");
            ExitCode::SUCCESS
        }
        other => {
            eprintln!("planner: unknown subcommand '{other}'\n{USAGE}");
            ExitCode::from(2)
        }
    }
}
