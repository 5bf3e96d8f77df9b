//! Rough codec throughput: `cargo run --release -p mfnp-go1-driver --bin codec_bench`.
//! Runs well under a second; numbers are indicative only (shared machine).

use std::hint::black_box;
use std::time::Instant;

use mfnp_go1_driver::protocol::{crc, CrcForm, HighCmd, HighState};

fn measure(name: &str, iters: u32, bytes: usize, mut f: impl FnMut()) {
    let t = Instant::now();
    for _ in 0..iters {
        f();
    }
    let s = t.elapsed().as_secs_f64();
    println!(
        "{name:<28} {:>9.0} ns/op {:>9.1} MB/s",
        s * 1e9 / f64::from(iters),
        bytes as f64 * f64::from(iters) / s / 1e6
    );
}

fn main() {
    let cmd = HighCmd {
        mode: 2,
        gait_type: 1,
        velocity: [0.3, -0.1],
        ..HighCmd::default()
    };
    let state = HighState::default();
    let state_bytes = state.encode(CrcForm::Encrypted);
    let cmd_bytes = cmd.encode();
    let n = 20_000;
    measure("crc32 table (1080 B)", n, 1080, || {
        black_box(crc::crc32(black_box(&state_bytes[..1080])));
    });
    measure("crc32 bitwise (1080 B)", n / 10, 1080, || {
        black_box(crc::crc32_bitwise(black_box(&state_bytes[..1080])));
    });
    measure("HighCmd encode", n, 129, || {
        black_box(black_box(&cmd).encode());
    });
    measure("HighCmd decode", n, 129, || {
        let _ = black_box(HighCmd::decode(black_box(&cmd_bytes)));
    });
    measure("HighState encode", n, 1087, || {
        black_box(black_box(&state).encode(CrcForm::Encrypted));
    });
    measure("HighState decode", n, 1087, || {
        let _ = black_box(HighState::decode(black_box(&state_bytes)));
    });
}
