//! A `CameraFrame` on the heap for tests, benchmarks and offline tools (the struct is ~2.7 MB:
//! never on the stack). The process itself writes into loaned shared-memory samples instead.

use std::alloc::{alloc_zeroed, handle_alloc_error, Layout};

use mfnp_shared::msg::CameraFrame;

/// A zeroed frame: header all zero, every plane zero.
pub fn zeroed_frame() -> Box<CameraFrame> {
    let layout = Layout::new::<CameraFrame>();
    // SAFETY: `CameraFrame` is `repr(C)` plain data (integers and floats), for which all-zero
    // bytes are a valid value; the pointer comes from the global allocator with the type's
    // layout, which is what `Box::from_raw` requires.
    unsafe {
        let p = alloc_zeroed(layout) as *mut CameraFrame;
        if p.is_null() {
            handle_alloc_error(layout);
        }
        Box::from_raw(p)
    }
}
