//! Inter-send gaps of the 500 Hz loop, as a latency histogram (up to 100 ms).

use mfnp_shared::runtime::{LatencyHistogram, LatencySummary};

#[derive(Debug, Clone)]
pub struct GapHistogram {
    hist: LatencyHistogram,
    last_ns: Option<u64>,
}

impl Default for GapHistogram {
    fn default() -> Self {
        Self {
            hist: LatencyHistogram::with_max_us(100_000),
            last_ns: None,
        }
    }
}

impl GapHistogram {
    pub fn record_send(&mut self, now_ns: u64) {
        if let Some(last) = self.last_ns.replace(now_ns) {
            self.hist.record(now_ns.saturating_sub(last));
        }
    }

    pub fn summary(&self) -> LatencySummary {
        self.hist.summary()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaps_not_times() {
        let mut h = GapHistogram::default();
        let mut t = 1_000_000_000;
        for i in 0..1000 {
            t += if i == 500 { 9_000_000 } else { 2_000_000 };
            h.record_send(t);
        }
        let s = h.summary();
        assert_eq!((s.count, s.p50_us, s.max_us), (999, 2000, 9000));
    }
}
