//! Reading the driver's commands while the proxy holds the dog's forward motion: how long the
//! planner went on pushing forward against a dog that did not move, and how often it gave that
//! up for an escape (backing off or turning), as its stuck monitor should after one window.

use super::proxy::Seen;

/// Forward commands at least this fast count as pushing. The planner's stuck monitor counts
/// 0.10 m/s and up; the driver's ramp passes through lower values on the way down.
pub const PUSH_VX: f32 = 0.05;

#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pushing {
    /// Datagrams commanding forward motion.
    pub pushing: usize,
    /// The longest run of pushing datagrams, s (undecodable datagrams do not end a run).
    pub longest_s: f64,
    /// Runs of at least `min_run_s` that a non-pushing command ended.
    pub given_up: u32,
}

/// Runs of pushing commands in `seen` (in arrival order).
pub fn pushing(seen: &[Seen], min_run_s: f64) -> Pushing {
    let mut out = Pushing::default();
    let mut run: Option<(u64, u64)> = None;
    for s in seen.iter().filter(|s| s.valid) {
        if s.vx >= PUSH_VX {
            out.pushing += 1;
            let (first, _) = run.unwrap_or((s.t_ns, s.t_ns));
            run = Some((first, s.t_ns));
            out.longest_s = out.longest_s.max(secs(first, s.t_ns));
        } else if let Some((first, last)) = run.take() {
            if secs(first, last) >= min_run_s {
                out.given_up += 1;
            }
        }
    }
    out
}

fn secs(from_ns: u64, to_ns: u64) -> f64 {
    to_ns.saturating_sub(from_ns) as f64 / 1e9
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One datagram every 2 ms with forward velocity `vx(t_ms)`.
    fn wire(ms: u64, vx: impl Fn(u64) -> f32) -> Vec<Seen> {
        (0..ms / 2)
            .map(|i| Seen {
                t_ns: i * 2_000_000,
                moving: true,
                valid: true,
                vx: vx(i * 2),
            })
            .collect()
    }

    #[test]
    fn a_push_of_two_seconds_then_a_back_off_is_one_escape() {
        let seen = wire(5_000, |t| match t {
            0..=1_999 => 0.4,
            2_000..=2_999 => -0.15,
            _ => 0.0,
        });
        let p = pushing(&seen, 1.8);
        assert_eq!(p.given_up, 1);
        assert!((p.longest_s - 1.998).abs() < 1e-9, "{p:?}");
        assert_eq!(p.pushing, 1000);
    }

    #[test]
    fn short_pushes_and_a_push_still_going_are_not_escapes() {
        // Turning between short pushes (the pursuit facing its path) and a push left running
        // when the data ends: no escape, and the running push still counts as the longest.
        let seen = wire(10_000, |t| {
            if t < 6_000 {
                [0.3, 0.0][(t / 500 % 2) as usize]
            } else {
                0.3
            }
        });
        let p = pushing(&seen, 1.8);
        assert_eq!(p.given_up, 0);
        assert!((p.longest_s - 3.998).abs() < 1e-9, "{p:?}");
    }

    #[test]
    fn undecodable_datagrams_do_not_break_a_run() {
        let mut seen = wire(3_000, |t| if t < 2_500 { 0.4 } else { 0.0 });
        for s in seen.iter_mut().skip(100).step_by(7) {
            s.valid = false;
            s.vx = 0.0;
        }
        let p = pushing(&seen, 2.0);
        assert_eq!(p.given_up, 1);
        assert!(p.longest_s > 2.49, "{p:?}");
    }
}
