//! Inter-send gap histogram with 1 us buckets up to 100 ms: p50/p99/max without storing samples.

#[derive(Debug, Clone)]
pub struct GapHistogram {
    buckets: Vec<u64>,
    count: u64,
    max_us: u64,
    last_ns: Option<u64>,
}

impl Default for GapHistogram {
    fn default() -> Self {
        Self {
            buckets: vec![0; 100_001],
            count: 0,
            max_us: 0,
            last_ns: None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GapSummary {
    pub count: u64,
    pub p50_us: u64,
    pub p99_us: u64,
    pub p999_us: u64,
    pub max_us: u64,
}

impl GapHistogram {
    pub fn record_send(&mut self, now_ns: u64) {
        if let Some(last) = self.last_ns.replace(now_ns) {
            let us = now_ns.saturating_sub(last) / 1000;
            let last_bucket = self.buckets.len() - 1;
            self.buckets[(us as usize).min(last_bucket)] += 1;
            self.count += 1;
            self.max_us = self.max_us.max(us);
        }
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
        self.max_us
    }

    pub fn summary(&self) -> GapSummary {
        GapSummary {
            count: self.count,
            p50_us: self.quantile(0.5),
            p99_us: self.quantile(0.99),
            p999_us: self.quantile(0.999),
            max_us: self.max_us,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_of_a_regular_loop_with_one_spike() {
        let mut h = GapHistogram::default();
        let mut t = 0;
        for i in 0..1000 {
            t += if i == 500 { 9_000_000 } else { 2_000_000 };
            h.record_send(t);
        }
        let s = h.summary();
        assert_eq!(s.count, 999);
        assert_eq!(s.p50_us, 2000);
        assert_eq!(s.p99_us, 2000);
        assert_eq!(s.max_us, 9000);
    }
}
