//! The lockstep agent threads a passage the inflated map leaves two cells wide when its heading
//! lattice is off the passage's axis: with the footprint it steps where its own radius fits;
//! with the inflated map alone every clear heading leads uphill and it walks away and back.

use mfnp_planner::fmm::{FastMarcher, SolveOptions, Sources};
use mfnp_planner::footprint::Footprint;
use mfnp_planner::inflate::{build_traversible, Inflater, TraversibleParams};
use mfnp_planner::local_policy::{wrap, Action, DiscreteParams, DiscretePolicy, Pose2};

const ROWS: usize = 100;
const COLS: usize = 120;
/// Inflation as the planner's default config gives it: (0.18 m + 0.05 m) / 5 cm, rounded.
const INFLATE: usize = 5;
/// The robot's own radius: 0.18 m / 5 cm, rounded up.
const BODY: usize = 4;

/// Two blocks with a 12-cell gap (rows 45..=56) between columns 40 and 80; inflated by 5 cells
/// the gap keeps rows 50 and 51 only.
fn passage() -> Vec<u8> {
    let mut obstacle = vec![0u8; ROWS * COLS];
    for r in 0..ROWS {
        for c in 40..=80 {
            if !(45..=56).contains(&r) {
                obstacle[r * COLS + c] = 1;
            }
        }
    }
    obstacle
}

/// True when a disc of `radius` cells at (x, y) overlaps no obstacle cell.
fn body_fits(obstacle: &[u8], x: f32, y: f32, radius: f32) -> bool {
    let k = radius.ceil() as isize + 1;
    let (r0, c0) = (y.floor() as isize, x.floor() as isize);
    for r in r0 - k..=r0 + k {
        for c in c0 - k..=c0 + k {
            if r < 0 || c < 0 || r as usize >= ROWS || c as usize >= COLS {
                continue;
            }
            if obstacle[r as usize * COLS + c as usize] == 0 {
                continue;
            }
            // Distance from (x, y) to the cell's square.
            let dx = (x - x.clamp(c as f32, c as f32 + 1.0)).abs();
            let dy = (y - y.clamp(r as f32, r as f32 + 1.0)).abs();
            if dx.hypot(dy) < radius {
                return false;
            }
        }
    }
    true
}

/// Steps of the discrete agent from the east side to a goal west of the passage; `Some(step)`
/// when it stops at the goal, `None` after `steps`.
fn walk(footprint: bool, steps: usize) -> Option<usize> {
    let obstacle = passage();
    let tp = TraversibleParams {
        inflate_radius: INFLATE,
        ..Default::default()
    };
    let no_marks = vec![0u8; ROWS * COLS];
    let (mut blocked, mut trav) = (vec![0u8; ROWS * COLS], vec![0u8; ROWS * COLS]);
    let mut inflater = Inflater::new();
    let mut fm = FastMarcher::new();
    let mut policy = DiscretePolicy::new(DiscreteParams::default());
    // The heading lattice sits 5 degrees off the passage's axis (west, toward lower rows).
    let mut pose = Pose2 {
        x: 100.5,
        y: 50.2,
        heading: wrap(185f32.to_radians()),
    };
    for step in 0..steps {
        let cell = pose.cell();
        build_traversible(
            &mut inflater,
            &obstacle,
            None,
            ROWS,
            COLS,
            Some((cell.0 as usize, cell.1 as usize)),
            &tp,
            &mut blocked,
            &mut trav,
        )
        .unwrap();
        fm.solve(
            &trav,
            ROWS,
            COLS,
            Sources::Cells(&[(50, 10)]),
            &SolveOptions::default(),
        )
        .unwrap();
        let fp = footprint.then_some(Footprint {
            obstacle: &obstacle,
            threshold: 0,
            marks: &no_marks,
            radius: BODY,
        });
        match policy.act_with(&fm, &trav, fp, pose, true).action {
            Action::Stop => return Some(step),
            Action::MoveForward => {
                let (s, c) = pose.heading.sin_cos();
                let next = (pose.x + 5.0 * c, pose.y + 5.0 * s);
                // The robot's body is a 0.18 m disc (3.6 cells): no step may overlap an obstacle.
                assert!(
                    body_fits(&obstacle, next.0, next.1, 3.6),
                    "step {step}: a forward into an obstacle at {next:?}"
                );
                (pose.x, pose.y) = next;
            }
            Action::TurnLeft => pose.heading = wrap(pose.heading + 30f32.to_radians()),
            Action::TurnRight => pose.heading = wrap(pose.heading - 30f32.to_radians()),
            Action::LookUp | Action::LookDown => unreachable!("the planner keeps the camera level"),
        }
    }
    None
}

#[test]
fn the_footprint_threads_a_passage_off_the_heading_lattice() {
    let with = walk(true, 300);
    assert!(
        with.is_some_and(|s| s < 120),
        "with the footprint: {with:?}"
    );
}

#[test]
fn the_inflated_map_alone_walks_to_and_fro() {
    // The failure the footprint mends (val 00277): kept as a test so that a change making the
    // inflated map alone thread the passage shows up, and the footprint can then go.
    assert_eq!(walk(false, 300), None);
}
