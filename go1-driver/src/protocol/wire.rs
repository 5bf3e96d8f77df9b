//! Little-endian field access at explicit byte offsets.
//!
//! Every message is a fixed-size byte array and every field has a constant offset, so
//! reads and writes are plain `from_le_bytes`/`to_le_bytes` on sub-slices: no packed
//! structs, no unaligned references.

/// A value with a fixed little-endian wire form.
pub(crate) trait Wire: Sized + Copy {
    const SIZE: usize;
    fn read(b: &[u8], at: usize) -> Self;
    fn write(self, b: &mut [u8], at: usize);
}

macro_rules! impl_wire_num {
    ($($t:ty),*) => {$(
        impl Wire for $t {
            const SIZE: usize = core::mem::size_of::<$t>();
            #[inline]
            fn read(b: &[u8], at: usize) -> Self {
                let mut raw = [0u8; core::mem::size_of::<$t>()];
                raw.copy_from_slice(&b[at..at + Self::SIZE]);
                <$t>::from_le_bytes(raw)
            }
            #[inline]
            fn write(self, b: &mut [u8], at: usize) {
                b[at..at + Self::SIZE].copy_from_slice(&self.to_le_bytes());
            }
        }
    )*};
}
impl_wire_num!(u8, i8, u16, i16, u32, i32, f32);

impl<T: Wire, const N: usize> Wire for [T; N] {
    const SIZE: usize = T::SIZE * N;
    #[inline]
    fn read(b: &[u8], at: usize) -> Self {
        core::array::from_fn(|i| T::read(b, at + i * T::SIZE))
    }
    #[inline]
    fn write(self, b: &mut [u8], at: usize) {
        for (i, v) in self.into_iter().enumerate() {
            v.write(b, at + i * T::SIZE);
        }
    }
}

/// Reads a `T` at byte offset `at`.
#[inline]
pub(crate) fn get<T: Wire>(b: &[u8], at: usize) -> T {
    T::read(b, at)
}

/// Writes `v` at byte offset `at`.
#[inline]
pub(crate) fn put<T: Wire>(b: &mut [u8], at: usize, v: T) {
    v.write(b, at)
}
