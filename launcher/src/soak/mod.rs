//! `mfnp soak`: the whole graph in real-time mode for a set duration with faults injected on a
//! schedule, and checks of what must hold whatever happens. Software-in-the-loop it runs against
//! the simulator's Go1 emulator; with `--robot IP:PORT` the same harness sits between the driver
//! and the real dog (hardware-in-the-loop; the camera source then comes from the config).
//!
//! The schedule, scaled to the duration: a warm-up, then one event after another (SIGKILL of each
//! process, the dog's forward motion held on the wire, a 1.5 s perception stall, the LLM slow /
//! down / answering garbage, UDP loss, duplication, corruption and reordering both ways), then a
//! quiet tail over which memory and file descriptors are compared. Exit status 0 only if every
//! check passed.

mod checks;
mod probe;
mod proxy;
mod pushing;
mod report;

use std::net::{SocketAddr, UdpSocket};
use std::path::PathBuf;
use std::time::{Duration, Instant};

use mfnp_decider::llm::stand_in::{FakeServer, Script};
use mfnp_shared::config::{Config, FrameSourceKind, RunMode};
use mfnp_shared::runtime::{init_tracing, Shutdown};
use mfnp_sim::go1_emulator::Faults;

use crate::supervisor;
use checks::Observer;
use report::Report;

pub const USAGE: &str =
    "mfnp soak [--config FILE] [--duration SECS] [--out DIR] [--robot IP:PORT] [--seed N]";

struct Options {
    config: Option<PathBuf>,
    duration: Duration,
    out: PathBuf,
    robot: Option<SocketAddr>,
    seed: u64,
}

fn parse(args: &[String]) -> Result<Options, String> {
    let mut o = Options {
        config: None,
        duration: Duration::from_secs(180),
        out: PathBuf::from("out/soak"),
        robot: None,
        seed: 1,
    };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut val = || it.next().ok_or(format!("{a} needs a value"));
        match a.as_str() {
            "--config" => o.config = Some(PathBuf::from(val()?)),
            "--duration" => {
                let s: f64 = val()?.parse().map_err(|_| "--duration: seconds")?;
                if !(60.0..=86_400.0 * 7.0).contains(&s) {
                    return Err("--duration must be 60 s .. 7 days".into());
                }
                o.duration = Duration::from_secs_f64(s);
            }
            "--out" => o.out = PathBuf::from(val()?),
            "--robot" => {
                o.robot = Some(val()?.parse().map_err(|_| "--robot must be IP:PORT")?);
            }
            "--seed" => o.seed = val()?.parse().map_err(|_| "--seed: an integer")?,
            other => return Err(format!("unknown argument {other:?}\nusage: {USAGE}")),
        }
    }
    Ok(o)
}

pub(crate) fn free_udp_addr() -> Result<SocketAddr, String> {
    UdpSocket::bind("127.0.0.1:0")
        .and_then(|s| s.local_addr())
        .map_err(|e| format!("no free UDP port: {e}"))
}

/// The soak's config: the user's (or the defaults), in real-time mode under a graph prefix of its
/// own, the mapper persisting its floors, the driver pointed at the fault proxy.
fn soak_config(o: &Options, proxy: SocketAddr, emulator: SocketAddr) -> Result<Config, String> {
    let mut c = match &o.config {
        Some(p) => Config::load(p).map_err(|e| e.to_string())?,
        None => Config::default(),
    };
    let id = std::process::id();
    c.graph.mode = RunMode::Realtime;
    c.graph.prefix = format!("soak{id}_");
    c.graph.root_path = format!("/tmp/mfnp-soak-{id}/");
    if o.robot.is_none() {
        c.perception.source = FrameSourceKind::Simulator;
        c.sim.go1_emulator_addr = emulator.to_string();
        c.sim.robot_proxy_addr = proxy.to_string();
    } else {
        c.driver.robot = proxy.to_string();
    }
    c.driver.bind_addr = "127.0.0.1".into();
    c.driver.local_port = 0;
    c.mapper.persist_dir = o.out.join("mapper-state").display().to_string();
    // The driver is at zero velocity by valid-until + its 50 ms deadman stop: with commands
    // valid for at most 40 ms the dog stands within 100 ms of losing the planner.
    c.planner.rate_hz = c.planner.rate_hz.max(50.0);
    c.planner.cmd_valid_ms = c.planner.cmd_valid_ms.min(40);
    c.launcher.max_restarts = c.launcher.max_restarts.max(20);
    Ok(c)
}

pub fn soak_command(args: &[String]) -> Result<(), String> {
    let o = parse(args)?;
    std::fs::create_dir_all(&o.out).map_err(|e| format!("{}: {e}", o.out.display()))?;
    let _ = std::fs::remove_dir_all(o.out.join("mapper-state"));
    let emulator = free_udp_addr()?;
    let proxy = proxy::Proxy::start(o.robot.unwrap_or(emulator))?;
    let mut cfg = soak_config(&o, proxy.driver_side, emulator)?;
    // The LLM path: a stand-in whose answers the schedule can slow down, cut or garble, unless
    // the config names a real server (then the LLM faults are skipped and the report says so).
    let llm = cfg.decider.llm.url.is_empty().then(|| {
        let s = FakeServer::start(vec![Script::Auto(0.7)]);
        for l in [&mut cfg.decider.llm, &mut cfg.decider.vlm] {
            l.url = s.url();
            l.timeout_ms = 12_000;
            l.breaker_cooldown_ms = 5_000;
        }
        s
    });
    init_tracing("mfnp", &cfg.graph.log);
    let shutdown = Shutdown::install();
    let graph_cfg = cfg.clone();
    let graph = std::thread::spawn(move || supervisor::run_graph(&graph_cfg, Shutdown));
    let marker = format!(
        "mfnp-{}-{}/config.toml",
        cfg.graph.prefix,
        std::process::id()
    );
    let mut obs = Observer::new(&cfg, marker, proxy)?;
    let mut report = Report::new(&o.duration, o.robot, llm.is_some());
    let stuck_window_s = f64::from(cfg.planner.stuck_window_s);
    let result = run_schedule(
        &mut obs,
        &mut report,
        llm.as_ref(),
        &o,
        stuck_window_s,
        &shutdown,
    );
    shutdown.request();
    let graph_result = graph.join();
    let stats = obs.finish();
    report.wire(stats);
    let text = report.render();
    let path = o.out.join("report.md");
    std::fs::write(&path, &text).map_err(|e| format!("{}: {e}", path.display()))?;
    println!("{text}");
    eprintln!("soak report written to {}", path.display());
    result?;
    match graph_result {
        Ok(Ok(_)) => {}
        Ok(Err(e)) => return Err(format!("the graph failed: {e}")),
        Err(_) => return Err("the supervisor thread panicked".into()),
    }
    let failed = report.failed();
    if failed > 0 {
        return Err(format!("{failed} soak checks failed"));
    }
    Ok(())
}

/// What runs when: the warm-up, the events in order, the quiet tail, as fractions of the run.
fn run_schedule(
    obs: &mut Observer,
    report: &mut Report,
    llm: Option<&FakeServer>,
    o: &Options,
    stuck_window_s: f64,
    shutdown: &Shutdown,
) -> Result<(), String> {
    let total = o.duration.as_secs_f64();
    let warmup = Duration::from_secs_f64((total * 0.15).max(15.0));
    let tail = Duration::from_secs_f64((total * 0.25).max(20.0));
    let events = 12.0;
    let slot = Duration::from_secs_f64(
        ((total - warmup.as_secs_f64() - tail.as_secs_f64()) / events).max(4.0),
    );
    let t0 = Instant::now();
    obs.observe_for(warmup, shutdown);
    report.add(obs.all_running(t0));
    let faults = |loss, duplicate, corrupt, reorder| Faults {
        loss,
        duplicate,
        corrupt,
        reorder,
        seed: o.seed,
    };
    // The mapper first, while its floors are the soak's; perception's restart starts a new one.
    for name in ["mapper", "planner"] {
        if shutdown.requested() {
            break;
        }
        report.add_all(obs.kill_and_recover(name, slot, t0));
    }
    // Early, like the planner kill: it needs a dog still exploring (one that found its target
    // stands, and there is no forward motion to hold).
    let max_hold = Duration::from_secs_f64(3.0 * stuck_window_s + 2.0);
    report.add_all(obs.forward_held(stuck_window_s, max_hold, slot, t0));
    for name in ["decider", "go1-driver"] {
        if shutdown.requested() {
            break;
        }
        report.add_all(obs.kill_and_recover(name, slot, t0));
    }
    report.add_all(obs.udp_faults(
        "UDP loss 20 %, duplication 10 %, corruption 10 %, reordering 10 %, both ways",
        &faults(0.2, 0.1, 0.1, 0.1),
        slot,
        t0,
    ));
    report.add_all(obs.udp_faults(
        "UDP loss 60 % both ways",
        &faults(0.6, 0.0, 0.0, 0.0),
        slot,
        t0,
    ));
    if let Some(server) = llm {
        for (what, script) in [
            (
                "LLM/VLM answers take 10 s",
                Script::Auto(0.7).delayed(Duration::from_secs(10)),
            ),
            ("LLM/VLM server closes every connection", Script::Close),
            ("LLM/VLM server answers malformed JSON", Script::Malformed),
        ] {
            report.add_all(obs.llm_fault(what, server, script, slot, t0));
        }
        server.set_script(vec![Script::Auto(0.7)]);
    }
    report.add_all(obs.pause("perception", Duration::from_millis(1500), slot, t0));
    report.add_all(obs.kill_and_recover("perception", slot, t0));
    let before = obs.usage();
    obs.observe_for(tail, shutdown);
    report.add_all(obs.resources_steady(&before, t0));
    report.add(obs.all_running(t0));
    Ok(())
}
