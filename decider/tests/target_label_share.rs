//! Target cells count by how consistently they were labelled the target, through the whole
//! policy step (no VLM): the mapper's sofa channel counts the frames that labelled a cell a
//! sofa, its object frames channel the frames that labelled it anything. A chair read as a sofa
//! in one frame of ten is no sofa; a first glimpse is not enough; a sofa labelled so in eight
//! frames of nine is confirmed, with its share as the segmentation confidence.

mod window_step;

use mfnp_decider::process::policy::{Policy, PolicyConfig, StepOutput};
use mfnp_decider::Point2;
use mfnp_shared::category;
use mfnp_shared::config::Config;
use mfnp_shared::msg::{EventKind, CH_TAG_OBJECT_FRAMES, GOAL_OBJECT};
use window_step::Window;

const ROWS: usize = 100;
const COLS: usize = 160;
const AGENT: Point2 = Point2::new(2.0, 2.5);

/// Channels: obstacle, explored, two unused, sofa, object frames. Free explored floor; a 10 x 10
/// cell object at x 3.5 m whose cells hold `sofa` sofa frames of `frames` object frames.
fn floor(sofa: u8, frames: u8, with_frames_channel: bool) -> (Vec<u8>, Vec<u8>) {
    let mut ids = vec![0, 0, 0, 0, category::SOFA];
    if with_frames_channel {
        ids.push(CH_TAG_OBJECT_FRAMES);
    }
    let n = ROWS * COLS;
    let mut cells = vec![0u8; ids.len() * n];
    cells[n..2 * n].fill(255);
    for r in 45..55 {
        for c in 70..80 {
            cells[4 * n + r * COLS + c] = sofa;
            if with_frames_channel {
                cells[5 * n + r * COLS + c] = frames;
            }
        }
    }
    (cells, ids)
}

fn step(policy: &mut Policy, cells: &[u8], ids: &[u8], step: u32) -> StepOutput {
    let w = Window {
        cells,
        ids,
        rows: ROWS,
        cols: COLS,
    };
    window_step::step(policy, &w, category::SOFA, AGENT, step)
}

/// Runs a few steps on one map; returns (detected, confirmed with c, object goal set).
fn run(sofa: u8, frames: u8, with_frames_channel: bool) -> (bool, Option<f32>, bool) {
    let mut cfg = Config::default();
    cfg.decider.look_around_deg = 0.0;
    let mut p = Policy::new(PolicyConfig::from_config(&cfg, false));
    let (cells, ids) = floor(sofa, frames, with_frames_channel);
    let (mut detected, mut confirmed, mut goal) = (false, None, false);
    for s in 0..5 {
        let out = step(&mut p, &cells, &ids, s);
        for e in &out.events {
            detected |= e.kind == EventKind::TargetDetected;
            if e.kind == EventKind::TargetConfirmed {
                confirmed = Some(e.values[2]);
            }
        }
        goal |= out.goal.kind == GOAL_OBJECT;
    }
    (detected, confirmed, goal)
}

#[test]
fn a_class_read_in_one_frame_of_ten_is_not_the_target() {
    assert_eq!(run(1, 10, true), (false, None, false));
}

#[test]
fn a_first_glimpse_is_not_enough_but_three_consistent_frames_are() {
    assert_eq!(run(2, 2, true), (false, None, false));
    let (detected, c, goal) = run(3, 3, true);
    assert!(detected && goal);
    assert_eq!(c, Some(1.0));
}

#[test]
fn a_sofa_labelled_in_most_frames_is_confirmed_with_its_share() {
    let (detected, c, goal) = run(8, 9, true);
    assert!(detected && goal);
    let c = c.expect("confirmed");
    assert!((c - 8.0 / 9.0).abs() < 1e-6, "c = {c}");
}

#[test]
fn without_the_object_frames_channel_every_labelled_cell_counts() {
    let (detected, c, goal) = run(1, 0, false);
    assert!(detected && goal);
    assert_eq!(c, Some(1.0));
}

/// A cell labelled the target as often as something else (two objects in one cell) is below
/// the share, so a target found only at the edge of another object does not count.
#[test]
fn an_even_split_is_below_the_share() {
    assert_eq!(run(5, 10, true), (false, None, false));
}
