//! Counters of one worker, shared between it and the caller (relaxed atomics: statistics only).

use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

#[derive(Debug, Default)]
pub struct Counters {
    pub(crate) sent: AtomicU64,
    pub(crate) attempts: AtomicU64,
    pub(crate) ok: AtomicU64,
    pub(crate) failed: AtomicU64,
    pub(crate) timed_out: AtomicU64,
    pub(crate) garbage: AtomicU64,
    pub(crate) breaker_open: AtomicU64,
    pub(crate) discarded_stale: AtomicU64,
    pub(crate) replaced: AtomicU64,
}

/// A copy of the counters. Every query the worker took ends in exactly one of ok, failed,
/// timed_out, garbage or breaker_open.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CounterSnapshot {
    /// Queries taken by the worker.
    pub sent: u64,
    /// HTTP attempts, retries included.
    pub attempts: u64,
    pub ok: u64,
    /// HTTP errors, refused or closed connections.
    pub failed: u64,
    pub timed_out: u64,
    /// 200 answers that were not valid answers (bad JSON, schema, truncated).
    pub garbage: u64,
    /// Queries not sent because the breaker was open.
    pub breaker_open: u64,
    /// Replies for a state that had moved on, dropped by `try_recv`.
    pub discarded_stale: u64,
    /// Queued queries replaced by a newer one before the worker took them.
    pub replaced: u64,
}

impl Counters {
    pub(crate) fn inc(c: &AtomicU64) {
        c.fetch_add(1, Relaxed);
    }

    pub fn snapshot(&self) -> CounterSnapshot {
        CounterSnapshot {
            sent: self.sent.load(Relaxed),
            attempts: self.attempts.load(Relaxed),
            ok: self.ok.load(Relaxed),
            failed: self.failed.load(Relaxed),
            timed_out: self.timed_out.load(Relaxed),
            garbage: self.garbage.load(Relaxed),
            breaker_open: self.breaker_open.load(Relaxed),
            discarded_stale: self.discarded_stale.load(Relaxed),
            replaced: self.replaced.load(Relaxed),
        }
    }
}
