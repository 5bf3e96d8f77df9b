//! The recorder process: subscribes to every service, copies each received message out of shared
//! memory at once (so it never holds a sample a publisher might want back) and hands it to a
//! writer thread that encodes and writes the MCAP file. It never publishes and never blocks a
//! publisher: the services use safe overflow, so a recorder that falls behind loses messages
//! (counted from gaps in each service's `seq`) instead of slowing the graph. If the writer falls
//! behind by more than `record.queue_mb`, messages are dropped and counted too.
//!
//! Maps (5-22 MB each) are written at `record.map_hz`; the newest map of each kind is always
//! written when the recording ends. On SIGINT/SIGTERM the writer finishes the file (summary,
//! footer), so a stopped recording is a complete, indexed MCAP.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Duration;

use crossbeam_channel::{Receiver, Sender};
use iceoryx2::prelude::*;

use mfnp_shared::config::Config;
use mfnp_shared::msg::{
    CameraFrame, FullMap, LocalMap, MapSummary, NavCmd, NavGoal, PolicyEvent, RobotState,
};
use mfnp_shared::runtime::{create_node, now_ns, Inlet, PlainData, Shutdown, Systemd};

use crate::raw::{self, Kind};
use crate::recording::{Recording, WriteError};

/// One message on its way to the writer thread.
struct Item {
    kind: Kind,
    log_ns: u64,
    data: Vec<u8>,
}

/// Per-service counts.
#[derive(Debug, Default, Clone, Copy)]
pub struct Counts {
    pub received: u64,
    pub queued: u64,
    /// Messages the publisher sent that this recorder never saw (gaps in `seq`).
    pub missed: u64,
    /// Dropped because the writer thread was behind.
    pub dropped: u64,
    last_seq: u64,
}

impl Counts {
    fn saw(&mut self, seq: u64) {
        self.received += 1;
        if self.last_seq != 0 && seq > self.last_seq + 1 {
            self.missed += seq - self.last_seq - 1;
        }
        // A smaller seq is a restarted publisher (or a second one): start counting again.
        self.last_seq = seq;
    }
}

/// The output path: `record.path`, or `mfnp-<UTC time>.mcap` when empty.
pub fn output_path(cfg: &Config) -> PathBuf {
    if !cfg.record.path.is_empty() {
        return PathBuf::from(&cfg.record.path);
    }
    PathBuf::from(format!("mfnp-{}.mcap", utc_stamp()))
}

/// `YYYYMMDDTHHMMSSZ` of the current wall-clock time.
fn utc_stamp() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    // Civil date from days since 1970-01-01 (proleptic Gregorian).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}{m:02}{d:02}T{:02}{:02}{:02}Z",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

/// The writer side: owns the file; returns the summary when the channel closes.
fn writer_thread(
    mut rec: Recording,
    rx: Receiver<Item>,
    pool: Sender<Vec<u8>>,
    queued_bytes: Arc<AtomicUsize>,
) -> Result<(Recording, u64), String> {
    // A frame-sized scratch buffer on the heap (2.7 MB must never be on a stack).
    let mut scratch: Box<CameraFrame> = zeroed_box();
    let mut last_flush = now_ns();
    let mut errors = 0u64;
    for item in rx {
        queued_bytes.fetch_sub(item.data.len(), Ordering::Relaxed);
        match rec.write(item.kind, item.log_ns, &item.data, &mut scratch) {
            Ok(()) => {}
            Err(WriteError::Fatal(e)) => return Err(e),
            Err(WriteError::BadMessage(e)) => {
                errors += 1;
                tracing::warn!(kind = ?item.kind, error = %e, "message not recorded");
            }
        }
        let _ = pool.try_send(item.data);
        let now = now_ns();
        if now.saturating_sub(last_flush) > 1_000_000_000 {
            rec.flush()?;
            last_flush = now;
        }
    }
    Ok((rec, errors))
}

/// A zero-filled heap allocation of a plain-data message.
pub(crate) fn zeroed_box<T: PlainData>() -> Box<T> {
    let layout = std::alloc::Layout::new::<T>();
    // SAFETY: PlainData types are valid when all-zero; the layout is T's (non-zero size).
    unsafe {
        let p = std::alloc::alloc_zeroed(layout) as *mut T;
        if p.is_null() {
            std::alloc::handle_alloc_error(layout);
        }
        Box::from_raw(p)
    }
}

struct Queue {
    tx: Option<Sender<Item>>,
    pool: Receiver<Vec<u8>>,
    queued_bytes: Arc<AtomicUsize>,
    limit: usize,
}

impl Queue {
    fn buffer(&self) -> Vec<u8> {
        let mut b = self.pool.try_recv().unwrap_or_default();
        b.clear();
        b
    }

    /// Hands `data` to the writer unless it is too far behind; false if dropped.
    fn push(&self, kind: Kind, log_ns: u64, data: Vec<u8>) -> bool {
        let n = data.len();
        if self.queued_bytes.load(Ordering::Relaxed) + n > self.limit {
            return false;
        }
        let Some(tx) = &self.tx else { return false };
        self.queued_bytes.fetch_add(n, Ordering::Relaxed);
        if tx.send(Item { kind, log_ns, data }).is_err() {
            self.queued_bytes.fetch_sub(n, Ordering::Relaxed);
            return false;
        }
        true
    }
}

/// A map kept back by the rate limit, written if it is the newest when the recording ends.
struct HeldMap {
    data: Vec<u8>,
    log_ns: u64,
    pending: bool,
    last_written_ns: Option<u64>,
}

impl HeldMap {
    fn new() -> Self {
        Self {
            data: Vec::new(),
            log_ns: 0,
            pending: false,
            last_written_ns: None,
        }
    }
}

pub struct Ports {
    frames: Inlet<CameraFrame>,
    local: Inlet<LocalMap>,
    full: Inlet<FullMap>,
    summary: Inlet<MapSummary>,
    state: Inlet<RobotState>,
    goal: Inlet<NavGoal>,
    cmd: Inlet<NavCmd>,
    events: Inlet<PolicyEvent>,
}

fn open_ports(node: &mfnp_shared::runtime::IpcNode) -> Result<Ports, String> {
    let e = |e: mfnp_shared::runtime::RuntimeError| e.to_string();
    Ok(Ports {
        frames: Inlet::open(node, Kind::Frame.spec()).map_err(e)?,
        local: Inlet::open(node, Kind::LocalMap.spec()).map_err(e)?,
        full: Inlet::open(node, Kind::FullMap.spec()).map_err(e)?,
        summary: Inlet::open(node, Kind::Summary.spec()).map_err(e)?,
        state: Inlet::open(node, Kind::RobotState.spec()).map_err(e)?,
        goal: Inlet::open(node, Kind::Goal.spec()).map_err(e)?,
        cmd: Inlet::open(node, Kind::Cmd.spec()).map_err(e)?,
        events: Inlet::open(node, Kind::Event.spec()).map_err(e)?,
    })
}

/// What a finished recording holds, for the log and for `mfnp record`.
#[derive(Debug, Clone)]
pub struct Report {
    pub path: PathBuf,
    pub messages: u64,
    pub bytes: u64,
    pub seconds: f64,
    pub counts: BTreeMap<Kind, Counts>,
}

pub fn run(cfg: &Config, shutdown: Shutdown) -> Result<Report, String> {
    let path = output_path(cfg);
    run_to(cfg, &path, shutdown)
}

/// Records until shutdown into `path`.
pub fn run_to(cfg: &Config, path: &Path, shutdown: Shutdown) -> Result<Report, String> {
    let node = create_node(&cfg.graph, "recorder").map_err(|e| e.to_string())?;
    let ports = open_ports(&node)?;
    let waitset = WaitSetBuilder::new()
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<ipc::Service>()
        .map_err(|e| format!("waitset: {e:?}"))?;
    let listeners = [
        ports.frames.listener(),
        ports.local.listener(),
        ports.full.listener(),
        ports.summary.listener(),
        ports.state.listener(),
        ports.goal.listener(),
        ports.cmd.listener(),
        ports.events.listener(),
    ];
    let mut guards = Vec::new();
    for l in listeners {
        guards.push(
            waitset
                .attach_notification(l)
                .map_err(|e| format!("waitset attach: {e:?}"))?,
        );
    }
    // The file appears only now, with every subscriber in place: a launcher or test that waits
    // for it knows that no frame sent from here on is missed.
    let meta = BTreeMap::from([
        ("prefix".to_string(), cfg.graph.prefix.clone()),
        ("mode".to_string(), format!("{:?}", cfg.graph.mode)),
        ("source".to_string(), format!("{:?}", cfg.perception.source)),
        ("config".to_string(), cfg.to_toml()),
    ]);
    let rec = Recording::create(path, &cfg.record, meta)?;
    let (tx, rx) = crossbeam_channel::unbounded::<Item>();
    let (pool_tx, pool_rx) = crossbeam_channel::bounded::<Vec<u8>>(16);
    let queued_bytes = Arc::new(AtomicUsize::new(0));
    let qb = queued_bytes.clone();
    let writer = std::thread::Builder::new()
        .name("mcap-writer".into())
        .spawn(move || writer_thread(rec, rx, pool_tx, qb))
        .map_err(|e| format!("writer thread: {e}"))?;
    let mut q = Queue {
        tx: Some(tx),
        pool: pool_rx,
        queued_bytes,
        limit: cfg.record.queue_mb as usize * (1 << 20),
    };
    let map_period_ns = if cfg.record.map_hz > 0.0 {
        (1e9 / cfg.record.map_hz as f64) as u64
    } else {
        0
    };
    let mut counts: BTreeMap<Kind, Counts> =
        Kind::ALL.iter().map(|&k| (k, Counts::default())).collect();
    let mut held = (HeldMap::new(), HeldMap::new());
    let mut systemd = Systemd::from_env();
    systemd.ready();
    tracing::info!(path = %path.display(), raw = cfg.record.raw, image_hz = cfg.record.image_hz,
        map_hz = cfg.record.map_hz, "recording");
    let t0 = now_ns();
    let mut writer_failed = false;
    while !shutdown.requested() {
        let _ = waitset.wait_and_process_once_with_timeout(
            |_| CallbackProgression::Continue,
            Duration::from_millis(50),
        );
        let now = now_ns();
        systemd.pet(now);
        for l in listeners {
            let _ = l.try_wait(|_| {});
        }
        drain(&ports, &q, &mut counts, &mut held, map_period_ns);
        if writer.is_finished() {
            writer_failed = true;
            break;
        }
    }
    // What came in since the last pass, then the newest maps, so that a recording always ends
    // with the final map.
    drain(&ports, &q, &mut counts, &mut held, map_period_ns);
    take_map(
        &mut held.0,
        Kind::LocalMap,
        map_period_ns,
        &q,
        &mut counts,
        true,
    );
    take_map(
        &mut held.1,
        Kind::FullMap,
        map_period_ns,
        &q,
        &mut counts,
        true,
    );
    systemd.stopping();
    q.tx = None;
    let (rec, errors) = writer
        .join()
        .map_err(|_| "the writer thread panicked".to_string())??;
    if writer_failed {
        return Err("the writer thread stopped early".into());
    }
    let messages = rec.messages;
    let summary = rec.finish()?;
    let bytes = std::fs::metadata(path).map_or(0, |m| m.len());
    let seconds = (now_ns() - t0) as f64 / 1e9;
    for (k, c) in &counts {
        if c.received > 0 {
            tracing::info!(kind = ?k, received = c.received, written = c.queued, missed = c.missed,
                dropped = c.dropped, "recorded");
        }
    }
    tracing::info!(path = %path.display(), messages, errors,
        chunks = summary.chunk_indexes.len(), mb = bytes as f64 / 1e6, seconds,
        "recording finished");
    Ok(Report {
        path: path.to_path_buf(),
        messages,
        bytes,
        seconds,
        counts,
    })
}

/// Takes everything queued on every service.
fn drain(
    ports: &Ports,
    q: &Queue,
    counts: &mut BTreeMap<Kind, Counts>,
    held: &mut (HeldMap, HeldMap),
    map_period_ns: u64,
) {
    // Small messages first: they come fast and have short queues.
    drain_small(&ports.state, Kind::RobotState, q, counts, |m| m.seq);
    drain_small(&ports.cmd, Kind::Cmd, q, counts, |m| m.seq);
    drain_small(&ports.goal, Kind::Goal, q, counts, |m| m.seq);
    drain_small(&ports.events, Kind::Event, q, counts, |m| m.seq);
    drain_small(&ports.summary, Kind::Summary, q, counts, |m| m.seq);
    while let Some(f) = ports.frames.next() {
        let c = counts.get_mut(&Kind::Frame).expect("all kinds");
        c.saw(f.header.seq);
        let mut buf = q.buffer();
        raw::encode_frame(&f, &mut buf);
        drop(f);
        if q.push(Kind::Frame, now_ns(), buf) {
            c.queued += 1;
        } else {
            c.dropped += 1;
        }
    }
    while let Some(m) = ports.local.next() {
        counts
            .get_mut(&Kind::LocalMap)
            .expect("all kinds")
            .saw(m.header.seq);
        held.0.data.clear();
        raw::encode_local_map(&m, &mut held.0.data);
        drop(m);
        take_map(&mut held.0, Kind::LocalMap, map_period_ns, q, counts, false);
    }
    while let Some(m) = ports.full.next() {
        counts
            .get_mut(&Kind::FullMap)
            .expect("all kinds")
            .saw(m.header.seq);
        held.1.data.clear();
        raw::encode_full_map(&m, &mut held.1.data);
        drop(m);
        take_map(&mut held.1, Kind::FullMap, map_period_ns, q, counts, false);
    }
}

fn drain_small<T: PlainData + Copy>(
    inlet: &Inlet<T>,
    kind: Kind,
    q: &Queue,
    counts: &mut BTreeMap<Kind, Counts>,
    seq: impl Fn(&T) -> u64,
) {
    let c = counts.get_mut(&kind).expect("all kinds");
    while let Some(s) = inlet.next() {
        let v: T = *s;
        drop(s);
        c.saw(seq(&v));
        let mut buf = q.buffer();
        buf.extend_from_slice(raw::bytes_of(&v));
        if q.push(kind, now_ns(), buf) {
            c.queued += 1;
        } else {
            c.dropped += 1;
        }
    }
}

/// Writes the held map if its period has passed (or `last` and it was not written yet).
fn take_map(
    held: &mut HeldMap,
    kind: Kind,
    period_ns: u64,
    q: &Queue,
    counts: &mut BTreeMap<Kind, Counts>,
    last: bool,
) {
    let now = now_ns();
    if !last {
        held.pending = true;
        held.log_ns = now;
    }
    let due = held
        .last_written_ns
        .is_none_or(|t| now.saturating_sub(t) >= period_ns);
    if !held.pending || !(due || last) {
        return;
    }
    let c = counts.get_mut(&kind).expect("all kinds");
    let mut buf = q.buffer();
    buf.extend_from_slice(&held.data);
    if q.push(kind, held.log_ns, buf) {
        c.queued += 1;
        held.pending = false;
        held.last_written_ns = Some(now);
    } else {
        c.dropped += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missed_messages_are_counted_from_seq_gaps() {
        let mut c = Counts::default();
        for s in [1, 2, 5, 6, 1, 2] {
            c.saw(s);
        }
        assert_eq!((c.received, c.missed), (6, 2));
    }

    #[test]
    fn utc_stamp_has_the_expected_shape() {
        let s = utc_stamp();
        assert_eq!(s.len(), 16, "{s}");
        assert!(s.starts_with("20") && s.ends_with('Z') && s.as_bytes()[8] == b'T');
    }
}
