//! Frontier extraction latency on maps the decider really saw: `frontier_candidates_in` on
//! every dump in a directory written by a run with `MFNP_DEBUG_FRONTIER_DIR` set
//! (`decider/src/process/frontier_dump.rs` has the format), with the stair plane kept off as
//! the decider keeps it when it is not seeking stairs.
//!
//!   MFNP_DEBUG_FRONTIER_DIR=$PWD/out/fdump ./target/release/mfnp eval --set val-mini:0,16 \
//!       --policy mfnp --out out/fdump-run --jobs 1
//!   ./target/release/frontier_bench --dir out/fdump [--runs N]
//!
//! Prints the median and p90 over the dumps of each dump's median time, and a fingerprint of
//! every candidate list (row, column, size, distance): builds that must pick the same
//! frontiers print the same one.

use mfnp_planner::frontier::{frontier_candidates_in, FrontierGrid, FrontierParams};
use mfnp_planner::frontier::{FrontierResult, FrontierScratch};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

struct Dump {
    rows: usize,
    cols: usize,
    agent: (usize, usize),
    obstacle: Vec<u8>,
    explored: Vec<u8>,
    stairs: Vec<u8>,
}

fn read_dump(bytes: &[u8]) -> Option<Dump> {
    let word = |k: usize| -> Option<usize> {
        let b = bytes.get(4 * k..4 * k + 4)?;
        Some(u32::from_le_bytes(b.try_into().ok()?) as usize)
    };
    let (rows, cols) = (word(0)?, word(1)?);
    let agent = (word(2)?, word(3)?);
    let n = rows.checked_mul(cols)?;
    let plane = |k: usize| bytes.get(16 + k * n..16 + (k + 1) * n).map(<[u8]>::to_vec);
    Some(Dump {
        rows,
        cols,
        agent,
        obstacle: plane(0)?,
        explored: plane(1)?,
        stairs: plane(3)?,
    })
}

/// FNV-1a over the candidates, so two builds can be compared at a glance.
fn fingerprint(h: &mut u64, res: &FrontierResult) {
    for c in &res.candidates {
        for v in [
            c.row as u64,
            c.col as u64,
            c.size_cells as u64,
            u64::from(c.distance_m.to_bits()),
        ] {
            for b in v.to_le_bytes() {
                *h = (*h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3);
            }
        }
    }
}

fn parse() -> Result<(PathBuf, usize), String> {
    let (mut dir, mut runs) = (None, 5usize);
    let mut it = std::env::args().skip(1);
    while let Some(k) = it.next() {
        let v = it.next().ok_or(format!("{k} needs a value"))?;
        match k.as_str() {
            "--dir" => dir = Some(PathBuf::from(v)),
            "--runs" => runs = v.parse().map_err(|_| format!("bad --runs {v}"))?,
            _ => return Err(format!("unknown argument {k}")),
        }
    }
    let dir = dir.ok_or("--dir DIR is required")?;
    Ok((dir, runs.max(1)))
}

fn main() -> ExitCode {
    let (dir, runs) = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("frontier_bench: {e}");
            return ExitCode::from(2);
        }
    };
    let mut paths: Vec<PathBuf> = match std::fs::read_dir(&dir) {
        Ok(d) => d
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "bin"))
            .collect(),
        Err(e) => {
            eprintln!("frontier_bench: {}: {e}", dir.display());
            return ExitCode::FAILURE;
        }
    };
    paths.sort();
    let params = FrontierParams::default();
    let mut scratch = FrontierScratch::default();
    let (mut medians, mut hash, mut skipped) = (Vec::new(), 0xcbf2_9ce4_8422_2325u64, 0);
    for p in &paths {
        let Some(d) = std::fs::read(p).ok().as_deref().and_then(read_dump) else {
            skipped += 1;
            continue;
        };
        let grid = FrontierGrid {
            obstacle: &d.obstacle,
            explored: &d.explored,
            avoid: Some(&d.stairs),
            rows: d.rows,
            cols: d.cols,
        };
        let mut ms = Vec::with_capacity(runs);
        let mut last = None;
        for _ in 0..runs {
            let t = Instant::now();
            let res = frontier_candidates_in(&grid, d.agent, &params, &mut scratch);
            ms.push(t.elapsed().as_secs_f64() * 1e3);
            last = Some(res);
        }
        match last {
            Some(Ok(res)) => fingerprint(&mut hash, &res),
            _ => skipped += 1,
        }
        ms.sort_by(f64::total_cmp);
        medians.push(ms[runs / 2]);
    }
    if medians.is_empty() {
        eprintln!("frontier_bench: no readable dump in {}", dir.display());
        return ExitCode::FAILURE;
    }
    medians.sort_by(f64::total_cmp);
    let k = medians.len();
    println!(
        "dumps {k} (skipped {skipped}) | median ms {:.2} | p90 ms {:.2} | max ms {:.2} | sum ms {:.1} | candidates {hash:016x}",
        medians[k / 2],
        medians[(k * 9) / 10],
        medians[k - 1],
        medians.iter().sum::<f64>(),
    );
    ExitCode::SUCCESS
}
