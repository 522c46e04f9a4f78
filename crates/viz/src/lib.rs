//! # slither-viz — plots, replays and GIFs
//!
//! Turns plain data (time series, paths, maze walls) into PNG/SVG figures
//! ([`plot`], [`map`]), the self-contained HTML replay ([`replay`]) and
//! animated GIFs ([`anim`]).
//! Text uses the DejaVu Sans font committed under `assets/`, so no system
//! fonts are needed. Every file is written to a temporary name first and
//! renamed, so an interrupted run never leaves a half-written figure.

pub mod anim;
pub mod map;
pub mod plot;
pub mod replay;

pub use anim::save_gif;
pub use map::{MapFigure, save_map};
pub use plot::{LinePlot, Series, save_grid};
pub use replay::{Replay, ReplayFrame, save_replay};

use std::path::{Path, PathBuf};

/// Writes `path` through a temporary file in the same directory, so a kill
/// leaves either the old file or the new one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temp_path(path);
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path)
}

/// A sibling of `path` that keeps its extension (plotters picks the image
/// format from it): `dir/.name.tmp.ext`.
pub fn temp_path(path: &Path) -> PathBuf {
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    path.with_file_name(format!(".tmp-{}-{name}", std::process::id()))
}
