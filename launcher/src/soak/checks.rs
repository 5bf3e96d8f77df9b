//! The soak's eyes and hands: an iceoryx2 observer of the graph's outputs, the fault proxy's view
//! of the wire, /proc for the processes; each event injects one fault and returns its checks.

use std::collections::BTreeMap;
use std::time::{Duration, Instant};

use mfnp_decider::llm::stand_in::{FakeServer, Script};
use mfnp_shared::config::Config;
use mfnp_shared::msg::{MapSummary, NavCmd, NavGoal};
use mfnp_shared::runtime::{create_node, now_ns, Inlet, IpcNode, Shutdown};
use mfnp_shared::services;
use mfnp_sim::go1_emulator::Faults;

use super::probe::{self, Usage};
use super::proxy::{Proxy, WireTotals};
use super::pushing::{pushing, PUSH_VX};
use super::report::Check;

/// Output counters, advanced by [`Observer::poll`].
#[derive(Debug, Default, Clone, Copy)]
struct Flow {
    cmds: u64,
    goals: u64,
    summaries: u64,
    last_summary: Option<MapSummary>,
    /// Decisions seen (goal epoch or kind changed).
    goal_changes: u64,
    last_goal: Option<(u32, u8)>,
}

pub struct Observer {
    _node: IpcNode,
    cmds: Inlet<NavCmd>,
    goals: Inlet<NavGoal>,
    summaries: Inlet<MapSummary>,
    flow: Flow,
    marker: String,
    proxy: Option<Proxy>,
    /// No killed process is restarted sooner than this (the supervisor's first back-off).
    restart_backoff_ns: u64,
}

fn secs(t0: Instant) -> f64 {
    t0.elapsed().as_secs_f64()
}

impl Observer {
    pub fn new(cfg: &Config, marker: String, proxy: Proxy) -> Result<Self, String> {
        let node = create_node(&cfg.graph, "soak-observer").map_err(|e| e.to_string())?;
        let cmds = Inlet::open(&node, services::NAV_CMD).map_err(|e| e.to_string())?;
        let goals = Inlet::open(&node, services::NAV_GOAL).map_err(|e| e.to_string())?;
        let summaries = Inlet::open(&node, services::MAP_SUMMARY).map_err(|e| e.to_string())?;
        Ok(Self {
            _node: node,
            cmds,
            goals,
            summaries,
            flow: Flow::default(),
            marker,
            proxy: Some(proxy),
            restart_backoff_ns: cfg.launcher.restart_backoff_ms * 1_000_000,
        })
    }

    fn proxy(&self) -> &Proxy {
        self.proxy.as_ref().expect("proxy runs until finish")
    }

    fn poll(&mut self) {
        while self.cmds.next().is_some() {
            self.flow.cmds += 1;
        }
        while let Some(g) = self.goals.next() {
            self.flow.goals += 1;
            let key = (g.epoch, g.kind);
            if self.flow.last_goal.is_some_and(|k| k != key) {
                self.flow.goal_changes += 1;
            }
            self.flow.last_goal = Some(key);
        }
        while let Some(s) = self.summaries.next() {
            self.flow.summaries += 1;
            self.flow.last_summary = Some(*s);
        }
    }

    pub fn observe_for(&mut self, d: Duration, shutdown: &Shutdown) {
        let end = Instant::now() + d;
        while Instant::now() < end && !shutdown.requested() {
            self.poll();
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    fn observe_until(&mut self, d: Duration, mut done: impl FnMut(&Self) -> bool) -> bool {
        let end = Instant::now() + d;
        while Instant::now() < end {
            self.poll();
            if done(self) {
                return true;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        false
    }

    fn pids(&self) -> BTreeMap<String, u32> {
        probe::graph_pids(&self.marker)
    }

    fn driver_sent(&self) -> u64 {
        self.proxy().totals().from_driver
    }

    fn robot_sent(&self) -> u64 {
        self.proxy().totals().from_robot
    }

    pub fn all_running(&mut self, t0: Instant) -> Check {
        let pids = self.pids();
        let want = ["perception", "mapper", "planner", "decider", "go1-driver"];
        let missing: Vec<_> = want.iter().filter(|n| !pids.contains_key(**n)).collect();
        self.poll();
        Check::new(
            secs(t0),
            "all five processes running, outputs flowing",
            missing.is_empty() && self.flow.cmds > 0 && self.flow.goals > 0,
            format!(
                "missing {missing:?}; {} commands, {} goals, {} map summaries so far",
                self.flow.cmds, self.flow.goals, self.flow.summaries
            ),
        )
    }

    /// SIGKILL `name`, then wait for the supervisor to restart it and its output to flow again.
    pub fn kill_and_recover(&mut self, name: &str, slot: Duration, t0: Instant) -> Vec<Check> {
        let t_start = Instant::now();
        self.poll();
        let Some(&old) = self.pids().get(name) else {
            return vec![Check::new(
                secs(t0),
                &format!("kill {name}"),
                false,
                "not running".into(),
            )];
        };
        let before = self.flow;
        let driver_before = self.driver_sent();
        if name == "go1-driver" {
            self.proxy().ignore_gaps_until_ns.store(
                now_ns() + 20_000_000_000,
                std::sync::atomic::Ordering::Relaxed,
            );
        }
        let kill_ns = now_ns();
        // SAFETY: kill(2) on a pid found under this soak's config.
        unsafe { libc::kill(old as i32, libc::SIGKILL) };
        let at = secs(t0);
        let mut checks = Vec::new();
        if name == "planner" {
            std::thread::sleep(Duration::from_millis(400));
            checks.push(self.stood_after_planner_loss(kill_ns, at));
        }
        let marker = self.marker.clone();
        let nm = name.to_string();
        let recovered = self.observe_until(Duration::from_secs(20), |s| {
            let new_pid = probe::graph_pids(&marker)
                .get(&nm)
                .is_some_and(|&p| p != old);
            let flowing = match nm.as_str() {
                "mapper" | "perception" => s.flow.summaries >= before.summaries + 10,
                "planner" => s.flow.cmds >= before.cmds + 20,
                "decider" => s.flow.goals >= before.goals + 5,
                _ => s.driver_sent() >= driver_before + 500,
            };
            new_pid && flowing
        });
        let took = secs_since(kill_ns);
        checks.push(Check::new(
            at,
            &format!("SIGKILL {name}: restarted by the supervisor, output flowing again"),
            recovered,
            if recovered {
                format!("recovered in {took:.2} s")
            } else {
                format!("not recovered after {took:.1} s")
            },
        ));
        if name == "mapper" {
            checks.push(self.floors_kept(&before, at));
        }
        self.observe_rest_of(slot, t_start);
        checks
    }

    /// After a planner kill the driver must command standing still within 100 ms.
    fn stood_after_planner_loss(&self, kill_ns: u64, at: f64) -> Check {
        let seen = self.proxy().since(kill_ns.saturating_sub(300_000_000));
        let was_moving = seen.iter().any(|s| s.t_ns < kill_ns && s.moving);
        let first_still = seen
            .iter()
            .find(|s| s.t_ns >= kill_ns && s.valid && !s.moving)
            .map(|s| s.t_ns);
        // Until the supervisor can have restarted the planner, nothing may move the dog again.
        let quiet_until = kill_ns + self.restart_backoff_ns;
        let moved_after = first_still
            .map(|t| {
                seen.iter()
                    .filter(|s| s.t_ns > t && s.t_ns < quiet_until && s.moving)
                    .count()
            })
            .unwrap_or(0);
        let ms = first_still.map(|t| (t - kill_ns) as f64 / 1e6);
        let streamed = seen.iter().filter(|s| s.t_ns >= kill_ns).count();
        Check::new(
            at,
            "planner lost while the dog moved: the driver commands standing within 100 ms and keeps streaming",
            // Only a dog that was moving shows that the loss stopped it.
            was_moving && ms.is_some_and(|m| m <= 100.0) && moved_after == 0 && streamed >= 100,
            format!(
                "{} (moving before the kill: {was_moving}); {streamed} datagrams in the 400 ms after; {moved_after} moving between the stand and the earliest restart",
                ms.map_or("no stand command".to_string(), |m| format!("standing {m:.1} ms after the kill"))
            ),
        )
    }

    /// The restarted mapper has the floors the killed one had (restored from its snapshot).
    fn floors_kept(&mut self, before: &Flow, at: f64) -> Check {
        let (Some(b), Some(a)) = (before.last_summary, self.flow.last_summary) else {
            return Check::new(
                at,
                "mapper restart keeps the floor maps",
                false,
                "no map summary".into(),
            );
        };
        // The snapshot is at most persist_every_ms old: allow the area mapped in that time.
        let ok = a.num_floors >= b.num_floors && a.explored_m2 >= 0.9 * b.explored_m2;
        Check::new(
            at,
            "mapper restart keeps the floor maps (snapshot restored)",
            ok,
            format!(
                "before the kill {} floor(s), {:.1} m2 explored on floor {}; after the restart {} floor(s), {:.1} m2 on floor {}",
                b.num_floors, b.explored_m2, b.floor, a.num_floors, a.explored_m2, a.floor
            ),
        )
    }

    fn observe_rest_of(&mut self, slot: Duration, started: Instant) {
        let left = slot.saturating_sub(started.elapsed());
        self.observe_for(left, &Shutdown);
    }

    pub fn udp_faults(
        &mut self,
        what: &str,
        f: &Faults,
        slot: Duration,
        t0: Instant,
    ) -> Vec<Check> {
        let started = Instant::now();
        let at = secs(t0);
        let (d0, r0) = (self.driver_sent(), self.robot_sent());
        self.proxy().set_faults(f);
        let hold = slot.mul_f64(0.6);
        self.observe_for(hold, &Shutdown);
        self.proxy().set_faults(&Faults::default());
        let sent = self.driver_sent() - d0;
        let rate = sent as f64 / hold.as_secs_f64();
        let r1 = self.robot_sent();
        let cmds0 = self.flow.cmds;
        let flowing = self.observe_until(Duration::from_secs(5), |s| {
            s.robot_sent() > r1 + 100 && s.flow.cmds > cmds0 + 10
        });
        self.observe_rest_of(slot, started);
        vec![Check::new(
            at,
            &format!("{what}: the driver keeps sending at 500 Hz, the link comes back"),
            rate >= 400.0 && flowing,
            format!(
                "driver sent {rate:.0}/s under faults; robot sent {} datagrams; after the faults the link {}",
                r1 - r0,
                if flowing { "carried on" } else { "did not recover in 5 s" }
            ),
        )]
    }

    /// Hold the dog's forward motion on the wire (an obstacle the map does not show) until the
    /// planner has given up pushing once, or `max_hold`. The planner's stuck monitor must stop
    /// pushing after about one `window_s` without progress and escape (back off, turn), and the
    /// dog must drive forward again once the hold is lifted.
    pub fn forward_held(
        &mut self,
        window_s: f64,
        max_hold: Duration,
        slot: Duration,
        t0: Instant,
    ) -> Vec<Check> {
        let started = Instant::now();
        let at = secs(t0);
        let from = now_ns();
        let held0 = self.proxy().totals().held_forward;
        let changes0 = self.flow.goal_changes;
        // A run counts as given up only once it lasted most of a window: shorter pauses are the
        // pursuit turning to its path, not the stuck monitor.
        let min_run = 0.9 * window_s;
        self.proxy().hold_forward(true);
        let escaped = self.observe_until(max_hold, |s| {
            pushing(&s.proxy().since(from), min_run).given_up > 0
        });
        let p = pushing(&self.proxy().since(from), min_run);
        let released = now_ns();
        self.proxy().hold_forward(false);
        let held = self.proxy().totals().held_forward - held0;
        let decisions = self.flow.goal_changes - changes0;
        let resumed = self.observe_until(Duration::from_secs(8), |s| {
            s.proxy()
                .since(released)
                .iter()
                .any(|x| x.valid && x.vx >= 2.0 * PUSH_VX)
        });
        let after = secs_since(released);
        self.observe_rest_of(slot, started);
        let bound = window_s + 1.5;
        vec![Check::new(
            at,
            "forward motion held on the wire (an obstacle the map does not show): the planner stops pushing within a stuck window, escapes, and drives on once it is lifted",
            escaped && p.longest_s <= bound && resumed,
            format!(
                "held {:.1} s, {held} commands lost their forward velocity, {decisions} new goals; longest push {:.2} s (limit {bound:.1} s); {}; forward again {}",
                (released - from) as f64 / 1e9,
                p.longest_s,
                if escaped {
                    "the planner gave the push up".to_string()
                } else if p.pushing == 0 {
                    "no forward command during the hold: nothing to hold".to_string()
                } else {
                    "the planner never gave a push up".to_string()
                },
                if resumed {
                    format!("{after:.2} s after the hold")
                } else {
                    "not within 8 s of the hold".to_string()
                }
            ),
        )]
    }

    pub fn llm_fault(
        &mut self,
        what: &str,
        server: &FakeServer,
        script: Script,
        slot: Duration,
        t0: Instant,
    ) -> Vec<Check> {
        let started = Instant::now();
        let at = secs(t0);
        let (g0, c0, h0) = (self.flow.goals, self.flow.cmds, server.hits());
        server.set_script(vec![script]);
        self.observe_for(slot.mul_f64(0.8), &Shutdown);
        let dt = started.elapsed().as_secs_f64();
        let (goals, cmds) = (self.flow.goals - g0, self.flow.cmds - c0);
        let asked = server.hits() - h0;
        server.set_script(vec![Script::Auto(0.7)]);
        self.observe_rest_of(slot, started);
        vec![Check::new(
            at,
            &format!("{what}: decisions and commands go on"),
            goals as f64 >= 2.0 * dt && cmds as f64 >= 15.0 * dt,
            format!(
                "{:.1} goals/s, {:.1} commands/s over {dt:.1} s; {asked} requests reached the server",
                goals as f64 / dt,
                cmds as f64 / dt
            ),
        )]
    }

    /// SIGSTOP `name` for `d`: no frames (and, with the simulator, no robot state) for that
    /// long; then the graph must pick up again.
    pub fn pause(&mut self, name: &str, d: Duration, slot: Duration, t0: Instant) -> Vec<Check> {
        let started = Instant::now();
        let at = secs(t0);
        let Some(&pid) = self.pids().get(name) else {
            return vec![Check::new(
                at,
                &format!("pause {name}"),
                false,
                "not running".into(),
            )];
        };
        let d0 = self.driver_sent();
        // SAFETY: kill(2) on a pid found under this soak's config.
        unsafe { libc::kill(pid as i32, libc::SIGSTOP) };
        let stop_ns = now_ns();
        self.observe_for(d, &Shutdown);
        // SAFETY: as above.
        unsafe { libc::kill(pid as i32, libc::SIGCONT) };
        let sent = self.driver_sent() - d0;
        let late = self.proxy().since(stop_ns + 1_200_000_000);
        let still_moving = late
            .iter()
            .filter(|s| s.moving && s.t_ns < stop_ns + d.as_nanos() as u64)
            .count();
        let s0 = self.flow.summaries;
        let resumed = self.observe_until(Duration::from_secs(10), |s| s.flow.summaries > s0 + 10);
        self.observe_rest_of(slot, started);
        vec![Check::new(
            at,
            &format!("{name} stalled {:.1} s (no frames, no robot state): the dog stands, the driver streams, the graph resumes", d.as_secs_f64()),
            resumed && still_moving == 0 && sent as f64 >= 400.0 * d.as_secs_f64(),
            format!(
                "driver sent {sent} datagrams during the stall; {still_moving} moving commands more than 1.2 s into it; maps {}",
                if resumed { "resumed" } else { "did not resume in 10 s" }
            ),
        )]
    }

    pub fn usage(&self) -> BTreeMap<String, Usage> {
        self.pids()
            .into_iter()
            .filter_map(|(n, p)| probe::usage(p).map(|u| (n, u)))
            .collect()
    }

    /// Over the quiet tail: no process's memory or descriptor count grows.
    pub fn resources_steady(
        &mut self,
        before: &BTreeMap<String, Usage>,
        t0: Instant,
    ) -> Vec<Check> {
        let after = self.usage();
        let at = secs(t0);
        let mut out = Vec::new();
        for (name, b) in before {
            let Some(a) = after.get(name) else {
                out.push(Check::new(
                    at,
                    &format!("{name}: memory and fds steady"),
                    false,
                    "gone".into(),
                ));
                continue;
            };
            if a.pid != b.pid {
                out.push(Check::new(
                    at,
                    &format!("{name}: memory and fds steady"),
                    false,
                    format!("restarted during the quiet tail ({} -> {})", b.pid, a.pid),
                ));
                continue;
            }
            let rss_ok = a.rss_kb <= b.rss_kb + b.rss_kb / 10 + 8 * 1024;
            let fd_ok = a.fds <= b.fds + 2;
            out.push(Check::new(
                at,
                &format!("{name}: memory and file descriptors do not grow over the quiet tail"),
                rss_ok && fd_ok,
                format!(
                    "RSS {:.1} -> {:.1} MB, fds {} -> {}",
                    b.rss_kb as f64 / 1024.0,
                    a.rss_kb as f64 / 1024.0,
                    b.fds,
                    a.fds
                ),
            ));
        }
        out
    }

    pub fn finish(&mut self) -> WireTotals {
        let p = self.proxy.take().expect("finish once");
        let totals = p.totals();
        p.stop();
        totals
    }
}

fn secs_since(t_ns: u64) -> f64 {
    now_ns().saturating_sub(t_ns) as f64 / 1e9
}
