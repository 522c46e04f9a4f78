//! An animated GIF of a navigation run (the README's demo picture): the map
//! from above, the plan, the CoM trace and the body, with a small fixed
//! palette so frames need no colour quantisation.

use std::path::Path;

use slither_plan::Cell;

use crate::replay::ReplayPage;
use crate::{Result, VizError};

/// Palette indices.
const WHITE: u8 = 0;
const WALL: u8 = 1;
const UNKNOWN: u8 = 2;
const PLAN: u8 = 3;
const WAYPOINT: u8 = 4;
const TRACE: u8 = 5;
const BODY_LOW: u8 = 6;
const BODY_HIGH: u8 = 7;
const HEAD: u8 = 8;
const GOAL: u8 = 9;
const FAINT_WALL: u8 = 10;
/// Ground code c (crate::ground) is palette entry GROUND + c.
const GROUND: u8 = 11;
/// The palette's first entries, in index order (crate::colours).
const FIXED: [[u8; 3]; 11] = {
    use crate::colours::*;
    [[255, 255, 255], WALL, UNKNOWN, PLAN, WAYPOINT, TRACE, BODY_LOW, BODY_HIGH, HEAD, GOAL, FAINT_WALL]
};

struct Canvas {
    w: usize,
    h: usize,
    px: Vec<u8>,
}

impl Canvas {
    fn set(&mut self, x: i64, y: i64, c: u8) {
        if x >= 0 && y >= 0 && (x as usize) < self.w && (y as usize) < self.h {
            self.px[y as usize * self.w + x as usize] = c;
        }
    }

    fn disc(&mut self, x: f64, y: f64, r: f64, c: u8) {
        let ri = r.ceil() as i64;
        for dy in -ri..=ri {
            for dx in -ri..=ri {
                if (dx * dx + dy * dy) as f64 <= r * r {
                    self.set(x.round() as i64 + dx, y.round() as i64 + dy, c);
                }
            }
        }
    }

    fn line(&mut self, a: (f64, f64), b: (f64, f64), r: f64, c: u8) {
        let steps = ((b.0 - a.0).abs().max((b.1 - a.1).abs()).ceil() as usize).max(1);
        for k in 0..=steps {
            let t = k as f64 / steps as f64;
            let (x, y) = (a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1));
            if r <= 0.5 {
                self.set(x.round() as i64, y.round() as i64, c);
            } else {
                self.disc(x, y, r, c);
            }
        }
    }
}

/// World metres to GIF pixels (y down).
#[derive(Clone, Copy)]
struct ToPx {
    origin: [f64; 2],
    scale: f64,
    h: usize,
}

impl ToPx {
    fn at(&self, x: f64, y: f64) -> (f64, f64) {
        ((x - self.origin[0]) * self.scale, self.h as f64 - (y - self.origin[1]) * self.scale)
    }
}

/// The palette index of cell `k` of the true grid, drawn as the robot
/// knows it when `known` is given (the same rule as the map figures).
fn cell_index(replay: &ReplayPage, known: Option<&[Cell]>, k: usize) -> u8 {
    match crate::map::known_cell(replay.grid.cells[k], known.map(|m| m[k])) {
        crate::map::Shown::Cell(Cell::Free) => replay.ground.map_or(WHITE, |codes| GROUND + codes[k]),
        crate::map::Shown::Cell(Cell::Occupied) => WALL,
        crate::map::Shown::Cell(Cell::Unknown) => UNKNOWN,
        crate::map::Shown::FaintWall => FAINT_WALL,
    }
}

/// The cell under the centre of pixel (px, py), if any.
fn cell_at(g: &slither_plan::OccupancyGrid, to_px: ToPx, px: usize, py: usize) -> Option<usize> {
    let (x, y) = (g.origin[0] + (px as f64 + 0.5) / to_px.scale, g.origin[1] + (to_px.h as f64 - py as f64 - 0.5) / to_px.scale);
    g.world_to_cell(x, y).map(|(i, j)| j * g.width + i)
}

/// Repaints the map pixels of cell `k` (pixels holding a mark — plan,
/// trace, goal — keep it) after the robot's map changed there.
fn repaint_cell(c: &mut Canvas, replay: &ReplayPage, known: &[Cell], to_px: ToPx, k: usize) {
    let g = replay.grid;
    let (x, y) = g.cell_centre(k % g.width, k / g.width);
    let (cx, cy) = to_px.at(x, y);
    let reach = (0.5 * g.resolution_m * to_px.scale).ceil() as i64 + 1;
    let index = cell_index(replay, Some(known), k);
    for py in (cy as i64 - reach).max(0)..(cy as i64 + reach + 1).min(c.h as i64) {
        for px in (cx as i64 - reach).max(0)..(cx as i64 + reach + 1).min(c.w as i64) {
            let o = py as usize * c.w + px as usize;
            let is_map = matches!(c.px[o], WHITE | WALL | UNKNOWN | FAINT_WALL) || c.px[o] >= GROUND;
            if is_map && cell_at(g, to_px, px as usize, py as usize) == Some(k) {
                c.px[o] = index;
            }
        }
    }
    if known[k] == Cell::Occupied {
        c.set(cx as i64, cy as i64, WALL);
    }
}

/// The background of the first frame: cells (ground shading, walls,
/// unknown; the robot's map where it built one), plan, waypoints, goal.
fn background(replay: &ReplayPage, w: usize, h: usize, to_px: ToPx) -> Canvas {
    let g = replay.grid;
    let known = replay.known.map(|k| k.prior.cells.as_slice());
    let mut base = Canvas { w, h, px: vec![WHITE; w * h] };
    for py in 0..h {
        for px in 0..w {
            if let Some(k) = cell_at(g, to_px, px, py) {
                base.px[py * w + px] = cell_index(replay, known, k);
            }
        }
    }
    // Thin walls would vanish when scaled down: draw every occupied cell at least a pixel.
    let shown = known.unwrap_or(&g.cells);
    for j in 0..g.height {
        for i in 0..g.width {
            if shown[j * g.width + i] == Cell::Occupied {
                let (x, y) = g.cell_centre(i, j);
                let (px, py) = to_px.at(x, y);
                base.set(px as i64, py as i64, WALL);
            }
        }
    }
    for seg in replay.path.windows(2) {
        base.line(to_px.at(seg[0].0, seg[0].1), to_px.at(seg[1].0, seg[1].1), 0.5, PLAN);
    }
    for wp in &replay.waypoints {
        let (x, y) = to_px.at(wp.x, wp.y);
        base.disc(x, y, 2.0, WAYPOINT);
    }
    let (gx, gy) = to_px.at(replay.goal.0, replay.goal.1);
    base.disc(gx, gy, 3.5, GOAL);
    base
}

/// The body of frame `f` over `c`: links on the ground and lifted, the head.
fn draw_body(c: &mut Canvas, f: &crate::replay::ReplayFrame, to_px: ToPx, body_r: f64) {
    for pair in f.links.windows(2) {
        let z = 0.5 * (pair[0][2] + pair[1][2]) as f64;
        let colour = if z > 0.08 { BODY_HIGH } else { BODY_LOW };
        c.line(to_px.at(pair[0][0] as f64, pair[0][1] as f64), to_px.at(pair[1][0] as f64, pair[1][1] as f64), body_r, colour);
    }
    if let Some(head) = f.links.first() {
        let (x, y) = to_px.at(head[0] as f64, head[1] as f64);
        c.disc(x, y, body_r + 1.0, HEAD);
    }
}

/// The most frames a GIF has, besides the last: 60 s of animation at the
/// 50 ms a frame `slither navigate --gif` shows. A longer run's GIF is
/// thinned further, evenly, so its size does not grow with the run.
pub const GIF_MAX_FRAMES: usize = 1200;

/// Writes `replay` as an animated GIF about `size_px` across, one frame per
/// `every` replay frames (more, evenly, where that would be over
/// [`GIF_MAX_FRAMES`]) and the last, each shown for `frame_ms`.
pub fn save_gif(path: &Path, replay: &ReplayPage, size_px: usize, every: usize, frame_ms: u16) -> Result<()> {
    let g = replay.grid;
    let (ex, ey) = g.extent_m();
    let scale = size_px as f64 / ex.max(ey);
    let (w, h) = (((ex * scale).ceil() as usize).max(1), ((ey * scale).ceil() as usize).max(1));
    let to_px = ToPx { origin: g.origin, scale, h };
    let base = background(replay, w, h, to_px);

    let gif_error = |source| VizError::Gif { path: path.to_path_buf(), source };
    let file = crate::AtomicFile::create(path)?;
    let palette: Vec<u8> = FIXED.into_iter().chain(crate::ground::ground_palette()).flatten().collect();
    let mut enc = gif::Encoder::new(file, w as u16, h as u16, &palette).map_err(gif_error)?;
    enc.set_repeat(gif::Repeat::Infinite).map_err(gif_error)?;
    let body_r = (0.04 * scale).max(1.5);
    let mut trace = base.px;
    let mut last_com: Option<(f64, f64)> = None;
    let frames = &replay.frames;
    let every = every.max(1).max(frames.len().div_ceil(GIF_MAX_FRAMES));
    // The robot's map as it grew, changes applied as their time comes.
    let mut known: Option<(Vec<Cell>, usize)> = replay.known.map(|k| (k.prior.cells.clone(), 0));
    for (k, f) in frames.iter().enumerate() {
        if let (Some((cells, next)), Some(layer)) = (&mut known, replay.known) {
            let mut c = Canvas { w, h, px: std::mem::take(&mut trace) };
            while *next < layer.changes.len() && layer.changes[*next].0 <= f.t + 1e-9 {
                let (_, cell, state) = layer.changes[*next];
                cells[cell as usize] = state;
                repaint_cell(&mut c, replay, cells, to_px, cell as usize);
                *next += 1;
            }
            trace = c.px;
        }
        let n = f.links.len().max(1) as f64;
        let com = f.links.iter().fold((0.0, 0.0), |a, l| (a.0 + l[0] as f64 / n, a.1 + l[1] as f64 / n));
        let p = to_px.at(com.0, com.1);
        if let Some(q) = last_com {
            let mut c = Canvas { w, h, px: std::mem::take(&mut trace) };
            c.line(q, p, 0.5, TRACE);
            trace = c.px;
        }
        last_com = Some(p);
        if k % every != 0 && k + 1 != frames.len() {
            continue;
        }
        let mut c = Canvas { w, h, px: trace.clone() };
        draw_body(&mut c, f, to_px, body_r);
        let mut frame = gif::Frame::from_indexed_pixels(w as u16, h as u16, c.px, None);
        frame.delay = (frame_ms / 10).max(2);
        enc.write_frame(&frame).map_err(gif_error)?;
    }
    // The trailer and the buffer's last bytes: a failure here is reported,
    // not lost (or a panic) in a drop.
    Ok(enc.into_inner().map_err(VizError::io(path))?.finish()?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::replay::ReplayFrame;
    use slither_plan::{Maze, MazeConfig, OccupancyGrid};

    /// A GIF of `count` replay frames of a 3×3 maze, one per `every`: its frame count.
    fn gif_frames(count: usize, every: usize) -> usize {
        let maze = Maze::kruskal(3, 3, 1, MazeConfig::default());
        let grid = OccupancyGrid::from_maze(&maze, 0.1);
        let frames = (0..count)
            .map(|k| ReplayFrame {
                t: k as f64 * 0.1,
                links: (0..12).map(|l| [1.5 + 0.15 * l as f32, 1.5 + 0.001 * k as f32, 0.04]).collect(),
                waypoint: 0,
            })
            .collect();
        let replay = ReplayPage {
            title: "t".into(),
            grid: &grid,
            path: vec![(1.5, 1.5), (7.5, 7.5)],
            waypoints: vec![],
            start: (1.5, 1.5),
            goal: (7.5, 7.5),
            frames,
            ground: None,
            known: None,
        };
        let dir = std::env::temp_dir().join(format!("slither-gif-{}-{count}-{every}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.gif");
        save_gif(&path, &replay, 100, every, 50).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(&bytes[..6], b"GIF89a");
        let mut decoder = gif::DecodeOptions::new().read_info(std::fs::File::open(&path).unwrap()).unwrap();
        let mut n = 0;
        while decoder.read_next_frame().unwrap().is_some() {
            n += 1;
        }
        std::fs::remove_dir_all(&dir).ok();
        n
    }

    #[test]
    fn writes_an_animated_gif_with_one_frame_per_step() {
        assert_eq!(gif_frames(10, 2), 6, "every second of 10 frames, and the last");
    }

    #[test]
    fn a_long_run_gif_is_thinned_evenly_to_the_bound() {
        // 5,000 frames at every 2nd would be 2,500: every 5th is 1,000, and the last.
        assert_eq!(gif_frames(5000, 2), 1001);
        assert!(gif_frames(3 * GIF_MAX_FRAMES + 7, 1) <= GIF_MAX_FRAMES + 1);
    }
}
