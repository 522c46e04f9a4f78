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

/// Writes the figure, at most about 1000 px across: SVG when `path` ends in
/// `.svg`, PNG otherwise. A legend names each mark; the colours are the
/// palette's, as in the GIF and the replay page.
pub fn save_map(path: &Path, grid: &OccupancyGrid, fig: &MapFigure) -> Result<()> {
    register_font();
    let (ex, ey) = grid.extent_m();
    let scale = 900.0 / ex.max(ey);
    let size = ((ex * scale) as u32 + 100, (ey * scale) as u32 + 90);
    let tmp = temp_path(path);
    if path.extension().is_some_and(|e| e == "svg") {
        draw_map(SVGBackend::new(&tmp, size).into_drawing_area(), grid, fig, scale)?;
    } else {
        draw_map(BitMapBackend::new(&tmp, size).into_drawing_area(), grid, fig, scale)?;
    }
    std::fs::rename(&tmp, path).with_context(|| format!("cannot write {}", path.display()))
}

fn draw_map<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    grid: &OccupancyGrid,
    fig: &MapFigure,
    scale: f64,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let (ex, ey) = grid.extent_m();
    let (x0, y0) = (grid.origin[0], grid.origin[1]);
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| anyhow::anyhow!("drawing failed: {e:?}");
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
    let line_legend = |c: RGBColor| move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2));
    if !fig.trace.is_empty() {
        chart
            .draw_series(LineSeries::new(fig.trace.iter().copied(), palette(0).stroke_width(2)))
            .map_err(err)?
            .label("CoM trace")
            .legend(line_legend(palette(0)));
    }
    if !fig.path.is_empty() {
        chart
            .draw_series(LineSeries::new(fig.path.iter().copied(), palette(1).stroke_width(2)))
            .map_err(err)?
            .label("A* plan")
            .legend(line_legend(palette(1)));
    }
    for (n, w) in fig.waypoints.iter().enumerate() {
        let marks = chart.draw_series([Circle::new((w.x, w.y), 5, palette(2).filled())]).map_err(err)?;
        if n == 0 {
            marks.label("waypoints").legend(|(x, y)| Circle::new((x + 10, y), 5, palette(2).filled()));
        }
        chart.draw_series([Text::new(format!("{}", n + 1), (w.x, w.y), ("sans-serif", 12).into_font().color(&BLACK))]).map_err(err)?;
    }
    for (p, c, name) in [(fig.start, palette(3), "start"), (fig.goal, palette(1), "goal")] {
        if let Some(p) = p {
            chart
                .draw_series([TriangleMarker::new(p, 9, c.filled())])
                .map_err(err)?
                .label(name)
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 7, c.filled()));
        }
    }
    if !(fig.trace.is_empty() && fig.path.is_empty() && fig.waypoints.is_empty() && fig.start.is_none() && fig.goal.is_none()) {
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use slither_plan::{Maze, MazeConfig};

    #[test]
    fn writes_png_and_svg_maps_with_a_legend() {
        let maze = Maze::kruskal(3, 3, 1, MazeConfig::default());
        let grid = OccupancyGrid::from_maze(&maze, 0.1);
        let fig = MapFigure {
            title: "3×3".into(),
            path: vec![(1.5, 1.5), (7.5, 7.5)],
            trace: vec![(1.5, 1.5), (2.0, 2.5)],
            start: Some((1.5, 1.5)),
            goal: Some((7.5, 7.5)),
            ..Default::default()
        };
        let dir = std::env::temp_dir().join(format!("slither-viz-map-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        save_map(&dir.join("m.svg"), &grid, &fig).unwrap();
        let svg = std::fs::read_to_string(dir.join("m.svg")).unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..40.min(svg.len())]);
        for label in ["CoM trace", "A* plan", "start", "goal"] {
            assert!(svg.contains(label), "legend names {label}");
        }
        save_map(&dir.join("m.png"), &grid, &fig).unwrap();
        assert_eq!(&std::fs::read(dir.join("m.png")).unwrap()[1..4], b"PNG");
        std::fs::remove_dir_all(&dir).ok();
    }
}
