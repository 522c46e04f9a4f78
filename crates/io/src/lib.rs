//! # slither-io — files (the bottom layer, beside sim, gait and plan)
//!
//! What every layer above writes or reads, with no knowledge of robots or
//! learning, so that learn and viz share it without depending on each other:
//! - [`write_atomic`] and [`AtomicFile`]: a file written whole or not at all;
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

use std::io::Write;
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
    let mut file = AtomicFile::create(path)?;
    file.write_all(bytes).map_err(|source| file.error(source))?;
    file.finish()
}

/// A file written piece by piece into its temporary sibling
/// ([`temp_path`]), buffered, and renamed into place by
/// [`AtomicFile::finish`]: a reader never sees half of it. Dropped
/// unfinished (an error, or a run that failed), it removes the sibling.
pub struct AtomicFile {
    path: PathBuf,
    tmp: PathBuf,
    out: Option<std::io::BufWriter<std::fs::File>>,
}

impl AtomicFile {
    /// Starts writing `path` (its folder must exist).
    pub fn create(path: &Path) -> Result<AtomicFile, WriteError> {
        let tmp = temp_path(path);
        let file = std::fs::File::create(&tmp).map_err(|source| WriteError { path: path.display().to_string(), source })?;
        Ok(AtomicFile { path: path.to_path_buf(), tmp, out: Some(std::io::BufWriter::new(file)) })
    }

    /// `source` as the error of writing this file.
    pub fn error(&self, source: std::io::Error) -> WriteError {
        WriteError { path: self.path.display().to_string(), source }
    }

    /// Flushes and renames the file into place.
    pub fn finish(mut self) -> Result<(), WriteError> {
        let flushed = self.out.take().map_or(Ok(()), |mut out| out.flush());
        let done = flushed.and_then(|()| std::fs::rename(&self.tmp, &self.path));
        if done.is_err() {
            let _ = std::fs::remove_file(&self.tmp);
        }
        done.map_err(|source| self.error(source))
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.out.as_mut().map_or(Ok(0), |out| out.write(buf))
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.out.as_mut().map_or(Ok(()), |out| out.flush())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.out.take().is_some() {
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_atomic_file_appears_whole_on_finish_and_not_at_all_when_dropped() {
        let dir = std::env::temp_dir().join(format!("slither-io-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.txt");
        let mut file = AtomicFile::create(&path).unwrap();
        file.write_all(b"half").unwrap();
        assert!(!path.exists(), "nothing at the path before finish");
        file.write_all(b" and half").unwrap();
        file.finish().unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"half and half");
        let mut dropped = AtomicFile::create(&dir.join("b.txt")).unwrap();
        dropped.write_all(b"never").unwrap();
        drop(dropped);
        let names: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, ["a.txt"], "a dropped file leaves nothing");
        std::fs::remove_dir_all(&dir).ok();
    }
}
