//! A plain row-major 2-D grid. Cell (r, c) lives at index `r * cols + c`.

/// Row-major grid that owns its cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid<T> {
    rows: usize,
    cols: usize,
    data: Vec<T>,
}

impl<T: Copy> Grid<T> {
    /// A grid filled with `value`.
    pub fn new(rows: usize, cols: usize, value: T) -> Self {
        Self {
            rows,
            cols,
            data: vec![value; rows * cols],
        }
    }

    /// Wrap existing row-major data; `None` when the length does not match.
    pub fn from_vec(rows: usize, cols: usize, data: Vec<T>) -> Option<Self> {
        (data.len() == rows * cols).then_some(Self { rows, cols, data })
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    pub fn len(&self) -> usize {
        self.data.len()
    }

    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    pub fn as_slice(&self) -> &[T] {
        &self.data
    }

    pub fn as_mut_slice(&mut self) -> &mut [T] {
        &mut self.data
    }

    pub fn into_vec(self) -> Vec<T> {
        self.data
    }

    /// Flat index of (r, c); the caller guarantees it is in range.
    #[inline]
    pub fn idx(&self, r: usize, c: usize) -> usize {
        r * self.cols + c
    }

    /// True when signed (r, c) is inside the grid.
    #[inline]
    pub fn contains(&self, r: isize, c: isize) -> bool {
        r >= 0 && c >= 0 && (r as usize) < self.rows && (c as usize) < self.cols
    }

    /// Cell value, or `None` outside the grid.
    #[inline]
    pub fn get(&self, r: isize, c: isize) -> Option<T> {
        self.contains(r, c)
            .then(|| self.data[r as usize * self.cols + c as usize])
    }

    /// Set a cell; out-of-range writes are ignored (callers mark blocks near the border).
    #[inline]
    pub fn set(&mut self, r: isize, c: isize, value: T) {
        if self.contains(r, c) {
            let i = r as usize * self.cols + c as usize;
            self.data[i] = value;
        }
    }

    /// Reset every cell to `value` and resize, keeping the allocation when it is big enough.
    pub fn reset(&mut self, rows: usize, cols: usize, value: T) {
        self.rows = rows;
        self.cols = cols;
        self.data.clear();
        self.data.resize(rows * cols, value);
    }
}

/// A buffer whose length does not match rows * cols.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SizeError {
    pub expected: usize,
    pub got: usize,
}

impl std::fmt::Display for SizeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "buffer has {} cells, expected {}",
            self.got, self.expected
        )
    }
}

impl std::error::Error for SizeError {}

/// Check that every buffer has rows * cols cells.
pub fn check_len(rows: usize, cols: usize, lens: &[usize]) -> Result<(), SizeError> {
    let expected = rows * cols;
    match lens.iter().find(|&&l| l != expected) {
        Some(&got) => Err(SizeError { expected, got }),
        None => Ok(()),
    }
}
