//! Loop latency histogram (1 us buckets up to 1 s): p50/p99/p99.9/max without storing samples.

#[derive(Debug, Clone)]
pub struct LatencyHistogram {
    buckets: Vec<u64>,
    count: u64,
    max_ns: u64,
}

impl Default for LatencyHistogram {
    fn default() -> Self {
        Self {
            buckets: vec![0; 1_000_001],
            count: 0,
            max_ns: 0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct LatencySummary {
    pub count: u64,
    pub p50_us: u64,
    pub p99_us: u64,
    pub p999_us: u64,
    pub max_us: u64,
}

impl LatencyHistogram {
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
