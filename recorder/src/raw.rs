//! Raw channels: the exact bytes of each received message, so that replay rebuilds messages bit
//! for bit. One MCAP channel per service, topic `/<service name>` (e.g. `/mfnp/camera/frame`),
//! message encoding [`RAW_ENCODING`], schema name = the iceoryx2 type name (`mfnp::CameraFrame.v1`)
//! with schema encoding [`RAW_SCHEMA_ENCODING`] and, as schema data, the field table of the type
//! from `docs/contract.md`.
//!
//! What a message holds:
//! - small messages (summary, state, goal, command, event): the whole `repr(C)` struct;
//! - maps (`LocalMap`, `FullMap`): the valid prefix, header plus `channels * rows * cols` cells;
//! - camera frames: the header, then the first `width * height` entries of each plane (rgb, depth,
//!   category, confidence), which for a 640x480 frame is exactly the struct's bytes.

use mfnp_shared::msg::layout::{all_layouts, service_payloads};
use mfnp_shared::msg::{
    CameraFrame, FrameHeader, FullMap, LocalMap, MapHeader, MapSummary, NavCmd, NavGoal,
    PolicyEvent, RobotState, FRAME_MAX_PIXELS,
};
use mfnp_shared::runtime::PlainData;
use mfnp_shared::services::{self, PubSubSpec};

pub const RAW_ENCODING: &str = "mfnp-raw";
pub const RAW_SCHEMA_ENCODING: &str = "mfnp-contract";

/// The recorded services.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    Frame,
    LocalMap,
    FullMap,
    Summary,
    RobotState,
    Goal,
    Cmd,
    Event,
}

impl Kind {
    pub const ALL: [Kind; 8] = [
        Kind::Frame,
        Kind::LocalMap,
        Kind::FullMap,
        Kind::Summary,
        Kind::RobotState,
        Kind::Goal,
        Kind::Cmd,
        Kind::Event,
    ];

    pub fn spec(self) -> PubSubSpec {
        match self {
            Kind::Frame => services::CAMERA_FRAME,
            Kind::LocalMap => services::MAP_SEMANTIC,
            Kind::FullMap => services::MAP_FULL,
            Kind::Summary => services::MAP_SUMMARY,
            Kind::RobotState => services::ROBOT_STATE,
            Kind::Goal => services::NAV_GOAL,
            Kind::Cmd => services::NAV_CMD,
            Kind::Event => services::POLICY_EVENTS,
        }
    }

    /// The iceoryx2 type name (from the contract, so a `.vN` bump follows by itself), also the
    /// raw channel's schema name.
    pub fn type_name(self) -> &'static str {
        static NAMES: std::sync::OnceLock<Vec<(&'static str, &'static str)>> =
            std::sync::OnceLock::new();
        let names = NAMES.get_or_init(|| {
            service_payloads()
                .into_iter()
                .map(|(spec, ty)| (spec.name, ty))
                .collect()
        });
        let service = self.spec().name;
        names
            .iter()
            .find(|(s, _)| *s == service)
            .map_or("unknown", |(_, ty)| ty)
    }

    pub fn raw_topic(self) -> String {
        format!("/{}", self.spec().name)
    }

    pub fn from_raw_topic(topic: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|k| k.raw_topic() == topic)
    }

    /// Schema data of the raw channel: the type's fields with offsets and sizes, and those of the
    /// nested header types, as text.
    pub fn schema_text(self) -> String {
        let layouts = all_layouts();
        let mut s = format!(
            "{}: little-endian repr(C), see docs/contract.md; data layout: {}\n",
            self.type_name(),
            match self {
                Kind::Frame => "header, then width*height entries of rgb (3 B), depth (f32), category, confidence",
                Kind::LocalMap | Kind::FullMap => "header, then channels*rows*cols cells (valid prefix)",
                _ => "the whole struct",
            }
        );
        // Nested types by their Rust names.
        let nested: &[&str] = match self {
            Kind::Frame => &["FrameHeader", "CameraPoseMsg", "EpisodeStep"],
            Kind::LocalMap | Kind::FullMap => &["MapHeader", "EpisodeStep"],
            Kind::RobotState => &["Pose3"],
            Kind::Event => &["EpisodeStep", "Text64"],
            _ => &["EpisodeStep"],
        };
        for l in layouts
            .iter()
            .filter(|l| l.type_name == self.type_name() || nested.contains(&l.rust_name))
        {
            s.push_str(&format!(
                "{} size {} align {}\n",
                l.type_name, l.size, l.align
            ));
            for f in &l.fields {
                s.push_str(&format!(
                    "  {} {} @{} +{}\n",
                    f.name, f.ty, f.offset, f.size
                ));
            }
        }
        s
    }
}

/// The bytes of a plain-data message.
pub fn bytes_of<T: PlainData>(v: &T) -> &[u8] {
    // SAFETY: PlainData types are repr(C) numbers and arrays of numbers laid out without implicit
    // padding (every gap is an explicit `_pad` field; a test checks the layouts), so every byte
    // of the value is initialised.
    unsafe { std::slice::from_raw_parts(v as *const T as *const u8, std::mem::size_of::<T>()) }
}

fn bytes_of_mut<T: PlainData>(v: &mut T) -> &mut [u8] {
    // SAFETY: as in `bytes_of`; PlainData also guarantees that any bytes form a valid value.
    unsafe { std::slice::from_raw_parts_mut(v as *mut T as *mut u8, std::mem::size_of::<T>()) }
}

fn slice_bytes<T: Copy>(s: &[T]) -> &[u8] {
    // SAFETY: used for u8 and f32 planes only: plain numbers, no padding.
    unsafe { std::slice::from_raw_parts(s.as_ptr() as *const u8, std::mem::size_of_val(s)) }
}

fn slice_bytes_mut(s: &mut [f32]) -> &mut [u8] {
    // SAFETY: f32 has no invalid bit patterns and no padding.
    unsafe { std::slice::from_raw_parts_mut(s.as_mut_ptr() as *mut u8, std::mem::size_of_val(s)) }
}

/// Bytes of the raw form of a frame with `n` pixels.
pub fn frame_raw_len(n: usize) -> usize {
    std::mem::size_of::<FrameHeader>() + n * (3 + 4 + 1 + 1)
}

/// Appends the raw form of `frame` to `out`.
pub fn encode_frame(frame: &CameraFrame, out: &mut Vec<u8>) {
    let n = frame.pixels();
    out.reserve(frame_raw_len(n));
    out.extend_from_slice(header_bytes(&frame.header));
    out.extend_from_slice(&frame.rgb[..3 * n]);
    out.extend_from_slice(slice_bytes(&frame.depth[..n]));
    out.extend_from_slice(&frame.category[..n]);
    out.extend_from_slice(&frame.confidence[..n]);
}

fn header_bytes(h: &FrameHeader) -> &[u8] {
    // SAFETY: FrameHeader is repr(C) numbers without implicit padding (see `bytes_of`).
    unsafe {
        std::slice::from_raw_parts(
            h as *const FrameHeader as *const u8,
            std::mem::size_of::<FrameHeader>(),
        )
    }
}

/// The header of a raw frame.
pub fn frame_header(data: &[u8]) -> Result<FrameHeader, String> {
    let hs = std::mem::size_of::<FrameHeader>();
    if data.len() < hs {
        return Err(format!(
            "raw camera frame of {} bytes has no header",
            data.len()
        ));
    }
    let mut h = FrameHeader::default();
    // SAFETY: FrameHeader is plain numbers; any bytes are a valid value.
    let dst = unsafe { std::slice::from_raw_parts_mut(&mut h as *mut FrameHeader as *mut u8, hs) };
    dst.copy_from_slice(&data[..hs]);
    Ok(h)
}

/// Writes a raw frame into `frame` (a loaned sample); only the valid part of each plane is
/// written. Fails on a length that does not match the header.
pub fn decode_frame(data: &[u8], frame: &mut CameraFrame) -> Result<(), String> {
    let h = frame_header(data)?;
    let n = h.width as usize * h.height as usize;
    if n > FRAME_MAX_PIXELS {
        return Err(format!(
            "raw camera frame of {}x{} exceeds the message",
            h.width, h.height
        ));
    }
    if data.len() != frame_raw_len(n) {
        return Err(format!(
            "raw camera frame {}x{} has {} bytes, expected {}",
            h.width,
            h.height,
            data.len(),
            frame_raw_len(n)
        ));
    }
    let mut at = std::mem::size_of::<FrameHeader>();
    let mut take = |len: usize| {
        let s = &data[at..at + len];
        at += len;
        s
    };
    frame.header = h;
    frame.rgb[..3 * n].copy_from_slice(take(3 * n));
    slice_bytes_mut(&mut frame.depth[..n]).copy_from_slice(take(4 * n));
    frame.category[..n].copy_from_slice(take(n));
    frame.confidence[..n].copy_from_slice(take(n));
    Ok(())
}

/// The valid prefix of a map message: its header and `channels * rows * cols` cells.
pub fn map_prefix_len(h: &MapHeader, cells_cap: usize) -> usize {
    std::mem::size_of::<MapHeader>() + (h.channels as usize * h.plane()).min(cells_cap)
}

pub fn encode_local_map(m: &LocalMap, out: &mut Vec<u8>) {
    out.extend_from_slice(&bytes_of(m)[..map_prefix_len(&m.header, m.cells.len())]);
}

pub fn encode_full_map(m: &FullMap, out: &mut Vec<u8>) {
    out.extend_from_slice(&bytes_of(m)[..map_prefix_len(&m.header, m.cells.len())]);
}

/// A raw map's header and cells (channel-major `channels x rows x cols`).
pub fn decode_map(data: &[u8]) -> Result<(MapHeader, &[u8]), String> {
    let hs = std::mem::size_of::<MapHeader>();
    if data.len() < hs {
        return Err(format!("raw map of {} bytes has no header", data.len()));
    }
    let mut h = MapHeader::default();
    // SAFETY: MapHeader is plain numbers; any bytes are a valid value.
    let dst = unsafe { std::slice::from_raw_parts_mut(&mut h as *mut MapHeader as *mut u8, hs) };
    dst.copy_from_slice(&data[..hs]);
    let cells = &data[hs..];
    if cells.len() != h.channels as usize * h.plane() {
        return Err(format!(
            "raw map {}x{}x{} has {} cell bytes",
            h.channels,
            h.rows,
            h.cols,
            cells.len()
        ));
    }
    Ok((h, cells))
}

/// A small message from its raw bytes (the whole struct).
pub fn decode_small<T: PlainData + Copy + Default>(data: &[u8]) -> Result<T, String> {
    let mut v = T::default();
    let dst = bytes_of_mut(&mut v);
    if data.len() != dst.len() {
        return Err(format!(
            "raw {} has {} bytes, expected {}",
            std::any::type_name::<T>(),
            data.len(),
            dst.len()
        ));
    }
    dst.copy_from_slice(data);
    Ok(v)
}

/// Which small types decode_small is meant for (a compile check that they are Copy + Default).
#[allow(dead_code)]
fn _small_types(d: &[u8]) {
    let _ = decode_small::<MapSummary>(d);
    let _ = decode_small::<RobotState>(d);
    let _ = decode_small::<NavGoal>(d);
    let _ = decode_small::<NavCmd>(d);
    let _ = decode_small::<PolicyEvent>(d);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contract_types_have_no_implicit_padding() {
        for l in all_layouts() {
            let mut end = 0;
            for f in &l.fields {
                assert_eq!(f.offset, end, "{}: gap before {}", l.type_name, f.name);
                end = f.offset + f.size;
            }
            assert_eq!(end, l.size, "{}: tail padding", l.type_name);
        }
    }

    #[test]
    fn small_messages_round_trip() {
        let g = NavGoal {
            seq: 7,
            x: 1.5,
            kind: 2,
            epoch: 3,
            ..NavGoal::default()
        };
        let back: NavGoal = decode_small(bytes_of(&g)).unwrap();
        assert_eq!(back, g);
        assert!(decode_small::<NavGoal>(&bytes_of(&g)[..10]).is_err());
    }

    #[test]
    fn every_kind_has_a_layout_and_a_unique_topic() {
        let names: Vec<_> = all_layouts().iter().map(|l| l.type_name).collect();
        let mut topics = std::collections::HashSet::new();
        for k in Kind::ALL {
            assert!(names.contains(&k.type_name()), "{k:?}");
            assert!(topics.insert(k.raw_topic()));
            assert_eq!(Kind::from_raw_topic(&k.raw_topic()), Some(k));
            assert!(k.schema_text().contains(k.type_name()));
        }
    }
}
