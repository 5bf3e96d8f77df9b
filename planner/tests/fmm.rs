//! Fast marching against analytic distances and its structural properties.

mod common;

use common::{random_boxes, Lcg};
use mfnp_planner::fmm::{FastMarcher, FmmError, Order, SolveOptions, Sources};

fn solve(
    free: &[u8],
    rows: usize,
    cols: usize,
    src: &[(usize, usize)],
    order: Order,
) -> FastMarcher {
    let mut fm = FastMarcher::new();
    let opts = SolveOptions {
        order,
        ..Default::default()
    };
    fm.solve(free, rows, cols, Sources::Cells(src), &opts)
        .unwrap();
    fm
}

fn euclid_errors(order: Order) -> (f32, f32) {
    let n = 101;
    let fm = solve(&vec![1u8; n * n], n, n, &[(50, 50)], order);
    let (mut max, mut sum) = (0f32, 0f32);
    for r in 0..n {
        for c in 0..n {
            let e = ((r as f32 - 50.0).powi(2) + (c as f32 - 50.0).powi(2)).sqrt();
            let err = (fm.distance(r as isize, c as isize) - e).abs();
            max = max.max(err);
            sum += err;
        }
    }
    (max, sum / (n * n) as f32)
}

#[test]
fn free_grid_matches_euclidean_order2() {
    // scikit-fmm order 2 on a free grid stays within ~0.33 cells of Euclidean; we allow 0.4.
    let (max, mean) = euclid_errors(Order::Second);
    assert!(max <= 0.4, "order 2 max error {max}");
    assert!(mean <= 0.25, "order 2 mean error {mean}");
}

#[test]
fn order2_beats_order1_on_free_grid() {
    let (max1, mean1) = euclid_errors(Order::First);
    let (max2, mean2) = euclid_errors(Order::Second);
    assert!(
        max2 < max1 && mean2 < mean1,
        "o1 {max1}/{mean1} o2 {max2}/{mean2}"
    );
    // First order overestimates along diagonals but stays bounded at this size.
    assert!(max1 <= 3.0, "order 1 max error {max1}");
}

#[test]
fn axis_distances_are_exact() {
    let n = 64;
    for order in [Order::First, Order::Second] {
        let fm = solve(&vec![1u8; n * n], n, n, &[(10, 10)], order);
        for k in 0..40 {
            assert!((fm.distance(10, 10 + k) - k as f32).abs() < 1e-4);
            assert!((fm.distance(10 + k, 10) - k as f32).abs() < 1e-4);
        }
    }
}

#[test]
fn wall_with_gap_goes_around() {
    // Wall at column 30 except the gap rows 28..=32; path from (30,10) to (10,50).
    let n = 61;
    let mut g = vec![1u8; n * n];
    for r in 0..n {
        if !(28..=32).contains(&r) {
            g[r * n + 30] = 0;
        }
    }
    let fm = solve(&g, n, n, &[(30, 10)], Order::Second);
    let via = |r: f32, c: f32| {
        ((30.0 - r).powi(2) + (10.0 - c).powi(2)).sqrt()
            + ((r - 10.0).powi(2) + (c - 50.0).powi(2)).sqrt()
    };
    // Shortest polyline through the top gap cell (28, 30): 47.0 cells.
    let expected = via(28.0, 30.0);
    let got = fm.distance(10, 50);
    assert!(
        (got - expected).abs() <= 1.0,
        "got {got}, expected {expected}"
    );
    assert!(got > 44.72 + 1.0, "must not cut through the wall");
    assert!(
        !fm.distance(0, 30).is_finite(),
        "wall cells are unreachable"
    );
}

#[test]
fn enclosed_region_is_unreachable_and_nan_in_field() {
    let n = 20;
    let mut g = vec![1u8; n * n];
    for k in 5..=10 {
        g[5 * n + k] = 0;
        g[10 * n + k] = 0;
        g[k * n + 5] = 0;
        g[k * n + 10] = 0;
    }
    let fm = solve(&g, n, n, &[(0, 0)], Order::Second);
    assert!(!fm.distance(7, 7).is_finite());
    let mut out = vec![0f32; n * n];
    fm.write_field(&mut out, f32::NAN).unwrap();
    assert!(out[7 * n + 7].is_nan() && out[5 * n + 5].is_nan() && out[1].is_finite());
}

#[test]
fn random_maps_have_no_local_minima_and_are_lipschitz() {
    let mut rng = Lcg(7);
    for _ in 0..5 {
        let (rows, cols) = (90, 110);
        let g = random_boxes(rows, cols, 25, 2, 12, &mut rng);
        let src = (0..rows * cols)
            .find(|&i| g[i] > 0 && i > rows * cols / 2)
            .unwrap();
        let fm = solve(&g, rows, cols, &[(src / cols, src % cols)], Order::Second);
        for r in 0..rows as isize {
            for c in 0..cols as isize {
                let v = fm.distance(r, c);
                if !v.is_finite() || v == 0.0 {
                    continue;
                }
                let nb = [(r - 1, c), (r + 1, c), (r, c - 1), (r, c + 1)]
                    .map(|(a, b)| fm.distance(a, b));
                let lowest = nb.iter().cloned().fold(f32::INFINITY, f32::min);
                assert!(lowest < v, "local minimum at ({r},{c})");
                for w in nb.iter().filter(|w| w.is_finite()) {
                    assert!((v - w).abs() <= 1.0 + 1e-4, "gradient > 1 at ({r},{c})");
                }
            }
        }
    }
}

#[test]
fn multi_source_is_min_of_sources() {
    let n = 80;
    let fm = solve(
        &vec![1u8; n * n],
        n,
        n,
        &[(10, 10), (60, 70)],
        Order::Second,
    );
    for (r, c) in [(10usize, 40usize), (50, 70), (35, 40), (79, 0)] {
        let e1 = ((r as f32 - 10.0).powi(2) + (c as f32 - 10.0).powi(2)).sqrt();
        let e2 = ((r as f32 - 60.0).powi(2) + (c as f32 - 70.0).powi(2)).sqrt();
        assert!((fm.distance(r as isize, c as isize) - e1.min(e2)).abs() <= 0.5);
    }
}

#[test]
fn early_exit_and_bounded_agree_with_full_solve() {
    let mut rng = Lcg(3);
    let (rows, cols) = (100, 100);
    let g = random_boxes(rows, cols, 20, 3, 15, &mut rng);
    let src = (0..rows * cols).find(|&i| g[i] > 0 && i > 5000).unwrap();
    let s = [(src / cols, src % cols)];
    let full = solve(&g, rows, cols, &s, Order::Second);
    let target = (0..rows * cols)
        .rev()
        .find(|&i| {
            full.distance((i / cols) as isize, (i % cols) as isize)
                .is_finite()
        })
        .unwrap();
    let mut fm = FastMarcher::new();
    let opts = SolveOptions {
        stop_at: Some((target / cols, target % cols)),
        ..Default::default()
    };
    let st = fm.solve(&g, rows, cols, Sources::Cells(&s), &opts).unwrap();
    assert!(st.reached_target);
    let (tr, tc) = ((target / cols) as isize, (target % cols) as isize);
    assert_eq!(fm.distance(tr, tc), full.distance(tr, tc));
    let opts = SolveOptions {
        max_distance: 20.0,
        ..Default::default()
    };
    let st = fm.solve(&g, rows, cols, Sources::Cells(&s), &opts).unwrap();
    assert!(st.hit_limit);
    for r in 0..rows as isize {
        for c in 0..cols as isize {
            let (b, f) = (fm.distance(r, c), full.distance(r, c));
            if f <= 20.0 {
                assert_eq!(b, f);
            } else {
                assert!(!b.is_finite());
            }
        }
    }
}

#[test]
fn marcher_reuse_across_sizes_is_clean() {
    let mut fm = FastMarcher::new();
    let o = SolveOptions::default();
    fm.solve(
        &vec![1u8; 200 * 150],
        200,
        150,
        Sources::Cells(&[(5, 5)]),
        &o,
    )
    .unwrap();
    fm.solve(&vec![1u8; 30 * 40], 30, 40, Sources::Cells(&[(29, 39)]), &o)
        .unwrap();
    let fresh = solve(&vec![1u8; 30 * 40], 30, 40, &[(29, 39)], Order::Second);
    assert_eq!(fm.field(), fresh.field());
}

#[test]
fn bad_input_is_an_error_not_a_panic() {
    let mut fm = FastMarcher::new();
    let o = SolveOptions::default();
    assert!(matches!(
        fm.solve(&[1u8; 10], 3, 4, Sources::Cells(&[(0, 0)]), &o),
        Err(FmmError::SizeMismatch { .. })
    ));
    assert_eq!(
        fm.solve(&[1u8; 12], 3, 4, Sources::Cells(&[]), &o),
        Err(FmmError::NoSource)
    );
    assert!(matches!(
        fm.solve(&[1u8; 12], 3, 4, Sources::Cells(&[(3, 0)]), &o),
        Err(FmmError::SourceOutOfRange { .. })
    ));
    assert!(fm
        .solve(&[1u8; 12], 3, 4, Sources::Mask(&[0u8; 5]), &o)
        .is_err());
    assert!(fm.solve(&[], 0, 0, Sources::Cells(&[]), &o).is_err());
    // Coded grid without a goal.
    assert_eq!(
        fm.solve_coded(&[1u8; 12], 3, 4, &o),
        Err(FmmError::NoSource)
    );
}

#[test]
fn goal_on_obstacle_still_seeds() {
    let n = 20;
    let mut g = vec![1u8; n * n];
    g[10 * n + 10] = 0;
    let fm = solve(&g, n, n, &[(10, 10)], Order::Second);
    assert_eq!(fm.distance(10, 10), 0.0);
    assert!((fm.distance(10, 15) - 5.0).abs() < 1e-4);
}

/// Waiting only for some cells: their distances are those of a whole solve, bit for bit, and
/// the march stops well short of the rest of the map; unreachable targets do not hold it up
/// once the reachable ones are counted.
#[test]
fn a_solve_until_its_targets_are_final_gives_them_the_whole_solve_distances() {
    let (rows, cols) = (120, 140);
    let mut rng = Lcg(99);
    let mut free = random_boxes(rows, cols, 40, 3, 14, &mut rng);
    // A sealed room in a corner: its cells are unreachable targets.
    for r in 100..119 {
        for c in 120..139 {
            let edge = r == 100 || r == 118 || c == 120 || c == 138;
            free[r * cols + c] = u8::from(!edge);
        }
    }
    let agent = (30, 30);
    free[agent.0 * cols + agent.1] = 1;
    let whole = solve(&free, rows, cols, &[agent], Order::Second);
    let mut targets = vec![0u8; rows * cols];
    // Four reachable targets near the agent (the first reachable cell from each point on),
    // two in the sealed room.
    for (r, c) in [(20, 50), (45, 25), (60, 70), (35, 40)] {
        let i = (r * cols + c..rows * cols)
            .find(|&i| {
                whole
                    .distance((i / cols) as isize, (i % cols) as isize)
                    .is_finite()
            })
            .unwrap();
        targets[i] = 1;
    }
    targets[110 * cols + 130] = 1;
    targets[105 * cols + 125] = 1;
    let reachable = (0..rows * cols)
        .filter(|&i| targets[i] > 0)
        .filter(|&i| {
            whole
                .distance((i / cols) as isize, (i % cols) as isize)
                .is_finite()
        })
        .count();
    assert_eq!(reachable, 4, "two targets are in the sealed room");
    let mut fm = FastMarcher::new();
    let stats = fm
        .solve_until_all(
            &free,
            rows,
            cols,
            Sources::Cells(&[agent]),
            &SolveOptions::default(),
            &targets,
            reachable,
        )
        .unwrap();
    assert!(stats.reached_target);
    for (i, _) in targets.iter().enumerate().filter(|(_, &t)| t > 0) {
        let (r, c) = ((i / cols) as isize, (i % cols) as isize);
        assert_eq!(
            fm.distance(r, c).to_bits(),
            whole.distance(r, c).to_bits(),
            "target ({r}, {c})"
        );
    }
    let all = (0..rows * cols)
        .filter(|&i| {
            whole
                .distance((i / cols) as isize, (i % cols) as isize)
                .is_finite()
        })
        .count();
    assert!(stats.frozen * 2 < all, "froze {} of {all}", stats.frozen);
    // Cells past the farthest target read +inf, not a tentative value.
    assert_eq!(fm.distance(115, 5), f32::INFINITY);
    assert!(whole.distance(115, 5).is_finite());
    // A target mask of the wrong size is an error.
    assert!(matches!(
        fm.solve_until_all(
            &free,
            rows,
            cols,
            Sources::Cells(&[agent]),
            &SolveOptions::default(),
            &targets[1..],
            reachable
        ),
        Err(FmmError::SizeMismatch { .. })
    ));
}
