//! Stair policy (gating windows, each term, ablation switches) and the inter-floor state machine.

use mfnp_decider::inter_floor::{
    Direction, EventKind, FloorGoal, FloorObservation, FloorState, InterFloor, InterFloorConfig,
    StairRegion,
};
use mfnp_decider::prior;
use mfnp_decider::stair_policy::{
    CategorySet, Gate, PSource, StairInputs, StairPolicyConfig, TermSwitches,
};
use mfnp_decider::Point2;
use mfnp_shared::category;

fn inputs(step: u32) -> StairInputs {
    StairInputs {
        step,
        stairs_mapped: true,
        enabled: true,
        seen_on_floor: CategorySet::all_objects(),
        explored_growth: Some(0.0),
        p_llm: 1.0,
        p_source: PSource::Llm,
    }
}

/// Inputs with P_LLM below the sure level, so the ordinary window applies.
fn unsure(step: u32) -> StairInputs {
    StairInputs {
        p_llm: 0.7,
        ..inputs(step)
    }
}

#[test]
fn gating_windows() {
    let c = StairPolicyConfig::default();
    assert_eq!(c.evaluate(&unsure(149)).gate, Gate::TooEarly);
    assert!(!c.evaluate(&unsure(149)).change_floor);
    assert!(c.evaluate(&unsure(150)).change_floor);
    assert!(c.evaluate(&unsure(299)).change_floor);
    assert_eq!(c.evaluate(&unsure(300)).gate, Gate::TooLate);
    assert!(!c.evaluate(&unsure(300)).change_floor);
    let mut i = inputs(200);
    i.stairs_mapped = false;
    assert_eq!(c.evaluate(&i).gate, Gate::NoStairs);
    let mut i = inputs(200);
    i.enabled = false;
    assert_eq!(c.evaluate(&i).gate, Gate::CoolDown);
    // Terms are still computed when gated, for the log.
    assert!(c.evaluate(&i).terms.n > 0.0);
    // Configurable window.
    let c2 = StairPolicyConfig {
        no_change_first: 10,
        ..c
    };
    assert!(c2.evaluate(&inputs(10)).change_floor);
}

#[test]
fn a_sure_p_opens_the_window_early_unless_the_llm_term_is_off() {
    let c = StairPolicyConfig::default();
    assert_eq!(c.sure_first, 50);
    assert_eq!(c.evaluate(&inputs(49)).gate, Gate::TooEarly);
    assert!(c.evaluate(&inputs(50)).change_floor, "P = 1.0 >= sure_p");
    assert_eq!(c.evaluate(&unsure(50)).gate, Gate::TooEarly);
    // Ablated LLM term: P says nothing, about the window either.
    let no_llm = StairPolicyConfig {
        terms: TermSwitches {
            llm: false,
            ..TermSwitches::default()
        },
        ..c.clone()
    };
    assert_eq!(no_llm.evaluate(&inputs(50)).gate, Gate::TooEarly);
    let zero_w = StairPolicyConfig {
        weights: [0.25, 0.25, 0.25, 0.0],
        ..c
    };
    assert_eq!(zero_w.evaluate(&inputs(50)).gate, Gate::TooEarly);
}

#[test]
fn a_sure_p_closes_the_window_later() {
    let c = StairPolicyConfig::default();
    assert_eq!(c.sure_last, 100);
    assert!(c.evaluate(&inputs(300)).change_floor, "P = 1.0 >= sure_p");
    assert!(c.evaluate(&inputs(399)).change_floor);
    assert_eq!(c.evaluate(&inputs(400)).gate, Gate::TooLate);
    // An unsure P keeps the usual end.
    assert_eq!(c.evaluate(&unsure(300)).gate, Gate::TooLate);
    // sure_last never closes the window earlier than no_change_last does.
    let odd = StairPolicyConfig {
        sure_last: 300,
        ..c
    };
    assert!(odd.evaluate(&inputs(250)).change_floor);
}

#[test]
fn each_term() {
    let c = StairPolicyConfig {
        normalize: false,
        weights: [1.0, 2.0, 4.0, 8.0],
        expected: CategorySet::from_ids([
            category::BED,
            category::SINK,
            category::TABLE,
            category::SOFA,
        ]),
        ..Default::default()
    };
    let d = c.evaluate(&StairInputs {
        step: 200,
        stairs_mapped: true,
        enabled: true,
        // CHAIR is not expected: it does not count.
        seen_on_floor: CategorySet::from_ids([category::BED, category::CHAIR]),
        explored_growth: Some(0.25),
        p_llm: 0.5,
        p_source: PSource::Prior,
    });
    let t = d.terms;
    assert!((t.f_t - 0.6).abs() < 1e-6);
    assert_eq!((t.objects_seen, t.objects_total), (1, 4));
    assert!((t.object_ratio - 0.25).abs() < 1e-6);
    assert!((t.e_t - 0.25).abs() < 1e-6);
    let want = [0.6, 0.5, 3.0, 4.0];
    for (got, want) in t.contributions.iter().zip(want) {
        assert!((got - want).abs() < 1e-5, "{t:?}");
    }
    assert!((t.n - 8.1).abs() < 1e-5);
    assert_eq!(t.p_source, PSource::Prior);
    // Out-of-range and NaN inputs are clamped, not propagated.
    let mut i = inputs(200);
    i.p_llm = f32::NAN;
    i.explored_growth = Some(7.0);
    let d = StairPolicyConfig::default().evaluate(&i);
    assert_eq!((d.terms.p_llm, d.terms.e_t), (0.0, 1.0));
    // No growth history yet counts as still growing.
    i.explored_growth = None;
    assert_eq!(StairPolicyConfig::default().evaluate(&i).terms.e_t, 1.0);
}

#[test]
fn ablation_switches() {
    let base = StairPolicyConfig::default();
    let mut i = inputs(200);
    i.p_llm = 0.0;
    let only = |time, objects, stagnation, llm| StairPolicyConfig {
        terms: TermSwitches {
            time,
            objects,
            stagnation,
            llm,
        },
        ..base.clone()
    };
    // LLM term alone with P = 0: N = 0, no change.
    let d = only(false, false, false, true).evaluate(&i);
    assert_eq!(d.terms.n, 0.0);
    assert!(!d.change_floor);
    assert_eq!(d.terms.contributions[0], 0.0);
    // Without the LLM term the others (all maximal except f = 0.6) decide; normalised.
    let d = only(true, true, true, false).evaluate(&i);
    assert!((d.terms.n - (0.6 + 1.0 + 1.0) / 3.0).abs() < 1e-5);
    assert!(d.change_floor);
    // All off never fires.
    assert!(
        !only(false, false, false, false)
            .evaluate(&inputs(200))
            .change_floor
    );
}

#[test]
fn floor_prior_rises_with_companions_seen() {
    let none = prior::floor_change_prior(category::TOILET, CategorySet::default());
    let bath = prior::floor_change_prior(
        category::TOILET,
        CategorySet::from_ids([category::SINK, category::BATHTUB, category::SHOWER]),
    );
    let here =
        prior::floor_change_prior(category::TOILET, CategorySet::from_ids([category::TOILET]));
    assert!((none - 0.3).abs() < 1e-6 && (bath - 0.7).abs() < 1e-6 && here < none);
}

fn region(direction: Direction) -> StairRegion {
    StairRegion {
        direction,
        centroid: Point2::new(5.0, 0.0),
        entrance: Point2::new(4.0, 0.0),
        far_end: Point2::new(7.0, 0.0),
    }
}

fn obs(step: u32, floor: i32, on_stairs: bool) -> FloorObservation {
    at(step, floor, on_stairs, Point2::new(0.0, 0.0))
}

fn at(step: u32, floor: i32, on_stairs: bool, agent: Point2) -> FloorObservation {
    FloorObservation {
        step,
        floor,
        on_stairs,
        agent,
    }
}

fn kinds(m: &mut InterFloor) -> Vec<(u32, EventKind)> {
    m.drain_events()
        .into_iter()
        .map(|e| (e.step, e.kind))
        .collect()
}

fn traverse(direction: Direction, to: i32) {
    let mut m = InterFloor::new(InterFloorConfig::default());
    assert_eq!(m.update(obs(199, 0, false)), FloorGoal::Explore);
    assert!(m.request_floor_change(200, 0, region(direction)));
    assert_eq!(
        m.update(obs(201, 0, false)),
        FloorGoal::StairEntrance(Point2::new(4.0, 0.0))
    );
    assert!(!m.stair_policy_enabled(201));
    assert_eq!(
        m.update(obs(210, 0, true)),
        FloorGoal::StairFarEnd(Point2::new(7.0, 0.0))
    );
    let want_state = match direction {
        Direction::Up => matches!(m.state(), FloorState::Climbing { .. }),
        Direction::Down => matches!(m.state(), FloorState::Descending { .. }),
    };
    assert!(want_state, "{:?}", m.state());
    // Floor estimate flips while still on the flight: not arrived yet.
    assert_eq!(
        m.update(obs(220, to, true)),
        FloorGoal::StairFarEnd(Point2::new(7.0, 0.0))
    );
    assert_eq!(m.update(obs(225, to, false)), FloorGoal::Explore);
    assert_eq!(m.state(), FloorState::ArrivedNewFloor { floor: to });
    assert_eq!(m.update(obs(226, to, false)), FloorGoal::Explore);
    assert_eq!(m.state(), FloorState::Exploring);
    let ev = kinds(&mut m);
    assert_eq!(
        ev,
        vec![
            (
                200,
                EventKind::Started {
                    direction,
                    entrance: Point2::new(4.0, 0.0)
                }
            ),
            (210, EventKind::EnteredStairs { direction }),
            (
                210,
                EventKind::BlockEntrance {
                    floor: 0,
                    point: Point2::new(4.0, 0.0),
                    radius_m: 0.6
                }
            ),
            (225, EventKind::ArrivedNewFloor { from: 0, to }),
            (226, EventKind::ResumedExploring),
        ]
    );
    // Settling: no immediate second change.
    assert!(!m.stair_policy_enabled(260));
    assert!(m.stair_policy_enabled(275));
}

#[test]
fn climb_up() {
    traverse(Direction::Up, 1);
}

#[test]
fn descend_down() {
    traverse(Direction::Down, -1);
}

#[test]
fn timeout_resets_and_cools_down() {
    let cfg = InterFloorConfig {
        cooldown_steps: 30,
        ..Default::default()
    };
    let mut m = InterFloor::new(cfg);
    assert!(m.request_floor_change(100, 0, region(Direction::Up)));
    m.update(obs(150, 0, false));
    // Reached the flight at 290, 190 steps after the decision: the climb has its own 100 steps.
    m.update(obs(290, 0, true)); // climbing, but never arrives
    assert_eq!(
        m.update(obs(389, 0, true)),
        FloorGoal::StairFarEnd(Point2::new(7.0, 0.0))
    );
    assert_eq!(m.update(obs(390, 0, true)), FloorGoal::Explore);
    assert_eq!(m.state(), FloorState::Exploring);
    let ev = kinds(&mut m);
    assert_eq!(
        ev.last(),
        Some(&(
            390,
            EventKind::TimedOut {
                elapsed: 100,
                cooldown_until: 420
            }
        ))
    );
    assert!(!m.stair_policy_enabled(419));
    assert!(!m.request_floor_change(400, 0, region(Direction::Up)));
    assert_eq!(kinds(&mut m), vec![(400, EventKind::Refused)]);
    assert!(m.stair_policy_enabled(420));
    assert!(m.request_floor_change(420, 0, region(Direction::Up)));
}

#[test]
fn timeout_while_going_to_stairs_and_unplanned_change() {
    let mut m = InterFloor::new(InterFloorConfig::default());
    assert!(m.request_floor_change(0, 0, region(Direction::Down)));
    assert_eq!(m.update(obs(200, 0, false)), FloorGoal::Explore);
    assert!(matches!(
        kinds(&mut m).last(),
        Some((200, EventKind::TimedOut { .. }))
    ));
    m.update(obs(201, 1, false));
    assert_eq!(
        kinds(&mut m),
        vec![(201, EventKind::UnplannedFloorChange { from: 0, to: 1 })]
    );
    // A non-finite region is refused.
    let mut m = InterFloor::new(InterFloorConfig::default());
    let mut r = region(Direction::Up);
    r.far_end.x = f32::NAN;
    assert!(!m.request_floor_change(0, 0, r));
}

#[test]
fn a_walk_still_getting_nearer_the_flight_is_not_cut_off_at_the_budget() {
    // The entrance is at x = 4; the robot starts 40 m away (a long way round a stairwell).
    let walk = |speed_m: f32, steps: u32| {
        let mut m = InterFloor::new(InterFloorConfig::default());
        assert!(m.request_floor_change(0, 0, region(Direction::Up)));
        for step in 1..=steps {
            let x = 44.0 - speed_m * step as f32;
            if m.update(at(step, 0, false, Point2::new(x, 0.0))) == FloorGoal::Explore {
                return Some(step);
            }
        }
        None
    };
    // Getting nearer: past the 200 steps, up to twice them.
    assert_eq!(walk(0.05, 300), None);
    assert_eq!(walk(0.05, 500), Some(400));
    // Standing still, or crawling (0.3 m in 100 steps): the 200 steps.
    assert_eq!(walk(0.0, 300), Some(200));
    assert_eq!(walk(0.003, 300), Some(200));
    // With progress_steps = 0 the budget is fixed.
    let mut m = InterFloor::new(InterFloorConfig {
        progress_steps: 0,
        ..Default::default()
    });
    assert!(m.request_floor_change(0, 0, region(Direction::Up)));
    let stopped = (1..=300).find(|&step| {
        let x = 44.0 - 0.05 * step as f32;
        m.update(at(step, 0, false, Point2::new(x, 0.0))) == FloorGoal::Explore
    });
    assert_eq!(stopped, Some(200));
}

#[test]
fn the_entrance_follows_the_same_flight_as_mapped_but_not_another() {
    let mut m = InterFloor::new(InterFloorConfig::default());
    let moved = |x: f32| StairRegion {
        entrance: Point2::new(x, 0.0),
        ..region(Direction::Down)
    };
    // Not changing floor: nothing to refine.
    assert!(!m.refine_region(moved(4.5), 1.5));
    assert!(m.request_floor_change(200, 1, region(Direction::Down)));
    // The same flight seen better: the entrance moves with it.
    assert!(m.refine_region(moved(5.0), 1.5));
    assert_eq!(
        m.update(obs(201, 1, false)),
        FloorGoal::StairEntrance(Point2::new(5.0, 0.0))
    );
    // Steps of 1 m cannot walk the entrance to another flight: the test is against the first.
    assert!(!m.refine_region(moved(6.0), 1.5));
    // Nor a flight the other way.
    let up = StairRegion {
        entrance: Point2::new(4.2, 0.0),
        ..region(Direction::Up)
    };
    assert!(!m.refine_region(up, 1.5));
    // On the flight the region is kept.
    m.update(obs(210, 1, true));
    assert!(!m.refine_region(moved(4.1), 1.5));
}

#[test]
fn a_flight_reread_with_its_entrance_at_the_other_end_is_redirected_to_once() {
    let mut m = InterFloor::new(InterFloorConfig::default());
    let reread = |x: f32| StairRegion {
        entrance: Point2::new(x, 0.0),
        far_end: Point2::new(4.5, 0.0),
        ..region(Direction::Down)
    };
    // Not changing floor: nothing to redirect.
    assert!(!m.redirect_region(199, reread(9.0)));
    assert!(m.request_floor_change(200, 1, region(Direction::Down)));
    // Entrance 5 m away from the one chosen: not a refinement, but a redirect.
    assert!(!m.refine_region(reread(9.0), 1.5));
    let up = StairRegion {
        entrance: Point2::new(9.0, 0.0),
        ..region(Direction::Up)
    };
    assert!(
        !m.redirect_region(230, up),
        "never to a flight the other way"
    );
    assert!(m.redirect_region(230, reread(9.0)));
    assert_eq!(
        kinds(&mut m).last(),
        Some(&(
            230,
            EventKind::Redirected {
                entrance: Point2::new(9.0, 0.0)
            }
        ))
    );
    assert_eq!(
        m.update(obs(231, 1, false)),
        FloorGoal::StairEntrance(Point2::new(9.0, 0.0))
    );
    // Small refinements now follow the new entrance; a second redirect is refused.
    assert!(m.refine_region(reread(9.5), 1.5));
    assert!(!m.redirect_region(240, reread(4.0)));
    // A new floor change may be redirected again.
    m.update(obs(250, 1, true));
    m.update(obs(260, 0, false));
    m.update(obs(261, 0, false));
    assert!(m.request_floor_change(400, 0, region(Direction::Down)));
    assert!(m.redirect_region(401, reread(9.0)));
}

#[test]
fn a_walk_given_up_by_the_policy_cools_down_as_a_timeout() {
    let cfg = InterFloorConfig {
        cooldown_steps: 30,
        ..Default::default()
    };
    let mut m = InterFloor::new(cfg);
    assert!(!m.abandon(90), "nothing to give up");
    assert!(m.request_floor_change(100, 0, region(Direction::Down)));
    assert!(m.abandon(140));
    assert_eq!(m.state(), FloorState::Exploring);
    assert_eq!(
        kinds(&mut m).last(),
        Some(&(
            140,
            EventKind::TimedOut {
                elapsed: 40,
                cooldown_until: 170
            }
        ))
    );
    assert!(!m.stair_policy_enabled(169) && m.stair_policy_enabled(170));
    // On the flight the walk is over: the climb or descent is not given up this way.
    assert!(m.request_floor_change(200, 0, region(Direction::Down)));
    m.update(obs(210, 0, true));
    assert!(!m.abandon(220));
}
