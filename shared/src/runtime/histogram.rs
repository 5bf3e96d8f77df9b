//! Latency histogram with 1 us buckets: p50/p99/p99.9/max without storing samples, so a loop can
//! record every tick for hours. Used by the planner loop, the driver's send gaps and the mapper.

#[derive(Debug, Clone)]
pub struct LatencyHistogram {
    buckets: Vec<u64>,
    count: u64,
    max_ns: u64,
}

impl Default for LatencyHistogram {
    /// Buckets up to 1 s; slower samples land in the last bucket (and in `max_us`).
    fn default() -> Self {
        Self::with_max_us(1_000_000)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct LatencySummary {
    pub count: u64,
    pub p50_us: u64,
    pub p99_us: u64,
    pub p999_us: u64,
    pub max_us: u64,
}

impl LatencyHistogram {
    pub fn with_max_us(max_us: usize) -> Self {
        Self {
            buckets: vec![0; max_us + 1],
            count: 0,
            max_ns: 0,
        }
    }

    pub fn record(&mut self, ns: u64) {
        let last = self.buckets.len() - 1;
        self.buckets[((ns / 1000) as usize).min(last)] += 1;
        self.count += 1;
        self.max_ns = self.max_ns.max(ns);
    }

    fn quantile(&self, q: f64) -> u64 {
        let target = ((self.count as f64) * q).ceil().max(1.0) as u64;
        let mut acc = 0;
        for (us, &n) in self.buckets.iter().enumerate() {
            acc += n;
            if acc >= target {
                return us as u64;
            }
        }
        self.max_ns / 1000
    }

    pub fn summary(&self) -> LatencySummary {
        LatencySummary {
            count: self.count,
            p50_us: self.quantile(0.5),
            p99_us: self.quantile(0.99),
            p999_us: self.quantile(0.999),
            max_us: self.max_ns / 1000,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_of_a_regular_loop_with_one_spike() {
        let mut h = LatencyHistogram::with_max_us(100_000);
        for i in 0..1000 {
            h.record(if i == 500 { 9_000_000 } else { 2_000_000 });
        }
        let s = h.summary();
        assert_eq!(
            (s.count, s.p50_us, s.p99_us, s.max_us),
            (1000, 2000, 2000, 9000)
        );
    }
}
