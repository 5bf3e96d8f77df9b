//! Reading a recording's raw channels back, streaming (a recording may be many GB), with the
//! chunk CRCs checked. Every failure is an error that names the file and says what is wrong:
//! not an MCAP file, truncated (a recorder that was killed before it could finish), or corrupt.

use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};

use mcap::records::Record;
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use mcap::McapError;

use crate::raw::{Kind, RAW_ENCODING};

/// Where a raw message came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawMeta {
    pub kind: Kind,
    pub log_time: u64,
    pub publish_time: u64,
}

pub struct RawReader {
    path: PathBuf,
    file: File,
    reader: LinearReader,
    /// Raw channel id -> kind; channels of other kinds and the Foxglove channels are skipped.
    channels: HashMap<u16, Kind>,
    wanted: Vec<Kind>,
    read_bytes: u64,
    done: bool,
}

fn describe(path: &Path, at: u64, e: &McapError) -> String {
    let why = match e {
        McapError::BadMagic => "not an MCAP file (bad magic)".to_string(),
        McapError::UnexpectedEof => format!(
            "truncated: the file ends in the middle of a record near byte {at} (was the recorder \
             killed before it finished? `mcap recover` can salvage the complete part)"
        ),
        McapError::BadChunkCrc { .. } | McapError::BadDataCrc { .. } => {
            format!("corrupt near byte {at}: {e}")
        }
        // The reader does no I/O itself: an I/O error here comes from decompressing a chunk.
        McapError::Io(io) => {
            format!("corrupt near byte {at}: a compressed chunk does not decode ({io})")
        }
        other => format!("corrupt or truncated near byte {at}: {other}"),
    };
    format!("recording {}: {why}", path.display())
}

impl RawReader {
    /// Opens `path` for reading the raw messages of `wanted` kinds (all kinds if empty).
    pub fn open(path: &Path, wanted: &[Kind]) -> Result<Self, String> {
        let file = File::open(path).map_err(|e| format!("recording {}: {e}", path.display()))?;
        let opts = LinearReaderOptions::default()
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true)
            // A map is ~22 MB at most; anything far larger is a corrupt length field.
            .with_record_length_limit(256 << 20);
        Ok(Self {
            path: path.to_path_buf(),
            file,
            reader: LinearReader::new_with_options(opts),
            channels: HashMap::new(),
            wanted: if wanted.is_empty() {
                Kind::ALL.to_vec()
            } else {
                wanted.to_vec()
            },
            read_bytes: 0,
            done: false,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The next raw message of a wanted kind: its bytes replace `buf`'s content. `None` at the
    /// end of a complete file.
    pub fn next_into(&mut self, buf: &mut Vec<u8>) -> Result<Option<RawMeta>, String> {
        if self.done {
            return Ok(None);
        }
        while let Some(event) = self.reader.next_event() {
            let at = self.read_bytes;
            match event.map_err(|e| describe(&self.path, at, &e))? {
                LinearReadEvent::ReadRequest(need) => {
                    let n = self
                        .file
                        .read(self.reader.insert(need))
                        .map_err(|e| format!("recording {}: {e}", self.path.display()))?;
                    self.reader.notify_read(n);
                    self.read_bytes += n as u64;
                }
                LinearReadEvent::Record { data, opcode } => {
                    let rec = mcap::parse_record(opcode, data)
                        .map_err(|e| describe(&self.path, at, &e))?;
                    match rec {
                        Record::Channel(c) if c.message_encoding == RAW_ENCODING => {
                            if let Some(k) =
                                Kind::from_raw_topic(&c.topic).filter(|k| self.wanted.contains(k))
                            {
                                self.channels.insert(c.id, k);
                            }
                        }
                        Record::Message { header, data } => {
                            if let Some(&kind) = self.channels.get(&header.channel_id) {
                                buf.clear();
                                buf.extend_from_slice(&data);
                                return Ok(Some(RawMeta {
                                    kind,
                                    log_time: header.log_time,
                                    publish_time: header.publish_time,
                                }));
                            }
                        }
                        _ => {}
                    }
                }
            }
        }
        self.done = true;
        Ok(None)
    }
}

/// What a complete pass over a recording found.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scan {
    /// Raw messages per kind.
    pub raw: BTreeMap<String, u64>,
    /// Every message per topic (raw and Foxglove).
    pub topics: BTreeMap<String, u64>,
    /// Schema names of every channel.
    pub schemas: BTreeMap<String, String>,
    pub first_log_ns: u64,
    pub last_log_ns: u64,
    pub bytes: u64,
}

impl Scan {
    pub fn raw_count(&self, k: Kind) -> u64 {
        self.raw.get(k.type_name()).copied().unwrap_or(0)
    }
}

/// Reads the whole file once, checking its structure and CRCs; counts messages per topic.
pub fn scan(path: &Path) -> Result<Scan, String> {
    let mut file = File::open(path).map_err(|e| format!("recording {}: {e}", path.display()))?;
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_validate_chunk_crcs(true)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true)
            .with_record_length_limit(256 << 20),
    );
    let mut topic_of: HashMap<u16, (String, bool)> = HashMap::new();
    let mut schema_of: HashMap<u16, String> = HashMap::new();
    let mut s = Scan {
        first_log_ns: u64::MAX,
        ..Scan::default()
    };
    while let Some(event) = reader.next_event() {
        let at = s.bytes;
        match event.map_err(|e| describe(path, at, &e))? {
            LinearReadEvent::ReadRequest(need) => {
                let n = file
                    .read(reader.insert(need))
                    .map_err(|e| format!("recording {}: {e}", path.display()))?;
                reader.notify_read(n);
                s.bytes += n as u64;
            }
            LinearReadEvent::Record { data, opcode } => {
                match mcap::parse_record(opcode, data).map_err(|e| describe(path, at, &e))? {
                    Record::Schema { header, .. } => {
                        schema_of.insert(header.id, header.name.clone());
                    }
                    Record::Channel(c) => {
                        let schema = schema_of.get(&c.schema_id).cloned().unwrap_or_default();
                        s.schemas.insert(c.topic.clone(), schema);
                        topic_of
                            .insert(c.id, (c.topic.clone(), c.message_encoding == RAW_ENCODING));
                    }
                    Record::Message { header, .. } => {
                        let Some((topic, raw)) = topic_of.get(&header.channel_id) else {
                            return Err(format!(
                                "recording {}: corrupt: a message on unknown channel {}",
                                path.display(),
                                header.channel_id
                            ));
                        };
                        *s.topics.entry(topic.clone()).or_insert(0) += 1;
                        if *raw {
                            if let Some(k) = Kind::from_raw_topic(topic) {
                                *s.raw.entry(k.type_name().to_string()).or_insert(0) += 1;
                            }
                        }
                        s.first_log_ns = s.first_log_ns.min(header.log_time);
                        s.last_log_ns = s.last_log_ns.max(header.log_time);
                    }
                    _ => {}
                }
            }
        }
    }
    if s.first_log_ns == u64::MAX {
        s.first_log_ns = 0;
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raw;
    use mfnp_shared::msg::CameraFrame;

    fn temp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("mfnp-reader-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        d.join(name)
    }

    #[test]
    fn frames_come_back_bit_exact_and_in_order() {
        let p = temp("roundtrip.mcap");
        crate::testing::write_test_recording(&p, 3).unwrap();
        let s = scan(&p).unwrap();
        assert_eq!(s.raw_count(Kind::Frame), 3);
        assert_eq!(s.raw_count(Kind::RobotState), 3);
        assert_eq!(s.schemas["/camera/rgb"], "foxglove.RawImage");
        let mut r = RawReader::open(&p, &[Kind::Frame]).unwrap();
        let mut buf = Vec::new();
        let mut frame: Box<CameraFrame> = crate::process::zeroed_box();
        let mut seqs = Vec::new();
        while let Some(m) = r.next_into(&mut buf).unwrap() {
            assert_eq!(m.kind, Kind::Frame);
            raw::decode_frame(&buf, &mut frame).unwrap();
            seqs.push(frame.header.seq);
            let mut again = Vec::new();
            raw::encode_frame(&frame, &mut again);
            assert!(again == buf, "re-encoding a decoded frame changes it");
        }
        assert_eq!(seqs, vec![1, 2, 3]);
        std::fs::remove_file(&p).unwrap();
    }

    #[test]
    fn damage_is_an_error_that_says_what_is_wrong() {
        let p = temp("damaged.mcap");
        crate::testing::write_test_recording(&p, 2).unwrap();
        let bytes = std::fs::read(&p).unwrap();
        std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
        let e = scan(&p).unwrap_err();
        assert!(e.contains("truncated"), "{e}");
        std::fs::write(&p, b"hello").unwrap();
        let e = scan(&p).unwrap_err();
        assert!(
            e.contains("not an MCAP file") || e.contains("truncated"),
            "{e}"
        );
        std::fs::write(&p, vec![0u8; 4096]).unwrap();
        let e = scan(&p).unwrap_err();
        assert!(e.contains("not an MCAP file"), "{e}");
        std::fs::remove_file(&p).unwrap();
    }
}
