//! What can be asked (yes/no probability, one-of-N choice), images, and the request body.

use std::sync::Arc;

use base64::Engine as _;
use serde_json::{json, Value};

use super::config::{ClientConfig, ServerKind};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageMime {
    Jpeg,
    Png,
}

/// An already-encoded JPEG or PNG (see [`super::png::encode_rgb`] for raw RGB).
#[derive(Clone, PartialEq, Eq)]
pub struct ImageData {
    pub mime: ImageMime,
    pub bytes: Arc<[u8]>,
}

impl std::fmt::Debug for ImageData {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "ImageData({:?}, {} bytes)", self.mime, self.bytes.len())
    }
}

impl ImageData {
    /// Recognise JPEG / PNG by their magic bytes; anything else is refused before sending
    /// (a server answers it with a 400 that would only waste a round trip).
    pub fn from_encoded(bytes: impl Into<Arc<[u8]>>) -> Option<Self> {
        let bytes = bytes.into();
        let mime = if bytes.starts_with(&[0xff, 0xd8, 0xff]) {
            ImageMime::Jpeg
        } else if bytes.starts_with(b"\x89PNG\r\n\x1a\n") {
            ImageMime::Png
        } else {
            return None;
        };
        Some(Self { mime, bytes })
    }

    pub fn data_uri(&self) -> String {
        let m = match self.mime {
            ImageMime::Jpeg => "image/jpeg",
            ImageMime::Png => "image/png",
        };
        let b64 = base64::engine::general_purpose::STANDARD.encode(&self.bytes);
        format!("data:{m};base64,{b64}")
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum QueryKind {
    /// Answer `{"answer": "yes"|"no"}`; the result is P(yes).
    YesNo,
    /// Answer `{"choice": k}` with k one of `options`.
    Choice { options: Vec<i64> },
}

#[derive(Debug, Clone, PartialEq)]
pub struct Query {
    pub system: Option<String>,
    pub prompt: String,
    pub images: Vec<ImageData>,
    pub kind: QueryKind,
}

impl Query {
    pub fn yes_no(prompt: impl Into<String>) -> Self {
        Self {
            system: None,
            prompt: prompt.into(),
            images: Vec::new(),
            kind: QueryKind::YesNo,
        }
    }

    pub fn choice(prompt: impl Into<String>, options: Vec<i64>) -> Self {
        Self {
            system: None,
            prompt: prompt.into(),
            images: Vec::new(),
            kind: QueryKind::Choice { options },
        }
    }

    pub fn with_system(mut self, s: impl Into<String>) -> Self {
        self.system = Some(s.into());
        self
    }

    pub fn with_image(mut self, img: ImageData) -> Self {
        self.images.push(img);
        self
    }

    /// The JSON schema of the answer: enums only, so every server can enforce it.
    pub fn schema(&self) -> Value {
        let (key, prop) = match &self.kind {
            QueryKind::YesNo => ("answer", json!({"type": "string", "enum": ["yes", "no"]})),
            QueryKind::Choice { options } => {
                ("choice", json!({"type": "integer", "enum": options}))
            }
        };
        json!({"type": "object", "additionalProperties": false,
               "required": [key], "properties": {key: prop}})
    }

    /// The full chat-completions body for `cfg`.
    pub fn body(&self, cfg: &ClientConfig) -> Value {
        let mut messages = Vec::new();
        if let Some(s) = &self.system {
            messages.push(json!({"role": "system", "content": s}));
        }
        let content = if self.images.is_empty() {
            json!(self.prompt)
        } else {
            let mut parts = vec![json!({"type": "text", "text": self.prompt})];
            for img in &self.images {
                parts.push(json!({"type": "image_url", "image_url": {"url": img.data_uri()}}));
            }
            Value::Array(parts)
        };
        messages.push(json!({"role": "user", "content": content}));
        let name = match self.kind {
            QueryKind::YesNo => "yes_no",
            QueryKind::Choice { .. } => "choice",
        };
        let mut body = json!({
            "model": cfg.model,
            "messages": messages,
            "max_tokens": cfg.max_tokens.max(4),
            "temperature": cfg.temperature,
            "stream": false,
            "response_format": {"type": "json_schema",
                "json_schema": {"name": name, "strict": true, "schema": self.schema()}},
        });
        if let Some(seed) = cfg.seed {
            body["seed"] = json!(seed);
        }
        if matches!(self.kind, QueryKind::YesNo) && cfg.top_logprobs > 0 {
            body["logprobs"] = json!(true);
            body["top_logprobs"] = json!(cfg.top_logprobs);
            if cfg.kind == ServerKind::LlamaCpp {
                // Neutral samplers: the default top_k/min_p would cut the tail before the
                // probabilities are reported.
                body["top_k"] = json!(0);
                body["top_p"] = json!(1.0);
                body["min_p"] = json!(0.0);
            }
        }
        body
    }
}
