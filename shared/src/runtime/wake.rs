//! Sleeping until a deadline or a wake-up of one inlet, whichever comes first, with timer
//! precision. A listener's own timed wait (`Inlet::wait`) blocks in `recv` with `SO_RCVTIMEO`,
//! which the kernel rounds to scheduler ticks (several ms late) and which blocks without limit
//! for a timeout below 1 us; a WaitSet sleeps in `select(2)`, which keeps microseconds.

use std::time::Duration;

use iceoryx2::prelude::*;
use iceoryx2::waitset::WaitSetGuard;

use super::node::RuntimeError;
use super::ports::{Inlet, PlainData};

/// A WaitSet for one inlet's wake-ups.
pub struct Waker {
    ws: WaitSet<ipc::Service>,
}

/// A [`Waker`] attached to an inlet.
pub struct InletWaker<'a, T: PlainData> {
    ws: &'a WaitSet<ipc::Service>,
    inlet: &'a Inlet<T>,
    _guard: WaitSetGuard<'a, 'a, ipc::Service>,
}

impl Waker {
    pub fn new() -> Result<Self, RuntimeError> {
        let ws = WaitSetBuilder::new()
            .signal_handling_mode(SignalHandlingMode::Disabled)
            .create::<ipc::Service>()
            .map_err(|e| RuntimeError::Service {
                service: "waitset",
                detail: format!("create: {e:?}"),
            })?;
        Ok(Self { ws })
    }

    pub fn attach<'a, T: PlainData>(
        &'a self,
        inlet: &'a Inlet<T>,
    ) -> Result<InletWaker<'a, T>, RuntimeError> {
        let guard =
            self.ws
                .attach_notification(inlet.listener())
                .map_err(|e| RuntimeError::Service {
                    service: inlet.spec().name,
                    detail: format!("attach to a WaitSet: {e:?}"),
                })?;
        Ok(InletWaker {
            ws: &self.ws,
            inlet,
            _guard: guard,
        })
    }
}

impl<T: PlainData> InletWaker<'_, T> {
    /// Returns after `timeout` or as soon as the inlet is notified (pending notifications are
    /// consumed). A signal also ends the wait.
    pub fn wait(&self, timeout: Duration) {
        if !timeout.is_zero() {
            let _ = self
                .ws
                .wait_and_process_once_with_timeout(|_| CallbackProgression::Stop, timeout);
        }
        self.inlet.drain_wakeups();
    }
}
