//! One supervised child process: start, restart with back-off, stop.

use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::{Duration, Instant};

pub struct Supervised {
    pub name: String,
    pub binary: PathBuf,
    pub args: Vec<String>,
    pub child: Option<Child>,
    pub restarts: u32,
    pub backoff: Duration,
    pub next_start: Option<Instant>,
    pub started_at: Option<Instant>,
    /// Exited with status 0: finished its work, not restarted.
    pub finished: bool,
    pub gave_up: bool,
}

impl Supervised {
    pub fn new(name: &str, bin_dir: &Path, config: &Path) -> Self {
        Self {
            name: name.to_string(),
            binary: bin_dir.join(name),
            args: vec!["--config".into(), config.display().to_string()],
            child: None,
            restarts: 0,
            backoff: Duration::ZERO,
            next_start: Some(Instant::now()),
            started_at: None,
            finished: false,
            gave_up: false,
        }
    }

    pub fn pid(&self) -> Option<u32> {
        self.child.as_ref().map(Child::id)
    }

    pub fn start(&mut self) -> std::io::Result<()> {
        let child = Command::new(&self.binary).args(&self.args).spawn()?;
        self.child = Some(child);
        self.started_at = Some(Instant::now());
        self.next_start = None;
        Ok(())
    }

    pub fn signal(&self, sig: i32) {
        if let Some(pid) = self.pid() {
            // SAFETY: kill(2) with a pid we spawned and have not reaped yet.
            unsafe { libc::kill(pid as i32, sig) };
        }
    }
}
