//! Map-update benchmark; see `mfnp_mapper::bench`.

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match mfnp_mapper::bench_cli(&args) {
        Ok(out) => println!("{}", out.trim_end()),
        Err(e) => {
            eprintln!("map_bench: {e}");
            std::process::exit(2);
        }
    }
}
