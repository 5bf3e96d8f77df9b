//! `[record]`: the recorder process (an MCAP file that opens in Foxglove and feeds replay), and
//! `[replay]`: how perception's replay source (`perception.source = "replay"`, file in
//! `perception.replay_path`) paces a recording.

use serde::{Deserialize, Serialize};

use super::Problems;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RecordCompression {
    None,
    /// LZ4 chunks: fast (a few percent of a core at 10 frames/s); Foxglove reads them.
    Lz4,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RecordConfig {
    /// The MCAP file to write; empty: `mfnp-<UTC date and time>.mcap` in the working directory.
    pub path: String,
    /// Replace an existing file at `path` (otherwise the recorder refuses to start).
    pub overwrite: bool,
    /// Compression of the MCAP chunks.
    pub compression: RecordCompression,
    /// Raw channels: every received message's bytes, which replay needs.
    pub raw: bool,
    /// Foxglove RGB images (and camera calibration) per second; 0 = none.
    pub image_hz: f32,
    /// Also a depth image (32FC1) with each RGB image.
    pub depth: bool,
    /// Maps (`map/semantic`, `map/full`) written per second, as Foxglove grids and raw; the newest
    /// is always written when the recording ends. 0 = every map.
    pub map_hz: f32,
    /// Bytes that may wait for the writer thread; past this, messages are dropped and counted.
    pub queue_mb: u32,
}

impl Default for RecordConfig {
    fn default() -> Self {
        Self {
            path: String::new(),
            overwrite: false,
            compression: RecordCompression::Lz4,
            raw: true,
            image_hz: 5.0,
            depth: false,
            map_hz: 1.0,
            queue_mb: 256,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReplayPace {
    /// Send a frame, wait for the mapper's `map/summary` of that frame, then send the next: every
    /// frame is mapped, in order, however slow the machine (deterministic maps).
    Mapper,
    /// Keep the recorded gaps between frames (divided by `replay.speed`); the mapper may skip
    /// frames, as it would live.
    Recorded,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ReplayConfig {
    pub pace: ReplayPace,
    /// `pace = "mapper"`: send the frame again if no summary came within this time (the mapper
    /// was not up yet or restarted; a repeated frame is not mapped twice).
    pub resend_ms: u64,
    /// `pace = "recorded"`: playback speed factor.
    pub speed: f32,
}

impl Default for ReplayConfig {
    fn default() -> Self {
        Self {
            pace: ReplayPace::Mapper,
            resend_ms: 1000,
            speed: 1.0,
        }
    }
}

impl RecordConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        p.range("record.image_hz", self.image_hz as f64, 0.0, 100.0);
        p.range("record.map_hz", self.map_hz as f64, 0.0, 100.0);
        if self.queue_mb < 16 {
            p.add("record.queue_mb", "must be >= 16 (a few camera frames)");
        }
    }
}

impl ReplayConfig {
    pub(super) fn check(&self, p: &mut Problems) {
        if self.resend_ms < 50 {
            p.add("replay.resend_ms", "must be >= 50");
        }
        p.range("replay.speed", self.speed as f64, 0.01, 100.0);
    }
}
