//! `mapper [--config FILE]`: the mapper process. `mapper bench --frame NAME.json --repeat N`:
//! one JSON line with the median and p99 update time for a frame dumped by semexp_map_bench.py.

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("bench") {
        return match mfnp_mapper::bench_cli(&args[1..]) {
            Ok(line) => {
                println!("{line}");
                std::process::ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("mapper bench: {e}");
                std::process::ExitCode::from(2)
            }
        };
    }
    mfnp_shared::runtime::process_main("mapper", |args, shutdown| {
        mfnp_mapper::process::run(&args.config, shutdown).map_err(Into::into)
    })
}
