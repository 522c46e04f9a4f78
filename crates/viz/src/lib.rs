//! # slither-viz — plots, replays and GIFs
//!
//! Turns plain data (time series, paths, maze walls) into PNG/SVG figures
//! ([`plot`], [`map`]), the self-contained HTML replay ([`replay`]) and
//! animated GIFs ([`anim`]).
//! Text uses the DejaVu Sans font committed under `assets/`, so no system
//! fonts are needed. Every file is written to a temporary name first and
//! renamed, so an interrupted run never leaves a half-written figure.

pub mod anim;
pub mod ground;
pub mod map;
pub mod plot;
pub mod replay;
pub mod runs;
pub mod scheme;

pub use anim::save_gif;
pub use map::{MapFigure, save_map_figure, save_map_panels};
pub use plot::{LinePlot, Series, save_grid};
pub use replay::{ReplayFrame, ReplayPage, save_replay};
pub use scheme::{SchemeLayer, save_scheme};

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use plotters::coord::Shift;
use plotters::prelude::*;

/// A figure plotters can draw on any backend (PNG or SVG).
pub(crate) trait Figure {
    /// Draws onto `root` (already sized; `present` is the caller's).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static;
}

/// What plotters reports, as an error for people.
pub(crate) fn drawing_failed<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> anyhow::Error {
    anyhow::anyhow!("drawing failed: {e:?}")
}

/// Writes `panels` as one image, `columns` per row, each `panel_px`: SVG
/// when `path` ends in `.svg`, PNG otherwise, through a temporary file.
pub(crate) fn save_panels<F: Figure>(path: &Path, panels: &[F], columns: usize, panel_px: (u32, u32)) -> anyhow::Result<()> {
    plot::register_font();
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    let size = (panel_px.0 * columns as u32, panel_px.1 * rows as u32);
    fn draw_all<DB: DrawingBackend, F: Figure>(
        root: DrawingArea<DB, Shift>,
        panels: &[F],
        rows: usize,
        columns: usize,
    ) -> anyhow::Result<()>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE).map_err(drawing_failed)?;
        for (area, panel) in root.split_evenly((rows, columns)).iter().zip(panels) {
            panel.draw(area)?;
        }
        root.present().map_err(drawing_failed)
    }
    let tmp = temp_path(path);
    if path.extension().is_some_and(|e| e == "svg") {
        draw_all(SVGBackend::new(&tmp, size).into_drawing_area(), panels, rows, columns)?;
    } else {
        draw_all(BitMapBackend::new(&tmp, size).into_drawing_area(), panels, rows, columns)?;
    }
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))
}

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
