//! A scripted OpenAI-compatible chat-completions server (STAND-IN, not a model) for the tests
//! and the soak harness's LLM faults: scripted answers, delays, error statuses, malformed JSON and
//! closed connections. std only: a TcpListener on 127.0.0.1 port 0, one thread per connection,
//! `Connection: close`. The script can be swapped while it runs; it stops when dropped.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::thread;
use std::time::Duration;

#[derive(Debug, Clone)]
pub enum Script {
    /// 200 with this message content; logprobs with P(yes) at the answer token if `p_yes`.
    Answer {
        content: String,
        p_yes: Option<f64>,
        finish: &'static str,
    },
    /// An OpenAI-style error body with this status.
    Status(u16),
    /// 200 whose body is not JSON.
    Malformed,
    /// Read the request, then close the connection without answering.
    Close,
    Delay(Duration, Box<Script>),
    /// Whatever the request asks for: the first option of a choice, else yes with this P.
    Auto(f64),
}

impl Script {
    pub fn yes_no(p_yes: f64) -> Self {
        let w = if p_yes >= 0.5 { "yes" } else { "no" };
        Script::Answer {
            content: format!("{{\"answer\":\"{w}\"}}"),
            p_yes: Some(p_yes),
            finish: "stop",
        }
    }

    pub fn yes_no_plain(word: &str) -> Self {
        Script::Answer {
            content: format!("{{\"answer\":\"{word}\"}}"),
            p_yes: None,
            finish: "stop",
        }
    }

    pub fn choice(k: i64) -> Self {
        Script::Answer {
            content: format!("{{\"choice\":{k}}}"),
            p_yes: None,
            finish: "stop",
        }
    }

    pub fn truncated() -> Self {
        Script::Answer {
            content: "{\"answ".into(),
            p_yes: None,
            finish: "length",
        }
    }

    pub fn delayed(self, d: Duration) -> Self {
        Script::Delay(d, Box::new(self))
    }
}

#[derive(Debug, Clone)]
pub struct Recorded {
    pub head: String,
    pub body: String,
}

pub struct FakeServer {
    pub addr: SocketAddr,
    hits: Arc<AtomicUsize>,
    requests: Arc<Mutex<Vec<Recorded>>>,
    stop: Arc<AtomicBool>,
    script: Arc<Mutex<ScriptState>>,
}

/// The script and the hit count at which it was set (request i gets `steps[i - base]`).
struct ScriptState {
    base: usize,
    steps: Arc<Vec<Script>>,
}

impl FakeServer {
    /// Request i gets `script[i]`, the last entry repeating.
    pub fn start(script: Vec<Script>) -> Self {
        let listener = TcpListener::bind("127.0.0.1:0").expect("bind");
        listener.set_nonblocking(true).expect("nonblocking");
        let addr = listener.local_addr().expect("addr");
        let hits = Arc::new(AtomicUsize::new(0));
        let requests = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(AtomicBool::new(false));
        let (h, r, s) = (hits.clone(), requests.clone(), stop.clone());
        let script = Arc::new(Mutex::new(ScriptState {
            base: 0,
            steps: Arc::new(script),
        }));
        let sc = script.clone();
        thread::spawn(move || {
            while !s.load(Ordering::Relaxed) {
                match listener.accept() {
                    Ok((stream, _)) => {
                        let (h, r, sc) = (h.clone(), r.clone(), sc.clone());
                        thread::spawn(move || serve(stream, &h, &r, &sc));
                    }
                    Err(_) => thread::sleep(Duration::from_millis(2)),
                }
            }
        });
        Self {
            addr,
            hits,
            requests,
            stop,
            script,
        }
    }

    /// Replaces the script; the next request gets `script[0]`.
    pub fn set_script(&self, script: Vec<Script>) {
        if let Ok(mut st) = self.script.lock() {
            st.base = self.hits();
            st.steps = Arc::new(script);
        }
    }

    pub fn url(&self) -> String {
        format!("http://{}", self.addr)
    }

    /// Complete requests read so far.
    pub fn hits(&self) -> usize {
        self.hits.load(Ordering::SeqCst)
    }

    pub fn requests(&self) -> Vec<Recorded> {
        self.requests.lock().map(|v| v.clone()).unwrap_or_default()
    }
}

impl Drop for FakeServer {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
    }
}

fn serve(
    stream: TcpStream,
    hits: &AtomicUsize,
    reqs: &Mutex<Vec<Recorded>>,
    script: &Mutex<ScriptState>,
) {
    let _ = stream.set_nonblocking(false);
    let _ = stream.set_read_timeout(Some(Duration::from_secs(5)));
    let mut rd = BufReader::new(match stream.try_clone() {
        Ok(s) => s,
        Err(_) => return,
    });
    let mut head = String::new();
    let mut len = 0usize;
    loop {
        let mut line = String::new();
        match rd.read_line(&mut line) {
            Ok(0) | Err(_) => return,
            Ok(_) => {}
        }
        if let Some(v) = line.to_ascii_lowercase().strip_prefix("content-length:") {
            len = v.trim().parse().unwrap_or(0);
        }
        let end = line == "\r\n";
        head.push_str(&line);
        if end {
            break;
        }
    }
    let mut body = vec![0u8; len.min(16 << 20)];
    if rd.read_exact(&mut body).is_err() {
        return;
    }
    let i = hits.fetch_add(1, Ordering::SeqCst);
    if let Ok(mut v) = reqs.lock() {
        v.push(Recorded {
            head,
            body: String::from_utf8_lossy(&body).into_owned(),
        });
    }
    let (base, steps) = match script.lock() {
        Ok(st) => (st.base, st.steps.clone()),
        Err(_) => return,
    };
    let k = i.saturating_sub(base).min(steps.len().saturating_sub(1));
    let Some(step) = steps.get(k) else {
        return;
    };
    let body = String::from_utf8_lossy(&body);
    respond(stream, step, &body);
}

fn respond(mut stream: TcpStream, step: &Script, request: &str) {
    let (status, body) = match step {
        Script::Delay(d, inner) => {
            thread::sleep(*d);
            return respond(stream, inner, request);
        }
        Script::Auto(p) => {
            let answer = if request.contains("\"choice\"") {
                Script::choice(0)
            } else {
                Script::yes_no(*p)
            };
            return respond(stream, &answer, request);
        }
        Script::Close => return,
        Script::Malformed => (200, "{\"choices\": [ this is not json".to_owned()),
        Script::Status(s) => (
            *s,
            format!(
                "{{\"error\":{{\"code\":{s},\"message\":\"injected failure\",\"type\":\"server_error\"}}}}"
            ),
        ),
        Script::Answer {
            content,
            p_yes,
            finish,
        } => (200, completion(content, *p_yes, finish)),
    };
    let reason = if status == 200 { "OK" } else { "Error" };
    let msg = format!(
        "HTTP/1.1 {status} {reason}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    );
    let _ = stream.write_all(msg.as_bytes());
    let _ = stream.flush();
}

fn completion(content: &str, p_yes: Option<f64>, finish: &str) -> String {
    let mut choice = serde_json::json!({
        "index": 0, "finish_reason": finish,
        "message": {"role": "assistant", "content": content},
    });
    if let Some(p) = p_yes {
        // Tokens as a JSON-constrained answer comes out: the yes/no is the 4th token.
        let word = if p >= 0.5 { "yes" } else { "no" };
        let lp = |q: f64| q.max(1e-12).ln();
        let plain = |t: &str| {
            serde_json::json!({"token": t, "logprob": -0.01, "top_logprobs": [
            {"token": t, "logprob": -0.01}]})
        };
        choice["logprobs"] = serde_json::json!({"content": [
            plain("{\""), plain("answer"), plain("\":\""),
            {"token": word, "logprob": lp(if p >= 0.5 { p } else { 1.0 - p }), "top_logprobs": [
                {"token": "yes", "logprob": lp(p * 0.7)},
                {"token": " Yes", "logprob": lp(p * 0.3)},
                {"token": "no", "logprob": lp(1.0 - p)},
                {"token": "maybe", "logprob": lp(0.001)}]},
            plain("\"}")]});
    }
    serde_json::json!({
        "id": "chatcmpl-fake", "object": "chat.completion", "created": 0, "model": "stand-in",
        "choices": [choice],
        "usage": {"prompt_tokens": 1, "completion_tokens": 5, "total_tokens": 6}
    })
    .to_string()
}
