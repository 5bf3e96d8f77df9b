//! Latency profiling: one fixed-bucket histogram per named span, recorded in the process loops
//! without allocating, and written as JSON to `<profile.dir>/<process>.json` every
//! `profile.write_every_s` seconds and when the process ends. `mfnp profile DIR` merges the files
//! and prints the percentiles.
//!
//! The buckets are log-linear: exact 1 ns buckets below 32 ns, then 32 buckets per power of two,
//! so a bucket is at most 1/32 (3.1 %) of its lower edge wide, up to 2^37 ns (137 s; slower
//! samples land in the last bucket and in `max_ns`). The bucket edges are a fixed function of the
//! index, so histograms from different processes and runs merge by adding counts, and merged
//! percentiles are exact to the bucket resolution. A reported percentile is the upper edge of the
//! bucket holding it (capped at the largest sample), so it never understates a latency.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::config::ProfileConfig;

const SUB_BITS: u32 = 5;
const SUB: u64 = 1 << SUB_BITS;
/// Powers of two covered by the log buckets: [2^5, 2^37) ns.
const MAX_EXP: u32 = 37;
/// Number of buckets of the scheme.
pub const PROFILE_BUCKETS: usize = (SUB + (MAX_EXP - SUB_BITS) as u64 * SUB) as usize;
/// Names the bucket scheme in the files, so a reader can refuse a scheme it does not know.
pub const PROFILE_SCHEME: &str = "log2-32sub-ns";

/// The bucket a latency of `ns` falls in.
pub fn bucket_of(ns: u64) -> usize {
    if ns < SUB {
        return ns as usize;
    }
    let msb = 63 - ns.leading_zeros();
    if msb >= MAX_EXP {
        return PROFILE_BUCKETS - 1;
    }
    let shift = msb - SUB_BITS;
    let sub = (ns >> shift) - SUB;
    (SUB + u64::from(shift) * SUB + sub) as usize
}

/// The half-open range `[lo, hi)` of nanoseconds bucket `i` holds.
pub fn bucket_bounds(i: usize) -> (u64, u64) {
    let i = i.min(PROFILE_BUCKETS - 1) as u64;
    if i < SUB {
        return (i, i + 1);
    }
    let shift = (i - SUB) / SUB;
    let sub = (i - SUB) % SUB;
    let lo = (SUB + sub) << shift;
    (lo, lo + (1u64 << shift))
}

/// A fixed-bucket latency histogram (about 8 KB, allocated once).
#[derive(Debug, Clone)]
pub struct LogHistogram {
    counts: Box<[u64]>,
    count: u64,
    sum_ns: u64,
    min_ns: u64,
    max_ns: u64,
}

impl Default for LogHistogram {
    fn default() -> Self {
        Self {
            counts: vec![0; PROFILE_BUCKETS].into_boxed_slice(),
            count: 0,
            sum_ns: 0,
            min_ns: u64::MAX,
            max_ns: 0,
        }
    }
}

impl LogHistogram {
    #[inline]
    pub fn record(&mut self, ns: u64) {
        self.counts[bucket_of(ns)] += 1;
        self.count += 1;
        self.sum_ns = self.sum_ns.saturating_add(ns);
        self.min_ns = self.min_ns.min(ns);
        self.max_ns = self.max_ns.max(ns);
    }

    pub fn count(&self) -> u64 {
        self.count
    }

    /// The non-empty buckets as a mergeable record.
    pub fn to_record(&self, name: &str, what: &str) -> SpanRecord {
        SpanRecord {
            name: name.to_string(),
            what: what.to_string(),
            count: self.count,
            sum_ns: self.sum_ns,
            min_ns: if self.count == 0 { 0 } else { self.min_ns },
            max_ns: self.max_ns,
            buckets: self
                .counts
                .iter()
                .enumerate()
                .filter(|(_, &n)| n > 0)
                .map(|(i, &n)| {
                    let (lo, hi) = bucket_bounds(i);
                    [lo, hi, n]
                })
                .collect(),
        }
    }
}

/// One span's histogram as stored in a profile file: non-empty buckets as `[lo_ns, hi_ns, count]`
/// in increasing order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpanRecord {
    pub name: String,
    #[serde(default)]
    pub what: String,
    pub count: u64,
    pub sum_ns: u64,
    pub min_ns: u64,
    pub max_ns: u64,
    pub buckets: Vec<[u64; 3]>,
}

/// Percentiles of one span, in nanoseconds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct SpanSummary {
    pub count: u64,
    pub p50_ns: u64,
    pub p99_ns: u64,
    pub p999_ns: u64,
    pub max_ns: u64,
    pub mean_ns: u64,
}

impl SpanRecord {
    /// Adds `other`'s samples (same bucket scheme).
    pub fn merge(&mut self, other: &SpanRecord) {
        if other.count == 0 {
            return;
        }
        self.min_ns = if self.count == 0 {
            other.min_ns
        } else {
            self.min_ns.min(other.min_ns)
        };
        self.count += other.count;
        self.sum_ns = self.sum_ns.saturating_add(other.sum_ns);
        self.max_ns = self.max_ns.max(other.max_ns);
        let mut out = Vec::with_capacity(self.buckets.len() + other.buckets.len());
        let (mut a, mut b) = (
            self.buckets.iter().peekable(),
            other.buckets.iter().peekable(),
        );
        loop {
            match (a.peek(), b.peek()) {
                (Some(x), Some(y)) if x[0] == y[0] => {
                    out.push([x[0], x[1], x[2] + y[2]]);
                    a.next();
                    b.next();
                }
                (Some(x), Some(y)) if x[0] < y[0] => {
                    out.push(**x);
                    a.next();
                }
                (Some(_), Some(y)) => {
                    out.push(**y);
                    b.next();
                }
                (Some(x), None) => {
                    out.push(**x);
                    a.next();
                }
                (None, Some(y)) => {
                    out.push(**y);
                    b.next();
                }
                (None, None) => break,
            }
        }
        self.buckets = out;
    }

    /// The `q` quantile: the upper edge of the bucket holding the `ceil(q * count)`-th sample,
    /// capped at the largest sample. 0 without samples.
    pub fn quantile(&self, q: f64) -> u64 {
        if self.count == 0 {
            return 0;
        }
        let target = ((self.count as f64) * q).ceil().max(1.0) as u64;
        let mut acc = 0;
        for b in &self.buckets {
            acc += b[2];
            if acc >= target {
                return b[1].min(self.max_ns.max(b[0]));
            }
        }
        self.max_ns
    }

    pub fn summary(&self) -> SpanSummary {
        SpanSummary {
            count: self.count,
            p50_ns: self.quantile(0.5),
            p99_ns: self.quantile(0.99),
            p999_ns: self.quantile(0.999),
            max_ns: self.max_ns,
            mean_ns: self.sum_ns.checked_div(self.count).unwrap_or(0),
        }
    }
}

/// One process's profile file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProfileFile {
    pub process: String,
    pub pid: u32,
    pub scheme: String,
    /// CLOCK_MONOTONIC when the process started profiling and when the file was written.
    pub started_ns: u64,
    pub written_ns: u64,
    /// Written at a clean exit (not a periodic snapshot).
    #[serde(rename = "final")]
    pub is_final: bool,
    pub spans: Vec<SpanRecord>,
}

fn json_str(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

impl ProfileFile {
    /// The JSON text (hand-written: the shared crate carries no JSON library).
    pub fn to_json(&self) -> String {
        let mut s = String::with_capacity(256 + self.spans.len() * 1024);
        s.push_str("{\n  \"process\": ");
        json_str(&mut s, &self.process);
        let _ = write!(s, ",\n  \"pid\": {},\n  \"scheme\": ", self.pid);
        json_str(&mut s, &self.scheme);
        let _ = write!(
            s,
            ",\n  \"started_ns\": {},\n  \"written_ns\": {},\n  \"final\": {},\n  \"spans\": [",
            self.started_ns, self.written_ns, self.is_final
        );
        for (i, sp) in self.spans.iter().enumerate() {
            s.push_str(if i == 0 {
                "\n    {\"name\": "
            } else {
                ",\n    {\"name\": "
            });
            json_str(&mut s, &sp.name);
            s.push_str(", \"what\": ");
            json_str(&mut s, &sp.what);
            let _ = write!(
                s,
                ", \"count\": {}, \"sum_ns\": {}, \"min_ns\": {}, \"max_ns\": {},\n     \"buckets\": [",
                sp.count, sp.sum_ns, sp.min_ns, sp.max_ns
            );
            for (j, b) in sp.buckets.iter().enumerate() {
                if j > 0 {
                    s.push(',');
                }
                let _ = write!(s, "[{},{},{}]", b[0], b[1], b[2]);
            }
            s.push_str("]}");
        }
        s.push_str("\n  ]\n}\n");
        s
    }
}

/// A handle to one registered span.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SpanId(usize);

struct Span {
    name: &'static str,
    what: &'static str,
    hist: LogHistogram,
}

/// The spans of one process. Recording is always on (an array increment); files are written
/// only when `profile.dir` is set.
pub struct Profiler {
    process: String,
    dir: Option<PathBuf>,
    every_ns: u64,
    next_write_ns: u64,
    started_ns: u64,
    spans: Vec<Span>,
    write_failed: bool,
}

impl Profiler {
    /// Profiling for `process`. With a directory set, an earlier `<process>.json` there (an
    /// instance before a restart) is kept as `<process>-N.json`, so `mfnp profile` merges both.
    pub fn new(process: &str, cfg: &ProfileConfig) -> Self {
        let now = super::now_ns();
        let dir = (!cfg.dir.is_empty()).then(|| PathBuf::from(&cfg.dir));
        if let Some(d) = &dir {
            if let Err(e) = std::fs::create_dir_all(d) {
                tracing::warn!(dir = %d.display(), error = %e, "profile directory not created");
            }
            keep_earlier(d, process);
        }
        Self {
            process: process.to_string(),
            dir,
            every_ns: u64::from(cfg.write_every_s) * 1_000_000_000,
            next_write_ns: now + u64::from(cfg.write_every_s) * 1_000_000_000,
            started_ns: now,
            spans: Vec::new(),
            write_failed: false,
        }
    }

    /// Registers a span (at start-up; this allocates its buckets).
    pub fn span(&mut self, name: &'static str, what: &'static str) -> SpanId {
        if let Some(i) = self.spans.iter().position(|s| s.name == name) {
            return SpanId(i);
        }
        self.spans.push(Span {
            name,
            what,
            hist: LogHistogram::default(),
        });
        SpanId(self.spans.len() - 1)
    }

    #[inline]
    pub fn record(&mut self, id: SpanId, ns: u64) {
        self.spans[id.0].hist.record(ns);
    }

    /// Records `now - start` (0 if the clock reads earlier) and returns `now`.
    #[inline]
    pub fn record_since(&mut self, id: SpanId, start_ns: u64) -> u64 {
        let now = super::now_ns();
        self.record(id, now.saturating_sub(start_ns));
        now
    }

    pub fn is_writing(&self) -> bool {
        self.dir.is_some()
    }

    /// Writes the file if `write_every_s` has passed since the last write.
    pub fn maybe_write(&mut self, now_ns: u64) {
        if self.dir.is_some() && now_ns >= self.next_write_ns {
            self.next_write_ns = now_ns + self.every_ns;
            self.write(false);
        }
    }

    /// The current histograms as a file.
    pub fn snapshot(&self, is_final: bool) -> ProfileFile {
        ProfileFile {
            process: self.process.clone(),
            pid: std::process::id(),
            scheme: PROFILE_SCHEME.to_string(),
            started_ns: self.started_ns,
            written_ns: super::now_ns(),
            is_final,
            spans: self
                .spans
                .iter()
                .map(|s| s.hist.to_record(s.name, s.what))
                .collect(),
        }
    }

    /// Writes `<dir>/<process>.json` (through a temporary file and a rename, so a reader never
    /// sees half a file). Failures are logged once.
    pub fn write(&mut self, is_final: bool) {
        let Some(dir) = &self.dir else { return };
        let path = dir.join(format!("{}.json", self.process));
        let tmp = dir.join(format!(".{}.json.tmp", self.process));
        let text = self.snapshot(is_final).to_json();
        let res = std::fs::write(&tmp, text).and_then(|()| std::fs::rename(&tmp, &path));
        if let Err(e) = res {
            if !self.write_failed {
                tracing::warn!(path = %path.display(), error = %e, "profile not written");
            }
            self.write_failed = true;
        }
    }

    /// One line per span for the exit log: `name=count/p50/p99/max us`.
    pub fn log_line(&self) -> String {
        let mut s = String::new();
        for sp in &self.spans {
            let r = sp.hist.to_record(sp.name, "").summary();
            let _ = write!(
                s,
                "{}{}={}/{}/{}/{}us",
                if s.is_empty() { "" } else { " " },
                sp.name,
                r.count,
                r.p50_ns / 1000,
                r.p99_ns / 1000,
                r.max_ns / 1000
            );
        }
        s
    }
}

impl Drop for Profiler {
    /// The final file, on every way out of the process loop.
    fn drop(&mut self) {
        self.write(true);
    }
}

fn keep_earlier(dir: &Path, process: &str) {
    let path = dir.join(format!("{process}.json"));
    if !path.exists() {
        return;
    }
    for n in 1..10_000 {
        let to = dir.join(format!("{process}-{n}.json"));
        if !to.exists() {
            let _ = std::fs::rename(&path, &to);
            return;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buckets_tile_the_range_and_bound_the_error() {
        let mut expect_lo = 0;
        for i in 0..PROFILE_BUCKETS {
            let (lo, hi) = bucket_bounds(i);
            assert_eq!(lo, expect_lo, "bucket {i}");
            assert!(hi > lo);
            assert!((hi - lo) * 32 <= lo.max(32), "bucket {i} too wide");
            assert_eq!(bucket_of(lo), i);
            assert_eq!(bucket_of(hi - 1), i);
            expect_lo = hi;
        }
        assert_eq!(expect_lo, 1 << MAX_EXP);
        assert_eq!(bucket_of(u64::MAX), PROFILE_BUCKETS - 1);
    }

    fn record_of(samples: &[u64]) -> SpanRecord {
        let mut h = LogHistogram::default();
        for &s in samples {
            h.record(s);
        }
        h.to_record("x", "")
    }

    #[test]
    fn quantiles_are_upper_bucket_edges_within_resolution() {
        let samples: Vec<u64> = (1..=1000).map(|i| i * 10_000).collect(); // 10 us .. 10 ms
        let r = record_of(&samples);
        let s = r.summary();
        assert_eq!(s.count, 1000);
        assert_eq!(s.max_ns, 10_000_000);
        for (q, got) in [(0.5, s.p50_ns), (0.99, s.p99_ns), (0.999, s.p999_ns)] {
            let exact = samples[(1000.0_f64 * q).ceil() as usize - 1];
            assert!(got >= exact, "q {q}: {got} < {exact}");
            assert!(
                got as f64 <= exact as f64 * (1.0 + 1.0 / 32.0),
                "q {q}: {got} vs {exact}"
            );
        }
        // A constant loop reports its constant exactly (the cap at the largest sample).
        let c = record_of(&[2_000_000; 100]).summary();
        assert_eq!(
            (c.p50_ns, c.p99_ns, c.max_ns),
            (2_000_000, 2_000_000, 2_000_000)
        );
        assert_eq!(record_of(&[]).summary().p99_ns, 0);
    }

    #[test]
    fn merged_percentiles_equal_those_of_all_samples() {
        let a: Vec<u64> = (0..5000).map(|i| 1_000 + (i * 7919) % 3_000_000).collect();
        let b: Vec<u64> = (0..3000)
            .map(|i| 500_000 + (i * 104_729) % 40_000_000)
            .collect();
        let mut merged = record_of(&a);
        merged.merge(&record_of(&b));
        let all: Vec<u64> = a.iter().chain(&b).copied().collect();
        let whole = record_of(&all);
        assert_eq!(merged, whole);
        assert_eq!(merged.summary(), whole.summary());
        let mut empty = record_of(&[]);
        empty.merge(&record_of(&b));
        assert_eq!(empty, record_of(&b));
    }

    #[test]
    fn json_has_every_span_and_bucket() {
        let mut f = ProfileFile {
            process: "planner".into(),
            pid: 7,
            scheme: PROFILE_SCHEME.into(),
            started_ns: 1,
            written_ns: 2,
            is_final: true,
            spans: vec![record_of(&[5, 50_000, 50_000])],
        };
        f.spans[0].name = "tick \"q\"".into();
        let j = f.to_json();
        assert!(j.contains("\"process\": \"planner\""));
        assert!(j.contains("\"name\": \"tick \\\"q\\\"\""));
        assert!(j.contains("[5,6,1]"));
        assert!(j.contains("\"final\": true"));
    }
}
