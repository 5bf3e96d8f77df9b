//! One query over HTTP: bounded attempts with exponential back-off inside an overall deadline.
//! Runs on the worker thread only; it blocks for at most `overall_timeout` (+ one connect).

use std::io::Read as _;
use std::time::{Duration, Instant};

use super::config::ClientConfig;
use super::counters::Counters;
use super::query::Query;
use super::response::{self, Answer, Garbage};

/// Why a query produced no answer.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LlmError {
    #[error("timed out")]
    Timeout,
    #[error("connection failed: {0}")]
    Connection(String),
    #[error("HTTP {status}: {message}")]
    Http { status: u16, message: String },
    #[error("garbage answer: {0}")]
    Garbage(Garbage),
    #[error("circuit breaker open")]
    BreakerOpen,
    #[error("request could not be built: {0}")]
    Request(String),
}

impl LlmError {
    /// Worth another attempt: the server may answer next time (not our bug, not garbage).
    fn retryable(&self) -> bool {
        match self {
            Self::Timeout | Self::Connection(_) => true,
            Self::Http { status, .. } => *status >= 500,
            _ => false,
        }
    }
}

/// Largest response body accepted (answers are tiny; an image never comes back).
const MAX_BODY: u64 = 1 << 20;

pub(crate) fn make_agent(cfg: &ClientConfig) -> ureq::Agent {
    ureq::Agent::config_builder()
        .timeout_connect(Some(cfg.connect_timeout))
        .timeout_recv_response(Some(cfg.read_timeout))
        .timeout_recv_body(Some(cfg.read_timeout))
        .http_status_as_error(false)
        // ureq reads *_PROXY from the environment by default; the LLM is on the LAN.
        .proxy(None)
        .build()
        .into()
}

fn classify(e: ureq::Error) -> LlmError {
    match e {
        ureq::Error::Timeout(_) => LlmError::Timeout,
        ureq::Error::Io(io)
            if matches!(
                io.kind(),
                std::io::ErrorKind::TimedOut | std::io::ErrorKind::WouldBlock
            ) =>
        {
            LlmError::Timeout
        }
        ureq::Error::BadUri(s) => LlmError::Request(s),
        ureq::Error::Http(h) => LlmError::Request(h.to_string()),
        other => LlmError::Connection(other.to_string()),
    }
}

fn attempt(
    agent: &ureq::Agent,
    cfg: &ClientConfig,
    body: &str,
    query: &Query,
    budget: Duration,
) -> Result<Answer, LlmError> {
    let mut req = agent
        .post(cfg.chat_url())
        .config()
        .timeout_global(Some(budget.min(cfg.attempt_timeout)))
        .build()
        .header("Content-Type", "application/json");
    if let Some(b) = cfg.api_key.bearer() {
        req = req.header("Authorization", b);
    }
    let mut resp = req.send(body).map_err(classify)?;
    let status = resp.status().as_u16();
    let mut text = String::new();
    resp.body_mut()
        .as_reader()
        .take(MAX_BODY)
        .read_to_string(&mut text)
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::TimedOut | std::io::ErrorKind::WouldBlock => LlmError::Timeout,
            std::io::ErrorKind::InvalidData => LlmError::Garbage(Garbage::NotJson(e.to_string())),
            _ => LlmError::Connection(e.to_string()),
        })?;
    if status != 200 {
        return Err(LlmError::Http {
            status,
            message: response::error_message(&text),
        });
    }
    response::parse(&text, query, cfg.min_yes_no_mass, cfg.parsed_yes_p).map_err(LlmError::Garbage)
}

/// Run `query` with retries. Returns the answer and the number of attempts made.
pub(crate) fn run_query(
    agent: &ureq::Agent,
    cfg: &ClientConfig,
    query: &Query,
    counters: &Counters,
) -> (Result<Answer, LlmError>, u32) {
    let body = query.body(cfg).to_string();
    let deadline = Instant::now() + cfg.overall_timeout;
    let mut backoff = cfg.backoff_initial;
    let mut n = 0u32;
    loop {
        n += 1;
        Counters::inc(&counters.attempts);
        let left = deadline.saturating_duration_since(Instant::now());
        let res = attempt(agent, cfg, &body, query, left);
        let err = match res {
            Ok(a) => return (Ok(a), n),
            Err(e) => e,
        };
        let left = deadline.saturating_duration_since(Instant::now());
        if !err.retryable() || n > cfg.max_retries || left <= backoff {
            return (Err(err), n);
        }
        tracing::debug!(attempt = n, error = %err, "llm attempt failed, retrying");
        std::thread::sleep(backoff);
        backoff = (backoff * 2).min(cfg.backoff_max);
    }
}
