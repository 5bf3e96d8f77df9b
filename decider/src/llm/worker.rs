//! One worker thread per model. The control loop only calls `try_submit` / `try_recv`, never
//! anything that blocks. Every query carries a state id (e.g. the decision epoch); a reply for
//! a state the caller has left is dropped by `try_recv` and counted.

use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use crossbeam_channel::{bounded, Receiver, Sender, TryRecvError, TrySendError};

use super::breaker::Breaker;
use super::config::ClientConfig;
use super::counters::{CounterSnapshot, Counters};
use super::http::{self, LlmError};
use super::query::Query;
use super::response::{Answer, Garbage};

#[derive(Debug)]
struct Job {
    state_id: u64,
    query: Query,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Reply {
    pub state_id: u64,
    pub result: Result<Answer, LlmError>,
    pub latency: Duration,
    pub attempts: u32,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum SubmitError {
    #[error("worker has stopped")]
    Disconnected,
}

/// Handle to a worker thread. Dropping it stops the worker after its current call (the thread
/// is detached: a call in flight cannot be cancelled, its timeout bounds it).
pub struct LlmWorker {
    name: String,
    jobs_tx: Sender<Job>,
    // Second end of the job queue: lets the caller replace a queued job with a newer one.
    jobs_rx: Receiver<Job>,
    replies_rx: Receiver<Reply>,
    counters: Arc<Counters>,
    thread: Option<JoinHandle<()>>,
}

impl std::fmt::Debug for LlmWorker {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LlmWorker")
            .field("name", &self.name)
            .field("counters", &self.counters.snapshot())
            .finish()
    }
}

/// Replies kept when the caller does not drain them; the oldest is dropped first.
const REPLY_CAPACITY: usize = 4;

impl LlmWorker {
    /// Start the worker thread for one model.
    pub fn spawn(name: &str, cfg: ClientConfig) -> std::io::Result<Self> {
        let (jobs_tx, jobs_rx) = bounded::<Job>(1);
        let (replies_tx, replies_rx) = bounded::<Reply>(REPLY_CAPACITY);
        let counters = Arc::new(Counters::default());
        let (rx, c, rrx) = (jobs_rx.clone(), counters.clone(), replies_rx.clone());
        tracing::info!(worker = name, url = %cfg.base_url, model = %cfg.model,
                       api_key = ?cfg.api_key, "starting llm worker");
        let thread = std::thread::Builder::new()
            .name(format!("llm-{name}"))
            .spawn(move || worker_loop(cfg, rx, replies_tx, rrx, c))?;
        Ok(Self {
            name: name.to_owned(),
            jobs_tx,
            jobs_rx,
            replies_rx,
            counters,
            thread: Some(thread),
        })
    }

    /// Queue a query. If one is already waiting (the worker is busy), the newer replaces it
    /// (counted as `replaced`): an old question is worth less than a fresh one.
    pub fn try_submit(&self, state_id: u64, query: Query) -> Result<(), SubmitError> {
        let mut job = Job { state_id, query };
        for _ in 0..2 {
            match self.jobs_tx.try_send(job) {
                Ok(()) => return Ok(()),
                Err(TrySendError::Disconnected(_)) => return Err(SubmitError::Disconnected),
                Err(TrySendError::Full(j)) => {
                    job = j;
                    if self.jobs_rx.try_recv().is_ok() {
                        Counters::inc(&self.counters.replaced);
                    }
                }
            }
        }
        // The worker took the old one in between and a third party filled the slot: drop ours.
        Counters::inc(&self.counters.replaced);
        Ok(())
    }

    /// Next reply for `current_state`, if any; replies for other states are discarded and
    /// counted. Never blocks.
    pub fn try_recv(&self, current_state: u64) -> Option<Reply> {
        loop {
            match self.replies_rx.try_recv() {
                Ok(r) if r.state_id == current_state => return Some(r),
                Ok(r) => {
                    tracing::debug!(worker = %self.name, state = r.state_id, current_state,
                                    "discarding stale llm reply");
                    Counters::inc(&self.counters.discarded_stale);
                }
                Err(TryRecvError::Empty | TryRecvError::Disconnected) => return None,
            }
        }
    }

    pub fn counters(&self) -> CounterSnapshot {
        self.counters.snapshot()
    }

    /// Stop and wait for the thread (blocks up to one query timeout: not for the control loop).
    pub fn join(mut self) {
        let t = self.thread.take();
        drop(self);
        if let Some(t) = t {
            let _ = t.join();
        }
    }
}

fn worker_loop(
    cfg: ClientConfig,
    jobs: Receiver<Job>,
    replies: Sender<Reply>,
    replies_rx: Receiver<Reply>,
    counters: Arc<Counters>,
) {
    let agent = http::make_agent(&cfg);
    let mut breaker = Breaker::new(cfg.breaker_failures, cfg.breaker_cooldown);
    // `recv` fails once every handle (and so every sender) is gone.
    while let Ok(job) = jobs.recv() {
        Counters::inc(&counters.sent);
        let t0 = Instant::now();
        let (result, attempts) = if breaker.allow(t0) {
            http::run_query(&agent, &cfg, &job.query, &counters)
        } else {
            (Err(LlmError::BreakerOpen), 0)
        };
        let now = Instant::now();
        match &result {
            Ok(_) => {
                Counters::inc(&counters.ok);
                breaker.on_success();
            }
            Err(LlmError::BreakerOpen) => Counters::inc(&counters.breaker_open),
            Err(e) => {
                match e {
                    LlmError::Timeout => Counters::inc(&counters.timed_out),
                    LlmError::Garbage(g) => {
                        Counters::inc(&counters.garbage);
                        log_garbage(g);
                    }
                    _ => Counters::inc(&counters.failed),
                }
                tracing::warn!(error = %e, "llm query failed; the policy uses its fallback");
                if breaker.on_failure(now) {
                    tracing::warn!(cooldown = ?cfg.breaker_cooldown, "llm circuit breaker opened");
                }
            }
        }
        let mut reply = Reply {
            state_id: job.state_id,
            result,
            latency: now - t0,
            attempts,
        };
        // Never block on a caller that does not drain: drop the oldest reply instead.
        loop {
            match replies.try_send(reply) {
                Ok(()) => break,
                Err(TrySendError::Full(r)) => {
                    reply = r;
                    if replies_rx.try_recv().is_ok() {
                        Counters::inc(&counters.discarded_stale);
                    }
                }
                Err(TrySendError::Disconnected(_)) => return,
            }
        }
    }
}

fn log_garbage(g: &Garbage) {
    tracing::warn!(reason = %g, "llm answered garbage");
}
