//! Re-plan latency on the planner's 480x480 map window: one `PlannedField::prepare` (inflation,
//! goal cells, fast marching; for a goal cut off from the agent, the fallback to the reachable
//! cell nearest to it), per scenario, as the real-time loop's re-plan thread runs it.
//!
//! cargo run --release -p mfnp-planner --bin replan_bench -- [--runs N] [--scenario NAME]
//!
//! Prints one row per scenario: median, p90 and max in ms, and the cells the field reached.
//! Compare builds A/B in one shell (the machine is shared): the figures are only comparable
//! within one run.

use mfnp_planner::field::PlannedField;
use mfnp_planner::local_policy::Pose2;
use mfnp_planner::navigate::{GoalSpec, MapView, NavParams};
use std::process::ExitCode;
use std::time::Instant;

const N: usize = 480;
const RES: f32 = 0.05;

/// Deterministic boxes and walls, about a fifth of the window, like a furnished floor.
fn furnished(seed: u64) -> Vec<u8> {
    let mut s = seed;
    let mut next = |lo: usize, hi: usize| {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        lo + ((s >> 33) as usize) % (hi - lo)
    };
    let mut g = vec![0u8; N * N];
    for _ in 0..220 {
        let (h, w) = if next(0, 10) < 3 {
            if next(0, 2) == 0 {
                (2, next(20, 121))
            } else {
                (next(20, 121), 2)
            }
        } else {
            (next(3, 31), next(3, 31))
        };
        let (r0, c0) = (next(0, N - h), next(0, N - w));
        for r in r0..r0 + h {
            g[r * N + c0..r * N + c0 + w].fill(255);
        }
    }
    g
}

/// A closed square room, walls 3 cells thick, inside clear: what a map error or a shut door
/// makes of a goal's surroundings.
fn wall_in(g: &mut [u8], r0: usize, c0: usize, side: usize) {
    for r in r0..r0 + side {
        for c in c0..c0 + side {
            let edge = r < r0 + 3 || r >= r0 + side - 3 || c < c0 + 3 || c >= c0 + side - 3;
            g[r * N + c] = if edge { 255 } else { 0 };
        }
    }
}

/// Clears a square round (r, c) so the agent and goals do not start inside furniture.
fn clear(g: &mut [u8], r: usize, c: usize, half: usize) {
    for rr in r - half..r + half {
        g[rr * N + c - half..rr * N + c + half].fill(0);
    }
}

struct Scenario {
    name: &'static str,
    obstacle: Vec<u8>,
    agent: (usize, usize),
    goal: (usize, usize),
}

fn scenarios() -> Vec<Scenario> {
    let base = furnished(7);
    let agent = (240, 120);
    let near = (240, 240);
    let mut reachable = base.clone();
    clear(&mut reachable, agent.0, agent.1, 12);
    clear(&mut reachable, near.0, near.1, 12);
    let mut goal_cut_off = reachable.clone();
    wall_in(&mut goal_cut_off, near.0 - 30, near.1 - 30, 60);
    let mut agent_cut_off = reachable.clone();
    wall_in(&mut agent_cut_off, agent.0 - 30, agent.1 - 30, 60);
    vec![
        Scenario {
            name: "reachable_6m",
            obstacle: reachable,
            agent,
            goal: near,
        },
        Scenario {
            name: "goal_walled_in",
            obstacle: goal_cut_off,
            agent,
            goal: near,
        },
        Scenario {
            name: "agent_walled_in",
            obstacle: agent_cut_off,
            agent,
            goal: near,
        },
    ]
}

struct Args {
    runs: usize,
    /// Only this scenario (for an instruction count under valgrind, one at a time).
    scenario: Option<String>,
}

fn parse() -> Result<Args, String> {
    let mut runs = 41;
    let mut scenario = None;
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let v = it.next().ok_or(format!("{k} needs a value"))?;
        match k.as_str() {
            "--runs" => runs = v.parse().map_err(|_| format!("bad --runs {v}"))?,
            "--scenario" => scenario = Some(v),
            _ => return Err(format!("unknown argument {k}")),
        }
    }
    if runs == 0 {
        return Err("--runs must be at least 1".into());
    }
    Ok(Args { runs, scenario })
}

fn main() -> ExitCode {
    let args = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("replan_bench: {e}");
            return ExitCode::from(2);
        }
    };
    let runs = args.runs;
    let chosen: Vec<Scenario> = scenarios()
        .into_iter()
        .filter(|s| args.scenario.as_deref().is_none_or(|n| n == s.name))
        .collect();
    if chosen.is_empty() {
        eprintln!("replan_bench: no scenario {:?}", args.scenario);
        return ExitCode::from(2);
    }
    let params = NavParams::default();
    println!("scenario         runs | median ms   p90 ms   max ms | reached cells  distance sum");
    for s in chosen {
        let map = MapView {
            obstacle: &s.obstacle,
            avoid: None,
            explored: None,
            object_frames: None,
            rows: N,
            cols: N,
            origin_x: 0.0,
            origin_y: 0.0,
            resolution_m: RES,
            floor: 0,
        };
        let goal = GoalSpec {
            x: (s.goal.1 as f32 + 0.5) * RES,
            y: (s.goal.0 as f32 + 0.5) * RES,
            radius_m: 0.3,
            stop_at_goal: true,
            approach_if_cut_off: true,
            pass_through: false,
            block: None,
        };
        let agent = Pose2 {
            x: s.agent.1 as f32 + 0.5,
            y: s.agent.0 as f32 + 0.5,
            heading: 0.0,
        };
        let mut field = PlannedField::default();
        let mut ms = Vec::with_capacity(runs);
        for _ in 0..runs {
            let t = Instant::now();
            if !field.prepare(&params, None, &map, &goal, agent) {
                eprintln!("replan_bench: {}: the field could not be built", s.name);
                return ExitCode::FAILURE;
            }
            ms.push(t.elapsed().as_secs_f64() * 1e3);
        }
        ms.sort_by(f64::total_cmp);
        // The field's size and sum: equal across builds that must build the same field.
        let (mut reached, mut sum) = (0usize, 0f64);
        for r in 0..N as isize {
            for c in 0..N as isize {
                let d = field.distance(r, c);
                if d.is_finite() {
                    reached += 1;
                    sum += f64::from(d);
                }
            }
        }
        println!(
            "{:<16} {:>4} | {:>9.2} {:>8.2} {:>8.2} | {:>13} {:>13.1}",
            s.name,
            runs,
            ms[runs / 2],
            ms[(runs * 9) / 10],
            ms[runs - 1],
            reached,
            sum
        );
    }
    ExitCode::SUCCESS
}
