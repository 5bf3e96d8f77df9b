//! The replay source (`perception.source = "replay"`): the raw camera frames of a recording made
//! by the recorder (`perception.replay_path`), byte for byte, and with each frame the newest robot
//! state recorded before the next frame.
//!
//! Pacing (`replay.pace`):
//! - `mapper` (default): send a frame, then wait until the mapper has published the `map/summary`
//!   of that frame (same episode step, stamped after the send) before sending the next. The
//!   mapper takes only the newest frame, so this is what guarantees that every frame is mapped,
//!   once and in order, on any machine: replaying a recording twice gives the same map bytes.
//!   Without an answer within `replay.resend_ms` the frame is sent again (the mapper was not up
//!   yet); the mapper does not integrate a repeated frame twice.
//! - `recorded`: the recorded gaps between frames (by receive time), divided by `replay.speed`;
//!   like live, a slow mapper may skip frames.
//!
//! The whole file is checked first (structure and CRCs): a truncated or corrupt recording is an
//! error before anything is published, never a panic and never half a replay.

use std::path::Path;

use mfnp_recorder::raw::{self, Kind};
use mfnp_recorder::{RawMeta, RawReader};
use mfnp_shared::config::{Config, ReplayPace};
use mfnp_shared::msg::{CameraFrame, EpisodeStep, MapSummary, RobotState};
use mfnp_shared::runtime::{create_node, ms_to_ns, Inlet, IpcNode};
use mfnp_shared::services;

use crate::sanitize::{Drop as Dropped, Sanitizer};
use crate::source::{FrameSource, Poll};

/// A frame read from the file, with the robot state recorded after it.
struct Loaded {
    data: Vec<u8>,
    log_ns: u64,
    state: Option<RobotState>,
}

struct Awaiting {
    episode: EpisodeStep,
    sent_at: u64,
}

pub struct Replay {
    reader: RawReader,
    expected: (u32, u32),
    pace: ReplayPace,
    resend_ns: u64,
    speed: f64,
    /// The frame to send next (read one ahead, so that its robot state is known).
    next: Option<Loaded>,
    /// A frame read while looking for the end of `next`'s states.
    ahead: Option<(Vec<u8>, u64)>,
    /// The frame last sent, for a resend.
    current: Option<Loaded>,
    awaiting: Option<Awaiting>,
    acks: Option<(IpcNode, Inlet<MapSummary>)>,
    /// Recorded pace: (first frame's log time, when it was sent).
    clock: Option<(u64, u64)>,
    sanitizer: Sanitizer,
    spare: Vec<u8>,
    pub frames_sent: u64,
    pub frames_skipped: u64,
    pub resends: u64,
    finished: bool,
}

impl Replay {
    pub fn new(cfg: &Config) -> Result<Self, String> {
        let path = Path::new(&cfg.perception.replay_path);
        let scan = mfnp_recorder::scan(path)?;
        let frames = scan.raw_count(Kind::Frame);
        if frames == 0 {
            return Err(format!(
                "recording {}: no raw camera frames (recorded with record.raw = false, or \
                 before any frame came?)",
                path.display()
            ));
        }
        tracing::info!(
            path = %path.display(),
            frames,
            robot_states = scan.raw_count(Kind::RobotState),
            seconds = (scan.last_log_ns - scan.first_log_ns) as f64 / 1e9,
            pace = ?cfg.replay.pace,
            "replaying"
        );
        let acks = if cfg.replay.pace == ReplayPace::Mapper {
            let node = create_node(&cfg.graph, "perception-replay").map_err(|e| e.to_string())?;
            let inlet = Inlet::<MapSummary>::open(&node, services::MAP_SUMMARY)
                .map_err(|e| e.to_string())?;
            Some((node, inlet))
        } else {
            None
        };
        Ok(Self {
            reader: RawReader::open(path, &[Kind::Frame, Kind::RobotState])?,
            expected: (cfg.camera.width, cfg.camera.height),
            pace: cfg.replay.pace,
            resend_ns: ms_to_ns(cfg.replay.resend_ms),
            speed: cfg.replay.speed.max(0.01) as f64,
            next: None,
            ahead: None,
            current: None,
            awaiting: None,
            acks,
            clock: None,
            sanitizer: Sanitizer::default(),
            spare: Vec::new(),
            frames_sent: 0,
            frames_skipped: 0,
            resends: 0,
            finished: false,
        })
    }

    /// Reads the next frame and the robot states after it, up to the frame after that.
    fn load(&mut self) -> Result<Option<Loaded>, String> {
        let (data, log_ns) = match self.ahead.take() {
            Some(f) => f,
            None => loop {
                let mut buf = std::mem::take(&mut self.spare);
                match self.reader.next_into(&mut buf)? {
                    None => return Ok(None),
                    Some(RawMeta {
                        kind: Kind::Frame,
                        log_time,
                        ..
                    }) => break (buf, log_time),
                    // States before the first frame belong to no frame.
                    Some(_) => self.spare = buf,
                }
            },
        };
        let mut state = None;
        loop {
            let mut buf = Vec::new();
            match self.reader.next_into(&mut buf)? {
                None => break,
                Some(RawMeta {
                    kind: Kind::Frame,
                    log_time,
                    ..
                }) => {
                    self.ahead = Some((buf, log_time));
                    break;
                }
                Some(_) => state = Some(raw::decode_small::<RobotState>(&buf)?),
            }
        }
        Ok(Some(Loaded {
            data,
            log_ns,
            state,
        }))
    }

    /// True once the mapper has published the summary of the frame we wait for.
    fn acknowledged(&mut self) -> bool {
        let (Some(w), Some((_, acks))) = (&self.awaiting, &self.acks) else {
            return true;
        };
        let mut ok = false;
        while let Some(s) = acks.next() {
            if s.episode == w.episode && s.stamp_ns >= w.sent_at {
                ok = true;
            }
        }
        ok
    }

    /// Writes `data` into the loaned frame and applies the same checks as the process's
    /// sanitizer, so that a frame it would drop is skipped here instead of awaited forever.
    fn fill(&mut self, data: &[u8], frame: &mut CameraFrame) -> Result<bool, String> {
        raw::decode_frame(data, frame)
            .map_err(|e| format!("recording {}: {e}", self.reader.path().display()))?;
        match self.sanitizer.check(frame, self.expected) {
            Ok(()) => Ok(true),
            Err(Dropped::BadSize) => Err(format!(
                "recording {}: frames are {}x{} but camera.width x camera.height is {}x{}; \
                 replay with the camera settings of the recording",
                self.reader.path().display(),
                frame.header.width,
                frame.header.height,
                self.expected.0,
                self.expected.1
            )),
            Err(why) => {
                tracing::warn!(seq = frame.header.seq, ?why, "recorded frame skipped");
                Ok(false)
            }
        }
    }
}

impl FrameSource for Replay {
    fn next_frame(&mut self, now_ns: u64, frame: &mut CameraFrame) -> Result<Poll, String> {
        if self.awaiting.is_some() {
            if self.acknowledged() {
                self.awaiting = None;
            } else {
                let w = self.awaiting.as_mut().expect("checked");
                if now_ns.saturating_sub(w.sent_at) < self.resend_ns {
                    return Ok(Poll::NotYet);
                }
                // No answer: send the same frame again (the mapper maps it once).
                w.sent_at = now_ns;
                self.resends += 1;
                let cur = self.current.take().expect("a frame is out");
                let res = self.fill(&cur.data, frame);
                self.current = Some(cur);
                tracing::warn!(
                    seq = frame.header.seq,
                    "no map summary for this frame yet; sending it again (is the mapper running?)"
                );
                return res.map(|_| Poll::Frame);
            }
        }
        if self.finished {
            return Ok(Poll::EndOfStream);
        }
        loop {
            if self.next.is_none() {
                self.next = self.load()?;
            }
            let Some(next) = self.next.as_ref() else {
                self.finished = true;
                tracing::info!(
                    frames = self.frames_sent,
                    skipped = self.frames_skipped,
                    resends = self.resends,
                    "recording replayed"
                );
                return Ok(Poll::EndOfStream);
            };
            if self.pace == ReplayPace::Recorded {
                let (log0, sent0) = *self.clock.get_or_insert((next.log_ns, now_ns));
                let due = sent0 + ((next.log_ns.saturating_sub(log0)) as f64 / self.speed) as u64;
                if now_ns < due {
                    return Ok(Poll::NotYet);
                }
            }
            let next = self.next.take().expect("checked");
            if !self.fill(&next.data, frame)? {
                self.frames_skipped += 1;
                self.spare = next.data;
                continue;
            }
            self.frames_sent += 1;
            if self.acks.is_some() {
                self.awaiting = Some(Awaiting {
                    episode: frame.header.episode,
                    sent_at: now_ns,
                });
            }
            if let Some(old) = self.current.replace(next) {
                self.spare = old.data;
            }
            return Ok(Poll::Frame);
        }
    }

    fn robot_state(&self, _now_ns: u64) -> Option<RobotState> {
        self.current.as_ref().and_then(|c| c.state)
    }

    fn name(&self) -> &'static str {
        "replay"
    }
}
