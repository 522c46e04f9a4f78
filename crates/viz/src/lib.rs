//! # slither-viz — drawing (layer 7 of 7: above sim, gait, plan and io)
//!
//! Plots, replays and GIFs, beside the front ends (the `slither` command
//! line draws through it). Turns plain data (time series, paths, maze walls,
//! plans, terrain) into PNG/SVG figures ([`plot`], [`map`]), the
//! self-contained HTML replay ([`replay`]) and animated GIFs ([`anim`]).
//! Text uses the DejaVu Sans font committed under `assets/`, so no system
//! fonts are needed. Every file is written to a temporary name first and
//! renamed, so an interrupted run never leaves a half-written figure.
//!
//! ```
//! use slither_viz::{LinePlot, Series};
//!
//! let dir = std::env::temp_dir().join(format!("slither-viz-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir).unwrap();
//! let path = dir.join("sine.svg"); // `.svg` gives SVG, anything else PNG
//! let points = (0..50).map(|i| (i as f64 * 0.1, (i as f64 * 0.1).sin())).collect();
//! LinePlot::new("A sine", "t (s)", "angle (rad)").with(Series::new("yaw", points)).save(&path).unwrap();
//! assert!(std::fs::metadata(&path).unwrap().len() > 0);
//! # std::fs::remove_dir_all(&dir).unwrap();
//! ```

/// The one colour scheme of the map figures (PNG/SVG), the GIF and the
/// replay page, RGB.
pub mod colours {
    /// Walls and occupied cells.
    pub const WALL: [u8; 3] = [40, 40, 40];
    /// Unknown cells.
    pub const UNKNOWN: [u8; 3] = [160, 160, 160];
    /// A true wall the robot's map does not hold (yet): drawn faint.
    pub const FAINT_WALL: [u8; 3] = [205, 205, 205];
    /// The A* plan.
    pub const PLAN: [u8; 3] = [56, 161, 105];
    /// Waypoints.
    pub const WAYPOINT: [u8; 3] = [221, 107, 32];
    /// The CoM trace.
    pub const TRACE: [u8; 3] = [120, 120, 210];
    /// Links on the ground.
    pub const BODY_LOW: [u8; 3] = [43, 108, 176];
    /// Links lifted.
    pub const BODY_HIGH: [u8; 3] = [229, 62, 62];
    /// The head.
    pub const HEAD: [u8; 3] = [15, 15, 15];
    /// The start marker.
    pub const START: [u8; 3] = [49, 130, 206];
    /// The goal marker.
    pub const GOAL: [u8; 3] = [197, 48, 48];
    /// Every colour by name, for the replay page's script.
    pub const NAMED: [(&str, [u8; 3]); 11] = [
        ("wall", WALL),
        ("unknown", UNKNOWN),
        ("faint_wall", FAINT_WALL),
        ("plan", PLAN),
        ("waypoint", WAYPOINT),
        ("trace", TRACE),
        ("body_low", BODY_LOW),
        ("body_high", BODY_HIGH),
        ("head", HEAD),
        ("start", START),
        ("goal", GOAL),
    ];
}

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
pub use replay::{KnownLayer, ReplayFrame, ReplayPage, save_replay};
pub use scheme::{SchemeLayer, save_scheme};

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

/// Why a figure, page or GIF could not be written. Every variant names the
/// file it was writing; the underlying cause, where there is one, is the
/// error's [`source`](std::error::Error::source).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum VizError {
    /// plotters could not draw the figure or encode the image.
    #[error("drawing {} failed: {message}", path.display())]
    Draw {
        /// The figure being written.
        path: PathBuf,
        /// What plotters reported.
        message: String,
    },
    /// The file could not be created, written or renamed into place.
    #[error("cannot write {}", path.display())]
    Io {
        /// The file being written.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// The GIF encoder failed (bad frame geometry or palette, or a write).
    #[error("cannot encode the GIF {}", path.display())]
    Gif {
        /// The GIF being written.
        path: PathBuf,
        /// Why.
        #[source]
        source: gif::EncodingError,
    },
}

impl VizError {
    /// An I/O failure writing `path`.
    pub(crate) fn io(path: &Path) -> impl FnOnce(std::io::Error) -> VizError + '_ {
        move |source| VizError::Io { path: path.to_path_buf(), source }
    }
}

impl From<slither_io::WriteError> for VizError {
    fn from(e: slither_io::WriteError) -> Self {
        VizError::Io { path: PathBuf::from(e.path), source: e.source }
    }
}

/// The result of everything in this crate that writes a file.
pub type Result<T, E = VizError> = std::result::Result<T, E>;

/// What plotters reported while drawing, before the file is attached
/// ([`save_panels`] turns it into [`VizError::Draw`]).
#[derive(Debug)]
pub(crate) struct DrawingFailed(String);

/// A figure plotters can draw on any backend (PNG or SVG).
pub(crate) trait Figure {
    /// Draws onto `root` (already sized; `present` is the caller's).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), DrawingFailed>
    where
        DB::ErrorType: 'static;
}

/// What plotters reports, kept for the error [`save_panels`] returns.
pub(crate) fn drawing_failed<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> DrawingFailed {
    DrawingFailed(format!("{e:?}"))
}

/// Writes `panels` as one image, `columns` per row, each `panel_px`: SVG
/// when `path` ends in `.svg`, PNG otherwise, through a temporary file.
pub(crate) fn save_panels<F: Figure>(path: &Path, panels: &[F], columns: usize, panel_px: (u32, u32)) -> Result<()> {
    plot::register_font();
    let columns = columns.clamp(1, panels.len().max(1));
    let rows = panels.len().div_ceil(columns).max(1);
    let size = (panel_px.0 * columns as u32, panel_px.1 * rows as u32);
    fn draw_all<DB: DrawingBackend, F: Figure>(
        root: DrawingArea<DB, Shift>,
        panels: &[F],
        rows: usize,
        columns: usize,
    ) -> Result<(), DrawingFailed>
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
    let drawn = if path.extension().is_some_and(|e| e == "svg") {
        draw_all(SVGBackend::new(&tmp, size).into_drawing_area(), panels, rows, columns)
    } else {
        draw_all(BitMapBackend::new(&tmp, size).into_drawing_area(), panels, rows, columns)
    };
    drawn.map_err(|DrawingFailed(message)| VizError::Draw { path: path.to_path_buf(), message })?;
    std::fs::rename(&tmp, path).map_err(VizError::io(path))
}

/// Every file is written through a temporary sibling and renamed (one
/// implementation, slither-io's), so a kill leaves either the old file or
/// the new one.
pub use slither_io::{AtomicFile, temp_path, write_atomic};

#[cfg(test)]
mod tests {
    use super::*;
    use slither_plan::{Maze, MazeConfig, OccupancyGrid};

    #[test]
    fn one_colour_scheme_across_map_figure_gif_and_replay_page() {
        let grid = OccupancyGrid::from_maze(&Maze::kruskal(3, 3, 1, MazeConfig::default()), 0.1);
        let dir = std::env::temp_dir().join(format!("slither-colours-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = vec![(1.5, 1.5), (7.5, 7.5)];
        let fig = MapFigure { path: path.clone(), trace: path.clone(), goal: Some((7.5, 7.5)), ..Default::default() };
        save_map_figure(&dir.join("m.svg"), &grid, &fig).unwrap();
        let svg = std::fs::read_to_string(dir.join("m.svg")).unwrap();
        let hex = |[r, g, b]: [u8; 3]| format!("#{r:02X}{g:02X}{b:02X}");
        for c in [colours::PLAN, colours::TRACE, colours::GOAL] {
            assert!(svg.contains(&hex(c)), "map figure uses {}", hex(c));
        }
        let page = ReplayPage {
            title: "t".into(),
            grid: &grid,
            path,
            waypoints: vec![],
            start: (1.5, 1.5),
            goal: (7.5, 7.5),
            frames: vec![],
            ground: None,
            known: None,
        };
        save_replay(&dir.join("r.html"), &page).unwrap();
        let html = std::fs::read_to_string(dir.join("r.html")).unwrap();
        let [r, g, b] = colours::PLAN;
        assert!(html.contains(&format!("rgb({r},{g},{b})")) && !html.contains("{{"), "replay legend from the scheme");
        assert!(html.contains(&format!("\"plan\":[{r},{g},{b}]")), "replay script gets the scheme");
        save_gif(&dir.join("g.gif"), &page, 100, 1, 50).unwrap();
        let decoder = gif::DecodeOptions::new().read_info(std::fs::File::open(dir.join("g.gif")).unwrap()).unwrap();
        let palette = decoder.global_palette().unwrap().to_vec();
        assert!(palette.chunks(3).any(|c| c == colours::PLAN), "GIF palette has the plan colour");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn errors_name_the_file_that_could_not_be_written() {
        let grid = OccupancyGrid::from_maze(&Maze::kruskal(3, 3, 1, MazeConfig::default()), 0.1);
        let dir = std::env::temp_dir().join(format!("slither-viz-missing-{}", std::process::id())).join("no-such-dir");
        let chain = |e: &VizError| {
            let mut text = e.to_string();
            let mut cause = std::error::Error::source(e);
            while let Some(c) = cause {
                text += &format!(": {c}");
                cause = c.source();
            }
            text
        };
        let page = ReplayPage {
            title: "t".into(),
            grid: &grid,
            path: vec![],
            waypoints: vec![],
            start: (1.5, 1.5),
            goal: (7.5, 7.5),
            frames: vec![],
            ground: None,
            known: None,
        };
        let plot = LinePlot::new("t", "x", "y").with(Series::new("s", vec![(0.0, 0.0), (1.0, 1.0)]));
        for name in ["p.png", "p.svg"] {
            let path = dir.join(name);
            let e = plot.save(&path).unwrap_err();
            assert!(matches!(&e, VizError::Draw { path: p, .. } if *p == path), "{e:?}");
            assert!(e.to_string().starts_with(&format!("drawing {} failed: ", path.display())), "{e}");
        }
        let path = dir.join("m.svg");
        let e = save_map_figure(&path, &grid, &MapFigure::default()).unwrap_err();
        assert!(e.to_string().contains(&path.display().to_string()), "{e}");
        for (path, e) in [
            (dir.join("g.gif"), save_gif(&dir.join("g.gif"), &page, 100, 1, 50).unwrap_err()),
            (dir.join("r.html"), save_replay(&dir.join("r.html"), &page).unwrap_err()),
        ] {
            assert!(matches!(&e, VizError::Io { path: p, .. } if *p == path), "{e:?}");
            assert_eq!(e.to_string(), format!("cannot write {}", path.display()));
            assert!(chain(&e).len() > e.to_string().len() + 2, "the OS reason follows: {}", chain(&e));
        }
        assert!(!dir.exists());
    }
}
