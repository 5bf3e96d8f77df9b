//! The LLM/VLM workers as the decider process uses them: built from the config, fed without
//! blocking, polled once per step. With no server configured there is no worker and the policy
//! runs on its embedded prior.

use std::time::Duration;

use mfnp_shared::config::{LlmConfig, ServerKind as CfgKind};

use crate::llm::{ApiKey, ClientConfig, LlmWorker, ServerKind};

pub fn client_config(c: &LlmConfig, vlm: bool) -> Result<ClientConfig, String> {
    let base = if vlm {
        ClientConfig::vlm(&c.url, &c.model)
    } else {
        ClientConfig::llm(&c.url, &c.model)
    };
    let mut api_key = ApiKey::from_env(&c.api_key_env);
    if !c.api_key_file.is_empty() && std::env::var_os(&c.api_key_env).is_none() {
        api_key = ApiKey::from_file(std::path::Path::new(&c.api_key_file))
            .map_err(|e| format!("API key file {}: {e}", c.api_key_file))?;
    }
    Ok(ClientConfig {
        kind: match c.kind {
            CfgKind::LlamaCpp => ServerKind::LlamaCpp,
            CfgKind::Vllm => ServerKind::Vllm,
            CfgKind::Ollama => ServerKind::Ollama,
        },
        api_key,
        connect_timeout: Duration::from_millis(c.connect_timeout_ms),
        overall_timeout: Duration::from_millis(c.timeout_ms),
        max_retries: c.retries,
        breaker_failures: c.breaker_failures,
        breaker_cooldown: Duration::from_millis(c.breaker_cooldown_ms),
        ..base
    })
}

/// A worker for `c`, or None when no URL is configured.
pub fn spawn(name: &str, c: &LlmConfig, vlm: bool) -> Result<Option<LlmWorker>, String> {
    if c.url.is_empty() {
        return Ok(None);
    }
    let cfg = client_config(c, vlm)?;
    LlmWorker::spawn(name, cfg)
        .map(Some)
        .map_err(|e| format!("cannot start the {name} worker: {e}"))
}
