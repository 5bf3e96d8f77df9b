//! The fault proxy: sits on the wire between the go1-driver and the robot (the simulator's Go1
//! emulator here, the real dog in hardware-in-the-loop), forwards both ways with scheduled loss,
//! duplication, corruption and reordering, and watches what the driver sends: every datagram's
//! arrival time and the velocity it commands, before any fault is applied. It can also hold
//! the dog's forward motion (`hold_forward`): forward velocity is taken out of the commands on
//! their way to the robot, as a glass door or a chair leg the map does not show would hold it.
//! That only ever removes motion, so it is as safe on the real dog as on the emulator.

use std::collections::VecDeque;
use std::net::{SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use mfnp_go1_driver::protocol::{DecodedCmd, HighCmd, HIGH_CMD_LEN};
use mfnp_shared::runtime::now_ns;
use mfnp_sim::go1_emulator::{Faults, Outbox};

/// The driver's datagrams of the last seconds, for the stand-still check after a planner kill.
const RECENT: usize = 8192;

#[derive(Debug, Clone, Copy)]
pub struct Seen {
    pub t_ns: u64,
    /// Decoded and commanding motion (any velocity or yaw rate above 1 mm/s or 1 mrad/s).
    pub moving: bool,
    pub valid: bool,
    /// Forward velocity commanded, m/s (0 when not decoded).
    pub vx: f32,
}

/// What crossed the wire, counted since the start.
#[derive(Debug, Default, Clone, Copy)]
pub struct WireTotals {
    pub from_driver: u64,
    pub undecodable_from_driver: u64,
    pub from_robot: u64,
    /// Largest gap between two driver datagrams.
    pub max_gap_ns: u64,
    pub gaps_over_20ms: u64,
    /// Commands whose forward velocity the proxy took out (`hold_forward`).
    pub held_forward: u64,
}

#[derive(Default)]
pub struct WireStats {
    pub totals: WireTotals,
    pub recent: VecDeque<Seen>,
}

pub struct Proxy {
    /// Where the driver sends (the driver's `robot` address).
    pub driver_side: SocketAddr,
    pub stats: Arc<Mutex<WireStats>>,
    pub to_robot_faults: Arc<Mutex<Faults>>,
    pub to_driver_faults: Arc<Mutex<Faults>>,
    /// While set, forward velocity is taken out of the driver's commands.
    holding: Arc<AtomicBool>,
    /// Gaps are not counted before this time (the driver is being killed and restarted).
    pub ignore_gaps_until_ns: Arc<AtomicU64>,
    stop: Arc<AtomicBool>,
    threads: Vec<JoinHandle<()>>,
}

impl Proxy {
    pub fn start(robot: SocketAddr) -> Result<Self, String> {
        let driver_sock = UdpSocket::bind("127.0.0.1:0").map_err(|e| format!("proxy bind: {e}"))?;
        let bind_any = if robot.ip().is_loopback() {
            "127.0.0.1:0"
        } else {
            "0.0.0.0:0"
        };
        let robot_sock = UdpSocket::bind(bind_any).map_err(|e| format!("proxy bind: {e}"))?;
        for s in [&driver_sock, &robot_sock] {
            s.set_read_timeout(Some(Duration::from_millis(50)))
                .map_err(|e| e.to_string())?;
        }
        let driver_side = driver_sock.local_addr().map_err(|e| e.to_string())?;
        let stats = Arc::new(Mutex::new(WireStats::default()));
        let to_robot_faults = Arc::new(Mutex::new(Faults::default()));
        let to_driver_faults = Arc::new(Mutex::new(Faults::default()));
        let ignore = Arc::new(AtomicU64::new(0));
        let hold_forward = Arc::new(AtomicBool::new(false));
        let stop = Arc::new(AtomicBool::new(false));
        let driver_addr: Arc<Mutex<Option<SocketAddr>>> = Arc::new(Mutex::new(None));
        let mut threads = Vec::new();
        {
            let (ds, rs) = (
                driver_sock.try_clone().map_err(|e| e.to_string())?,
                robot_sock.try_clone().map_err(|e| e.to_string())?,
            );
            let taps = DriverTaps {
                stats: stats.clone(),
                faults: to_robot_faults.clone(),
                ignore_until: ignore.clone(),
                hold_forward: hold_forward.clone(),
                stop: stop.clone(),
                driver_addr: driver_addr.clone(),
            };
            threads.push(std::thread::spawn(move || {
                driver_to_robot(&ds, &rs, robot, &taps)
            }));
        }
        {
            let (stats, faults, stop, daddr) = (
                stats.clone(),
                to_driver_faults.clone(),
                stop.clone(),
                driver_addr.clone(),
            );
            threads.push(std::thread::spawn(move || {
                robot_to_driver(&robot_sock, &driver_sock, &stats, &faults, &stop, &daddr)
            }));
        }
        Ok(Self {
            driver_side,
            stats,
            to_robot_faults,
            to_driver_faults,
            holding: hold_forward,
            ignore_gaps_until_ns: ignore,
            stop,
            threads,
        })
    }

    pub fn set_faults(&self, f: &Faults) {
        for m in [&self.to_robot_faults, &self.to_driver_faults] {
            if let Ok(mut g) = m.lock() {
                *g = f.clone();
            }
        }
    }

    /// Start or end holding the dog's forward motion.
    pub fn hold_forward(&self, on: bool) {
        self.holding.store(on, Ordering::Relaxed);
    }

    pub fn totals(&self) -> WireTotals {
        self.stats.lock().map(|s| s.totals).unwrap_or_default()
    }

    /// The driver's datagrams seen since `t_ns`.
    pub fn since(&self, t_ns: u64) -> Vec<Seen> {
        self.stats
            .lock()
            .map(|s| {
                s.recent
                    .iter()
                    .filter(|x| x.t_ns >= t_ns)
                    .copied()
                    .collect()
            })
            .unwrap_or_default()
    }

    pub fn stop(mut self) {
        self.stop.store(true, Ordering::Relaxed);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

fn faults_now(m: &Mutex<Faults>) -> Faults {
    m.lock().map(|f| f.clone()).unwrap_or_default()
}

/// What the driver-to-robot thread shares with the proxy's owner.
struct DriverTaps {
    stats: Arc<Mutex<WireStats>>,
    faults: Arc<Mutex<Faults>>,
    ignore_until: Arc<AtomicU64>,
    hold_forward: Arc<AtomicBool>,
    stop: Arc<AtomicBool>,
    driver_addr: Arc<Mutex<Option<SocketAddr>>>,
}

/// The command re-encoded (same CRC form) with its forward velocity taken out; None when it
/// does not go forward (then it is forwarded as it came, as is one that does not decode).
pub fn without_forward(d: &DecodedCmd<HighCmd>) -> Option<[u8; HIGH_CMD_LEN]> {
    (d.cmd.velocity[0] > 0.0).then(|| {
        let mut cmd = d.cmd;
        cmd.velocity[0] = 0.0;
        cmd.encode_with(d.crc_form)
    })
}

fn driver_to_robot(from: &UdpSocket, to: &UdpSocket, robot: SocketAddr, taps: &DriverTaps) {
    let mut buf = [0u8; 2048];
    let (mut out, mut tick, mut last) = (Outbox::default(), 0u64, 0u64);
    while !taps.stop.load(Ordering::Relaxed) {
        let Ok((n, src)) = from.recv_from(&mut buf) else {
            continue;
        };
        let t = now_ns();
        if let Ok(mut d) = taps.driver_addr.lock() {
            *d = Some(src);
        }
        let decoded = HighCmd::decode(&buf[..n]).ok();
        let moving = decoded.as_ref().is_some_and(|d| {
            let c = &d.cmd;
            c.velocity[0].abs() > 1e-3 || c.velocity[1].abs() > 1e-3 || c.yaw_speed.abs() > 1e-3
        });
        let held = decoded
            .as_ref()
            .filter(|_| taps.hold_forward.load(Ordering::Relaxed))
            .and_then(without_forward);
        if let Ok(mut s) = taps.stats.lock() {
            s.totals.from_driver += 1;
            s.totals.held_forward += u64::from(held.is_some());
            if decoded.is_none() {
                s.totals.undecodable_from_driver += 1;
            }
            let ignored = t < taps.ignore_until.load(Ordering::Relaxed);
            if last > 0 && !ignored {
                let gap = t - last;
                if gap > 20_000_000 {
                    s.totals.gaps_over_20ms += 1;
                }
                s.totals.max_gap_ns = s.totals.max_gap_ns.max(gap);
            }
            if s.recent.len() == RECENT {
                s.recent.pop_front();
            }
            s.recent.push_back(Seen {
                t_ns: t,
                moving,
                valid: decoded.is_some(),
                vx: decoded.as_ref().map_or(0.0, |d| d.cmd.velocity[0]),
            });
        }
        last = t;
        tick += 1;
        let bytes = held.as_ref().map_or(&buf[..n], |h| &h[..]);
        out.send(to, robot, bytes, &faults_now(&taps.faults), tick);
    }
}

fn robot_to_driver(
    from: &UdpSocket,
    to: &UdpSocket,
    stats: &Mutex<WireStats>,
    faults: &Mutex<Faults>,
    stop: &AtomicBool,
    driver_addr: &Mutex<Option<SocketAddr>>,
) {
    let mut buf = [0u8; 2048];
    let (mut out, mut tick) = (Outbox::default(), 0u64);
    while !stop.load(Ordering::Relaxed) {
        let Ok((n, _)) = from.recv_from(&mut buf) else {
            continue;
        };
        if let Ok(mut s) = stats.lock() {
            s.totals.from_robot += 1;
        }
        let Some(dst) = driver_addr.lock().ok().and_then(|d| *d) else {
            continue;
        };
        tick += 1;
        out.send(
            to,
            dst,
            &buf[..n],
            &faults_now(faults),
            tick.wrapping_add(1 << 40),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::without_forward;
    use mfnp_go1_driver::protocol::{CrcForm, HighCmd, HIGH_CMD_LEN};

    /// What the proxy sends on for these bytes while holding: None = as they came.
    fn held(bytes: &[u8]) -> Option<[u8; HIGH_CMD_LEN]> {
        without_forward(&HighCmd::decode(bytes).ok()?)
    }

    fn cmd(vx: f32) -> HighCmd {
        HighCmd {
            mode: 2,
            velocity: [vx, 0.1],
            yaw_speed: 0.3,
            ..HighCmd::default()
        }
    }

    #[test]
    fn forward_is_taken_out_and_the_rest_kept_in_the_same_crc_form() {
        for form in [CrcForm::Plain, CrcForm::Encrypted] {
            let out = held(&cmd(0.4).encode_with(form)).expect("goes forward");
            let d = HighCmd::decode(&out).expect("still a valid command");
            assert_eq!(d.crc_form, form);
            assert_eq!(d.cmd, cmd(0.0));
        }
    }

    #[test]
    fn backing_off_turning_and_garbage_pass_as_they_came() {
        assert!(held(&cmd(-0.15).encode()).is_none());
        assert!(held(&cmd(0.0).encode()).is_none());
        let mut bad = cmd(0.4).encode();
        bad[30] ^= 0x5A;
        assert!(held(&bad).is_none());
        assert!(held(&[1, 2, 3]).is_none());
    }
}
