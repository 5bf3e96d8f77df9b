//! Opt-in: the client against a REAL llama.cpp `llama-server` with the tiny random GGUF models
//! of `shared/llm/` (recipe in `shared/llm/README.md`; building llama.cpp takes 6-30 min, so
//! these are off by default). Set MFNP_LLAMA_URL (text model, e.g. http://127.0.0.1:8088) and
//! optionally MFNP_LLAMA_VL_URL (server started with --mmproj). Without them each test prints
//! why it skipped and passes. The model is random: only the contract is checked, not answers.

use std::time::{Duration, Instant};

use mfnp_decider::llm::{png, prompts, Answer, ClientConfig, ImageData, LlmWorker, Query, Reply};
use mfnp_shared::category;

fn url(var: &str) -> Option<String> {
    let u = std::env::var(var).ok().filter(|s| !s.is_empty());
    if u.is_none() {
        eprintln!("skipped: set {var} to a running llama-server (see shared/llm/README.md)");
    }
    u
}

fn worker(url: &str) -> LlmWorker {
    let mut c = ClientConfig::llm(url, "tiny");
    // Rare 1-4 s outliers on the tiny model: give it room.
    c.attempt_timeout = Duration::from_secs(10);
    c.read_timeout = Duration::from_secs(10);
    c.overall_timeout = Duration::from_secs(12);
    LlmWorker::spawn("real", c).expect("spawn")
}

fn ask(w: &LlmWorker, q: Query) -> Reply {
    w.try_submit(1, q).expect("submit");
    let t0 = Instant::now();
    loop {
        if let Some(r) = w.try_recv(1) {
            return r;
        }
        assert!(t0.elapsed() < Duration::from_secs(15), "no reply");
        std::thread::sleep(Duration::from_millis(5));
    }
}

#[test]
fn real_yes_no_gives_a_probability() {
    let Some(u) = url("MFNP_LLAMA_URL") else {
        return;
    };
    let w = worker(&u);
    let r = ask(
        &w,
        Query::yes_no("Should the robot search another floor now? Answer yes or no."),
    );
    match r.result {
        Ok(Answer::Probability { p_yes, .. }) => assert!((0.0..=1.0).contains(&p_yes)),
        other => panic!("{other:?}"),
    }
}

#[test]
fn real_choice_is_one_of_the_options() {
    let Some(u) = url("MFNP_LLAMA_URL") else {
        return;
    };
    let w = worker(&u);
    for _ in 0..5 {
        let r = ask(&w, Query::choice("Pick a candidate.", vec![3, 5, 8]));
        match r.result {
            Ok(Answer::Choice(k)) => assert!([3, 5, 8].contains(&k)),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn real_vlm_check_with_png() {
    let Some(u) = url("MFNP_LLAMA_VL_URL") else {
        return;
    };
    let w = worker(&u);
    let rgb: Vec<u8> = (0..64 * 48 * 3).map(|i| (i * 7 % 251) as u8).collect();
    let img = ImageData::from_encoded(png::encode_rgb(64, 48, &rgb).unwrap()).unwrap();
    let r = ask(&w, prompts::target_check_query(category::TOILET, img));
    assert!(matches!(r.result, Ok(Answer::Probability { .. })), "{r:?}");
}
