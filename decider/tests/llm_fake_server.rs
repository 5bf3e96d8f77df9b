//! The LLM client against the scripted Rust stand-in server: answers, faults, timeouts, the
//! breaker, stale replies, and a 50 Hz loop that keeps its rate while an answer takes 10 s.

mod common;

use std::time::{Duration, Instant};

use common::{FakeServer, Script};
use mfnp_decider::llm::{
    png, prompts, Answer, ApiKey, ClientConfig, ImageData, LlmError, LlmWorker, ProbSource, Query,
    Reply,
};
use mfnp_decider::prior;
use mfnp_decider::stair_policy::{CategorySet, PSource, StairInputs, StairPolicyConfig};
use mfnp_shared::category;

fn cfg(url: &str) -> ClientConfig {
    let mut c = ClientConfig::llm(url, "stand-in");
    c.connect_timeout = Duration::from_millis(300);
    c.read_timeout = Duration::from_millis(800);
    c.attempt_timeout = Duration::from_millis(800);
    c.overall_timeout = Duration::from_millis(1500);
    c.max_retries = 1;
    c.backoff_initial = Duration::from_millis(20);
    c.breaker_failures = 3;
    c.breaker_cooldown = Duration::from_millis(300);
    c
}

/// Poll like the control loop does (try_recv only) until a reply or `limit`.
fn poll(w: &LlmWorker, state: u64, limit: Duration) -> Option<Reply> {
    let t0 = Instant::now();
    while t0.elapsed() < limit {
        if let Some(r) = w.try_recv(state) {
            return Some(r);
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    None
}

fn ask(w: &LlmWorker, state: u64, q: Query) -> Reply {
    w.try_submit(state, q).expect("submit");
    poll(w, state, Duration::from_secs(5)).expect("reply in time")
}

fn p_yes(r: &Reply) -> (f32, ProbSource) {
    match r.result {
        Ok(Answer::Probability { p_yes, source }) => (p_yes, source),
        ref other => panic!("not a probability: {other:?}"),
    }
}

#[test]
fn yes_no_probability_from_logprobs() {
    let srv = FakeServer::start(vec![Script::yes_no(0.7)]);
    let w = LlmWorker::spawn("t", cfg(&srv.url())).unwrap();
    let r = ask(
        &w,
        1,
        Query::yes_no("Should the robot search another floor now?"),
    );
    let (p, src) = p_yes(&r);
    assert!((p - 0.7).abs() < 1e-3, "p = {p}");
    assert_eq!(src, ProbSource::Logprobs);
    let req = &srv.requests()[0];
    let body: serde_json::Value = serde_json::from_str(&req.body).unwrap();
    assert_eq!(body["logprobs"], true);
    assert_eq!(body["response_format"]["type"], "json_schema");
    let c = w.counters();
    assert_eq!((c.sent, c.ok, c.attempts), (1, 1, 1));
}

#[test]
fn parsed_answer_when_no_logprobs() {
    let srv = FakeServer::start(vec![Script::yes_no_plain("no")]);
    let w = LlmWorker::spawn("t", cfg(&srv.url())).unwrap();
    let (p, src) = p_yes(&ask(&w, 1, Query::yes_no("?")));
    assert_eq!(src, ProbSource::Parsed);
    assert!((p - 0.2).abs() < 1e-6);
}

#[test]
fn choice_in_and_out_of_options() {
    let srv = FakeServer::start(vec![Script::choice(2), Script::choice(9)]);
    let w = LlmWorker::spawn("t", cfg(&srv.url())).unwrap();
    let r = ask(&w, 1, Query::choice("pick", vec![0, 1, 2]));
    assert_eq!(r.result, Ok(Answer::Choice(2)));
    let r = ask(&w, 2, Query::choice("pick", vec![0, 1, 2]));
    assert!(matches!(r.result, Err(LlmError::Garbage(_))), "{r:?}");
    assert_eq!(w.counters().garbage, 1);
}

#[test]
fn http_500_is_retried_then_fails_and_400_is_not_retried() {
    let srv = FakeServer::start(vec![Script::Status(500)]);
    let w = LlmWorker::spawn("t", cfg(&srv.url())).unwrap();
    let r = ask(&w, 1, Query::yes_no("?"));
    assert!(matches!(r.result, Err(LlmError::Http { status: 500, .. })));
    assert_eq!(r.attempts, 2);
    assert_eq!(srv.hits(), 2);

    let srv4 = FakeServer::start(vec![Script::Status(400)]);
    let w4 = LlmWorker::spawn("t", cfg(&srv4.url())).unwrap();
    let r = ask(&w4, 1, Query::yes_no("?"));
    assert!(matches!(r.result, Err(LlmError::Http { status: 400, .. })));
    assert_eq!((r.attempts, srv4.hits()), (1, 1));
    assert_eq!(w4.counters().failed, 1);
}

#[test]
fn retry_recovers_after_one_500() {
    let srv = FakeServer::start(vec![Script::Status(503), Script::yes_no(0.9)]);
    let w = LlmWorker::spawn("t", cfg(&srv.url())).unwrap();
    let r = ask(&w, 1, Query::yes_no("?"));
    assert!((p_yes(&r).0 - 0.9).abs() < 1e-3);
    assert_eq!(r.attempts, 2);
}

#[test]
fn malformed_truncated_and_closed_are_counted_and_the_policy_falls_back() {
    let srv = FakeServer::start(vec![
        Script::Malformed,
        Script::truncated(),
        Script::Close,
        Script::Close,
    ]);
    let mut c = cfg(&srv.url());
    c.breaker_failures = 10;
    let w = LlmWorker::spawn("t", c).unwrap();
    let policy = StairPolicyConfig::default();
    let seen = CategorySet::from_ids([category::SINK, category::TABLE]);
    for state in 1..=3 {
        let r = ask(&w, state, Query::yes_no("?"));
        assert!(r.result.is_err(), "{r:?}");
        // The decision goes on with the prior in place of P_LLM.
        let (p, src) = match r.result {
            Ok(Answer::Probability { p_yes, .. }) => (p_yes, PSource::Llm),
            _ => (
                prior::floor_change_prior(category::TOILET, seen),
                PSource::Prior,
            ),
        };
        let d = policy.evaluate(&StairInputs {
            step: 200,
            stairs_mapped: true,
            enabled: true,
            seen_on_floor: seen,
            explored_growth: Some(0.0),
            p_llm: p,
            p_source: src,
        });
        assert_eq!(d.terms.p_source, PSource::Prior);
        assert!(d.terms.n.is_finite());
    }
    let c = w.counters();
    assert_eq!(c.garbage, 2, "{c:?}");
    assert_eq!(c.failed, 1, "{c:?}");
    assert_eq!(c.sent, 3);
}

#[test]
fn slow_answer_times_out_without_blocking_the_caller() {
    let srv = FakeServer::start(vec![Script::yes_no(0.8).delayed(Duration::from_secs(2))]);
    let mut c = cfg(&srv.url());
    c.max_retries = 0;
    let w = LlmWorker::spawn("t", c).unwrap();
    let t0 = Instant::now();
    w.try_submit(1, Query::yes_no("?")).unwrap();
    assert!(
        t0.elapsed() < Duration::from_millis(20),
        "try_submit blocked"
    );
    let mut polls = 0u32;
    let r = loop {
        let t = Instant::now();
        let r = w.try_recv(1);
        assert!(t.elapsed() < Duration::from_millis(20), "try_recv blocked");
        polls += 1;
        if let Some(r) = r {
            break r;
        }
        assert!(t0.elapsed() < Duration::from_secs(3), "no timeout reply");
        std::thread::sleep(Duration::from_millis(5));
    };
    assert_eq!(r.result, Err(LlmError::Timeout));
    assert!(r.latency < Duration::from_millis(1500), "{:?}", r.latency);
    assert!(polls > 20);
    assert_eq!(w.counters().timed_out, 1);
}

#[test]
fn fifty_hz_loop_keeps_its_rate_while_an_answer_takes_10_s() {
    let srv = FakeServer::start(vec![Script::yes_no(0.6).delayed(Duration::from_secs(10))]);
    let mut c = cfg(&srv.url());
    c.read_timeout = Duration::from_secs(11);
    c.attempt_timeout = Duration::from_secs(11);
    c.overall_timeout = Duration::from_secs(11);
    let w = LlmWorker::spawn("t", c).unwrap();
    let period = Duration::from_millis(20);
    let t0 = Instant::now();
    w.try_submit(7, Query::yes_no("?")).unwrap();
    let (mut iters, mut worst) = (0u64, Duration::ZERO);
    let mut next = t0;
    let reply = loop {
        let t = Instant::now();
        let got = w.try_recv(7);
        // ... the rest of a decision tick would run here on the fallback ...
        worst = worst.max(t.elapsed());
        iters += 1;
        if let Some(r) = got {
            break r;
        }
        assert!(t0.elapsed() < Duration::from_secs(12), "answer never came");
        next += period;
        if let Some(d) = next.checked_duration_since(Instant::now()) {
            std::thread::sleep(d);
        }
    };
    let elapsed = t0.elapsed();
    let expected = elapsed.as_secs_f64() / period.as_secs_f64();
    assert!(elapsed >= Duration::from_secs(10), "{elapsed:?}");
    assert!((p_yes(&reply).0 - 0.6).abs() < 1e-3);
    assert!(
        iters as f64 >= 0.9 * expected,
        "loop slowed down: {iters} iterations, expected ~{expected:.0}"
    );
    assert!(worst < Duration::from_millis(5), "a poll took {worst:?}");
}

#[test]
fn breaker_opens_and_recovers() {
    // 3 queries x 2 attempts of 500, then good answers.
    let mut script = vec![Script::Status(500); 6];
    script.push(Script::yes_no(0.8));
    let srv = FakeServer::start(script);
    let w = LlmWorker::spawn("t", cfg(&srv.url())).unwrap();
    for s in 1..=3 {
        assert!(ask(&w, s, Query::yes_no("?")).result.is_err());
    }
    assert_eq!(srv.hits(), 6);
    // Open: refused without touching the server.
    let r = ask(&w, 4, Query::yes_no("?"));
    assert_eq!(r.result, Err(LlmError::BreakerOpen));
    assert_eq!(srv.hits(), 6);
    assert_eq!(w.counters().breaker_open, 1);
    // After the cool-down one trial goes through and closes it.
    std::thread::sleep(Duration::from_millis(350));
    let r = ask(&w, 5, Query::yes_no("?"));
    assert!((p_yes(&r).0 - 0.8).abs() < 1e-3, "{r:?}");
    let r = ask(&w, 6, Query::yes_no("?"));
    assert!(r.result.is_ok());
    assert_eq!(srv.hits(), 8);
}

#[test]
fn stale_reply_is_discarded_and_counted() {
    let srv = FakeServer::start(vec![Script::yes_no(0.8).delayed(Duration::from_millis(200))]);
    let w = LlmWorker::spawn("t", cfg(&srv.url())).unwrap();
    w.try_submit(1, Query::yes_no("?")).unwrap();
    // The decision epoch moves on to 2 before the answer for 1 arrives.
    assert!(poll(&w, 2, Duration::from_millis(600)).is_none());
    assert_eq!(w.counters().discarded_stale, 1);
    assert_eq!(w.counters().ok, 1);
}

#[test]
fn queued_query_is_replaced_by_a_newer_one() {
    let srv = FakeServer::start(vec![Script::yes_no(0.8).delayed(Duration::from_millis(200))]);
    let w = LlmWorker::spawn("t", cfg(&srv.url())).unwrap();
    w.try_submit(1, Query::yes_no("?")).unwrap();
    std::thread::sleep(Duration::from_millis(50)); // worker busy with 1
    w.try_submit(2, Query::yes_no("?")).unwrap(); // queued
    w.try_submit(3, Query::yes_no("?")).unwrap(); // replaces 2
    assert!(poll(&w, 3, Duration::from_secs(2)).is_some());
    let c = w.counters();
    assert_eq!(c.replaced, 1, "{c:?}");
    assert_eq!(c.sent, 2, "{c:?}");
    assert_eq!(c.discarded_stale, 1, "{c:?}");
}

#[test]
fn connection_refused_fails_fast() {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let w = LlmWorker::spawn("t", cfg(&format!("http://127.0.0.1:{port}"))).unwrap();
    let r = ask(&w, 1, Query::yes_no("?"));
    assert!(matches!(r.result, Err(LlmError::Connection(_))), "{r:?}");
    assert!(r.latency < Duration::from_millis(500));
}

#[test]
fn api_key_is_sent_but_never_shown_and_images_go_as_data_uris() {
    let srv = FakeServer::start(vec![Script::yes_no(0.3)]);
    let mut c = cfg(&srv.url());
    c.api_key = ApiKey::new("sekrit-123");
    let shown = format!("{c:?}");
    assert!(!shown.contains("sekrit"), "{shown}");
    let w = LlmWorker::spawn("vlm", c).unwrap();
    assert!(!format!("{w:?}").contains("sekrit"));
    let img = png::encode_rgb(4, 2, &[128; 24]).unwrap();
    let img = ImageData::from_encoded(img).unwrap();
    let r = ask(&w, 1, prompts::target_check_query(category::PLANT, img));
    assert!((p_yes(&r).0 - 0.3).abs() < 1e-3);
    let req = &srv.requests()[0];
    assert!(req.head.contains("Bearer sekrit-123"));
    let body: serde_json::Value = serde_json::from_str(&req.body).unwrap();
    let parts = &body["messages"][1]["content"];
    assert!(parts[0]["text"].as_str().unwrap().contains("plant or vase"));
    let url = parts[1]["image_url"]["url"].as_str().unwrap();
    assert!(
        url.starts_with("data:image/png;base64,iVBORw0KGgo"),
        "{url}"
    );
    assert!(ImageData::from_encoded(vec![1u8, 2, 3]).is_none());
}
