//! Candidate exclusion, LLM vs prior ranking, repeated selection; target evidence + VLM fusion.

use mfnp_decider::candidates::{
    eligible, Candidate, CandidateSelector, LlmPick, RankSource, Selection, SelectorConfig,
};
use mfnp_decider::target::{
    fuse, TargetConfig, TargetDetector, TargetEvent, TargetEvidence, TargetState,
};
use mfnp_decider::{prior, Point2};
use mfnp_shared::category;

fn cand(id: u32, x: f32, score: f32, objects: Vec<(u8, u32)>, explored: f32) -> Candidate {
    Candidate {
        id,
        point: Point2::new(x, 0.0),
        score,
        objects,
        explored_fraction: explored,
    }
}

fn set() -> Vec<Candidate> {
    vec![
        cand(0, 10.0, 100.0, vec![], 0.95), // best S but explored
        cand(1, 20.0, 50.0, vec![(category::SINK, 12)], 0.5), // bathroom hint
        cand(2, 30.0, 60.0, vec![(category::OVEN, 3)], 0.2),
    ]
}

#[test]
fn explored_candidates_are_excluded_and_prior_ranks() {
    let cfg = SelectorConfig::default();
    let cs = set();
    let e: Vec<u32> = eligible(&cfg, &cs).iter().map(|c| c.id).collect();
    assert_eq!(e, vec![1, 2]);
    let mut s = CandidateSelector::new(cfg);
    let agent = Point2::new(0.0, 0.0);
    // Toilet: the sink outweighs candidate 2's higher S.
    let sel = s.select(10, agent, category::TOILET, 1, &cs, None);
    assert_eq!(
        sel,
        Selection::Candidate {
            id: 1,
            point: Point2::new(20.0, 0.0),
            source: RankSource::Prior
        }
    );
    // Nothing eligible.
    let all_done = vec![cand(0, 1.0, 1.0, vec![], 0.99)];
    assert_eq!(
        s.select(20, agent, category::TOILET, 2, &all_done, None),
        Selection::None
    );
    assert!(
        prior::affinity(category::TOILET, category::SINK)
            > prior::affinity(category::TOILET, category::OVEN)
    );
}

#[test]
fn llm_pick_used_only_for_its_own_set_and_eligible_ids() {
    let mut s = CandidateSelector::new(SelectorConfig::default());
    let cs = set();
    let a = Point2::new(0.0, 0.0);
    let pick = |set_id, candidate_id| {
        Some(LlmPick {
            set_id,
            candidate_id,
        })
    };
    let id_of = |sel: Selection| match sel {
        Selection::Candidate { id, source, .. } => (id, source),
        other => panic!("{other:?}"),
    };
    assert_eq!(
        id_of(s.select(0, a, category::TOILET, 5, &cs, pick(5, 2))),
        (2, RankSource::Llm)
    );
    // Stale set: ignored.
    assert_eq!(
        id_of(s.select(10, a, category::TOILET, 6, &cs, pick(5, 2))),
        (1, RankSource::Prior)
    );
    // Picks an excluded candidate: ignored.
    assert_eq!(
        id_of(s.select(20, a, category::TOILET, 7, &cs, pick(7, 0))),
        (1, RankSource::Prior)
    );
}

#[test]
fn repeated_selection_triggers_free_exploration() {
    let cfg = SelectorConfig {
        repeat_count: 3,
        free_explore_steps: 20,
        ..Default::default()
    };
    let mut s = CandidateSelector::new(cfg);
    let cs = set();
    let near1 = Point2::new(19.0, 0.0); // robot next to candidate 1
                                        // Far from the pick: never counts as repeated.
    for k in 0..5 {
        assert!(matches!(
            s.select(
                k * 10,
                Point2::new(0.0, 0.0),
                category::TOILET,
                1,
                &cs,
                None
            ),
            Selection::Candidate { id: 1, .. }
        ));
    }
    assert!(matches!(
        s.select(100, near1, category::TOILET, 1, &cs, None),
        Selection::Candidate { .. }
    ));
    assert!(matches!(
        s.select(110, near1, category::TOILET, 1, &cs, None),
        Selection::Candidate { .. }
    ));
    let sel = s.select(120, near1, category::TOILET, 1, &cs, None);
    // Free exploration with a suggestion away from the stuck spot (candidate 2).
    assert_eq!(
        sel,
        Selection::FreeExplore {
            until_step: 140,
            point: Some(Point2::new(30.0, 0.0))
        }
    );
    assert_eq!(s.free_explore_triggers, 1);
    assert!(matches!(
        s.select(139, near1, category::TOILET, 1, &cs, None),
        Selection::FreeExplore { .. }
    ));
    // After K steps normal selection resumes, with a fresh run count.
    assert!(matches!(
        s.select(140, near1, category::TOILET, 1, &cs, None),
        Selection::Candidate { id: 1, .. }
    ));
}

#[test]
fn vlm_fusion() {
    assert!((fuse(0.4, 1.0, 0.5) - 0.7).abs() < 1e-6);
    assert_eq!(fuse(0.5, f32::NAN, 2.0), 0.5);
    assert_eq!(fuse(1.0, 0.3, 1.0), 0.3);
}

fn ev(cells: u32, x: f32, p_seg: f32) -> Option<TargetEvidence> {
    Some(TargetEvidence {
        cells,
        point: Point2::new(x, 0.0),
        p_seg,
    })
}

fn check_id(d: &mut TargetDetector) -> u64 {
    match d.drain_events().as_slice() {
        [TargetEvent::RequestVlmCheck { check_id, .. }] => *check_id,
        other => panic!("{other:?}"),
    }
}

#[test]
fn target_min_cells_rejection_suppression_and_confirmation() {
    let mut d = TargetDetector::new(TargetConfig::default());
    d.update(1, ev(3, 1.0, 1.0)); // a few cells: not evidence
    assert_eq!(d.state(), TargetState::Searching);
    d.update(2, ev(50, 1.0, 0.9));
    let id = check_id(&mut d);
    // Wrong check id is ignored; VLM says no: C = 0.4*0.9 + 0.6*0.1 = 0.42 < 0.6.
    assert!(!d.vlm_answer(3, id + 1, 1.0));
    assert!(d.vlm_answer(3, id, 0.1));
    assert!(matches!(
        d.drain_events().as_slice(),
        [TargetEvent::Rejected { .. }]
    ));
    assert_eq!(d.suppressed(), &[(Point2::new(1.0, 0.0), 1.0)]);
    // Same place again: suppressed, no new check.
    d.update(4, ev(80, 1.3, 1.0));
    assert!(d.drain_events().is_empty());
    // Elsewhere, VLM says yes: confirmed, goal exposed, later evidence ignored.
    d.update(5, ev(40, 6.0, 0.8));
    let id = check_id(&mut d);
    assert!(d.vlm_answer(6, id, 0.9));
    assert_eq!(d.goal(), Some(Point2::new(6.0, 0.0)));
    d.update(7, ev(40, 9.0, 1.0));
    let evs = d.drain_events();
    assert!(
        matches!(
            evs.as_slice(),
            [TargetEvent::Confirmed { p_vlm: Some(_), .. }]
        ),
        "{evs:?}"
    );
}

#[test]
fn target_without_vlm_answer_decides_on_segmentation_alone() {
    let cfg = TargetConfig {
        vlm_wait_steps: 5,
        ..Default::default()
    };
    let mut d = TargetDetector::new(cfg);
    d.update(0, ev(30, 2.0, 0.7));
    check_id(&mut d);
    d.update(4, None);
    assert!(matches!(d.state(), TargetState::Pending { .. }));
    d.update(5, None); // waited long enough: 0.7 < 0.9 -> rejected
    assert!(matches!(
        d.drain_events().as_slice(),
        [TargetEvent::Rejected { p_vlm: None, .. }]
    ));
    d.update(6, ev(30, 8.0, 0.95));
    check_id(&mut d);
    d.update(11, None);
    assert_eq!(d.goal(), Some(Point2::new(8.0, 0.0)));
}

/// A detector without a VLM wait that has confirmed a target at x = 5 m at step 0.
fn confirmed_at_x5(give_up_steps: u32) -> TargetDetector {
    let cfg = TargetConfig {
        vlm_wait_steps: 0,
        give_up_steps,
        ..Default::default()
    };
    let mut d = TargetDetector::new(cfg);
    d.update(0, ev(30, 5.0, 1.0));
    check_id(&mut d);
    d.update(0, None);
    d
}

/// A confirmed target the robot stops getting nearer to is given up after `give_up_steps`, and
/// the object is then ignored (within the wider radius) while another one still counts.
#[test]
fn a_confirmed_target_without_progress_is_given_up() {
    let mut d = confirmed_at_x5(100);
    assert_eq!(d.goal(), Some(Point2::new(5.0, 0.0)));
    d.drain_events();
    // Walking in from x = 0 to 3.8 over 50 steps is progress, whatever the pace.
    for s in 0..50 {
        d.watch_progress(s, Point2::new(s as f32 * 0.08, 0.0));
    }
    // Then stuck 1.2 m short, shuffling by less than the 0.25 m that counts as progress.
    for s in 50..148 {
        let wobble = if s % 2 == 0 { 0.1 } else { 0.0 };
        d.watch_progress(s, Point2::new(3.8 + wobble, 0.1));
        assert_eq!(d.goal(), Some(Point2::new(5.0, 0.0)), "step {s}");
    }
    d.watch_progress(148, Point2::new(3.8, 0.0));
    assert_eq!(d.goal(), None);
    assert!(matches!(
        d.drain_events().as_slice(),
        [TargetEvent::Abandoned { step: 148, .. }]
    ));
    assert!(
        d.is_suppressed(Point2::new(6.5, 0.5)),
        "the object's far side"
    );
    // The same object seen again is ignored; another one is taken.
    d.update(149, ev(30, 6.0, 1.0));
    assert_eq!(d.state(), TargetState::Searching);
    d.update(150, ev(30, 9.0, 1.0));
    check_id(&mut d);
    d.update(150, None);
    assert_eq!(d.goal(), Some(Point2::new(9.0, 0.0)));
}

/// With `give_up_steps` 0 (the switch) a target is chased however long it takes.
#[test]
fn a_confirmed_target_is_kept_when_giving_up_is_off() {
    let mut d = confirmed_at_x5(0);
    for s in 0..1000 {
        d.watch_progress(s, Point2::new(3.8, 0.0));
    }
    assert_eq!(d.goal(), Some(Point2::new(5.0, 0.0)));
}
