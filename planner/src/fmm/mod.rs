//! Fast marching method (Sethian) for geodesic distance on an occupancy grid.
//!
//! Unit speed, dx = 1 cell, multi-source (sources are 0), obstacles impassable, second-order
//! upwind stencil where available (scikit-fmm's default `order=2`), first order elsewhere.
//! Unreachable cells are +inf internally; `write_field` can map them to NaN.
//!
//! Deliberate difference from scikit-fmm 2025.6: when both neighbours on an axis are frozen
//! and the nearer one has no monotone second neighbour, scikit-fmm keeps the second value
//! found on the *other* side and still applies the second-order formula. We use first order
//! there (the stencil the method defines). In 1-cell corridors this moves scikit-fmm up to
//! ~0.5 cell below us and the offset carries into the region behind (obst_960: max 0.49,
//! mean 0.006 cells); everywhere else the two agree to f32 rounding.
//!
//! Speed structure: one padded f32 state array (sign bit = not final, no bounds checks), an
//! untidy bucket queue (Yatziv et al.: buckets of 1/256 cell, first in first out inside one,
//! intrusive linked lists so a cell is queued once and nothing stale is popped), the "jump"
//! re-solve of scikit-fmm reduced to ties (the only case where it can change anything), and a
//! far cell's first value taken as the one-axis answer through the cell that reached it (no
//! full stencil for about half of all updates).
//! Measured on this host: the untidy queue is 1.35x faster than the exact two-level queue it
//! replaced (a ring of vectors with a small heap for the current bucket: half the branch
//! mispredictions), with the same accuracy against scikit-fmm. Measured and dropped: a radix
//! heap (slower), branch-free and 4-lane stencils (1.2-2x slower), separate known/tentative
//! arrays (same speed), wider buckets (1/64, 1/32 cell: same speed).

mod bucket_queue;
mod marcher;
mod stencil;

pub use marcher::FastMarcher;

/// Stencil order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Order {
    First,
    #[default]
    Second,
}

impl Order {
    pub fn from_number(n: u32) -> Option<Self> {
        match n {
            1 => Some(Order::First),
            2 => Some(Order::Second),
            _ => None,
        }
    }

    pub fn number(self) -> u32 {
        match self {
            Order::First => 1,
            Order::Second => 2,
        }
    }
}

/// Where the front starts.
#[derive(Debug, Clone, Copy)]
pub enum Sources<'a> {
    /// Row-major mask, > 0 = source.
    Mask(&'a [u8]),
    /// Explicit (row, col) cells.
    Cells(&'a [(usize, usize)]),
}

/// Per-solve options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolveOptions {
    pub order: Order,
    /// Stop once the front passes this distance (cells); farther cells stay +inf.
    pub max_distance: f32,
    /// Stop as soon as this (row, col) is final (e.g. the agent cell for the local policy).
    pub stop_at: Option<(usize, usize)>,
}

impl Default for SolveOptions {
    fn default() -> Self {
        Self {
            order: Order::Second,
            max_distance: f32::INFINITY,
            stop_at: None,
        }
    }
}

/// What one solve did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SolveStats {
    pub sources: usize,
    pub frozen: usize,
    pub pushes: usize,
    pub reached_target: bool,
    pub hit_limit: bool,
}

/// Bad input to a solve; never a panic.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FmmError {
    SizeMismatch { expected: usize, got: usize },
    SourceOutOfRange { row: usize, col: usize },
    NoSource,
    TooLarge,
}

impl std::fmt::Display for FmmError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FmmError::SizeMismatch { expected, got } => {
                write!(
                    f,
                    "grid size mismatch: expected {expected} cells, got {got}"
                )
            }
            FmmError::SourceOutOfRange { row, col } => {
                write!(f, "source cell ({row}, {col}) is outside the grid")
            }
            FmmError::NoSource => write!(f, "no source cell"),
            FmmError::TooLarge => write!(f, "grid too large"),
        }
    }
}

impl std::error::Error for FmmError {}
