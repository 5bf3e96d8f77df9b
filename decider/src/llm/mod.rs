//! The LLM/VLM client: OpenAI-compatible chat completions (llama.cpp, vLLM, Ollama) on a worker
//! thread per model, with timeouts, bounded retries, a circuit breaker and stale-reply dropping.

pub mod breaker;
pub mod config;
pub mod counters;
pub mod http;
pub mod png;
pub mod prompts;
pub mod query;
pub mod response;
pub mod stand_in;
pub mod worker;

pub use config::{ApiKey, ClientConfig, ServerKind};
pub use counters::CounterSnapshot;
pub use http::LlmError;
pub use query::{ImageData, ImageMime, Query, QueryKind};
pub use response::{Answer, Garbage, ProbSource};
pub use worker::{LlmWorker, Reply, SubmitError};
