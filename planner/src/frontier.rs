//! Frontier candidates scored S = B - alpha * D (MFNP).
//!
//! Frontier = explored cells with an unexplored 4-neighbour, minus the inflated obstacles.
//! Unexplored holes of at most `max_hole_cells` cells enclosed by explored ones count as
//! explored: depth samples thin out with range and leave single unseen cells in a room that was
//! seen (L3MVN closes the explored mask with a 5x5 kernel for the same reason).
//! 8-connected components smaller than `min_size` are dropped; every component (including the
//! first one labelled) is a candidate. Its representative point is the component cell nearest
//! to the component centroid, so it always lies on the frontier (a curved frontier's centroid
//! may not). B = component size in cells (at most `max_size_score` when set), D = geodesic
//! distance in metres from ONE fast marching solve from the agent over the inflated-obstacle
//! traversible map (unknown = free), going round the cells the planner keeps off when the
//! caller gives them.

use crate::fmm::{FastMarcher, SolveOptions, Sources};
use crate::grid::{check_len, SizeError};
use crate::inflate::Inflater;
use crate::mask_scan::for_each_set;
use crate::pocket::PocketProbe;
use crate::reach::{Flood, Reach};

/// Tunables; defaults follow L3MVN where it has a value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrontierParams {
    /// A map channel counts as set iff value > threshold (both channels).
    pub threshold: u8,
    /// Obstacle inflation for frontier removal and the distance field, in cells.
    pub obstacle_radius: usize,
    /// Components with fewer cells are dropped (L3MVN keeps area > 4).
    pub min_size: usize,
    /// Score weight in cells per metre: S = B - alpha * D.
    pub alpha: f32,
    /// Map cell size in metres.
    pub cell_size_m: f32,
    /// Keep at most this many candidates (0 = all).
    pub max_candidates: usize,
    /// Enclosed unexplored holes up to this many cells are no frontier (0 = keep every hole).
    pub max_hole_cells: usize,
    /// B counts at most this many cells (0 = no cap): past a door's width, a wider opening
    /// should not outweigh metres of walk.
    pub max_size_score: usize,
}

impl Default for FrontierParams {
    fn default() -> Self {
        Self {
            threshold: 0,
            obstacle_radius: 2,
            min_size: 5,
            alpha: 2.0,
            cell_size_m: crate::CELL_SIZE_M,
            max_candidates: 0,
            max_hole_cells: 16,
            max_size_score: 0,
        }
    }
}

/// B of a component of `size` cells, capped at `cap` cells unless `cap` is 0.
fn size_score(size: usize, cap: usize) -> f32 {
    if cap == 0 {
        size as f32
    } else {
        size.min(cap) as f32
    }
}

/// One scored frontier component.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// Representative cell, on the frontier.
    pub row: usize,
    pub col: usize,
    /// B: frontier cells in the component.
    pub size_cells: usize,
    /// D: geodesic distance agent -> representative cell, metres.
    pub distance_m: f32,
    /// S = B - alpha * D.
    pub score: f32,
    /// Component centroid (row, col), for logging only.
    pub centroid: (f32, f32),
    /// Label in `FrontierScratch::labels` (1-based).
    pub label: u32,
}

/// Everything a decider may want to log about one extraction.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FrontierResult {
    /// Sorted by score, best first.
    pub candidates: Vec<Candidate>,
    pub frontier_cells: usize,
    pub components: usize,
    pub dropped_small: usize,
    pub dropped_unreachable: usize,
    /// Enclosed unexplored holes treated as explored.
    pub filled_holes: usize,
}

/// Buffers reused across calls (no allocation per call once warmed up).
#[derive(Debug, Default)]
pub struct FrontierScratch {
    pub fmm: FastMarcher,
    inflater: Inflater,
    reach: Reach,
    blocked: Vec<u8>,
    traversible: Vec<u8>,
    /// 1 on frontier cells.
    pub frontier: Vec<u8>,
    /// Component label per cell, 0 = none.
    pub labels: Vec<u32>,
    stack: Vec<u32>,
    members: Vec<u32>,
    /// Per cell: 0 not visited, HOLE_OPEN part of a large or open unexplored region,
    /// HOLE_FILLED part of a small enclosed hole.
    holes: Vec<u8>,
    pocket: PocketProbe,
}

const HOLE_OPEN: u8 = 1;
const HOLE_FILLED: u8 = 2;

/// Bad input to `frontier_candidates`.
#[derive(Debug, Clone, PartialEq)]
pub enum FrontierError {
    Size(SizeError),
    AgentOutsideMap { row: usize, col: usize },
}

impl std::fmt::Display for FrontierError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FrontierError::Size(e) => write!(f, "{e}"),
            FrontierError::AgentOutsideMap { row, col } => {
                write!(f, "agent cell ({row}, {col}) outside the map")
            }
        }
    }
}

impl std::error::Error for FrontierError {}

impl From<SizeError> for FrontierError {
    fn from(e: SizeError) -> Self {
        FrontierError::Size(e)
    }
}

/// The maps frontier candidates are taken from, all row-major `rows` x `cols`.
#[derive(Debug, Clone, Copy)]
pub struct FrontierGrid<'a> {
    pub obstacle: &'a [u8],
    pub explored: &'a [u8],
    /// Cells (value > 0) the planner keeps off, the stairs: distances go round them, as the
    /// robot's own do, unless the agent stands on one or they shut it in a small pocket (the
    /// planner then drops the layer too).
    pub avoid: Option<&'a [u8]>,
    pub rows: usize,
    pub cols: usize,
}

/// Extract, filter and score frontier candidates. `agent` is the agent's (row, col).
pub fn frontier_candidates(
    obstacle: &[u8],
    explored: &[u8],
    rows: usize,
    cols: usize,
    agent: (usize, usize),
    params: &FrontierParams,
    s: &mut FrontierScratch,
) -> Result<FrontierResult, FrontierError> {
    let grid = FrontierGrid {
        obstacle,
        explored,
        avoid: None,
        rows,
        cols,
    };
    frontier_candidates_in(&grid, agent, params, s)
}

/// [`frontier_candidates`] with the planner's avoided cells taken into account.
pub fn frontier_candidates_in(
    grid: &FrontierGrid<'_>,
    agent: (usize, usize),
    params: &FrontierParams,
    s: &mut FrontierScratch,
) -> Result<FrontierResult, FrontierError> {
    let FrontierGrid {
        obstacle,
        explored,
        avoid,
        rows,
        cols,
    } = *grid;
    check_len(rows, cols, &[obstacle.len(), explored.len()])?;
    if let Some(a) = avoid {
        check_len(rows, cols, &[a.len()])?;
    }
    if agent.0 >= rows || agent.1 >= cols {
        return Err(FrontierError::AgentOutsideMap {
            row: agent.0,
            col: agent.1,
        });
    }
    let n = rows * cols;
    let thr = params.threshold;
    s.blocked.resize(n, 0);
    s.traversible.resize(n, 0);
    s.inflater.dilate(
        obstacle,
        rows,
        cols,
        params.obstacle_radius,
        thr,
        &mut s.blocked,
    )?;

    let filled_holes = mark_small_holes(explored, rows, cols, thr, params.max_hole_cells, s);

    // Frontier: explored, not inflated obstacle, with an unexplored 4-neighbour in the map.
    s.frontier.clear();
    s.frontier.resize(n, 0);
    let mut frontier_cells = 0;
    for r in 0..rows {
        for c in 0..cols {
            let i = r * cols + c;
            if explored[i] <= thr || s.blocked[i] != 0 {
                continue;
            }
            let unexplored = |j: usize| explored[j] <= thr && s.holes[j] != HOLE_FILLED;
            let edge = (c > 0 && unexplored(i - 1))
                || (c + 1 < cols && unexplored(i + 1))
                || (r > 0 && unexplored(i - cols))
                || (r + 1 < rows && unexplored(i + cols));
            if edge {
                s.frontier[i] = 1;
                frontier_cells += 1;
            }
        }
    }

    // One distance field from the agent over the inflated map (unknown counts as free), round
    // the avoided cells unless they shut the agent in (`pocket`).
    for (t, &b) in s.traversible.iter_mut().zip(&s.blocked) {
        *t = (b == 0) as u8;
    }
    let pocket = &mut s.pocket;
    if let Some(a) = avoid.filter(|a| !pocket.shut_in(a, obstacle, thr, (rows, cols), agent)) {
        for (t, &v) in s.traversible.iter_mut().zip(a) {
            *t &= (v == 0) as u8;
        }
    }
    // The agent may stand inside the inflation band (after a slide, or on arriving on a new
    // floor): free a square as wide as the band so the front can leave it.
    let k = params.obstacle_radius.max(1);
    for r in agent.0.saturating_sub(k)..(agent.0 + k + 1).min(rows) {
        for c in agent.1.saturating_sub(k)..(agent.1 + k + 1).min(cols) {
            s.traversible[r * cols + c] = 1;
        }
    }
    // Only the frontier cells' distances are read below, so the front can stop once every
    // frontier cell the agent can reach is final: the unexplored cells past the frontier,
    // free to the planner, are most of the map. A flood counts those cells first.
    let reachable = match s.reach.flood(&s.traversible, rows, cols, agent, None) {
        Ok(Flood::Exhausted) => {
            let mut k = 0;
            for_each_set(&s.frontier, |i| {
                k += usize::from(s.reach.reached(i / cols, i % cols))
            });
            Some(k)
        }
        _ => None,
    };
    let opts = SolveOptions::default();
    let from_agent = Sources::Cells(&[agent]);
    // Inputs were checked above, so the solve cannot fail; treat a failure as "no distances".
    let solved = match reachable {
        Some(0) => false,
        Some(k) => s
            .fmm
            .solve_until_all(
                &s.traversible,
                rows,
                cols,
                from_agent,
                &opts,
                &s.frontier,
                k,
            )
            .is_ok(),
        None => s
            .fmm
            .solve(&s.traversible, rows, cols, from_agent, &opts)
            .is_ok(),
    };

    let mut result = FrontierResult {
        frontier_cells,
        filled_holes,
        ..Default::default()
    };
    s.labels.clear();
    s.labels.resize(n, 0);
    let mut label = 0u32;
    for start in 0..n {
        if s.frontier[start] == 0 || s.labels[start] != 0 {
            continue;
        }
        label += 1;
        collect_component(s, rows, cols, start, label);
        result.components += 1;
        let size = s.members.len();
        if size < params.min_size.max(1) {
            result.dropped_small += 1;
            continue;
        }
        let (mut sr, mut sc) = (0f64, 0f64);
        for &m in &s.members {
            sr += (m as usize / cols) as f64;
            sc += (m as usize % cols) as f64;
        }
        let (cr, cc) = (sr / size as f64, sc / size as f64);
        // Nearest member to the centroid, preferring reachable members.
        let mut best: Option<(bool, f64, usize)> = None;
        for &m in &s.members {
            let (r, c) = (m as usize / cols, m as usize % cols);
            let reach = solved && s.fmm.distance(r as isize, c as isize).is_finite();
            let d2 = (r as f64 - cr).powi(2) + (c as f64 - cc).powi(2);
            let better = match best {
                None => true,
                Some((br, bd, _)) => (reach && !br) || (reach == br && d2 < bd),
            };
            if better {
                best = Some((reach, d2, m as usize));
            }
        }
        let Some((reach, _, rep)) = best else {
            continue;
        };
        if !reach {
            result.dropped_unreachable += 1;
            continue;
        }
        let (r, c) = (rep / cols, rep % cols);
        let distance_m = s.fmm.distance(r as isize, c as isize) * params.cell_size_m;
        result.candidates.push(Candidate {
            row: r,
            col: c,
            size_cells: size,
            distance_m,
            score: size_score(size, params.max_size_score) - params.alpha * distance_m,
            centroid: (cr as f32, cc as f32),
            label,
        });
    }
    result
        .candidates
        .sort_by(|a, b| b.score.total_cmp(&a.score));
    if params.max_candidates > 0 {
        result.candidates.truncate(params.max_candidates);
    }
    Ok(result)
}

/// Marks in `s.holes` the 4-connected unexplored regions of at most `max` cells that touch
/// neither the map border nor a larger region; returns how many there are. Each fill stops after
/// `max + 1` cells or on meeting a region already found large, so the whole pass is O(cells).
fn mark_small_holes(
    explored: &[u8],
    rows: usize,
    cols: usize,
    thr: u8,
    max: usize,
    s: &mut FrontierScratch,
) -> usize {
    let n = rows * cols;
    s.holes.clear();
    s.holes.resize(n, 0);
    if max == 0 {
        return 0;
    }
    let mut count = 0;
    for start in 0..n {
        if explored[start] > thr || s.holes[start] != 0 {
            continue;
        }
        // An unexplored left or upper neighbour was visited before this cell; had it been in a
        // small hole, that hole's fill would have reached this cell. So it is open, and so is
        // this cell: most of a map is open unknown, and this keeps the pass at a few ns a cell.
        let (r, c) = (start / cols, start % cols);
        if (c > 0 && explored[start - 1] <= thr) || (r > 0 && explored[start - cols] <= thr) {
            s.holes[start] = HOLE_OPEN;
            continue;
        }
        s.members.clear();
        s.stack.clear();
        s.stack.push(start as u32);
        // Visited cells of this fill are marked FILLED until it turns out open.
        s.holes[start] = HOLE_FILLED;
        let mut open = false;
        while let Some(i) = s.stack.pop() {
            s.members.push(i);
            if s.members.len() > max {
                open = true;
                break;
            }
            let (r, c) = (i as usize / cols, i as usize % cols);
            if r == 0 || c == 0 || r + 1 == rows || c + 1 == cols {
                open = true;
                break;
            }
            for j in [
                i as usize - 1,
                i as usize + 1,
                i as usize - cols,
                i as usize + cols,
            ] {
                if explored[j] > thr {
                    continue;
                }
                match s.holes[j] {
                    0 => {
                        s.holes[j] = HOLE_FILLED;
                        s.stack.push(j as u32);
                    }
                    HOLE_OPEN => open = true,
                    _ => {}
                }
            }
            if open {
                break;
            }
        }
        if open {
            for &m in s.members.iter().chain(&s.stack) {
                s.holes[m as usize] = HOLE_OPEN;
            }
        } else {
            count += 1;
        }
    }
    count
}

/// Flood-fill one 8-connected frontier component into `s.members`.
fn collect_component(s: &mut FrontierScratch, rows: usize, cols: usize, start: usize, label: u32) {
    s.members.clear();
    s.stack.clear();
    s.stack.push(start as u32);
    s.labels[start] = label;
    while let Some(i) = s.stack.pop() {
        s.members.push(i);
        let (r, c) = ((i as usize / cols) as isize, (i as usize % cols) as isize);
        for dr in -1..=1isize {
            for dc in -1..=1isize {
                let (nr, nc) = (r + dr, c + dc);
                if nr < 0 || nc < 0 || nr >= rows as isize || nc >= cols as isize {
                    continue;
                }
                let j = nr as usize * cols + nc as usize;
                if s.frontier[j] != 0 && s.labels[j] == 0 {
                    s.labels[j] = label;
                    s.stack.push(j as u32);
                }
            }
        }
    }
}
