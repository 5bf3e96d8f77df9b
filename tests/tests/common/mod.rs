//! Helpers for integration tests that start the real process binaries: a graph under a unique
//! iceoryx2 prefix and root path (so parallel tests and crashed earlier runs cannot disturb it),
//! cleaned up when dropped.
#![allow(dead_code)]

pub mod fake_robot;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::{Duration, Instant};

use mfnp_shared::config::Config;

static COUNTER: AtomicU32 = AtomicU32::new(0);

/// The directory of the workspace's binaries (`target/<profile>/`), found from the test binary
/// (`target/<profile>/deps/<test>`).
pub fn bin_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test exe");
    exe.parent()
        .and_then(Path::parent)
        .expect("target dir")
        .to_path_buf()
}

pub struct TestGraph {
    pub config: Config,
    pub dir: PathBuf,
    pub config_path: PathBuf,
    pub children: Vec<(String, Child)>,
}

impl TestGraph {
    /// A config with a unique prefix and root path; `tweak` adjusts the rest.
    pub fn new(tag: &str, tweak: impl FnOnce(&mut Config)) -> Self {
        let n = COUNTER.fetch_add(1, Ordering::SeqCst);
        let id = format!(
            "t{}{}{}",
            std::process::id(),
            tag.chars().next().unwrap_or('x'),
            n
        );
        let dir = std::env::temp_dir().join(format!("mfnp-test-{id}"));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let mut config = Config::default();
        config.graph.prefix = format!("{id}_");
        config.graph.root_path = format!("/tmp/{id}/");
        config.graph.log = "info".into();
        tweak(&mut config);
        let config_path = dir.join("config.toml");
        std::fs::write(&config_path, config.to_toml()).expect("write config");
        Self {
            config,
            dir,
            config_path,
            children: Vec::new(),
        }
    }

    /// Starts `name` (a binary in [`bin_dir`]) with this graph's config and extra args; its
    /// stderr goes to `<dir>/<name>.<k>.log`.
    pub fn start(&mut self, name: &str, extra: &[&str]) {
        let k = self.children.iter().filter(|(n, _)| n == name).count();
        let log = std::fs::File::create(self.dir.join(format!("{name}.{k}.log"))).expect("log");
        let child = Command::new(bin_dir().join(name))
            .arg("--config")
            .arg(&self.config_path)
            .args(extra)
            .stdout(Stdio::null())
            .stderr(log)
            .spawn()
            .unwrap_or_else(|e| panic!("start {name}: {e} (build the workspace binaries first)"));
        self.children.push((name.to_string(), child));
    }

    pub fn pid(&self, name: &str) -> Option<u32> {
        self.children
            .iter()
            .rev()
            .find(|(n, _)| n == name)
            .map(|(_, c)| c.id())
    }

    /// SIGKILLs the newest instance of `name` and reaps it.
    pub fn kill(&mut self, name: &str) {
        if let Some((_, c)) = self.children.iter_mut().rev().find(|(n, _)| n == name) {
            let _ = c.kill();
            let _ = c.wait();
        }
    }

    /// SIGTERMs `name` and waits for its exit status (None on timeout).
    pub fn terminate(&mut self, name: &str, timeout: Duration) -> Option<std::process::ExitStatus> {
        let (_, c) = self.children.iter_mut().rev().find(|(n, _)| n == name)?;
        // SAFETY: kill(2) on our own child.
        unsafe { libc::kill(c.id() as i32, libc::SIGTERM) };
        let end = Instant::now() + timeout;
        while Instant::now() < end {
            if let Ok(Some(s)) = c.try_wait() {
                return Some(s);
            }
            std::thread::sleep(Duration::from_millis(10));
        }
        None
    }

    /// Whether the newest instance of `name` is still running.
    pub fn running(&mut self, name: &str) -> bool {
        self.children
            .iter_mut()
            .rev()
            .find(|(n, _)| n == name)
            .is_some_and(|(_, c)| matches!(c.try_wait(), Ok(None)))
    }

    pub fn log(&self, name: &str, k: usize) -> String {
        std::fs::read_to_string(self.dir.join(format!("{name}.{k}.log"))).unwrap_or_default()
    }

    pub fn node(&self, name: &str) -> mfnp_shared::runtime::IpcNode {
        mfnp_shared::runtime::create_node(&self.config.graph, name).expect("test node")
    }
}

impl Drop for TestGraph {
    fn drop(&mut self) {
        for (_, c) in &mut self.children {
            let _ = c.kill();
            let _ = c.wait();
        }
        // Everything iceoryx2 left under this graph's prefix and root path.
        if let Ok(entries) = std::fs::read_dir("/dev/shm") {
            for e in entries.flatten() {
                if e.file_name()
                    .to_string_lossy()
                    .starts_with(&self.config.graph.prefix)
                {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
        let _ = std::fs::remove_dir_all(&self.config.graph.root_path);
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.dir);
        } else {
            eprintln!("test graph logs kept in {}", self.dir.display());
        }
    }
}

/// Polls `f` until it returns Some or `timeout` passes.
pub fn wait_for<T>(timeout: Duration, mut f: impl FnMut() -> Option<T>) -> Option<T> {
    let end = Instant::now() + timeout;
    loop {
        if let Some(v) = f() {
            return Some(v);
        }
        if Instant::now() >= end {
            return None;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}
