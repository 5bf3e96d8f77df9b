//! Update-time bookkeeping for the log (the benchmark is `map_bench`).

#[derive(Debug, Default)]
pub struct Latency {
    samples_ns: Vec<u64>,
}

impl Latency {
    pub fn record(&mut self, ns: u64) {
        if self.samples_ns.len() < 100_000 {
            self.samples_ns.push(ns);
        }
    }

    /// (median, p99, max) in milliseconds.
    pub fn summary_ms(&self) -> Option<(f64, f64, f64)> {
        if self.samples_ns.is_empty() {
            return None;
        }
        let mut v = self.samples_ns.clone();
        v.sort_unstable();
        let q = |p: f64| v[((v.len() - 1) as f64 * p) as usize] as f64 / 1e6;
        Some((q(0.5), q(0.99), *v.last().unwrap_or(&0) as f64 / 1e6))
    }
}
