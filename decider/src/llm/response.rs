//! Turning a chat-completions response body into an [`Answer`], or saying why it is garbage.

use serde::Deserialize;
use serde_json::Value;

use super::query::{Query, QueryKind};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProbSource {
    /// From the yes/no token probabilities.
    Logprobs,
    /// From the parsed answer word (the server gave no usable probabilities).
    Parsed,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Answer {
    Probability { p_yes: f32, source: ProbSource },
    Choice(i64),
}

/// Why a 200 response was not an answer.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Garbage {
    #[error("response is not JSON: {0}")]
    NotJson(String),
    #[error("no choices[0].message.content")]
    NoContent,
    #[error("answer truncated (finish_reason {0})")]
    Truncated(String),
    #[error("content does not match the schema: {0}")]
    Schema(String),
}

#[derive(Deserialize)]
struct Resp {
    choices: Vec<Choice>,
}

#[derive(Deserialize)]
struct Choice {
    #[serde(default)]
    finish_reason: Option<String>,
    message: Message,
    #[serde(default)]
    logprobs: Option<Logprobs>,
}

#[derive(Deserialize)]
struct Message {
    #[serde(default)]
    content: Option<String>,
}

#[derive(Deserialize)]
struct Logprobs {
    #[serde(default)]
    content: Option<Vec<TokenEntry>>,
}

/// One generated token. OpenAI form has `logprob`/`top_logprobs`; llama.cpp with
/// `post_sampling_probs` has `prob`/`top_probs`.
#[derive(Deserialize)]
struct TokenEntry {
    #[serde(default)]
    top_logprobs: Option<Vec<Alt>>,
    #[serde(default)]
    top_probs: Option<Vec<Alt>>,
}

#[derive(Deserialize)]
struct Alt {
    token: String,
    #[serde(default)]
    logprob: Option<f64>,
    #[serde(default)]
    prob: Option<f64>,
}

impl Alt {
    fn p(&self) -> f64 {
        match (self.prob, self.logprob) {
            (Some(p), _) if p.is_finite() => p.clamp(0.0, 1.0),
            (_, Some(lp)) if lp.is_finite() => lp.exp().clamp(0.0, 1.0),
            _ => 0.0,
        }
    }
}

/// First letter of a token once quotes/spaces are stripped: 'y', 'n' or other.
fn yes_no_letter(tok: &str) -> Option<char> {
    let c = tok
        .trim_start_matches(|c: char| c.is_whitespace() || c == '"' || c == '\'')
        .chars()
        .next()?
        .to_ascii_lowercase();
    matches!(c, 'y' | 'n').then_some(c)
}

/// P(yes) from the first token position whose alternatives carry enough yes/no mass:
/// sum(p of y*) / sum(p of y* or n*), aggregated by first letter (tokenizers split "yes" in
/// many ways: `y`, `ye`, `yes`, ` Yes`).
fn p_from_logprobs(lp: &Logprobs, min_mass: f32) -> Option<f32> {
    for e in lp.content.as_deref()? {
        let Some(alts) = e.top_probs.as_ref().or(e.top_logprobs.as_ref()) else {
            continue;
        };
        let (mut y, mut n) = (0.0f64, 0.0f64);
        for a in alts {
            match yes_no_letter(&a.token) {
                Some('y') => y += a.p(),
                Some('n') => n += a.p(),
                _ => {}
            }
        }
        if y + n >= f64::from(min_mass) && y + n > 0.0 {
            return Some((y / (y + n)) as f32);
        }
    }
    None
}

/// Parse a 200 body for `query`.
pub fn parse(
    body: &str,
    query: &Query,
    min_mass: f32,
    parsed_yes_p: f32,
) -> Result<Answer, Garbage> {
    let resp: Resp = serde_json::from_str(body).map_err(|e| Garbage::NotJson(e.to_string()))?;
    let ch = resp.choices.into_iter().next().ok_or(Garbage::NoContent)?;
    match ch.finish_reason.as_deref() {
        None | Some("stop") => {}
        Some(other) => return Err(Garbage::Truncated(other.to_owned())),
    }
    let content = ch.message.content.ok_or(Garbage::NoContent)?;
    let v: Value = serde_json::from_str(content.trim())
        .map_err(|e| Garbage::Schema(format!("content not JSON: {e}")))?;
    match &query.kind {
        QueryKind::YesNo => {
            let word = v
                .get("answer")
                .and_then(Value::as_str)
                .ok_or_else(|| Garbage::Schema("missing \"answer\"".into()))?;
            let parsed = match word {
                "yes" => parsed_yes_p,
                "no" => 1.0 - parsed_yes_p,
                w => return Err(Garbage::Schema(format!("answer {w:?} not yes/no"))),
            };
            let from_lp = ch
                .logprobs
                .as_ref()
                .and_then(|l| p_from_logprobs(l, min_mass));
            Ok(match from_lp {
                Some(p) => Answer::Probability {
                    p_yes: p,
                    source: ProbSource::Logprobs,
                },
                None => Answer::Probability {
                    p_yes: parsed.clamp(0.0, 1.0),
                    source: ProbSource::Parsed,
                },
            })
        }
        QueryKind::Choice { options } => {
            let k = v
                .get("choice")
                .and_then(Value::as_i64)
                .ok_or_else(|| Garbage::Schema("missing integer \"choice\"".into()))?;
            if options.contains(&k) {
                Ok(Answer::Choice(k))
            } else {
                Err(Garbage::Schema(format!("choice {k} not among the options")))
            }
        }
    }
}

/// The message of an error body in any of the three shapes servers use.
pub fn error_message(body: &str) -> String {
    let v: Value = serde_json::from_str(body).unwrap_or(Value::Null);
    let msg = v
        .get("error")
        .and_then(|e| e.get("message").and_then(Value::as_str).or(e.as_str()))
        .or_else(|| v.get("message").and_then(Value::as_str));
    let s = msg.map_or_else(|| body.to_owned(), str::to_owned);
    s.chars().take(200).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn letters_aggregate() {
        assert_eq!(yes_no_letter(" Yes"), Some('y'));
        assert_eq!(yes_no_letter("\"no"), Some('n'));
        assert_eq!(yes_no_letter("{"), None);
    }

    #[test]
    fn error_shapes() {
        assert_eq!(error_message(r#"{"error":{"message":"a"}}"#), "a");
        assert_eq!(error_message(r#"{"object":"error","message":"b"}"#), "b");
        assert_eq!(error_message(r#"{"error":"c"}"#), "c");
        assert_eq!(error_message("plain"), "plain");
    }

    #[test]
    fn post_sampling_probs_form() {
        let q = Query::yes_no("?");
        let body = r#"{"choices":[{"finish_reason":"stop","message":{"content":"{\"answer\":\"no\"}"},
          "logprobs":{"content":[{"token":"no","prob":0.6,"top_probs":[
            {"token":"no","prob":0.6},{"token":"y","prob":0.3},{"token":"ye","prob":0.1}]}]}}]}"#;
        let a = parse(body, &q, 0.5, 0.8).unwrap();
        let Answer::Probability { p_yes, source } = a else {
            panic!("{a:?}")
        };
        assert!((p_yes - 0.4).abs() < 1e-5);
        assert_eq!(source, ProbSource::Logprobs);
    }
}
