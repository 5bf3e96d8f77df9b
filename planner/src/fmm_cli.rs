//! `planner fmm`: solve a grid written by `fmm_bench.py dump` and write the f32 field.

use crate::fmm::{FastMarcher, Order, SolveOptions};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// A CLI failure: message for stderr; the binary exits with code 2.
#[derive(Debug)]
pub struct CliError(pub String);

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// Parsed `fmm` arguments.
#[derive(Debug, Clone, PartialEq)]
pub struct FmmArgs {
    pub grid: PathBuf,
    pub out: Option<PathBuf>,
    pub repeat: usize,
    pub order: Order,
}

pub const USAGE: &str =
    "usage: planner fmm --grid NAME.json [--out NAME.f32] [--repeat N] [--order 1|2]";

pub fn parse_args(args: &[String]) -> Result<FmmArgs, CliError> {
    let mut grid = None;
    let mut out = None;
    let mut repeat = 0usize;
    let mut order = Order::Second;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| CliError(format!("{name} needs a value\n{USAGE}")))
        };
        match a.as_str() {
            "--grid" => grid = Some(PathBuf::from(value("--grid")?)),
            "--out" => out = Some(PathBuf::from(value("--out")?)),
            "--repeat" => {
                let v = value("--repeat")?;
                repeat = v
                    .parse()
                    .map_err(|_| CliError(format!("--repeat: not a count: {v}")))?;
            }
            "--order" => {
                let v = value("--order")?;
                order = v
                    .parse()
                    .ok()
                    .and_then(Order::from_number)
                    .ok_or_else(|| CliError(format!("--order must be 1 or 2, got {v}")))?;
            }
            "-h" | "--help" => return Err(CliError(USAGE.to_string())),
            other => return Err(CliError(format!("unknown argument {other}\n{USAGE}"))),
        }
    }
    let grid = grid.ok_or_else(|| CliError(format!("--grid is required\n{USAGE}")))?;
    if out.is_none() && repeat == 0 {
        return Err(CliError(format!(
            "nothing to do: give --out and/or --repeat\n{USAGE}"
        )));
    }
    Ok(FmmArgs {
        grid,
        out,
        repeat,
        order,
    })
}

/// A dump header with the grid loaded.
#[derive(Debug)]
pub struct DumpedGrid {
    pub name: String,
    pub rows: usize,
    pub cols: usize,
    /// 0 obstacle, 1 free, 2 goal.
    pub codes: Vec<u8>,
}

/// Read NAME.json and the grid file it names (`files.grid`, relative to the header).
pub fn load_dump(header: &Path) -> Result<DumpedGrid, CliError> {
    let text = std::fs::read_to_string(header)
        .map_err(|e| CliError(format!("cannot read header {}: {e}", header.display())))?;
    let v: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| CliError(format!("bad JSON in {}: {e}", header.display())))?;
    let field = |k: &str| {
        v.get(k)
            .and_then(|x| x.as_u64())
            .map(|x| x as usize)
            .ok_or_else(|| {
                CliError(format!(
                    "header {}: missing integer '{k}'",
                    header.display()
                ))
            })
    };
    let rows = field("rows")?;
    let cols = field("cols")?;
    let grid_file = v
        .get("files")
        .and_then(|f| f.get("grid"))
        .and_then(|g| g.as_str())
        .ok_or_else(|| CliError(format!("header {}: missing files.grid", header.display())))?;
    let name = v
        .get("name")
        .and_then(|n| n.as_str())
        .unwrap_or(grid_file)
        .to_string();
    let dir = header.parent().unwrap_or(Path::new("."));
    let gpath = dir.join(grid_file);
    let codes = std::fs::read(&gpath)
        .map_err(|e| CliError(format!("cannot read grid {}: {e}", gpath.display())))?;
    let expected = rows
        .checked_mul(cols)
        .ok_or_else(|| CliError(format!("header {}: rows*cols overflows", header.display())))?;
    if codes.len() != expected {
        return Err(CliError(format!(
            "grid {} has {} bytes, header says {rows}x{cols} = {expected}",
            gpath.display(),
            codes.len()
        )));
    }
    Ok(DumpedGrid {
        name,
        rows,
        cols,
        codes,
    })
}

/// Timing of repeated solves (solve only, no file I/O). Wall time, plus this thread's CPU
/// time where Linux exposes it (the host is shared: CPU time excludes waiting for a core,
/// like the anchor's `thread_time`).
#[derive(Debug, Clone, Copy)]
pub struct Timing {
    pub median_ms: f64,
    pub min_ms: f64,
    /// Thread CPU time per solve, averaged over the runs.
    pub cpu_mean_ms: Option<f64>,
}

/// Nanoseconds this thread has run on a CPU (/proc/thread-self/schedstat), if available.
pub fn thread_cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

/// Median of `v` (sorted in place); NaN when empty.
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Solve `repeat` times (at least once) with one reused marcher.
pub fn time_solves(
    fm: &mut FastMarcher,
    g: &DumpedGrid,
    opts: &SolveOptions,
    repeat: usize,
) -> Result<Timing, CliError> {
    let n = repeat.max(1);
    let mut ms = Vec::with_capacity(n);
    // CPU time over the whole loop: the kernel's per-thread accounting can be tick-grained.
    let c0 = thread_cpu_ns();
    for _ in 0..n {
        let t0 = Instant::now();
        fm.solve_coded(&g.codes, g.rows, g.cols, opts)
            .map_err(|e| CliError(e.to_string()))?;
        ms.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    let cpu_mean_ms = match (c0, thread_cpu_ns()) {
        (Some(a), Some(b)) => Some(b.saturating_sub(a) as f64 * 1e-6 / n as f64),
        _ => None,
    };
    let median_ms = median(&mut ms);
    Ok(Timing {
        median_ms,
        min_ms: ms[0],
        cpu_mean_ms,
    })
}

/// Write a row-major f32 little-endian field.
pub fn write_f32(path: &Path, data: &[f32]) -> Result<(), CliError> {
    let mut bytes = Vec::with_capacity(data.len() * 4);
    for v in data {
        bytes.extend_from_slice(&v.to_le_bytes());
    }
    std::fs::write(path, bytes)
        .map_err(|e| CliError(format!("cannot write {}: {e}", path.display())))
}

/// Run the subcommand; on success returns the JSON timing line if --repeat was given.
pub fn run(args: &[String]) -> Result<Option<String>, CliError> {
    let a = parse_args(args)?;
    let g = load_dump(&a.grid)?;
    let opts = SolveOptions {
        order: a.order,
        ..SolveOptions::default()
    };
    let mut fm = FastMarcher::new();
    let timing = time_solves(&mut fm, &g, &opts, a.repeat)?;
    if let Some(out) = &a.out {
        let mut field = vec![0.0f32; g.rows * g.cols];
        fm.write_field(&mut field, f32::NAN)
            .map_err(|e| CliError(e.to_string()))?;
        write_f32(out, &field)?;
    }
    if a.repeat == 0 {
        return Ok(None);
    }
    let line = serde_json::json!({
        "grid": g.name, "rows": g.rows, "cols": g.cols, "order": a.order.number(),
        "median_ms": timing.median_ms, "min_ms": timing.min_ms, "repeat": a.repeat,
        "cpu_mean_ms": timing.cpu_mean_ms,
    });
    Ok(Some(line.to_string()))
}
