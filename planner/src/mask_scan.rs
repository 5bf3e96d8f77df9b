//! The set cells of a sparse mask (goal cells: a few hundred of 230 k), found without a test
//! per cell: 64-byte blocks are OR-ed together first (vector instructions), and only a block
//! with a set byte is read cell by cell. A per-cell scan cost a short re-plan about as much as
//! its whole fast marching front.

const BLOCK: usize = 64;

/// Calls `f` with the index of every byte of `mask` that is > 0, in increasing order.
#[inline]
pub fn for_each_set(mask: &[u8], mut f: impl FnMut(usize)) {
    let mut blocks = mask.chunks_exact(BLOCK);
    let mut base = 0;
    for block in &mut blocks {
        if block.iter().fold(0u8, |a, &b| a | b) != 0 {
            visit(block, base, &mut f);
        }
        base += BLOCK;
    }
    visit(blocks.remainder(), base, &mut f);
}

#[inline]
fn visit(cells: &[u8], base: usize, f: &mut impl FnMut(usize)) {
    for (j, &v) in cells.iter().enumerate() {
        if v > 0 {
            f(base + j);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_every_set_byte_in_order() {
        for len in [0usize, 1, 63, 64, 65, 200, 1000] {
            let mask: Vec<u8> = (0..len)
                .map(|i| {
                    u8::from(i % 37 == 3 || i % 64 == 63 || i + 1 == len) * (1 + (i % 5) as u8)
                })
                .collect();
            let mut got = Vec::new();
            for_each_set(&mask, |i| got.push(i));
            let want: Vec<usize> = (0..len).filter(|&i| mask[i] > 0).collect();
            assert_eq!(got, want, "len {len}");
        }
    }
}
