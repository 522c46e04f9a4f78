//! Top-view map figures: occupancy, inflation, plan, waypoints, traces.

use std::path::Path;

use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use slither_plan::planner::{INSCRIBED, LETHAL};
use slither_plan::{Cell, CostMap, OccupancyGrid, Waypoint};

use crate::colours::{GOAL, PLAN, START, TRACE, WAYPOINT};
use crate::plot::palette;
use crate::{DrawingFailed, Figure, Result, drawing_failed, save_panels};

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
    /// Draw only this window, [(x_min, y_min), (x_max, y_max)] in m
    /// (default: the whole grid).
    pub view: Option<[(f64, f64); 2]>,
    /// A labelled rectangle to point at (a junction, a region), m.
    pub highlight: Option<(String, [(f64, f64); 2])>,
    /// Per-cell ground codes (`crate::ground`) to shade free cells with.
    pub ground: Option<&'a [u8]>,
    /// The map as the robot knew it (same cells as the grid): drawn in its
    /// place, unknown grey, with the true walls it does not hold faint.
    pub known: Option<&'a OccupancyGrid>,
}

impl<'a> MapFigure<'a> {
    /// A planner's view titled `title`: `plan` (path, numbered waypoints,
    /// start and goal) over the inflation `costs` it was planned on.
    pub fn of_plan(title: String, plan: &slither_plan::Plan, costs: &'a CostMap) -> MapFigure<'a> {
        MapFigure {
            title,
            costs: Some(costs),
            path: plan.path.clone(),
            waypoints: plan.waypoints.clone(),
            start: Some(plan.start),
            goal: Some(plan.goal),
            ..Default::default()
        }
    }
}

impl MapFigure<'_> {
    /// The drawn window: `view`, or the grid's extent.
    fn window(&self, grid: &OccupancyGrid) -> [(f64, f64); 2] {
        let (ex, ey) = grid.extent_m();
        let (x0, y0) = (grid.origin[0], grid.origin[1]);
        self.view.unwrap_or([(x0, y0), (x0 + ex, y0 + ey)])
    }
}

fn rgb([r, g, b]: [u8; 3]) -> RGBColor {
    RGBColor(r, g, b)
}

/// Colour of one map cell for the figure.
/// What a cell is drawn as: its state, or a true wall the robot's map
/// does not hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shown {
    /// The cell's (known) state.
    Cell(Cell),
    /// A true wall the map has as free or unknown.
    FaintWall,
}

/// How a cell of the true map `truth` is drawn when the robot knows it as
/// `known` (None: the true map is drawn).
pub fn known_cell(truth: Cell, known: Option<Cell>) -> Shown {
    match known {
        None => Shown::Cell(truth),
        Some(Cell::Occupied) => Shown::Cell(Cell::Occupied),
        Some(_) if truth != Cell::Free => Shown::FaintWall,
        Some(state) => Shown::Cell(state),
    }
}

fn cell_colour(cell: Cell, cost: Option<u8>) -> RGBColor {
    match (cell, cost) {
        (Cell::Occupied, _) => rgb(crate::colours::WALL),
        (Cell::Unknown, _) => rgb(crate::colours::UNKNOWN),
        (Cell::Free, Some(LETHAL | INSCRIBED)) => RGBColor(240, 170, 170),
        (Cell::Free, Some(c)) if c > 0 => {
            // Eight shades: enough to read the gradient, few enough to merge.
            let t = (c as f64 / 252.0 * 8.0).ceil() / 8.0;
            RGBColor((255.0 - 60.0 * t) as u8, (255.0 - 30.0 * t) as u8, 255)
        }
        _ => WHITE,
    }
}

/// Writes the figure, at most about 1000 px across: SVG when `path` ends in
/// `.svg`, PNG otherwise. A legend names each mark; the colours are the
/// palette's, as in the GIF and the replay page.
pub fn save_map_figure(path: &Path, grid: &OccupancyGrid, fig: &MapFigure) -> Result<()> {
    let [(x0, y0), (x1, y1)] = fig.window(grid);
    let scale = 900.0 / (x1 - x0).max(y1 - y0);
    let size = (((x1 - x0) * scale) as u32 + 100, ((y1 - y0) * scale) as u32 + 90);
    save_map_panels(path, &[(grid, fig.clone())], 1, size)
}

/// Writes several maps as panels of one figure, `columns` per row, each
/// panel `panel_px` pixels; `.svg` gives SVG.
pub fn save_map_panels(path: &Path, panels: &[(&OccupancyGrid, MapFigure)], columns: usize, panel_px: (u32, u32)) -> Result<()> {
    save_panels(path, panels, columns, panel_px)
}

impl Figure for (&OccupancyGrid, MapFigure<'_>) {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, plotters::coord::Shift>) -> Result<(), DrawingFailed>
    where
        DB::ErrorType: 'static,
    {
        draw_map(root, self.0, &self.1)
    }
}

/// The map's non-white cells inside the window as filled rectangles, one
/// block of cells about a pixel wide each (`scale` px per m); runs of equal
/// colour along a row, merged with the same run in the rows below, become
/// one rectangle, so an SVG of a large grid stays small.
fn cell_rects(grid: &OccupancyGrid, fig: &MapFigure, scale: f64) -> Vec<Rectangle<(f64, f64)>> {
    let [(x0, y0), (x1, y1)] = fig.window(grid);
    let (gx, gy) = (grid.origin[0], grid.origin[1]);
    let block = ((1.0 / (scale * grid.resolution_m)).ceil() as usize).max(1);
    let res = grid.resolution_m;
    let cell_range = |lo: f64, hi: f64, origin: f64, n: usize| {
        let a = ((lo - origin) / res).floor().max(0.0) as usize;
        let b = (((hi - origin) / res).ceil().max(0.0) as usize).min(n);
        a..b
    };
    let b = block as f64 * res;
    let mut rects = Vec::new();
    // Open rectangles: (x from, x to, colour bits) → y from.
    let mut open: std::collections::BTreeMap<(u64, u64, u32), f64> = std::collections::BTreeMap::new();
    let key = |from: f64, to: f64, c: RGBColor| (from.to_bits(), to.to_bits(), (c.0 as u32) << 16 | (c.1 as u32) << 8 | c.2 as u32);
    let colour_of = |k: (u64, u64, u32)| RGBColor((k.2 >> 16) as u8, (k.2 >> 8) as u8, k.2 as u8);
    let mut ay = y0;
    for j in cell_range(y0, y1, gy, grid.height).step_by(block) {
        ay = gy + j as f64 * res;
        let mut row: Vec<(f64, f64, RGBColor)> = Vec::new();
        for i in cell_range(x0, x1, gx, grid.width).step_by(block) {
            let k = j * grid.width + i;
            let colour = match (known_cell(grid.cells[k], fig.known.map(|m| m.cells[k])), fig.ground) {
                (Shown::Cell(Cell::Free), Some(codes)) if fig.costs.is_none() => {
                    let [r, g, b] = crate::ground::ground_rgb(codes[k]);
                    RGBColor(r, g, b)
                }
                (Shown::Cell(cell), _) => cell_colour(cell, fig.costs.map(|c| c.cost[k])),
                (Shown::FaintWall, _) => rgb(crate::colours::FAINT_WALL),
            };
            let ax = (gx + i as f64 * res).max(x0);
            match row.last_mut() {
                Some(r) if r.2 == colour => r.1 = (ax + b).min(x1),
                _ => row.push((ax, (ax + b).min(x1), colour)),
            }
        }
        let keys: Vec<(u64, u64, u32)> = row.iter().filter(|r| r.2 != WHITE).map(|r| key(r.0, r.1, r.2)).collect();
        open.retain(|k, from_y| {
            let keep = keys.contains(k);
            if !keep {
                rects.push(Rectangle::new(
                    [(f64::from_bits(k.0), from_y.max(y0)), (f64::from_bits(k.1), ay.min(y1))],
                    colour_of(*k).filled(),
                ));
            }
            keep
        });
        for k in keys {
            open.entry(k).or_insert(ay);
        }
    }
    for (k, from_y) in open {
        rects.push(Rectangle::new([(f64::from_bits(k.0), from_y.max(y0)), (f64::from_bits(k.1), (ay + b).min(y1))], colour_of(k).filled()));
    }
    rects
}

fn draw_map<DB: DrawingBackend>(
    root: &DrawingArea<DB, plotters::coord::Shift>,
    grid: &OccupancyGrid,
    fig: &MapFigure,
) -> Result<(), DrawingFailed>
where
    DB::ErrorType: 'static,
{
    let [(x0, y0), (x1, y1)] = fig.window(grid);
    let (w_px, h_px) = root.dim_in_pixel();
    let scale = ((w_px as f64 - 70.0) / (x1 - x0)).min((h_px as f64 - 80.0) / (y1 - y0)).max(1e-3);
    let err = drawing_failed;
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(root)
        .caption(&fig.title, ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart.configure_mesh().disable_mesh().x_desc("x (m)").y_desc("y (m)").label_style(("sans-serif", 13)).draw().map_err(err)?;
    chart.draw_series(cell_rects(grid, fig, scale)).map_err(err)?;
    if let Some((label, [a, b])) = &fig.highlight {
        let c = palette(4);
        chart
            .draw_series([Rectangle::new([*a, *b], c.stroke_width(3))])
            .map_err(err)?
            .label(label.as_str())
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], c.stroke_width(2)));
    }
    for (line, colour, name) in [(&fig.trace, rgb(TRACE), "CoM trace"), (&fig.path, rgb(PLAN), "A* plan")] {
        if !line.is_empty() {
            chart
                .draw_series(LineSeries::new(line.iter().copied(), colour.stroke_width(2)))
                .map_err(err)?
                .label(name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
        }
    }
    draw_points(&mut chart, fig, [(x0, y0), (x1, y1)])?;
    if !(fig.trace.is_empty() && fig.path.is_empty() && fig.waypoints.is_empty() && fig.start.is_none() && fig.goal.is_none()) {
        chart
            .configure_series_labels()
            .position(legend_corner([(x0, y0), (x1, y1)], &[fig.start, fig.goal]))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

/// The numbered waypoints and the start and goal markers inside `window`.
fn draw_points<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    fig: &MapFigure,
    [(x0, y0), (x1, y1)]: [(f64, f64); 2],
) -> Result<(), DrawingFailed>
where
    DB::ErrorType: 'static,
{
    let err = drawing_failed;
    let inside = |(x, y): (f64, f64)| x >= x0 && x <= x1 && y >= y0 && y <= y1;
    let mut labelled = false;
    for (n, w) in fig.waypoints.iter().enumerate().filter(|(_, w)| inside((w.x, w.y))) {
        let marks = chart.draw_series([Circle::new((w.x, w.y), 5, rgb(WAYPOINT).filled())]).map_err(err)?;
        if !labelled {
            labelled = true;
            marks.label("waypoints").legend(|(x, y)| Circle::new((x + 10, y), 5, rgb(WAYPOINT).filled()));
        }
        chart.draw_series([Text::new(format!("{}", n + 1), (w.x, w.y), ("sans-serif", 12).into_font().color(&BLACK))]).map_err(err)?;
    }
    for (p, c, name) in [(fig.start, rgb(START), "start"), (fig.goal, rgb(GOAL), "goal")] {
        if let Some(p) = p.filter(|&p| inside(p)) {
            chart
                .draw_series([TriangleMarker::new(p, 9, c.filled())])
                .map_err(err)?
                .label(name)
                .legend(move |(x, y)| TriangleMarker::new((x + 10, y), 7, c.filled()));
        }
    }
    Ok(())
}

/// The corner of `window` farthest from the start and goal markers, where
/// the legend hides neither.
fn legend_corner(window: [(f64, f64); 2], marks: &[Option<(f64, f64)>]) -> SeriesLabelPosition {
    let [(x0, y0), (x1, y1)] = window;
    let corners = [
        ((x1, y1), SeriesLabelPosition::UpperRight),
        ((x0, y1), SeriesLabelPosition::UpperLeft),
        ((x1, y0), SeriesLabelPosition::LowerRight),
        ((x0, y0), SeriesLabelPosition::LowerLeft),
    ];
    let clearance = |c: (f64, f64)| marks.iter().flatten().map(|m| (m.0 - c.0).hypot(m.1 - c.1)).fold(f64::INFINITY, f64::min);
    corners.into_iter().max_by(|a, b| clearance(a.0).total_cmp(&clearance(b.0))).map(|c| c.1).unwrap_or(SeriesLabelPosition::UpperRight)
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
        save_map_figure(&dir.join("m.svg"), &grid, &fig).unwrap();
        let svg = std::fs::read_to_string(dir.join("m.svg")).unwrap();
        assert!(svg.starts_with("<svg"), "{}", &svg[..40.min(svg.len())]);
        for label in ["CoM trace", "A* plan", "start", "goal"] {
            assert!(svg.contains(label), "legend names {label}");
        }
        save_map_figure(&dir.join("m.png"), &grid, &fig).unwrap();
        assert_eq!(&std::fs::read(dir.join("m.png")).unwrap()[1..4], b"PNG");
        std::fs::remove_dir_all(&dir).ok();
    }
}
