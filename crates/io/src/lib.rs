//! # slither-io — files (the bottom layer, beside sim, gait and plan)
//!
//! What every layer above writes or reads, with no knowledge of robots or
//! learning, so that learn and viz share it without depending on each other:
//! - [`write_atomic`]: a file written whole or not at all;
//! - [`csv`]: records through serde, columns by name;
//! - [`tensorboard`]: TensorBoard event files of scalars;
//! - [`ros2`] and [`recording`]: ROS 2 messages in MCAP files;
//! - [`toml_error`]: a TOML parse error as one line with its place;
//!   [`merge_toml`]: settings over defaults, table by table.
//!
//! ```
//! let dir = std::env::temp_dir().join(format!("slither-io-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let path = dir.join("hello.txt");
//! slither_io::write_atomic(&path, b"hello").unwrap();
//! assert_eq!(std::fs::read(&path).unwrap(), b"hello");
//! # std::fs::remove_dir_all(&dir).unwrap();
//! ```

use std::path::{Path, PathBuf};

pub mod csv;
pub mod recording;
pub mod ros2;
pub mod tensorboard;

/// A file that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {source}")]
pub struct WriteError {
    /// The file.
    pub path: String,
    /// Why.
    #[source]
    pub source: std::io::Error,
}

/// Writes to a temporary sibling, then renames, so a reader (or a kill)
/// never sees half a file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let io = |source| WriteError { path: path.display().to_string(), source };
    let tmp = temp_path(path);
    std::fs::write(&tmp, bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}

/// [`write_atomic`] for a file written piece by piece: `write` fills a
/// buffered writer on the temporary sibling, which is renamed into place
/// only if every write and the flush succeeded.
pub fn write_atomic_with(
    path: &Path,
    write: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> std::io::Result<()>,
) -> Result<(), WriteError> {
    use std::io::Write as _;
    let io = |source| WriteError { path: path.display().to_string(), source };
    let tmp = temp_path(path);
    let mut out = std::io::BufWriter::new(std::fs::File::create(&tmp).map_err(io)?);
    let written = write(&mut out).and_then(|()| out.flush());
    drop(out);
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(io(e));
    }
    std::fs::rename(&tmp, path).map_err(io)
}

/// The temporary sibling [`write_atomic`] writes first: `dir/.tmp-PID-name`,
/// keeping the extension (plotters picks the image format from it).
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".tmp-{}-{name}", std::process::id()))
}

/// A TOML error as one line with its place: "line 3, column 12: …".
pub fn toml_error(text: &str, e: &toml::de::Error) -> String {
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("line {line}, column {column}: {}", e.message())
        }
        None => e.message().to_string(),
    }
}

/// Overlays `over` on `base`, table by table: a key `over` sets replaces
/// `base`'s (arrays whole), a table merges into `base`'s table. How every
/// settings file (training configs, params files) lays itself over the
/// defaults, so a key it leaves out keeps the default at any depth.
pub fn merge_toml(base: &mut toml::Table, over: &toml::Table) {
    for (key, value) in over {
        match (base.get_mut(key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge_toml(b, o),
            _ => {
                base.insert(key.clone(), value.clone());
            }
        }
    }
}
