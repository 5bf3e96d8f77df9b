//! CLOCK_MONOTONIC in nanoseconds: one clock that every process on the machine shares, so stamps
//! such as a command's valid-until can be compared across processes. Algorithms take time as an
//! argument; only the process loops call this.

pub fn now_ns() -> u64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes into the timespec we own; CLOCK_MONOTONIC always exists.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

pub const fn ms_to_ns(ms: u64) -> u64 {
    ms * 1_000_000
}
