//! Cross-process round-trip latency: a 2.7 MB camera frame and a 5.5 MB map over iceoryx2
//! (zero-copy, busy polling and WaitSet wake-ups), an 8-byte iceoryx2 message, and the same
//! payloads copied through a Unix stream socket, all in one run. Prints a table.
//!
//! `cargo run --release -p mfnp-shared --bin ipc_bench [-- --iterations N]`
//!
//! The ping side writes the payload's header in place in the loaned sample (the frame's pixels are
//! not rewritten: that is the point of zero-copy), the echo process reads the header and answers
//! with an 8-byte acknowledgement. The socket path must copy every byte both into and out of the
//! kernel.

use std::io::{Read, Write};
use std::os::unix::net::{UnixListener, UnixStream};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use iceoryx2::prelude::*;
use mfnp_shared::config::GraphConfig;
use mfnp_shared::msg::{CameraFrame, LocalMap};
use mfnp_shared::runtime::{create_node, Inlet, Outlet, PlainData};
use mfnp_shared::services::PubSubSpec;

const PING: &str = "bench/ping";
const PONG: &str = "bench/pong";

fn spec(name: &'static str) -> PubSubSpec {
    PubSubSpec {
        name,
        max_publishers: 1,
        max_subscribers: 1,
        buffer: 1,
        borrowed: 1,
        history: 0,
        loaned: 1,
    }
}

fn graph(prefix: &str) -> GraphConfig {
    GraphConfig {
        prefix: prefix.into(),
        root_path: format!("/tmp/mfnp-bench-{prefix}/"),
        ..GraphConfig::default()
    }
}

trait Stamped: PlainData {
    fn set_seq(&mut self, s: u64);
    fn seq(&self) -> u64;
}
impl Stamped for CameraFrame {
    fn set_seq(&mut self, s: u64) {
        self.header.seq = s;
    }
    fn seq(&self) -> u64 {
        self.header.seq
    }
}
impl Stamped for LocalMap {
    fn set_seq(&mut self, s: u64) {
        self.header.seq = s;
    }
    fn seq(&self) -> u64 {
        self.header.seq
    }
}
impl Stamped for u64 {
    fn set_seq(&mut self, s: u64) {
        *self = s;
    }
    fn seq(&self) -> u64 {
        *self
    }
}

/// Waits for a sample: busy polling, or sleeping in a WaitSet until the event arrives.
fn recv_seq<T: Stamped>(inlet: &Inlet<T>, ws: Option<&WaitSet<ipc::Service>>) -> u64 {
    loop {
        if let Some(s) = inlet.next() {
            return s.seq();
        }
        if let Some(ws) = ws {
            let _ = ws.wait_and_process_once_with_timeout(
                |_| CallbackProgression::Stop,
                Duration::from_millis(100),
            );
            inlet.drain_wakeups();
        } else {
            std::hint::spin_loop();
        }
    }
}

fn echo_ipc<T: Stamped>(prefix: &str, iterations: usize, waitset: bool) {
    let node = create_node(&graph(prefix), "echo").expect("node");
    let inlet = Inlet::<T>::open(&node, spec(PING)).expect("ping inlet");
    let mut ack = Outlet::<u64>::open(&node, spec(PONG)).expect("pong outlet");
    let ws = WaitSetBuilder::new()
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<ipc::Service>()
        .expect("waitset");
    let _guard = ws.attach_notification(inlet.listener()).expect("attach");
    for _ in 0..iterations {
        let seq = recv_seq(&inlet, waitset.then_some(&ws));
        ack.publish(seq);
    }
}

fn ping_ipc<T: Stamped>(prefix: &str, iterations: usize, waitset: bool) -> Vec<f64> {
    let node = create_node(&graph(prefix), "ping").expect("node");
    let mut out = Outlet::<T>::open(&node, spec(PING)).expect("ping outlet");
    let ack = Inlet::<u64>::open(&node, spec(PONG)).expect("pong inlet");
    let ws = WaitSetBuilder::new()
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<ipc::Service>()
        .expect("waitset");
    let _guard = ws.attach_notification(ack.listener()).expect("attach");
    std::thread::sleep(Duration::from_millis(300)); // let the echo process connect
    let mut lat = Vec::with_capacity(iterations);
    for i in 0..iterations as u64 {
        let t = Instant::now();
        out.update_connections();
        out.publish_in_place(|m| {
            m.set_seq(i + 1);
            true
        });
        let got = recv_seq(&ack, waitset.then_some(&ws));
        assert_eq!(got, i + 1);
        lat.push(t.elapsed().as_secs_f64() * 1e6);
    }
    lat
}

fn socket_path(prefix: &str) -> String {
    format!("/tmp/mfnp-bench-{prefix}.sock")
}

fn echo_socket(prefix: &str, iterations: usize, size: usize) {
    let mut s = UnixStream::connect(socket_path(prefix)).expect("connect");
    let mut buf = vec![0u8; size];
    for _ in 0..iterations {
        s.read_exact(&mut buf).expect("read");
        s.write_all(&buf[..8]).expect("ack");
    }
}

fn ping_socket(prefix: &str, listener: UnixListener, iterations: usize, size: usize) -> Vec<f64> {
    let (mut s, _) = listener.accept().expect("accept");
    let mut payload = vec![7u8; size];
    let mut ack = [0u8; 8];
    let mut lat = Vec::with_capacity(iterations);
    for i in 0..iterations as u64 {
        let t = Instant::now();
        payload[..8].copy_from_slice(&(i + 1).to_le_bytes());
        s.write_all(&payload).expect("write");
        s.read_exact(&mut ack).expect("ack");
        assert_eq!(u64::from_le_bytes(ack), i + 1);
        lat.push(t.elapsed().as_secs_f64() * 1e6);
    }
    let _ = std::fs::remove_file(socket_path(prefix));
    lat
}

fn pct(v: &mut [f64], p: f64) -> f64 {
    v.sort_by(f64::total_cmp);
    v[((v.len() as f64 - 1.0) * p).round() as usize]
}

fn run_case(kind: &str, transport: &str, iterations: usize) -> Vec<f64> {
    let prefix = format!(
        "b{}{}",
        std::process::id(),
        kind.len() * 10 + transport.len()
    );
    let exe = std::env::current_exe().expect("exe");
    let listener = (transport == "socket").then(|| {
        let _ = std::fs::remove_file(socket_path(&prefix));
        UnixListener::bind(socket_path(&prefix)).expect("bind")
    });
    let mut child = Command::new(exe)
        .args(["--echo", kind, transport, &prefix, &iterations.to_string()])
        .stdout(Stdio::null())
        .spawn()
        .expect("spawn echo");
    let wait = transport == "waitset";
    let lat = match (kind, listener) {
        ("frame", Some(l)) => {
            ping_socket(&prefix, l, iterations, std::mem::size_of::<CameraFrame>())
        }
        ("map", Some(l)) => ping_socket(&prefix, l, iterations, std::mem::size_of::<LocalMap>()),
        ("u64", Some(l)) => ping_socket(&prefix, l, iterations, 8),
        ("frame", None) => ping_ipc::<CameraFrame>(&prefix, iterations, wait),
        ("map", None) => ping_ipc::<LocalMap>(&prefix, iterations, wait),
        _ => ping_ipc::<u64>(&prefix, iterations, wait),
    };
    let _ = child.wait();
    let _ = std::fs::remove_dir_all(format!("/tmp/mfnp-bench-{prefix}/"));
    lat
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("--echo") {
        let (kind, transport, prefix) = (&args[1], &args[2], &args[3]);
        let n: usize = args[4].parse().expect("iterations");
        let wait = transport == "waitset";
        match (kind.as_str(), transport.as_str()) {
            ("frame", "socket") => echo_socket(prefix, n, std::mem::size_of::<CameraFrame>()),
            ("map", "socket") => echo_socket(prefix, n, std::mem::size_of::<LocalMap>()),
            ("u64", "socket") => echo_socket(prefix, n, 8),
            ("frame", _) => echo_ipc::<CameraFrame>(prefix, n, wait),
            ("map", _) => echo_ipc::<LocalMap>(prefix, n, wait),
            _ => echo_ipc::<u64>(prefix, n, wait),
        }
        return;
    }
    let iterations = args
        .iter()
        .position(|a| a == "--iterations")
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(2000);
    println!("round trip: payload -> echo process -> 8-byte ack; {iterations} iterations each; microseconds");
    println!("| payload | bytes | transport | p50 us | p99 us | p50 / 8-byte same transport |");
    println!("|---|---:|---|---:|---:|---:|");
    for transport in ["busy", "waitset", "socket"] {
        let mut base = 0.0;
        for (kind, bytes) in [
            ("u64", 8),
            ("frame", std::mem::size_of::<CameraFrame>()),
            ("map", std::mem::size_of::<LocalMap>()),
        ] {
            let n = if transport == "socket" && kind != "u64" {
                iterations / 4
            } else {
                iterations
            };
            let mut lat = run_case(kind, transport, n.max(50));
            let skip = lat.len() / 20;
            let mut lat = lat.split_off(skip);
            let (p50, p99) = (pct(&mut lat, 0.5), pct(&mut lat, 0.99));
            if kind == "u64" {
                base = p50;
            }
            let label = match transport {
                "busy" => "iceoryx2 zero-copy, busy poll",
                "waitset" => "iceoryx2 zero-copy, WaitSet",
                _ => "Unix stream socket (copy)",
            };
            println!(
                "| {kind} | {bytes} | {label} | {p50:.1} | {p99:.1} | {:.2} |",
                p50 / base
            );
        }
    }
}
