//! A Go1 stand-in that speaks the real high-level UDP protocol, so that the real go1-driver runs
//! against it unmodified. It binds a UDP port, accepts HighCmd in either CRC form from whoever
//! sends it, integrates the commanded velocity in the simulated building within the Go1's limits
//! (the stair-gait limits on a flight, whatever gait was asked for), and sends HighState at 500 Hz
//! to the command's sender. Faults can be injected on the way out (loss, duplication, corruption,
//! reordering) for soak tests.

mod faults;
mod state;

pub use faults::{Faults, Outbox};

use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use mfnp_go1_driver::protocol::high_cmd::HighCmd;
use mfnp_go1_driver::protocol::CrcForm;
use mfnp_go1_driver::safety::{gait, gait_limits, mode};

use crate::{AgentState, World};

#[derive(Debug, Clone)]
pub struct EmulatorConfig {
    pub bind: SocketAddr,
    /// CRC form of the HighState it sends.
    pub state_crc: CrcForm,
    pub rate_hz: f32,
    /// The dog stops if no command arrives for this long (the real robot's behaviour is unknown;
    /// stopping is the conservative model).
    pub cmd_timeout: Duration,
    pub faults: Faults,
}

impl EmulatorConfig {
    pub fn new(bind: SocketAddr) -> Self {
        Self {
            bind,
            state_crc: CrcForm::Encrypted,
            rate_hz: 500.0,
            cmd_timeout: Duration::from_millis(200),
            faults: Faults::default(),
        }
    }
}

/// What the emulator has seen and done; shared with its owner.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct EmulatorStats {
    pub cmds_plain: u64,
    pub cmds_encrypted: u64,
    pub cmds_rejected: u64,
    pub states_sent: u64,
    pub walking_ticks: u64,
    pub collisions: u64,
    /// Largest gap between two accepted commands.
    pub max_cmd_gap_ms: f64,
}

pub struct Shared {
    pub agent: AgentState,
    pub stats: EmulatorStats,
    pub last_cmd: Option<HighCmd>,
    pub faults: Faults,
}

pub struct Go1Emulator {
    shared: Arc<Mutex<Shared>>,
    stop: Arc<AtomicBool>,
    local: SocketAddr,
    thread: Option<JoinHandle<()>>,
}

impl Go1Emulator {
    pub fn start(
        cfg: EmulatorConfig,
        world: Arc<World>,
        start: AgentState,
    ) -> std::io::Result<Self> {
        let sock = UdpSocket::bind(cfg.bind)?;
        sock.set_nonblocking(true)?;
        let local = sock.local_addr()?;
        let shared = Arc::new(Mutex::new(Shared {
            agent: start,
            stats: EmulatorStats::default(),
            last_cmd: None,
            faults: cfg.faults.clone(),
        }));
        let stop = Arc::new(AtomicBool::new(false));
        let (sh, st) = (shared.clone(), stop.clone());
        let thread = std::thread::Builder::new()
            .name("go1-emulator".into())
            .spawn(move || run(sock, cfg, world, sh, st))?;
        Ok(Self {
            shared,
            stop,
            local,
            thread: Some(thread),
        })
    }

    pub fn local_addr(&self) -> SocketAddr {
        self.local
    }

    /// The simulated dog's state now (None only if the emulator thread panicked).
    pub fn agent(&self) -> Option<AgentState> {
        self.shared.lock().map(|s| s.agent).ok()
    }

    pub fn stats(&self) -> EmulatorStats {
        self.shared.lock().map(|s| s.stats).unwrap_or_default()
    }

    /// Changes the injected faults while running.
    pub fn set_faults(&self, f: Faults) {
        if let Ok(mut s) = self.shared.lock() {
            s.faults = f;
        }
    }
}

impl Drop for Go1Emulator {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The velocity the dog would follow for a command, within the limits of the gait it can use.
pub fn commanded_velocity(cmd: Option<&HighCmd>, on_stairs: bool) -> (f32, f32, f32) {
    let Some(c) = cmd.filter(|c| c.mode == mode::WALK) else {
        return (0.0, 0.0, 0.0);
    };
    let g = if on_stairs {
        gait::CLIMB_STAIR
    } else {
        c.gait_type
    };
    let Some(lim) = gait_limits(g) else {
        return (0.0, 0.0, 0.0);
    };
    let clamp = |v: f32, lo: f32, hi: f32| if v.is_finite() { v.clamp(lo, hi) } else { 0.0 };
    (
        clamp(c.velocity[0], lim.vx.min, lim.vx.max),
        clamp(c.velocity[1], lim.vy.min, lim.vy.max),
        clamp(c.yaw_speed, lim.yaw_speed.min, lim.yaw_speed.max),
    )
}

fn run(
    sock: UdpSocket,
    cfg: EmulatorConfig,
    world: Arc<World>,
    shared: Arc<Mutex<Shared>>,
    stop: Arc<AtomicBool>,
) {
    let period = Duration::from_secs_f32(1.0 / cfg.rate_hz.max(1.0));
    let mut next = Instant::now() + period;
    let mut buf = [0u8; 2048];
    let mut peer: Option<SocketAddr> = None;
    let mut last_cmd_at: Option<Instant> = None;
    let mut out = faults::Outbox::default();
    let mut tick: u64 = 0;
    while !stop.load(Ordering::Relaxed) {
        let now = Instant::now();
        if next > now {
            std::thread::sleep(next - now);
        }
        next += period;
        tick += 1;
        let Ok(mut sh) = shared.lock() else { return };
        while let Ok((n, from)) = sock.recv_from(&mut buf) {
            match HighCmd::decode(&buf[..n]) {
                Ok(d) => {
                    match d.crc_form {
                        CrcForm::Plain => sh.stats.cmds_plain += 1,
                        CrcForm::Encrypted => sh.stats.cmds_encrypted += 1,
                    }
                    let t = Instant::now();
                    if let Some(prev) = last_cmd_at {
                        let gap = (t - prev).as_secs_f64() * 1e3;
                        sh.stats.max_cmd_gap_ms = sh.stats.max_cmd_gap_ms.max(gap);
                    }
                    last_cmd_at = Some(t);
                    sh.last_cmd = Some(d.cmd);
                    peer = Some(from);
                }
                Err(_) => sh.stats.cmds_rejected += 1,
            }
        }
        let fresh = last_cmd_at.is_some_and(|t| t.elapsed() < cfg.cmd_timeout);
        let on_stairs = world.nav.on_stairs(&sh.agent);
        let (vx, vy, w) = commanded_velocity(sh.last_cmd.as_ref().filter(|_| fresh), on_stairs);
        let dt = period.as_secs_f32();
        let mut agent = sh.agent;
        if let Ok(m) = world.nav.integrate(&mut agent, vx, vy, w, dt) {
            if m.collided {
                sh.stats.collisions += 1;
            }
        }
        if vx != 0.0 || vy != 0.0 || w != 0.0 {
            sh.stats.walking_ticks += 1;
        }
        sh.agent = agent;
        let mode_now = sh
            .last_cmd
            .as_ref()
            .filter(|_| fresh)
            .map_or(mode::IDLE, |c| c.mode);
        let bytes =
            state::high_state(&agent, (vx, vy, w), mode_now, on_stairs, tick).encode(cfg.state_crc);
        let faults = sh.faults.clone();
        drop(sh);
        if let Some(p) = peer {
            let sent = out.send(&sock, p, &bytes, &faults, tick);
            if let Ok(mut sh) = shared.lock() {
                sh.stats.states_sent += sent;
            }
        }
    }
}
