//! `planner [--config FILE]`: the planner process (real-time loop or lockstep answers).
//! `planner fmm --grid NAME.json --out NAME.f32 [--repeat N] [--order 1|2]`: solve a dumped grid.

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("fmm") {
        return match mfnp_planner::fmm_cli::run(&args[1..]) {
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
        };
    }
    mfnp_shared::runtime::process_main("planner", |args, shutdown| {
        mfnp_planner::control_loop::run(&args.config, shutdown).map_err(Into::into)
    })
}
