//! The graph's processes as the kernel sees them: found in /proc by the config file on their
//! command line, with their resident memory and open file descriptors.

use std::collections::BTreeMap;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Usage {
    pub pid: u32,
    pub rss_kb: u64,
    pub fds: u64,
}

/// Process name (binary file name) -> pid, for every process started with `config_marker` in
/// its arguments.
pub fn graph_pids(config_marker: &str) -> BTreeMap<String, u32> {
    let mut out = BTreeMap::new();
    let Ok(entries) = std::fs::read_dir("/proc") else {
        return out;
    };
    for e in entries.flatten() {
        let Some(pid) = e.file_name().to_str().and_then(|s| s.parse::<u32>().ok()) else {
            continue;
        };
        let Ok(cmd) = std::fs::read(format!("/proc/{pid}/cmdline")) else {
            continue;
        };
        let args: Vec<&[u8]> = cmd.split(|&b| b == 0).collect();
        if !args
            .iter()
            .any(|a| String::from_utf8_lossy(a).contains(config_marker))
        {
            continue;
        }
        if is_zombie(pid) {
            continue;
        }
        let name = String::from_utf8_lossy(args[0]);
        let name = name.rsplit('/').next().unwrap_or(&name).to_string();
        out.insert(name, pid);
    }
    out
}

fn is_zombie(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .ok()
        .and_then(|s| {
            s.rsplit(')')
                .next()
                .map(|r| r.trim_start().starts_with('Z'))
        })
        .unwrap_or(true)
}

pub fn usage(pid: u32) -> Option<Usage> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let rss_kb = status
        .lines()
        .find_map(|l| l.strip_prefix("VmRSS:"))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())?;
    let fds = std::fs::read_dir(format!("/proc/{pid}/fd")).ok()?.count() as u64;
    Some(Usage { pid, rss_kb, fds })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_a_child_by_its_arguments_and_reads_its_usage() {
        let marker = format!("soak-probe-marker-{}", std::process::id());
        let mut child = std::process::Command::new("sleep")
            .arg("5")
            .env("IGNORED", &marker)
            .spawn()
            .unwrap();
        // The marker is not on sleep's command line: not found.
        assert!(!graph_pids(&marker).contains_key("sleep"));
        let _ = child.kill();
        let _ = child.wait();
        let mut child = std::process::Command::new("sh")
            .args(["-c", "sleep 5", &marker])
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(100));
        let pids = graph_pids(&marker);
        assert_eq!(pids.get("sh"), Some(&child.id()), "{pids:?}");
        let u = usage(child.id()).unwrap();
        assert!(u.rss_kb > 0 && u.fds >= 3, "{u:?}");
        let _ = child.kill();
        let _ = child.wait();
    }
}
