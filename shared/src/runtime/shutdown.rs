//! SIGTERM / SIGINT turn into a flag that the main loops poll; nothing is done in the handler.

use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);
static SIGNAL: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(sig: libc::c_int) {
    SIGNAL.store(sig, Ordering::SeqCst);
    REQUESTED.store(true, Ordering::SeqCst);
}

/// A handle to the process-wide shutdown flag.
#[derive(Clone, Copy, Debug, Default)]
pub struct Shutdown;

impl Shutdown {
    /// Installs the SIGTERM/SIGINT handlers (idempotent).
    pub fn install() -> Self {
        // SAFETY: the handler only stores into atomics, which is async-signal-safe.
        unsafe {
            libc::signal(libc::SIGTERM, on_signal as *const () as libc::sighandler_t);
            libc::signal(libc::SIGINT, on_signal as *const () as libc::sighandler_t);
        }
        Shutdown
    }

    pub fn requested(&self) -> bool {
        REQUESTED.load(Ordering::Relaxed)
    }

    /// Lets a process end itself through the same path as a signal (e.g. end of an episode set).
    pub fn request(&self) {
        REQUESTED.store(true, Ordering::SeqCst);
    }

    /// The signal that asked for shutdown, 0 if none.
    pub fn signal(&self) -> i32 {
        SIGNAL.load(Ordering::Relaxed)
    }
}
