//! Publisher/subscriber pairs with their wake-up events, opened with the shared QoS.
//!
//! Large payloads are written in place in the loaned shared-memory sample
//! ([`Outlet::publish_in_place`]); nothing multi-megabyte is ever built on the stack.

use std::cell::Cell;
use std::fmt::Debug;
use std::time::{Duration, Instant};

use iceoryx2::port::listener::Listener;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::port::update_connections::UpdateConnections;
use iceoryx2::prelude::*;
use iceoryx2::sample::Sample;

use super::node::{IpcNode, RuntimeError};
use crate::services::PubSubSpec;

/// Marker for message types in which every bit pattern is a valid value (numbers and arrays of
/// numbers only). Only such types may be filled in place from a loaned, not yet initialised sample.
///
/// # Safety
/// Implementors must be `repr(C)` and consist solely of integers, floats and arrays/structs of them.
pub unsafe trait PlainData: Debug + ZeroCopySend + 'static {}

macro_rules! plain_data {
    ($($t:ty),* $(,)?) => { $(unsafe impl PlainData for $t {})* };
}
use crate::msg::*;
plain_data!(
    CameraFrame,
    LocalMap,
    FullMap,
    MapSummary,
    RobotState,
    NavGoal,
    NavCmd,
    PolicyEvent
);
plain_data!(u64, [u8; 8], [u8; 4096], [u8; 2_764_800], [u8; 5_529_600]);

/// How long port creation retries after `ExceedsMaxSupported*` (ports of a crashed process that
/// dead-node cleanup has not removed yet).
const PORT_RETRY: Duration = Duration::from_secs(2);

fn service_name(spec: &PubSubSpec) -> Result<ServiceName, RuntimeError> {
    ServiceName::new(spec.name).map_err(|e| RuntimeError::Service {
        service: spec.name,
        detail: format!("bad service name: {e:?}"),
    })
}

fn err(spec: &PubSubSpec, what: &str, e: impl Debug) -> RuntimeError {
    RuntimeError::Service {
        service: spec.name,
        detail: format!("{what}: {e:?}"),
    }
}

type PubSubFactory<T> =
    iceoryx2::service::port_factory::publish_subscribe::PortFactory<ipc::Service, T, ()>;
type EventFactory = iceoryx2::service::port_factory::event::PortFactory<ipc::Service>;

fn open_services<T: Debug + ZeroCopySend + 'static>(
    node: &IpcNode,
    spec: &PubSubSpec,
) -> Result<(PubSubFactory<T>, EventFactory), RuntimeError> {
    let name = service_name(spec)?;
    let pubsub = node
        .service_builder(&name)
        .publish_subscribe::<T>()
        .max_publishers(spec.max_publishers)
        .max_subscribers(spec.max_subscribers)
        .subscriber_max_buffer_size(spec.buffer)
        .subscriber_max_borrowed_samples(spec.borrowed)
        .history_size(spec.history)
        .enable_safe_overflow(true)
        .open_or_create()
        .map_err(|e| err(spec, "open publish-subscribe", e))?;
    let event = node
        .service_builder(&name)
        .event()
        .max_notifiers(spec.max_publishers + 2)
        .max_listeners(spec.max_subscribers + 2)
        .open_or_create()
        .map_err(|e| err(spec, "open event", e))?;
    Ok((pubsub, event))
}

/// Retries `make` while it fails, cleaning up dead nodes in between, up to [`PORT_RETRY`].
fn with_retry<P, E: Debug>(
    spec: &PubSubSpec,
    what: &str,
    cleanup: impl Fn(),
    mut make: impl FnMut() -> Result<P, E>,
) -> Result<P, RuntimeError> {
    let start = Instant::now();
    loop {
        match make() {
            Ok(p) => return Ok(p),
            Err(e) if start.elapsed() < PORT_RETRY => {
                tracing::debug!(service = spec.name, error = ?e, "{what} failed, retrying after cleanup");
                cleanup();
                std::thread::sleep(Duration::from_millis(20));
            }
            Err(e) => return Err(err(spec, what, e)),
        }
    }
}

/// Sending side of a service.
pub struct Outlet<T: PlainData> {
    publisher: Publisher<ipc::Service, T, ()>,
    notifier: Notifier<ipc::Service>,
    spec: PubSubSpec,
    pub sent: u64,
    pub failures: u64,
}

impl<T: PlainData> Outlet<T> {
    pub fn open(node: &IpcNode, spec: PubSubSpec) -> Result<Self, RuntimeError> {
        let (pubsub, event) = open_services::<T>(node, &spec)?;
        let publisher = with_retry(
            &spec,
            "create publisher",
            || {
                pubsub.try_cleanup_dead_nodes();
            },
            || {
                pubsub
                    .publisher_builder()
                    .max_loaned_samples(spec.loaned)
                    .create()
            },
        )?;
        let notifier = with_retry(
            &spec,
            "create notifier",
            || {
                event.try_cleanup_dead_nodes();
            },
            || event.notifier_builder().create(),
        )?;
        Ok(Self {
            publisher,
            notifier,
            spec,
            sent: 0,
            failures: 0,
        })
    }

    /// Loans a sample, lets `fill` write it in place, and if `fill` returns true sends it and
    /// wakes the receivers (false releases the loan unsent). `fill` sees whatever the chunk held
    /// before (an earlier message or zeros) and must write every field the receivers read.
    /// Returns whether a sample went out; loan and send failures are counted and logged.
    pub fn publish_in_place(&mut self, fill: impl FnOnce(&mut T) -> bool) -> bool {
        let mut sample = match self.publisher.loan_uninit() {
            Ok(s) => s,
            Err(e) => {
                self.failures += 1;
                tracing::warn!(service = self.spec.name, error = ?e, "loan failed");
                return false;
            }
        };
        // SAFETY: T is PlainData, so any bytes in the chunk form a valid T; shared memory chunks
        // are always backed by initialised pages (zero-filled on creation, or an earlier sample).
        let msg: &mut T = unsafe { &mut *sample.payload_mut().as_mut_ptr() };
        if !fill(msg) {
            return false;
        }
        // SAFETY: see above.
        let sample = unsafe { sample.assume_init() };
        self.finish_send(sample.send())
    }

    fn finish_send<E: Debug>(&mut self, res: Result<usize, E>) -> bool {
        match res {
            Ok(_) => {
                self.sent += 1;
                if let Err(e) = self.notifier.notify() {
                    tracing::debug!(service = self.spec.name, error = ?e, "notify failed");
                }
                true
            }
            Err(e) => {
                self.failures += 1;
                tracing::warn!(service = self.spec.name, error = ?e, "send failed");
                false
            }
        }
    }

    pub fn spec(&self) -> &PubSubSpec {
        &self.spec
    }

    /// Connects to subscribers that appeared since the last send (delivers history to them).
    pub fn update_connections(&self) {
        let _ = self.publisher.update_connections();
    }
}

impl<T: PlainData + Copy> Outlet<T> {
    /// Sends a small message by value (only for small types; large ones use `publish_in_place`).
    pub fn publish(&mut self, value: T) -> bool {
        const {
            assert!(
                std::mem::size_of::<T>() <= 64 * 1024,
                "use publish_in_place"
            )
        };
        let res = self.publisher.send_copy(value);
        self.finish_send(res)
    }
}

/// Receiving side of a service.
pub struct Inlet<T: PlainData> {
    subscriber: Subscriber<ipc::Service, T, ()>,
    listener: Listener<ipc::Service>,
    spec: PubSubSpec,
    // Cells, so that receiving needs only `&self` while a WaitSet guard borrows the listener.
    received: Cell<u64>,
    errors: Cell<u64>,
}

pub type Received<T> = Sample<ipc::Service, T, ()>;

impl<T: PlainData> Inlet<T> {
    pub fn open(node: &IpcNode, spec: PubSubSpec) -> Result<Self, RuntimeError> {
        let (pubsub, event) = open_services::<T>(node, &spec)?;
        let subscriber = with_retry(
            &spec,
            "create subscriber",
            || {
                pubsub.try_cleanup_dead_nodes();
            },
            || pubsub.subscriber_builder().create(),
        )?;
        let listener = with_retry(
            &spec,
            "create listener",
            || {
                event.try_cleanup_dead_nodes();
            },
            || event.listener_builder().create(),
        )?;
        Ok(Self {
            subscriber,
            listener,
            spec,
            received: Cell::new(0),
            errors: Cell::new(0),
        })
    }

    /// The next queued sample, oldest first.
    pub fn next(&self) -> Option<Received<T>> {
        match self.subscriber.receive() {
            Ok(Some(s)) => {
                self.received.set(self.received.get() + 1);
                Some(s)
            }
            Ok(None) => None,
            Err(e) => {
                self.errors.set(self.errors.get() + 1);
                tracing::warn!(service = self.spec.name, error = ?e, "receive failed");
                None
            }
        }
    }

    /// The newest queued sample; older ones are released unread.
    pub fn latest(&self) -> Option<Received<T>> {
        let mut last = self.next();
        // Release the held sample before the next receive: holding it and receiving another
        // would exceed the borrow limit.
        while last.is_some() && self.subscriber.has_samples().unwrap_or(false) {
            drop(last.take());
            last = self.next();
        }
        last
    }

    /// Replaces `held` with the newest sample if a newer one is queued. The held sample is
    /// released first, so that holding one never exhausts the borrow limit. Returns true if
    /// `held` changed.
    pub fn refresh(&self, held: &mut Option<Received<T>>) -> bool {
        if !self.subscriber.has_samples().unwrap_or(false) {
            return false;
        }
        *held = None;
        *held = self.latest();
        held.is_some()
    }

    /// The wake-up listener, for attaching to a WaitSet.
    pub fn listener(&self) -> &Listener<ipc::Service> {
        &self.listener
    }

    /// Consumes pending wake-ups; a fired listener must be drained or the WaitSet spins.
    pub fn drain_wakeups(&self) {
        let _ = self.listener.try_wait(|_| {});
    }

    /// Blocks up to `timeout` for a wake-up (for simple single-input loops and tests).
    pub fn wait(&self, timeout: Duration) {
        let _ = self.listener.timed_wait(|_| {}, timeout);
    }

    pub fn spec(&self) -> &PubSubSpec {
        &self.spec
    }

    pub fn received(&self) -> u64 {
        self.received.get()
    }

    pub fn errors(&self) -> u64 {
        self.errors.get()
    }
}
