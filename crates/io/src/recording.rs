//! MCAP recordings of ROS 2 messages: what Foxglove, RViz (through
//! rosbag2) and `ros2 bag play` open.
//!
//! A [`Recording`] writes the `ros2` MCAP profile: each topic is a channel
//! with `cdr` message encoding and a `ros2msg` schema ([`crate::ros2`]),
//! and a latched topic carries rosbag2's `transient_local` QoS, so a late
//! subscriber (RViz's map display) still gets its last message. Messages
//! are written in uncompressed chunks of [`CHUNK_BYTES`] as the run goes,
//! so a process killed mid-run leaves every finished chunk readable by an
//! MCAP recovery reader; [`Recording::finish`] writes the summary and its
//! index.
//!
//! ```
//! use slither_io::recording::Recording;
//! use slither_io::ros2::{Header, JointState, Time};
//! let path = std::env::temp_dir().join(format!("slither-io-rec-{}.mcap", std::process::id()));
//! let mut rec = Recording::create(&path).unwrap();
//! let msg = JointState { header: Header { stamp: Time::from_ns(20_000_000), ..Header::default() }, ..JointState::default() };
//! rec.write("/joint_states", 20_000_000, &msg).unwrap();
//! rec.finish().unwrap();
//! assert!(std::fs::metadata(&path).unwrap().len() > 0);
//! # std::fs::remove_file(&path).unwrap();
//! ```

use std::collections::{BTreeMap, HashMap};
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

use crate::ros2::{RosMessage, cdr_bytes};

/// Bytes per chunk: large enough that its index is small beside it, small
/// enough that a killed run loses little (a 4×4 maze run writes a dozen).
pub const CHUNK_BYTES: u64 = 256 * 1024;

/// rosbag2's QoS for a latched topic (`transient_local`, depth 1), as the
/// YAML it stores in a channel's `offered_qos_profiles`.
const LATCHED_QOS: &str = "- history: 1\n  depth: 1\n  reliability: 1\n  durability: 1\n  deadline:\n    sec: 2147483647\n    nsec: 4294967295\n  lifespan:\n    sec: 2147483647\n    nsec: 4294967295\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 2147483647\n    nsec: 4294967295\n  avoid_ros_namespace_conventions: false\n";

/// A recording that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {detail}")]
pub struct RecordingError {
    /// The file.
    pub path: String,
    /// What went wrong.
    pub detail: String,
}

/// An MCAP file being written, one channel per topic.
pub struct Recording<W: Write + Seek = BufWriter<File>> {
    writer: mcap::Writer<W>,
    path: PathBuf,
    /// Channel id and next sequence number of each topic.
    channels: HashMap<String, (u16, u32)>,
}

impl Recording {
    /// Creates the file at `path` (its folder must exist).
    pub fn create(path: &Path) -> Result<Recording, RecordingError> {
        let file = File::create(path).map_err(|e| error(path, &e.to_string()))?;
        Recording::new(BufWriter::new(file), path)
    }
}

impl<W: Write + Seek> Recording<W> {
    /// A recording into `writer`; `path` names it in errors.
    pub fn new(writer: W, path: &Path) -> Result<Recording<W>, RecordingError> {
        let options = mcap::WriteOptions::new()
            .profile("ros2")
            .library(concat!("slither ", env!("CARGO_PKG_VERSION")))
            // Uncompressed, as `ros2 bag record` writes by default; it keeps
            // a C compression library out of the build.
            .compression(None)
            .chunk_size(Some(CHUNK_BYTES));
        let writer = options.create(writer).map_err(|e| mcap_error(path, &e))?;
        Ok(Recording { writer, path: path.to_path_buf(), channels: HashMap::new() })
    }

    /// Writes `msg` on `topic` at `stamp_ns` (log and publish time).
    pub fn write<M: RosMessage>(&mut self, topic: &str, stamp_ns: u64, msg: &M) -> Result<(), RecordingError> {
        self.write_on(topic, false, stamp_ns, msg)
    }

    /// Like [`Recording::write`] on a latched topic (`transient_local`).
    pub fn write_latched<M: RosMessage>(&mut self, topic: &str, stamp_ns: u64, msg: &M) -> Result<(), RecordingError> {
        self.write_on(topic, true, stamp_ns, msg)
    }

    fn write_on<M: RosMessage>(&mut self, topic: &str, latched: bool, stamp_ns: u64, msg: &M) -> Result<(), RecordingError> {
        let data = cdr_bytes(msg).map_err(|e| error(&self.path, &format!("{topic}: {e}")))?;
        let (channel_id, sequence) = match self.channels.get_mut(topic) {
            Some(entry) => {
                entry.1 += 1;
                *entry
            }
            None => {
                let id = self.add_channel::<M>(topic, latched)?;
                self.channels.insert(topic.to_string(), (id, 0));
                (id, 0)
            }
        };
        let header = mcap::records::MessageHeader { channel_id, sequence, log_time: stamp_ns, publish_time: stamp_ns };
        self.writer.write_to_known_channel(&header, &data).map_err(|e| mcap_error(&self.path, &e))
    }

    fn add_channel<M: RosMessage>(&mut self, topic: &str, latched: bool) -> Result<u16, RecordingError> {
        let def = M::DEF;
        let schema = self.writer.add_schema(def.name, "ros2msg", def.schema().as_bytes()).map_err(|e| mcap_error(&self.path, &e))?;
        let mut metadata = BTreeMap::new();
        metadata.insert("offered_qos_profiles".to_string(), if latched { LATCHED_QOS.to_string() } else { String::new() });
        self.writer.add_channel(schema, topic, "cdr", &metadata).map_err(|e| mcap_error(&self.path, &e))
    }

    /// Writes the last chunk, the summary and its index, and flushes.
    pub fn finish(mut self) -> Result<(), RecordingError> {
        self.writer.finish().map_err(|e| mcap_error(&self.path, &e))?;
        let mut inner = self.writer.into_inner();
        inner.flush().map_err(|e| error(&self.path, &e.to_string()))
    }
}

fn error(path: &Path, detail: &str) -> RecordingError {
    RecordingError { path: path.display().to_string(), detail: detail.to_string() }
}

/// An MCAP error with its cause: the crate's own message ("I/O error from
/// writing") does not say that the disk is full; its source does.
fn mcap_error(path: &Path, e: &mcap::McapError) -> RecordingError {
    let mut detail = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(cause) = source {
        detail = format!("{detail}: {cause}");
        source = cause.source();
    }
    error(path, &detail)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros2::{Header, JointState, Time};
    use std::io::Cursor;

    /// A writer that fails after `left` bytes, as a full disk does.
    struct Full {
        inner: Cursor<Vec<u8>>,
        left: usize,
    }

    impl Write for Full {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if buf.len() > self.left {
                return Err(std::io::Error::new(std::io::ErrorKind::StorageFull, "No space left on device"));
            }
            self.left -= buf.len();
            self.inner.write(buf)
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    impl Seek for Full {
        fn seek(&mut self, pos: std::io::SeekFrom) -> std::io::Result<u64> {
            self.inner.seek(pos)
        }
    }

    fn joints(t_ns: u64) -> JointState {
        JointState {
            header: Header { stamp: Time::from_ns(t_ns), frame_id: String::new() },
            name: (1..=11).map(|j| format!("joint{j}")).collect(),
            position: vec![0.1; 11],
            velocity: vec![0.2; 11],
            effort: vec![0.3; 11],
        }
    }

    #[test]
    fn a_full_disk_is_an_error_naming_the_file() {
        let full = Full { inner: Cursor::new(Vec::new()), left: 4096 };
        let mut rec = Recording::new(full, Path::new("/mnt/full/run.mcap")).unwrap();
        let mut failed = None;
        for k in 0..20_000u64 {
            if let Err(e) = rec.write("/joint_states", k * 20_000_000, &joints(k * 20_000_000)) {
                failed = Some(e);
                break;
            }
        }
        let e = failed.or_else(|| rec.finish().err()).expect("a write past the space left fails");
        assert!(e.to_string().starts_with("/mnt/full/run.mcap: "), "{e}");
        assert!(e.to_string().contains("No space left"), "{e}");
    }

    #[test]
    fn messages_read_back_in_order_with_their_schema() {
        let mut rec = Recording::new(Cursor::new(Vec::new()), Path::new("mem.mcap")).unwrap();
        for k in 0..3u64 {
            rec.write("/joint_states", k * 20_000_000, &joints(k * 20_000_000)).unwrap();
        }
        rec.writer.finish().unwrap();
        let bytes = rec.writer.into_inner().into_inner();
        let messages: Vec<_> = mcap::MessageStream::new(&bytes).unwrap().map(|m| m.unwrap()).collect();
        assert_eq!(messages.len(), 3);
        for (k, m) in messages.iter().enumerate() {
            assert_eq!(m.log_time, k as u64 * 20_000_000);
            assert_eq!(m.channel.topic, "/joint_states");
            assert_eq!(m.channel.message_encoding, "cdr");
            let schema = m.channel.schema.as_ref().unwrap();
            assert_eq!(schema.name, "sensor_msgs/msg/JointState");
            assert_eq!(schema.encoding, "ros2msg");
            let back: JointState = crate::ros2::from_cdr_bytes(&m.data).unwrap();
            assert_eq!(back, joints(k as u64 * 20_000_000));
        }
    }
}
