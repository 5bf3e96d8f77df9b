//! systemd's notify protocol without a library: a datagram to `$NOTIFY_SOCKET`. Does nothing when
//! the process is not run by systemd with `Type=notify`.

use std::os::unix::net::UnixDatagram;
use std::time::Duration;

pub struct Systemd {
    socket: Option<(UnixDatagram, String)>,
    watchdog: Option<Duration>,
    last_pet_ns: u64,
}

impl Systemd {
    pub fn from_env() -> Self {
        let socket = std::env::var("NOTIFY_SOCKET").ok().and_then(|path| {
            let sock = UnixDatagram::unbound().ok()?;
            Some((sock, path))
        });
        let watchdog = std::env::var("WATCHDOG_USEC")
            .ok()
            .and_then(|v| v.parse::<u64>().ok())
            .filter(|&us| us > 0)
            .map(Duration::from_micros);
        Self {
            socket,
            watchdog,
            last_pet_ns: 0,
        }
    }

    pub fn enabled(&self) -> bool {
        self.socket.is_some()
    }

    fn send(&self, msg: &str) {
        let Some((sock, path)) = &self.socket else {
            return;
        };
        let res = if let Some(abstract_name) = path.strip_prefix('@') {
            send_abstract(sock, abstract_name, msg)
        } else {
            sock.send_to(msg.as_bytes(), path).map(|_| ())
        };
        if let Err(e) = res {
            tracing::warn!(error = %e, "sd_notify failed");
        }
    }

    /// Ready: the services are open and the first input has arrived.
    pub fn ready(&self) {
        self.send("READY=1");
    }

    pub fn stopping(&self) {
        self.send("STOPPING=1");
    }

    pub fn status(&self, text: &str) {
        self.send(&format!("STATUS={text}"));
    }

    /// Pets the watchdog at half its period; call it from the main loop only, so that a hung loop
    /// stops the petting.
    pub fn pet(&mut self, now_ns: u64) {
        let Some(period) = self.watchdog else { return };
        if now_ns.saturating_sub(self.last_pet_ns) >= period.as_nanos() as u64 / 2 {
            self.send("WATCHDOG=1");
            self.last_pet_ns = now_ns;
        }
    }
}

#[cfg(target_os = "linux")]
fn send_abstract(sock: &UnixDatagram, name: &str, msg: &str) -> std::io::Result<()> {
    use std::os::linux::net::SocketAddrExt;
    let addr = std::os::unix::net::SocketAddr::from_abstract_name(name.as_bytes())?;
    sock.send_to_addr(msg.as_bytes(), &addr).map(|_| ())
}

#[cfg(not(target_os = "linux"))]
fn send_abstract(_: &UnixDatagram, _: &str, _: &str) -> std::io::Result<()> {
    Err(std::io::Error::other("abstract sockets need Linux"))
}
