//! A robot stand-in on loopback: answers every HighCmd with a HighState and records what it got.

use std::net::UdpSocket;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use mfnp_go1_driver::protocol::high_cmd::HighCmd;
use mfnp_go1_driver::protocol::high_state::HighState;
use mfnp_go1_driver::protocol::CrcForm;

pub struct FakeRobot {
    pub port: u16,
    pub cmds: Arc<AtomicU64>,
    /// Largest forward velocity (mm/s) seen in a walking command.
    pub max_vx_mm: Arc<AtomicU64>,
    /// (CLOCK_MONOTONIC ns on arrival, commanded vx) of every command.
    pub log: Arc<Mutex<Vec<(u64, f32)>>>,
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl FakeRobot {
    pub fn start() -> Self {
        let sock = UdpSocket::bind("127.0.0.1:0").expect("bind");
        sock.set_read_timeout(Some(Duration::from_millis(50)))
            .unwrap();
        let port = sock.local_addr().unwrap().port();
        let (cmds, max_vx_mm, stop) = (
            Arc::new(AtomicU64::new(0)),
            Arc::new(AtomicU64::new(0)),
            Arc::new(AtomicBool::new(false)),
        );
        let log = Arc::new(Mutex::new(Vec::new()));
        let (c, m, s, l) = (cmds.clone(), max_vx_mm.clone(), stop.clone(), log.clone());
        let thread = std::thread::spawn(move || {
            let mut buf = [0u8; 2048];
            let state = HighState {
                mode: 2,
                ..HighState::default()
            }
            .encode(CrcForm::Encrypted);
            // Bounded: the test ends it, and it ends itself after two minutes at the latest.
            let end = Instant::now() + Duration::from_secs(120);
            while !s.load(Ordering::Relaxed) && Instant::now() < end {
                let Ok((n, from)) = sock.recv_from(&mut buf) else {
                    continue;
                };
                if let Ok(d) = HighCmd::decode(&buf[..n]) {
                    c.fetch_add(1, Ordering::Relaxed);
                    let vx = if d.cmd.mode == 2 {
                        d.cmd.velocity[0]
                    } else {
                        0.0
                    };
                    if vx > 0.0 {
                        m.fetch_max((vx * 1000.0) as u64, Ordering::Relaxed);
                    }
                    if let Ok(mut log) = l.lock() {
                        log.push((mfnp_shared::runtime::now_ns(), vx));
                    }
                    let _ = sock.send_to(&state, from);
                }
            }
        });
        Self {
            port,
            cmds,
            max_vx_mm,
            log,
            stop,
            thread: Some(thread),
        }
    }
}

impl Drop for FakeRobot {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
