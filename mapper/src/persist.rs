//! Floor maps that survive a mapper restart: a snapshot of every floor written atomically to a
//! file, restored when the mapper comes back for the same episode. The floor maps themselves are
//! persisted (not rebuilt): frames seen before the crash are gone by the time it restarts.
//!
//! Format (little-endian): magic, version, episode id, origin, current floor, floor count, then
//! per floor its scalars and each channel plane as the bounding box of its non-zero cells plus
//! the bytes inside it (most planes are empty or small, so a 960x960x24 floor of 22 MB is a few
//! hundred kB on disk). Derived state that is cheap to lose (the floor tracker's hysteresis, the
//! explored-growth window) starts afresh.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::floor::FloorMap;
use crate::mapper::Mapper;
use crate::project::CellBox;
use crate::stairs::StairRegion;

const MAGIC: &[u8; 8] = b"MFNPMAP\0";
const VERSION: u32 = 2;

/// Where the snapshot of a graph's mapper lives.
pub fn snapshot_path(dir: &Path) -> PathBuf {
    dir.join("floors.snapshot")
}

struct Writer(Vec<u8>);

impl Writer {
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn f32(&mut self, v: f32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn cell_box(&mut self, b: &CellBox) {
        for v in [b.r0, b.r1, b.c0, b.c1] {
            self.u32(v);
        }
    }
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.b.len());
        let end = end.ok_or_else(|| format!("snapshot truncated at byte {}", self.at))?;
        let s = &self.b[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn u32(&mut self) -> Result<u32, String> {
        let s = self.take(4)?;
        Ok(u32::from_le_bytes([s[0], s[1], s[2], s[3]]))
    }
    fn f32(&mut self) -> Result<f32, String> {
        Ok(f32::from_bits(self.u32()?))
    }
    fn cell_box(&mut self) -> Result<CellBox, String> {
        Ok(CellBox {
            r0: self.u32()?,
            r1: self.u32()?,
            c0: self.u32()?,
            c1: self.u32()?,
        })
    }
}

/// Bounding box (r0, r1, c0, c1 inclusive) of the non-zero cells of an `n x n` plane.
fn nonzero_box(plane: &[u8], n: usize) -> Option<(usize, usize, usize, usize)> {
    let mut b: Option<(usize, usize, usize, usize)> = None;
    for (r, row) in plane.chunks_exact(n).enumerate() {
        let Some(first) = row.iter().position(|&v| v != 0) else {
            continue;
        };
        let last = row.iter().rposition(|&v| v != 0).unwrap_or(first);
        b = Some(match b {
            None => (r, r, first, last),
            Some((r0, _, c0, c1)) => (r0, r, c0.min(first), c1.max(last)),
        });
    }
    b
}

/// The snapshot bytes of `mapper` for `episode`.
pub fn encode(mapper: &Mapper, episode: u32) -> Vec<u8> {
    let mut w = Writer(Vec::with_capacity(1 << 20));
    w.0.extend_from_slice(MAGIC);
    w.u32(VERSION);
    w.u32(episode);
    let origin = mapper.origin();
    w.u32(u32::from(origin.is_some()));
    let (ox, oy) = origin.unwrap_or_default();
    w.f32(ox);
    w.f32(oy);
    w.u32(mapper.current_floor().unwrap_or(0) as u32);
    let floors = mapper.floors();
    w.u32(floors.len() as u32);
    for f in floors {
        w.u32(f.id as u32);
        w.f32(f.height_m);
        w.u32(u32::from(f.provisional));
        w.u32(f.n as u32);
        w.u32(f.channels as u32);
        w.u32(f.window_rc.0 as u32);
        w.u32(f.window_rc.1 as u32);
        w.u32(f.explored_cells);
        w.u32(f.evidence_cells.len() as u32);
        for &e in &f.evidence_cells {
            w.u32(e);
        }
        w.cell_box(&f.stairs_box);
        match &f.stairs_region {
            Some(s) => {
                w.u32(1);
                w.u32(s.cells);
                w.f32(s.centroid_rc.0);
                w.f32(s.centroid_rc.1);
                w.cell_box(&s.bbox);
            }
            None => w.u32(0),
        }
        let n = f.n;
        for ch in 0..f.channels {
            let plane = f.plane(ch);
            match nonzero_box(plane, n) {
                None => w.u32(0),
                Some((r0, r1, c0, c1)) => {
                    w.u32(1);
                    for v in [r0, r1, c0, c1] {
                        w.u32(v as u32);
                    }
                    for row in plane.chunks_exact(n).take(r1 + 1).skip(r0) {
                        w.0.extend_from_slice(&row[c0..=c1]);
                    }
                }
            }
        }
    }
    w.0
}

/// What a snapshot holds, checked against the mapper's parameters.
pub struct Restored {
    pub episode: u32,
    pub origin: Option<(f32, f32)>,
    pub current: usize,
    pub floors: Vec<FloorMap>,
}

/// Parses a snapshot made with the same map geometry (`n` cells a side, `channels` planes,
/// `window` cells of local window); anything else is an error, never a panic.
pub fn decode(bytes: &[u8], n: usize, channels: usize, window: usize) -> Result<Restored, String> {
    let mut r = Reader { b: bytes, at: 0 };
    if r.take(MAGIC.len())? != MAGIC {
        return Err("not a mapper snapshot (bad magic)".into());
    }
    let version = r.u32()?;
    if version != VERSION {
        return Err(format!("snapshot version {version}, expected {VERSION}"));
    }
    let episode = r.u32()?;
    let has_origin = r.u32()? != 0;
    let (ox, oy) = (r.f32()?, r.f32()?);
    let current = r.u32()? as usize;
    let count = r.u32()? as usize;
    if count > 64 {
        return Err(format!("snapshot claims {count} floors"));
    }
    let mut floors = Vec::with_capacity(count);
    for _ in 0..count {
        let id = r.u32()? as usize;
        let height = r.f32()?;
        let provisional = r.u32()? != 0;
        let (fn_, fch) = (r.u32()? as usize, r.u32()? as usize);
        if fn_ != n || fch != channels {
            return Err(format!(
                "snapshot floor is {fn_}x{fn_}x{fch}, the mapper is {n}x{n}x{channels}"
            ));
        }
        let mut f = FloorMap::new(id, height, n, channels, window);
        f.provisional = provisional;
        f.window_rc = (r.u32()? as usize, r.u32()? as usize);
        if f.window_rc.0 + window > n || f.window_rc.1 + window > n {
            return Err("snapshot window offset outside the map".into());
        }
        f.explored_cells = r.u32()?;
        let ev = r.u32()? as usize;
        if ev != f.evidence_cells.len() {
            return Err(format!("snapshot has {ev} evidence counters"));
        }
        for e in f.evidence_cells.iter_mut() {
            *e = r.u32()?;
        }
        f.stairs_box = r.cell_box()?;
        f.stairs_region = match r.u32()? {
            0 => None,
            _ => Some(StairRegion {
                cells: r.u32()?,
                centroid_rc: (r.f32()?, r.f32()?),
                bbox: r.cell_box()?,
            }),
        };
        for ch in 0..channels {
            if r.u32()? == 0 {
                continue;
            }
            let (r0, r1, c0, c1) = (
                r.u32()? as usize,
                r.u32()? as usize,
                r.u32()? as usize,
                r.u32()? as usize,
            );
            if r0 > r1 || c0 > c1 || r1 >= n || c1 >= n {
                return Err(format!("snapshot plane {ch} box out of range"));
            }
            let w = c1 - c0 + 1;
            let plane = &mut f.data[ch * n * n..(ch + 1) * n * n];
            for row in r0..=r1 {
                let src = r.take(w)?;
                plane[row * n + c0..row * n + c0 + w].copy_from_slice(src);
            }
        }
        floors.push(f);
    }
    if !floors.is_empty() && current >= floors.len() {
        return Err(format!(
            "snapshot current floor {current} of {}",
            floors.len()
        ));
    }
    if r.at != bytes.len() {
        return Err(format!("{} trailing bytes in snapshot", bytes.len() - r.at));
    }
    Ok(Restored {
        episode,
        origin: has_origin.then_some((ox, oy)),
        current,
        floors,
    })
}

/// Writes the snapshot atomically (temporary file, fsync, rename), so a crash mid-write leaves
/// the previous snapshot intact.
pub fn save(dir: &Path, mapper: &Mapper, episode: u32) -> std::io::Result<usize> {
    write_atomically(dir, &encode(mapper, episode))
}

fn write_atomically(dir: &Path, bytes: &[u8]) -> std::io::Result<usize> {
    std::fs::create_dir_all(dir)?;
    let path = snapshot_path(dir);
    let tmp = path.with_extension("tmp");
    let mut f = std::fs::File::create(&tmp)?;
    f.write_all(bytes)?;
    f.sync_data()?;
    std::fs::rename(&tmp, &path)?;
    Ok(bytes.len())
}

/// Writes snapshots on a thread of its own: the file write and the fsync stay off the map
/// update loop, which only encodes (a scan of the floors).
struct SnapshotWriter {
    tx: Option<std::sync::mpsc::SyncSender<Vec<u8>>>,
    thread: Option<std::thread::JoinHandle<u64>>,
}

impl SnapshotWriter {
    fn spawn(dir: PathBuf) -> Self {
        let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<u8>>(1);
        let thread = std::thread::Builder::new()
            .name("floor-snapshot".into())
            .spawn(move || {
                let mut errors = 0u64;
                for bytes in rx {
                    if let Err(e) = write_atomically(&dir, &bytes) {
                        errors += 1;
                        tracing::warn!(dir = %dir.display(), error = %e, errors, "floor snapshot not written");
                    }
                }
                errors
            })
            .ok();
        Self {
            tx: thread.is_some().then_some(tx),
            thread,
        }
    }

    /// Hands the bytes over; false when the previous snapshot is still being written.
    fn offer(&self, bytes: Vec<u8>) -> bool {
        self.tx
            .as_ref()
            .is_some_and(|tx| tx.try_send(bytes).is_ok())
    }

    /// Waits for the last write; the number of failed writes.
    fn finish(&mut self, last: Option<Vec<u8>>) -> u64 {
        if let (Some(tx), Some(bytes)) = (&self.tx, last) {
            let _ = tx.send(bytes);
        }
        self.tx = None;
        self.thread.take().and_then(|t| t.join().ok()).unwrap_or(1)
    }
}

/// The mapper process's use of snapshots: restore once for the episode it was taken in, save
/// at most every `every_ns` while the map changes, and at exit.
pub struct Persistence {
    writer: Option<SnapshotWriter>,
    every_ns: u64,
    last_save_ns: u64,
    dirty: bool,
    pending: Option<Restored>,
    /// Snapshots handed to the writer, and those skipped because it was still busy.
    pub saves: u64,
    pub busy_skips: u64,
}

impl Persistence {
    /// Reads the snapshot in `dir` if there is one. A snapshot that does not parse is logged and
    /// set aside (renamed `.bad`), never fatal: the mapper then starts with empty floors.
    pub fn open(dir: &str, every_ms: u64, n: usize, channels: usize, window: usize) -> Self {
        let dir = (!dir.is_empty()).then(|| PathBuf::from(dir));
        let pending = dir.as_ref().and_then(|d| {
            let path = snapshot_path(d);
            let bytes = std::fs::read(&path).ok()?;
            match decode(&bytes, n, channels, window) {
                Ok(r) => Some(r),
                Err(e) => {
                    tracing::error!(path = %path.display(), error = %e, "floor snapshot unreadable; set aside, starting empty");
                    let _ = std::fs::rename(&path, path.with_extension("bad"));
                    None
                }
            }
        });
        Self {
            writer: dir.map(SnapshotWriter::spawn),
            every_ns: every_ms * 1_000_000,
            last_save_ns: 0,
            dirty: false,
            pending,
            saves: 0,
            busy_skips: 0,
        }
    }

    /// A fresh mapper for `episode`: gets the snapshot's floors if it was taken in that episode.
    pub fn on_new_mapper(&mut self, mapper: &mut Mapper, episode: u32) {
        let Some(r) = self.pending.take() else {
            return;
        };
        if r.episode == episode {
            tracing::info!(
                episode,
                floors = r.floors.len(),
                "floor maps restored from the snapshot of the previous mapper"
            );
            mapper.restore(r);
        } else {
            tracing::info!(
                snapshot_episode = r.episode,
                episode,
                "snapshot is of another episode; not restored"
            );
        }
    }

    pub fn after_update(&mut self, now_ns: u64, mapper: &Mapper, episode: u32) {
        self.dirty = true;
        let Some(w) = &self.writer else { return };
        if now_ns.saturating_sub(self.last_save_ns) < self.every_ns {
            return;
        }
        self.last_save_ns = now_ns;
        if w.offer(encode(mapper, episode)) {
            self.saves += 1;
            self.dirty = false;
        } else {
            self.busy_skips += 1;
        }
    }

    /// The final snapshot, written before returning; the number of writes that failed.
    pub fn finish(&mut self, mapper: &Mapper, episode: u32) -> u64 {
        let Some(w) = self.writer.as_mut() else {
            return 0;
        };
        let last = self.dirty.then(|| encode(mapper, episode));
        self.saves += u64::from(last.is_some());
        self.dirty = false;
        w.finish(last)
    }
}
