//! One MCAP file being written: raw channels for replay plus the Foxglove channels derived from
//! them. Channels and schemas are added when their first message comes, so a recording lists only
//! topics that carried data.
//!
//! Times: `log_time` is when the recorder received the message, `publish_time` the message's own
//! stamp, both CLOCK_MONOTONIC nanoseconds like every stamp in the graph; the `mfnp` metadata
//! record holds the offset to wall-clock time.

use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use mcap::records::MessageHeader;
use mcap::{WriteOptions, Writer};
use serde_json::Value;

use mfnp_shared::config::{RecordCompression, RecordConfig};
use mfnp_shared::msg::{CameraFrame, MapSummary, NavCmd, NavGoal, PolicyEvent, RobotState};

use crate::foxglove as fx;
use crate::raw::{self, Kind, RAW_ENCODING, RAW_SCHEMA_ENCODING};

/// Foxglove topics and their schema names.
pub mod topics {
    pub const IMAGE: (&str, &str) = ("/camera/rgb", "foxglove.RawImage");
    pub const DEPTH: (&str, &str) = ("/camera/depth", "foxglove.RawImage");
    pub const CALIBRATION: (&str, &str) = ("/camera/calibration", "foxglove.CameraCalibration");
    pub const TF: (&str, &str) = ("/tf", "foxglove.FrameTransform");
    pub const ROBOT_POSE: (&str, &str) = ("/robot/pose", "foxglove.PoseInFrame");
    pub const ROBOT_STATE: (&str, &str) = ("/robot/state", "mfnp.RobotState");
    pub const LOCAL_MAP: (&str, &str) = ("/map/local", "foxglove.Grid");
    pub const FULL_MAP: (&str, &str) = ("/map/full", "foxglove.Grid");
    pub const SUMMARY: (&str, &str) = ("/map/summary", "mfnp.MapSummary");
    pub const GOAL: (&str, &str) = ("/nav/goal", "mfnp.NavGoal");
    pub const GOAL_POSE: (&str, &str) = ("/nav/goal_pose", "foxglove.PoseInFrame");
    pub const CMD: (&str, &str) = ("/nav/cmd", "mfnp.NavCmd");
    pub const EVENTS: (&str, &str) = ("/policy/events", "mfnp.PolicyEvent");
    pub const LOG: (&str, &str) = ("/policy/log", "foxglove.Log");
}

/// Why a message was not written.
#[derive(Debug)]
pub enum WriteError {
    /// The file cannot be written (disk full, I/O error): the recording must stop.
    Fatal(String),
    /// The message's bytes do not decode; it is skipped.
    BadMessage(String),
}

impl From<String> for WriteError {
    fn from(e: String) -> Self {
        WriteError::Fatal(e)
    }
}

pub struct Recording {
    w: Writer<BufWriter<File>>,
    channels: HashMap<String, u16>,
    sequence: HashMap<u16, u32>,
    raw: bool,
    depth: bool,
    image_period_ns: u64,
    last_image_ns: Option<u64>,
    last_robot_z: f32,
    pub messages: u64,
    pub bytes_in: u64,
}

/// Wall-clock minus monotonic time, in nanoseconds.
pub fn realtime_offset_ns() -> i128 {
    let wall = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as i128);
    wall - mfnp_shared::runtime::now_ns() as i128
}

fn err(what: &str, e: impl std::fmt::Display) -> String {
    format!("{what}: {e}")
}

impl Recording {
    /// Creates the file (refusing to replace one unless `overwrite`) and writes the header and the
    /// `mfnp` metadata record (`extra` adds entries to it).
    pub fn create(
        path: &Path,
        cfg: &RecordConfig,
        extra: BTreeMap<String, String>,
    ) -> Result<Self, String> {
        if path.exists() && !cfg.overwrite {
            return Err(format!(
                "{} exists; remove it, choose another record.path or set record.overwrite",
                path.display()
            ));
        }
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| err(&dir.display().to_string(), e))?;
        }
        let file = File::create(path).map_err(|e| err(&path.display().to_string(), e))?;
        let opts = WriteOptions::new()
            .compression(match cfg.compression {
                RecordCompression::None => None,
                RecordCompression::Lz4 => Some(mcap::Compression::Lz4),
            })
            .profile("")
            .library(format!("mfnp-recorder/{}", env!("CARGO_PKG_VERSION")))
            // Chunks of ~4 MB: a camera frame or a map fills one by itself.
            .chunk_size(Some(4 * 1024 * 1024));
        let mut w = opts
            .create(BufWriter::with_capacity(1 << 20, file))
            .map_err(|e| err("mcap header", e))?;
        let mut meta = BTreeMap::from([
            ("clock".to_string(), "CLOCK_MONOTONIC".to_string()),
            (
                "realtime_offset_ns".to_string(),
                realtime_offset_ns().to_string(),
            ),
            ("contract".to_string(), "docs/contract.md".to_string()),
        ]);
        meta.extend(extra);
        w.write_metadata(&mcap::records::Metadata {
            name: "mfnp".into(),
            metadata: meta,
        })
        .map_err(|e| err("mcap metadata", e))?;
        w.flush().map_err(|e| err("mcap flush", e))?;
        Ok(Self {
            w,
            channels: HashMap::new(),
            sequence: HashMap::new(),
            raw: cfg.raw,
            depth: cfg.depth,
            image_period_ns: if cfg.image_hz > 0.0 {
                (1e9 / cfg.image_hz as f64) as u64
            } else {
                u64::MAX
            },
            last_image_ns: None,
            last_robot_z: 0.0,
            messages: 0,
            bytes_in: 0,
        })
    }

    fn channel(
        &mut self,
        topic: &str,
        schema: &str,
        schema_encoding: &str,
        schema_data: impl FnOnce() -> Vec<u8>,
        message_encoding: &str,
        metadata: BTreeMap<String, String>,
    ) -> Result<u16, String> {
        if let Some(&id) = self.channels.get(topic) {
            return Ok(id);
        }
        let sid = self
            .w
            .add_schema(schema, schema_encoding, &schema_data())
            .map_err(|e| err("mcap schema", e))?;
        let id = self
            .w
            .add_channel(sid, topic, message_encoding, &metadata)
            .map_err(|e| err("mcap channel", e))?;
        self.channels.insert(topic.to_string(), id);
        Ok(id)
    }

    fn put(&mut self, id: u16, log_ns: u64, stamp_ns: u64, data: &[u8]) -> Result<(), String> {
        let seq = self.sequence.entry(id).or_insert(0);
        *seq = seq.wrapping_add(1);
        let header = MessageHeader {
            channel_id: id,
            sequence: *seq,
            log_time: log_ns,
            publish_time: stamp_ns,
        };
        self.messages += 1;
        self.w
            .write_to_known_channel(&header, data)
            .map_err(|e| err("mcap write", e))
    }

    fn put_json(
        &mut self,
        (topic, schema): (&str, &str),
        log_ns: u64,
        stamp_ns: u64,
        v: &Value,
    ) -> Result<(), String> {
        let id = self.channel(
            topic,
            schema,
            fx::JSON_SCHEMA,
            || fx::schema(schema),
            fx::JSON,
            BTreeMap::new(),
        )?;
        let bytes = serde_json::to_vec(v).map_err(|e| err("json", e))?;
        self.put(id, log_ns, stamp_ns, &bytes)
    }

    fn put_raw(
        &mut self,
        kind: Kind,
        log_ns: u64,
        stamp_ns: u64,
        data: &[u8],
    ) -> Result<(), String> {
        let id = self.channel(
            &kind.raw_topic(),
            kind.type_name(),
            RAW_SCHEMA_ENCODING,
            || kind.schema_text().into_bytes(),
            RAW_ENCODING,
            BTreeMap::from([("service".to_string(), kind.spec().name.to_string())]),
        )?;
        self.put(id, log_ns, stamp_ns, data)
    }

    /// Writes one received message (its raw form, as `crate::raw` encodes it) and its Foxglove
    /// views. `scratch` is a frame-sized buffer for decoding camera frames (never on the stack).
    pub fn write(
        &mut self,
        kind: Kind,
        log_ns: u64,
        data: &[u8],
        scratch: &mut CameraFrame,
    ) -> Result<(), WriteError> {
        let bad = WriteError::BadMessage;
        self.bytes_in += data.len() as u64;
        match kind {
            Kind::Frame => {
                raw::decode_frame(data, scratch).map_err(bad)?;
                let h = scratch.header;
                self.raw_if(kind, log_ns, h.stamp_ns, data)?;
                self.put_json(topics::TF, log_ns, h.stamp_ns, &fx::camera_transform(&h))?;
                let due = self
                    .last_image_ns
                    .is_none_or(|t| h.stamp_ns.saturating_sub(t) >= self.image_period_ns);
                if self.image_period_ns != u64::MAX && due {
                    self.last_image_ns = Some(h.stamp_ns);
                    self.put_json(topics::IMAGE, log_ns, h.stamp_ns, &fx::raw_image(scratch))?;
                    self.put_json(
                        topics::CALIBRATION,
                        log_ns,
                        h.stamp_ns,
                        &fx::calibration(&h),
                    )?;
                    if self.depth {
                        self.put_json(
                            topics::DEPTH,
                            log_ns,
                            h.stamp_ns,
                            &fx::depth_image(scratch),
                        )?;
                    }
                }
            }
            Kind::LocalMap | Kind::FullMap => {
                let (h, cells) = raw::decode_map(data).map_err(bad)?;
                self.raw_if(kind, log_ns, h.stamp_ns, data)?;
                let topic = if kind == Kind::LocalMap {
                    topics::LOCAL_MAP
                } else {
                    topics::FULL_MAP
                };
                self.put_json(topic, log_ns, h.stamp_ns, &fx::grid(&h, cells))?;
            }
            Kind::Summary => {
                let s: MapSummary = raw::decode_small(data).map_err(bad)?;
                self.raw_if(kind, log_ns, s.stamp_ns, data)?;
                self.put_json(topics::SUMMARY, log_ns, s.stamp_ns, &fx::summary_json(&s))?;
            }
            Kind::RobotState => {
                let s: RobotState = raw::decode_small(data).map_err(bad)?;
                self.last_robot_z = s.pose.z;
                self.raw_if(kind, log_ns, s.stamp_ns, data)?;
                self.put_json(
                    topics::ROBOT_STATE,
                    log_ns,
                    s.stamp_ns,
                    &fx::robot_state_json(&s),
                )?;
                self.put_json(topics::ROBOT_POSE, log_ns, s.stamp_ns, &fx::robot_pose(&s))?;
                self.put_json(topics::TF, log_ns, s.stamp_ns, &fx::robot_transform(&s))?;
            }
            Kind::Goal => {
                let g: NavGoal = raw::decode_small(data).map_err(bad)?;
                self.raw_if(kind, log_ns, g.stamp_ns, data)?;
                self.put_json(topics::GOAL, log_ns, g.stamp_ns, &fx::goal_json(&g))?;
                let z = self.last_robot_z;
                self.put_json(topics::GOAL_POSE, log_ns, g.stamp_ns, &fx::goal_pose(&g, z))?;
            }
            Kind::Cmd => {
                let c: NavCmd = raw::decode_small(data).map_err(bad)?;
                self.raw_if(kind, log_ns, c.stamp_ns, data)?;
                self.put_json(topics::CMD, log_ns, c.stamp_ns, &fx::cmd_json(&c))?;
            }
            Kind::Event => {
                let e: PolicyEvent = raw::decode_small(data).map_err(bad)?;
                self.raw_if(kind, log_ns, e.stamp_ns, data)?;
                self.put_json(topics::EVENTS, log_ns, e.stamp_ns, &fx::event_json(&e))?;
                self.put_json(topics::LOG, log_ns, e.stamp_ns, &fx::event_log(&e))?;
            }
        }
        Ok(())
    }

    fn raw_if(&mut self, kind: Kind, log_ns: u64, stamp: u64, data: &[u8]) -> Result<(), String> {
        if self.raw {
            self.put_raw(kind, log_ns, stamp, data)?;
        }
        Ok(())
    }

    /// Writes everything still buffered to the file (a crash after this leaves a file that
    /// `mcap recover` can repair up to here).
    pub fn flush(&mut self) -> Result<(), String> {
        self.w.flush().map_err(|e| err("mcap flush", e))
    }

    /// Closes the data section, writes the summary and footer; the file is complete after this.
    pub fn finish(mut self) -> Result<mcap::read::Summary, String> {
        let s = self.w.finish().map_err(|e| err("mcap finish", e))?;
        let mut inner = self.w.into_inner();
        std::io::Write::flush(&mut inner).map_err(|e| err("flush", e))?;
        inner
            .into_inner()
            .map_err(|e| err("flush", e.error()))?
            .sync_all()
            .map_err(|e| err("sync", e))?;
        Ok(s)
    }
}
