//! Client configuration and the API key (never logged).

use std::fmt;
use std::path::Path;
use std::time::Duration;

use serde::{Deserialize, Serialize};

/// Server family: selects the few server-specific request extras.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ServerKind {
    /// llama.cpp `llama-server`: adds neutral samplers so reported probabilities are not cut.
    #[default]
    LlamaCpp,
    Vllm,
    Ollama,
}

/// A bearer token. `Debug` and `Display` never show it.
#[derive(Clone, Default, PartialEq, Eq)]
pub struct ApiKey(Option<String>);

impl ApiKey {
    pub fn none() -> Self {
        Self(None)
    }

    /// From an in-memory string (tests, config); empty means none.
    pub fn new(key: impl Into<String>) -> Self {
        let k = key.into().trim().to_owned();
        Self((!k.is_empty()).then_some(k))
    }

    /// From an environment variable; missing or empty means none.
    pub fn from_env(var: &str) -> Self {
        Self::new(std::env::var(var).unwrap_or_default())
    }

    /// From a file (first line, trimmed). A missing file is an error: it was asked for.
    pub fn from_file(path: &Path) -> std::io::Result<Self> {
        let s = std::fs::read_to_string(path)?;
        Ok(Self::new(s.lines().next().unwrap_or_default()))
    }

    pub fn is_set(&self) -> bool {
        self.0.is_some()
    }

    pub(crate) fn bearer(&self) -> Option<String> {
        self.0.as_ref().map(|k| format!("Bearer {k}"))
    }
}

impl fmt::Debug for ApiKey {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.0.is_some() {
            "ApiKey(<redacted>)"
        } else {
            "ApiKey(None)"
        })
    }
}

#[derive(Debug, Clone)]
pub struct ClientConfig {
    /// e.g. `http://127.0.0.1:8088` (no trailing `/v1`).
    pub base_url: String,
    pub model: String,
    pub kind: ServerKind,
    pub api_key: ApiKey,
    pub connect_timeout: Duration,
    /// Waiting for the response head and for each body read.
    pub read_timeout: Duration,
    /// Bound of one HTTP attempt, connect to last byte.
    pub attempt_timeout: Duration,
    /// Bound of one query including retries and back-off.
    pub overall_timeout: Duration,
    /// Retries after the first attempt, for 5xx / timeout / connection failures only.
    pub max_retries: u32,
    pub backoff_initial: Duration,
    pub backoff_max: Duration,
    /// Consecutive failed queries that open the breaker.
    pub breaker_failures: u32,
    /// Time the breaker stays open before one trial query (half-open).
    pub breaker_cooldown: Duration,
    pub max_tokens: u32,
    pub top_logprobs: u8,
    pub temperature: f32,
    pub seed: Option<u64>,
    /// Below this yes+no probability mass in the top list, the logprobs are not an answer.
    pub min_yes_no_mass: f32,
    /// P used when only the parsed answer is available: yes -> this, no -> 1 - this.
    pub parsed_yes_p: f32,
}

impl ClientConfig {
    /// Defaults for a text LLM (10 s per query).
    pub fn llm(base_url: impl Into<String>, model: impl Into<String>) -> Self {
        Self {
            base_url: base_url.into(),
            model: model.into(),
            kind: ServerKind::default(),
            api_key: ApiKey::none(),
            connect_timeout: Duration::from_millis(800),
            read_timeout: Duration::from_secs(8),
            attempt_timeout: Duration::from_secs(8),
            overall_timeout: Duration::from_secs(10),
            max_retries: 1,
            backoff_initial: Duration::from_millis(200),
            backoff_max: Duration::from_secs(2),
            breaker_failures: 3,
            breaker_cooldown: Duration::from_secs(15),
            // Room for a byte-level tokenizer spelling the JSON answer out (about 20 tokens);
            // the grammar ends the answer early on real vocabularies.
            max_tokens: 48,
            top_logprobs: 20,
            temperature: 1.0,
            seed: Some(7),
            min_yes_no_mass: 0.5,
            parsed_yes_p: 0.8,
        }
    }

    /// Defaults for a VLM (5 s per query).
    pub fn vlm(base_url: impl Into<String>, model: impl Into<String>) -> Self {
        Self {
            read_timeout: Duration::from_secs(4),
            attempt_timeout: Duration::from_secs(4),
            overall_timeout: Duration::from_secs(5),
            ..Self::llm(base_url, model)
        }
    }

    pub(crate) fn chat_url(&self) -> String {
        format!(
            "{}/v1/chat/completions",
            self.base_url.trim_end_matches('/')
        )
    }
}
