//! Top-view map figures: occupancy, inflation, plan, waypoints, traces.

use std::path::Path;

use anyhow::{Context, Result};
use plotters::prelude::*;
use slither_plan::planner::{INSCRIBED, LETHAL};
use slither_plan::{Cell, CostMap, OccupancyGrid, Waypoint};

use crate::plot::{palette, register_font};
use crate::temp_path;

/// What to draw over the map.
#[derive(Clone, Debug, Default)]
pub struct MapFigure<'a> {
    /// Caption.
    pub title: String,
    /// Inflation costs to shade (the planner's view), if any.
    pub costs: Option<&'a CostMap>,
    /// The planned path, m.
    pub path: Vec<(f64, f64)>,
    /// Waypoints, numbered in order.
    pub waypoints: Vec<Waypoint>,
    /// A trajectory (e.g. the CoM trace), m.
    pub trace: Vec<(f64, f64)>,
    /// Start and goal markers, m.
    pub start: Option<(f64, f64)>,
    /// Goal marker, m.
    pub goal: Option<(f64, f64)>,
}

/// Colour of one map cell for the figure.
fn cell_colour(cell: Cell, cost: Option<u8>) -> RGBColor {
    match (cell, cost) {
        (Cell::Occupied, _) => RGBColor(30, 30, 30),
        (Cell::Unknown, _) => RGBColor(150, 150, 150),
        (Cell::Free, Some(LETHAL | INSCRIBED)) => RGBColor(240, 170, 170),
        (Cell::Free, Some(c)) if c > 0 => {
            let t = c as f64 / 252.0;
            RGBColor((255.0 - 60.0 * t) as u8, (255.0 - 30.0 * t) as u8, 255)
        }
        _ => WHITE,
    }
}

/// Writes the figure as PNG, at most about 1000 px across.
pub fn save_map(path: &Path, grid: &OccupancyGrid, fig: &MapFigure) -> Result<()> {
    register_font();
    let (ex, ey) = grid.extent_m();
    let (x0, y0) = (grid.origin[0], grid.origin[1]);
    let plot_px = 900.0;
    let scale = plot_px / ex.max(ey);
    let size = ((ex * scale) as u32 + 100, (ey * scale) as u32 + 90);
    let tmp = temp_path(path);
    {
        let root = BitMapBackend::new(&tmp, size).into_drawing_area();
        let err = |e: DrawingAreaErrorKind<_>| anyhow::anyhow!("drawing failed: {e:?}");
        root.fill(&WHITE).map_err(err)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(&fig.title, ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(45)
            .build_cartesian_2d(x0..x0 + ex, y0..y0 + ey)
            .map_err(err)?;
        chart.configure_mesh().disable_mesh().x_desc("x (m)").y_desc("y (m)").label_style(("sans-serif", 13)).draw().map_err(err)?;
        // One rectangle per block of cells about a pixel wide.
        let block = ((1.0 / (scale * grid.resolution_m)).ceil() as usize).max(1);
        let res = grid.resolution_m;
        let mut rects = Vec::new();
        for j in (0..grid.height).step_by(block) {
            for i in (0..grid.width).step_by(block) {
                let k = j * grid.width + i;
                let colour = cell_colour(grid.cells[k], fig.costs.map(|c| c.cost[k]));
                if colour != WHITE {
                    let (ax, ay) = (x0 + i as f64 * res, y0 + j as f64 * res);
                    let b = block as f64 * res;
                    rects.push(Rectangle::new([(ax, ay), (ax + b, ay + b)], colour.filled()));
                }
            }
        }
        chart.draw_series(rects).map_err(err)?;
        if !fig.trace.is_empty() {
            chart.draw_series(LineSeries::new(fig.trace.iter().copied(), palette(0).stroke_width(2))).map_err(err)?;
        }
        if !fig.path.is_empty() {
            chart.draw_series(LineSeries::new(fig.path.iter().copied(), palette(1).stroke_width(2))).map_err(err)?;
        }
        for (n, w) in fig.waypoints.iter().enumerate() {
            chart.draw_series([Circle::new((w.x, w.y), 5, palette(2).filled())]).map_err(err)?;
            chart.draw_series([Text::new(format!("{}", n + 1), (w.x, w.y), ("sans-serif", 12).into_font().color(&BLACK))]).map_err(err)?;
        }
        for (p, c) in [(fig.start, palette(3)), (fig.goal, palette(1))] {
            if let Some(p) = p {
                chart.draw_series([TriangleMarker::new(p, 9, c.filled())]).map_err(err)?;
            }
        }
        root.present().map_err(err)?;
    }
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))
}
