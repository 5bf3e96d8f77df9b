//! The real-time loop's re-plan thread. A re-plan (inflation, marks, one to three fast-marching
//! solves) takes 3-30 ms at 480x480, longer than the 20 ms control period at its worst; on this
//! thread it no longer holds up the tick, which pursues the field in hand until the new one is
//! installed (`control_loop`). The map is copied out of shared memory for the job (about 1 MB
//! at 480x480, far under a millisecond), and fields travel back and forth so no buffer is
//! allocated per job.

use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender, TryRecvError};
use std::thread::JoinHandle;
use std::time::Duration;

use crate::field::{FieldGeometry, Marks, PlannedField};
use crate::navigate::{GoalSpec, MapView, NavParams};

/// What a job was built for, carried through unchanged for the control loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct JobTag {
    /// The goal alone: its epoch (which the decider bumps when the goal moves) times 256
    /// plus its kind.
    pub goal: u64,
    pub episode: u32,
    pub floor: i32,
    /// The navigator's collision marks version the job was given.
    pub marks_version: u64,
    /// The map's sequence number and stamps, for the profile's frame-to-command spans.
    pub map_seq: u64,
    pub frame_stamp_ns: u64,
    pub frame_received_ns: u64,
}

impl JobTag {
    pub fn goal_of(epoch: u32, kind: u8) -> u64 {
        (u64::from(epoch) << 8) | u64::from(kind)
    }

    pub fn goal_kind(&self) -> u8 {
        (self.goal & 0xff) as u8
    }

    /// The decider's goal epoch.
    pub fn epoch(&self) -> u64 {
        self.goal >> 8
    }

    /// Whether this tag's goal is the one the decider set right after `earlier`'s, of the same
    /// kind (the next point along a flight).
    pub fn follows(&self, earlier: &JobTag) -> bool {
        self.goal_kind() == earlier.goal_kind() && self.epoch() == earlier.epoch() + 1
    }

    /// The navigator's field key: which map and which goal the field is for.
    pub fn key(&self) -> u64 {
        self.map_seq ^ (self.epoch() << 40) ^ (u64::from(self.goal_kind()) << 56)
    }
}

/// A map window copied out of shared memory.
#[derive(Debug, Default)]
struct OwnedMap {
    obstacle: Vec<u8>,
    avoid: Option<Vec<u8>>,
    explored: Option<Vec<u8>>,
    object_frames: Option<Vec<u8>>,
    geometry: FieldGeometry,
}

fn copy_channel(dst: &mut Option<Vec<u8>>, src: Option<&[u8]>) {
    match src {
        Some(s) => {
            let v = dst.get_or_insert_with(Vec::new);
            v.clear();
            v.extend_from_slice(s);
        }
        None => *dst = None,
    }
}

impl OwnedMap {
    fn copy_from(&mut self, map: &MapView) {
        self.obstacle.clear();
        self.obstacle.extend_from_slice(map.obstacle);
        copy_channel(&mut self.avoid, map.avoid);
        copy_channel(&mut self.explored, map.explored);
        copy_channel(&mut self.object_frames, map.object_frames);
        self.geometry = FieldGeometry::of(map);
    }

    fn view(&self) -> MapView<'_> {
        let g = self.geometry;
        MapView {
            obstacle: &self.obstacle,
            avoid: self.avoid.as_deref(),
            explored: self.explored.as_deref(),
            object_frames: self.object_frames.as_deref(),
            rows: g.rows,
            cols: g.cols,
            origin_x: g.origin_x,
            origin_y: g.origin_y,
            resolution_m: g.resolution_m,
            floor: g.floor,
        }
    }
}

struct Job {
    tag: JobTag,
    goal: GoalSpec,
    /// The agent's world pose (x, y, yaw) when the job was made.
    agent: (f32, f32, f32),
    marks: Option<Marks>,
    map: OwnedMap,
    field: PlannedField,
}

/// A field the thread has built; `ok` is false when the goal or the agent was off the map
/// (the field is then not to be pursued).
#[derive(Debug)]
pub struct Built {
    pub tag: JobTag,
    pub ok: bool,
    pub field: PlannedField,
}

/// The thread is gone (it panicked): the caller plans inside its own tick from then on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ThreadGone;

impl std::fmt::Display for ThreadGone {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("the re-plan thread has stopped")
    }
}

pub struct ReplanThread {
    jobs: Option<Sender<Job>>,
    done: Receiver<(Built, OwnedMap)>,
    busy: bool,
    spare_map: Option<OwnedMap>,
    spare_field: Option<PlannedField>,
    handle: Option<JoinHandle<()>>,
}

impl ReplanThread {
    pub fn spawn(params: NavParams) -> std::io::Result<Self> {
        let (jobs, inbox) = mpsc::channel::<Job>();
        let (outbox, done) = mpsc::channel();
        let handle = std::thread::Builder::new()
            .name("planner-replan".into())
            .spawn(move || {
                while let Ok(mut job) = inbox.recv() {
                    let _span = tracing::debug_span!("replan_job", key = job.tag.key()).entered();
                    let (x, y, yaw) = job.agent;
                    let pose = job.map.geometry.pose(x, y, yaw);
                    let ok = job.field.prepare(
                        &params,
                        job.marks.as_ref(),
                        &job.map.view(),
                        &job.goal,
                        pose,
                    );
                    let built = Built {
                        tag: job.tag,
                        ok,
                        field: job.field,
                    };
                    if outbox.send((built, job.map)).is_err() {
                        break;
                    }
                }
            })?;
        Ok(Self {
            jobs: Some(jobs),
            done,
            busy: false,
            spare_map: None,
            spare_field: None,
            handle: Some(handle),
        })
    }

    /// A job is in flight.
    pub fn busy(&self) -> bool {
        self.busy
    }

    /// Hand a re-plan to the thread. Returns false, and does nothing, while one is in flight.
    pub fn submit(
        &mut self,
        tag: JobTag,
        map: &MapView,
        goal: &GoalSpec,
        agent: (f32, f32, f32),
        marks: Option<Marks>,
    ) -> Result<bool, ThreadGone> {
        if self.busy {
            return Ok(false);
        }
        let mut owned = self.spare_map.take().unwrap_or_default();
        owned.copy_from(map);
        let job = Job {
            tag,
            goal: *goal,
            agent,
            marks,
            map: owned,
            field: self.spare_field.take().unwrap_or_default(),
        };
        let jobs = self.jobs.as_ref().ok_or(ThreadGone)?;
        jobs.send(job).map_err(|_| ThreadGone)?;
        self.busy = true;
        Ok(true)
    }

    /// The field a newer one replaced, to build the next job in.
    pub fn give_back(&mut self, field: PlannedField) {
        self.spare_field = Some(field);
    }

    /// The finished job, if any, without waiting.
    pub fn try_take(&mut self) -> Result<Option<Built>, ThreadGone> {
        if !self.busy {
            return Ok(None);
        }
        match self.done.try_recv() {
            Ok(done) => Ok(Some(self.finish(done))),
            Err(TryRecvError::Empty) => Ok(None),
            Err(TryRecvError::Disconnected) => Err(ThreadGone),
        }
    }

    /// The finished job, waiting for it at most `timeout`.
    pub fn wait(&mut self, timeout: Duration) -> Result<Option<Built>, ThreadGone> {
        if !self.busy {
            return Ok(None);
        }
        match self.done.recv_timeout(timeout) {
            Ok(done) => Ok(Some(self.finish(done))),
            Err(RecvTimeoutError::Timeout) => Ok(None),
            Err(RecvTimeoutError::Disconnected) => Err(ThreadGone),
        }
    }

    fn finish(&mut self, (built, map): (Built, OwnedMap)) -> Built {
        self.busy = false;
        self.spare_map = Some(map);
        built
    }
}

impl Drop for ReplanThread {
    fn drop(&mut self) {
        // Closing the job channel ends the thread's loop once any job in flight is done.
        self.jobs = None;
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
