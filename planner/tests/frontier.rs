//! Frontier extraction on a hand-made map.

use mfnp_planner::frontier::{
    frontier_candidates, frontier_candidates_in, FrontierGrid, FrontierParams, FrontierResult,
    FrontierScratch,
};

const N: usize = 40;

/// Explored square rows/cols 10..=29; right column is a wall; two obstacle blocks cut the top
/// and left edges; one isolated explored cell at (35, 35).
fn hand_map() -> (Vec<u8>, Vec<u8>) {
    let mut obstacle = vec![0u8; N * N];
    let mut explored = vec![0u8; N * N];
    for r in 10..=29 {
        for c in 10..=29 {
            explored[r * N + c] = 200;
        }
        obstacle[r * N + 29] = 255;
    }
    for r in 10..=11 {
        for c in 18..=21 {
            obstacle[r * N + c] = 255;
        }
    }
    for r in 18..=21 {
        for c in 10..=11 {
            obstacle[r * N + c] = 255;
        }
    }
    explored[35 * N + 35] = 200;
    (obstacle, explored)
}

#[test]
fn components_sizes_and_points_on_frontier() {
    let (obstacle, explored) = hand_map();
    let params = FrontierParams {
        obstacle_radius: 1,
        min_size: 3,
        alpha: 1.0,
        ..Default::default()
    };
    let mut s = FrontierScratch::default();
    let res = frontier_candidates(&obstacle, &explored, N, N, (20, 20), &params, &mut s).unwrap();
    assert_eq!(res.components, 4);
    assert_eq!(res.dropped_small, 1, "the isolated cell");
    assert_eq!(res.candidates.len(), 3);
    let mut sizes: Vec<usize> = res.candidates.iter().map(|c| c.size_cells).collect();
    sizes.sort();
    // top-right run 23..=27 (5); top-left L 7+7-1 (13); bottom-left L 7+18-1 (24).
    assert_eq!(sizes, vec![5, 13, 24]);
    // The first labelled component (top-left, label 1) is a candidate (anchor skipped it).
    assert!(res
        .candidates
        .iter()
        .any(|c| c.label == 1 && c.size_cells == 13));
    for c in &res.candidates {
        let i = c.row * N + c.col;
        assert_eq!(
            s.frontier[i], 1,
            "representative ({}, {}) must be on the frontier",
            c.row, c.col
        );
        assert_eq!(s.labels[i], c.label);
        assert!(c.distance_m > 0.0 && c.distance_m.is_finite());
        assert!((c.score - (c.size_cells as f32 - params.alpha * c.distance_m)).abs() < 1e-4);
    }
    // The L-shaped component's centroid is off the frontier; its representative is not.
    let l = res.candidates.iter().find(|c| c.size_cells == 13).unwrap();
    let (cr, cc) = (l.centroid.0.round() as usize, l.centroid.1.round() as usize);
    assert_eq!(s.frontier[cr * N + cc], 0);
    // Sorted by score, best first.
    assert!(res.candidates.windows(2).all(|w| w[0].score >= w[1].score));
    // No frontier next to the right wall (inflated obstacle).
    assert!((0..N).all(|r| s.frontier[r * N + 28] == 0 && s.frontier[r * N + 29] == 0));
}

#[test]
fn alpha_and_the_size_cap_trade_size_against_distance() {
    let (obstacle, explored) = hand_map();
    let mut s = FrontierScratch::default();
    // Agent next to the small top-right run: with a large alpha the nearest wins.
    let agent = (12, 25);
    let near = FrontierParams {
        obstacle_radius: 1,
        min_size: 3,
        alpha: 100.0,
        ..Default::default()
    };
    let r = frontier_candidates(&obstacle, &explored, N, N, agent, &near, &mut s).unwrap();
    assert_eq!(r.candidates[0].size_cells, 5);
    let big = FrontierParams { alpha: 0.0, ..near };
    let r = frontier_candidates(&obstacle, &explored, N, N, agent, &big, &mut s).unwrap();
    assert_eq!(r.candidates[0].size_cells, 24);
    let top1 = FrontierParams {
        max_candidates: 1,
        ..big
    };
    assert_eq!(
        frontier_candidates(&obstacle, &explored, N, N, agent, &top1, &mut s)
            .unwrap()
            .candidates
            .len(),
        1
    );
    // At alpha 1 the 24-cell L a metre farther still wins on size; with B capped at 5 cells
    // every B is 5 and distance decides (sizes are still reported in full).
    let open = FrontierParams { alpha: 1.0, ..near };
    let r = frontier_candidates(&obstacle, &explored, N, N, agent, &open, &mut s).unwrap();
    assert_eq!(r.candidates[0].size_cells, 24);
    let capped = FrontierParams {
        max_size_score: 5,
        ..open
    };
    let r = frontier_candidates(&obstacle, &explored, N, N, agent, &capped, &mut s).unwrap();
    assert_eq!(r.candidates[0].size_cells, 5);
    for c in &r.candidates {
        let b = c.size_cells.min(5) as f32;
        assert!((c.score - (b - capped.alpha * c.distance_m)).abs() < 1e-4);
    }
}

#[test]
fn thresholds_and_bad_input() {
    let (obstacle, explored) = hand_map();
    let mut s = FrontierScratch::default();
    // Threshold above the explored value: nothing explored, no frontier.
    let p = FrontierParams {
        threshold: 250,
        ..Default::default()
    };
    let r = frontier_candidates(&obstacle, &explored, N, N, (20, 20), &p, &mut s).unwrap();
    assert_eq!(r.frontier_cells, 0);
    assert!(frontier_candidates(&obstacle[..10], &explored, N, N, (20, 20), &p, &mut s).is_err());
    assert!(frontier_candidates(&obstacle, &explored, N, N, (40, 0), &p, &mut s).is_err());
}

/// An explored room (no walls) with one-cell holes scattered in it, a 2x2 hole, and a 6x6 hole.
fn room_with_holes() -> (Vec<u8>, Vec<u8>) {
    let obstacle = vec![0u8; N * N];
    let mut explored = vec![0u8; N * N];
    for r in 2..38 {
        for c in 2..38 {
            explored[r * N + c] = 200;
        }
    }
    for (r, c) in [(8, 8), (8, 11), (10, 9), (12, 12), (9, 13)] {
        explored[r * N + c] = 0;
    }
    for r in 30..32 {
        for c in 8..10 {
            explored[r * N + c] = 0;
        }
    }
    for r in 20..26 {
        for c in 24..30 {
            explored[r * N + c] = 0;
        }
    }
    (obstacle, explored)
}

#[test]
fn small_enclosed_holes_are_no_frontier() {
    let (obstacle, explored) = room_with_holes();
    let mut s = FrontierScratch::default();
    let params = FrontierParams {
        obstacle_radius: 1,
        min_size: 3,
        ..Default::default()
    };
    let res = frontier_candidates(&obstacle, &explored, N, N, (4, 4), &params, &mut s).unwrap();
    assert_eq!(res.filled_holes, 6, "five single cells and the 2x2 hole");
    // Left: the room's outer edge and the 6x6 hole's rim.
    assert_eq!(res.candidates.len(), 2, "{:?}", res.candidates);
    let hole_rim = res
        .candidates
        .iter()
        .find(|c| (19..=26).contains(&c.row) && (23..=30).contains(&c.col))
        .expect("the 6x6 hole stays a frontier");
    assert_eq!(hole_rim.size_cells, 24, "4 sides of 6 cells");
    for (r, c) in [(8, 8), (8, 7), (31, 10), (29, 8)] {
        assert_eq!(s.frontier[r * N + c], 0, "({r}, {c}) borders a filled hole");
    }

    // Switched off, the scattered cells come back as frontier.
    let keep = FrontierParams {
        max_hole_cells: 0,
        ..params
    };
    let res = frontier_candidates(&obstacle, &explored, N, N, (4, 4), &keep, &mut s).unwrap();
    assert_eq!(res.filled_holes, 0);
    assert!(res.candidates.len() > 2, "{:?}", res.candidates);
    assert_eq!(s.frontier[8 * N + 7], 1);
}

/// Filled holes counted against a plain labelling of every 4-connected unexplored region, on
/// random maps.
#[test]
fn hole_filling_matches_a_plain_labelling() {
    let (rows, cols) = (60, 70);
    let mut seed = 7u64;
    let mut rand = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 33) as u32
    };
    for density in [2u32, 5, 10, 30, 60] {
        let explored: Vec<u8> = (0..rows * cols)
            .map(|_| if rand() % 100 < density { 0 } else { 200 })
            .collect();
        let obstacle = vec![0u8; rows * cols];
        let params = FrontierParams {
            max_hole_cells: 16,
            ..Default::default()
        };
        let mut s = FrontierScratch::default();
        let res =
            frontier_candidates(&obstacle, &explored, rows, cols, (0, 0), &params, &mut s).unwrap();
        // Reference: label each region, count those of <= 16 cells off the border.
        let mut label = vec![0u32; rows * cols];
        let mut want = 0;
        let mut next = 0;
        for start in 0..rows * cols {
            if explored[start] != 0 || label[start] != 0 {
                continue;
            }
            next += 1;
            let (mut stack, mut size, mut border) = (vec![start], 0, false);
            label[start] = next;
            while let Some(i) = stack.pop() {
                size += 1;
                let (r, c) = (i / cols, i % cols);
                border |= r == 0 || c == 0 || r + 1 == rows || c + 1 == cols;
                let mut near = Vec::new();
                if c > 0 {
                    near.push(i - 1);
                }
                if c + 1 < cols {
                    near.push(i + 1);
                }
                if r > 0 {
                    near.push(i - cols);
                }
                if r + 1 < rows {
                    near.push(i + cols);
                }
                for j in near {
                    if explored[j] == 0 && label[j] == 0 {
                        label[j] = next;
                        stack.push(j);
                    }
                }
            }
            if size <= 16 && !border {
                want += 1;
            }
        }
        assert_eq!(res.filled_holes, want, "density {density}%");
    }
}

/// The hand map with a band of avoided cells (stairs) across rows 10..=29 at columns 14..=15:
/// the left part of the room is reached only over it.
fn avoid_band() -> Vec<u8> {
    let mut avoid = vec![0u8; N * N];
    for r in 0..N {
        for c in 14..=15 {
            avoid[r * N + c] = 9;
        }
    }
    avoid
}

/// Candidates on the hand-made map with an avoided layer, from `agent`.
fn with_layer(
    avoid: Option<&[u8]>,
    agent: (usize, usize),
) -> Result<FrontierResult, mfnp_planner::frontier::FrontierError> {
    let (obstacle, explored) = hand_map();
    let grid = FrontierGrid {
        obstacle: &obstacle,
        explored: &explored,
        avoid,
        rows: N,
        cols: N,
    };
    let params = FrontierParams {
        obstacle_radius: 1,
        min_size: 3,
        ..Default::default()
    };
    frontier_candidates_in(&grid, agent, &params, &mut FrontierScratch::default())
}

#[test]
fn frontiers_reached_only_over_avoided_cells_are_unreachable() {
    let avoid = avoid_band();
    let left_of_band = |r: &FrontierResult| r.candidates.iter().filter(|c| c.col < 14).count();
    let free = with_layer(None, (20, 20)).unwrap();
    let kept_off = with_layer(Some(&avoid), (20, 20)).unwrap();
    assert!(
        left_of_band(&free) > 0,
        "without the layer the left edge is a candidate"
    );
    assert_eq!(
        left_of_band(&kept_off),
        0,
        "over the band: {:?}",
        kept_off.candidates
    );
    // Components crossing the band are represented by a member on the agent's side.
    assert!(
        !kept_off.candidates.is_empty(),
        "the right part's frontiers stay"
    );
    assert!(kept_off
        .candidates
        .iter()
        .all(|c| c.col > 15 && c.distance_m.is_finite()));
    // Standing on the band (a climb that timed out), the planner drops the layer: so do we.
    let on_band = with_layer(Some(&avoid), (20, 14)).unwrap();
    assert!(left_of_band(&on_band) > 0);
    // A layer of the wrong size is an error, not a panic.
    assert!(with_layer(Some(&avoid[..N]), (20, 20)).is_err());
}

/// An agent the avoided cells shut in (a landing or tread the map did not label as stairs,
/// val 00083) is treated as standing on them: the layer is dropped and the frontiers stay
/// reachable, as the planner does.
#[test]
fn an_agent_shut_in_by_avoided_cells_walks_off_over_them() {
    // A square ring of stair cells round the agent, rows and columns 16..=24.
    let mut ring = vec![0u8; N * N];
    for i in 16..=24 {
        for (r, c) in [(16, i), (24, i), (i, 16), (i, 24)] {
            ring[r * N + c] = 1;
        }
    }
    let open = with_layer(None, (20, 20)).unwrap();
    let shut = with_layer(Some(&ring), (20, 20)).unwrap();
    assert!(!open.candidates.is_empty());
    assert_eq!(shut.dropped_unreachable, 0);
    assert_eq!(shut.candidates, open.candidates);
    // Outside the ring the layer holds: distances go round it, not through.
    let beside = with_layer(Some(&ring), (13, 20)).unwrap();
    let beside_open = with_layer(None, (13, 20)).unwrap();
    assert_eq!(beside.candidates.len(), beside_open.candidates.len());
    assert!(beside
        .candidates
        .iter()
        .zip(&beside_open.candidates)
        .any(|(a, b)| a.distance_m > b.distance_m + 0.01));
}
