//! Message types that cross iceoryx2 without copies or serialization.
//!
//! Every type is `#[repr(C)]`, holds only numbers and fixed arrays, and carries an explicit
//! `type_name` with a version suffix: iceoryx2 compares only name, size and alignment, so any
//! layout change must bump the `.vN`. Bounded lists inside messages are fixed arrays plus a count
//! (not `heapless`, whose layout is not `repr(C)` and so cannot be shared with other languages).
//! `docs/contract.md` lists every field with its offset; `tests/contract_layout.rs` checks it.

mod camera_frame;
mod events;
pub mod layout;
mod map;
mod nav;
mod robot_state;
mod types;

pub use camera_frame::*;
pub use events::*;
pub use map::*;
pub use nav::*;
pub use robot_state::*;
pub use types::*;
