//! The soak report: one line per check with its figures, the wire totals, pass or fail.

use std::fmt::Write;
use std::net::SocketAddr;
use std::time::Duration;

use super::proxy::WireTotals;

/// The driver may pause this long at most between two datagrams (it sends every 2 ms).
pub const MAX_DRIVER_GAP_MS: f64 = 50.0;

pub struct Check {
    pub at_s: f64,
    pub what: String,
    pub ok: bool,
    pub detail: String,
}

impl Check {
    pub fn new(at_s: f64, what: &str, ok: bool, detail: String) -> Self {
        Self {
            at_s,
            what: what.to_string(),
            ok,
            detail,
        }
    }
}

pub struct Report {
    duration: Duration,
    robot: Option<SocketAddr>,
    llm_stand_in: bool,
    checks: Vec<Check>,
    wire: Option<WireTotals>,
}

impl Report {
    pub fn new(duration: &Duration, robot: Option<SocketAddr>, llm_stand_in: bool) -> Self {
        Self {
            duration: *duration,
            robot,
            llm_stand_in,
            checks: Vec::new(),
            wire: None,
        }
    }

    pub fn add(&mut self, c: Check) {
        let mark = if c.ok { "ok  " } else { "FAIL" };
        eprintln!("soak {:>7.1} s  {mark} {}: {}", c.at_s, c.what, c.detail);
        self.checks.push(c);
    }

    pub fn add_all(&mut self, cs: Vec<Check>) {
        for c in cs {
            self.add(c);
        }
    }

    /// The wire totals, and the check that the driver never stopped sending.
    pub fn wire(&mut self, w: WireTotals) {
        let gap_ms = w.max_gap_ns as f64 / 1e6;
        let at = self.checks.last().map_or(0.0, |c| c.at_s);
        self.add(Check::new(
            at,
            "the driver never stopped sending (outside its own kill)",
            gap_ms <= MAX_DRIVER_GAP_MS && w.from_driver > 0,
            format!(
                "largest gap {gap_ms:.1} ms (limit {MAX_DRIVER_GAP_MS} ms), {} gaps over 20 ms, {} datagrams",
                w.gaps_over_20ms, w.from_driver
            ),
        ));
        self.wire = Some(w);
    }

    pub fn failed(&self) -> usize {
        self.checks.iter().filter(|c| !c.ok).count()
    }

    pub fn render(&self) -> String {
        let mut s = String::new();
        let target = match self.robot {
            Some(r) => format!("the robot at {r} (hardware in the loop)"),
            None => "the simulator's Go1 emulator (software in the loop)".to_string(),
        };
        let _ = writeln!(s, "# Soak report\n");
        let _ = writeln!(
            s,
            "{:.0} s of the real-time graph against {target}; LLM/VLM: {}.\n",
            self.duration.as_secs_f64(),
            if self.llm_stand_in {
                "the scripted stand-in server (faults injected)"
            } else {
                "the configured server (no LLM faults injected)"
            }
        );
        let _ = writeln!(s, "| t (s) | check | result | figures |");
        let _ = writeln!(s, "|---:|---|---|---|");
        for c in &self.checks {
            let _ = writeln!(
                s,
                "| {:.1} | {} | {} | {} |",
                c.at_s,
                c.what,
                if c.ok { "pass" } else { "**FAIL**" },
                c.detail.replace('|', "/")
            );
        }
        if let Some(w) = &self.wire {
            let _ = writeln!(
                s,
                "\nWire: {} datagrams from the driver ({} undecodable), {} from the robot.",
                w.from_driver, w.undecodable_from_driver, w.from_robot
            );
        }
        let _ = writeln!(
            s,
            "\n{} of {} checks passed.",
            self.checks.len() - self.failed(),
            self.checks.len()
        );
        s
    }
}
