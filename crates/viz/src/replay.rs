//! `replay.html`: one self-contained page (no network, no files beside it)
//! that plays a navigation run back: the map, the plan and waypoints, and
//! the 12-link body from above, coloured by height, with play/pause, a time
//! slider and a speed control.
//!
//! The page sets `data-frames` (frame count) and, after drawing, `data-drawn`
//! (the number of non-background pixels) on `<body>`, so a headless browser
//! can check it without a screenshot.

use std::io::Write as _;
use std::path::Path;

use serde::Serialize;
use slither_plan::{Cell, OccupancyGrid, Waypoint};

use crate::{AtomicFile, Result};

/// One frame of the replay.
#[derive(Clone, Debug, Serialize)]
pub struct ReplayFrame {
    /// Simulated time, s.
    pub t: f64,
    /// Link origins, head first, m.
    pub links: Vec<[f32; 3]>,
    /// Index of the waypoint being driven to.
    pub waypoint: usize,
}

/// Everything the page shows.
#[derive(Clone, Debug)]
pub struct ReplayPage<'a> {
    /// Caption.
    pub title: String,
    /// The map.
    pub grid: &'a OccupancyGrid,
    /// Planned path, m.
    pub path: Vec<(f64, f64)>,
    /// Waypoints of the plan.
    pub waypoints: Vec<Waypoint>,
    /// Start, m.
    pub start: (f64, f64),
    /// Goal, m.
    pub goal: (f64, f64),
    /// Frames in time order.
    pub frames: Vec<ReplayFrame>,
    /// Per-cell ground codes (`crate::ground`) on terrain; `None` on flat ground.
    pub ground: Option<&'a [u8]>,
    /// The robot's own map as it grew, for a run without the true map
    /// (SPEC §9): drawn instead of the true map, which shows faint.
    pub known: Option<KnownLayer<'a>>,
}

/// The map a robot built as it went, and the scans it built it from.
#[derive(Clone, Copy, Debug)]
pub struct KnownLayer<'a> {
    /// The map it was given (same cells as the page's grid).
    pub prior: &'a OccupancyGrid,
    /// (simulated time, s; cell index; new state), in time order.
    pub changes: &'a [(f64, u32, Cell)],
    /// The scans, in time order (a long run's are an evenly spaced set).
    pub scans: &'a [slither_sim::Scan],
    /// Each beam's angle from the head's heading, rad.
    pub beam_angles_rad: &'a [f64],
    /// The sensor's range, m (a beam without a return is drawn this long).
    pub max_range_m: f64,
}

impl KnownLayer<'_> {
    /// Per frame (by time): the cell changes since the frame before, as
    /// cell·3 + state (0 free, 1 occupied, 2 unknown), and the latest scan
    /// as origin and heading (mm, mrad) then each range in mm (0: no
    /// return, −1: dropped).
    fn per_frame(&self, times: &[f64]) -> (Vec<Vec<u32>>, Vec<Vec<i32>>) {
        let (mut changes, mut scans) = (Vec::with_capacity(times.len()), Vec::with_capacity(times.len()));
        let (mut c, mut s) = (0, 0);
        for &t in times {
            let mut now = Vec::new();
            while c < self.changes.len() && self.changes[c].0 <= t + 1e-9 {
                let (_, k, state) = self.changes[c];
                now.push(k * 3 + cell_code(state));
                c += 1;
            }
            changes.push(now);
            while s + 1 < self.scans.len() && self.scans[s + 1].time_s <= t + 1e-9 {
                s += 1;
            }
            let scan = self.scans.get(s).filter(|scan| scan.time_s <= t + 1e-9).map(|scan| {
                let mm = |v: f64| (v * 1000.0).round() as i32;
                let mut out = vec![mm(scan.origin[0]), mm(scan.origin[1]), mm(scan.heading_rad)];
                out.extend(scan.ranges_m.iter().map(|&r| {
                    if r.is_nan() {
                        -1
                    } else if r.is_infinite() {
                        0
                    } else {
                        mm(r).max(1)
                    }
                }));
                out
            });
            scans.push(scan.unwrap_or_default());
        }
        (changes, scans)
    }
}

fn cell_code(c: Cell) -> u32 {
    match c {
        Cell::Free => 0,
        Cell::Occupied => 1,
        Cell::Unknown => 2,
    }
}

#[derive(Serialize)]
struct KnownOut<'a> {
    /// The prior, run-length encoded as `cells` is.
    prior: Codes<'a>,
    /// Beam angles from the heading, mrad.
    beams: Vec<i32>,
    max_range: f64,
}

#[derive(Serialize)]
struct Data<'a> {
    title: &'a str,
    width: usize,
    height: usize,
    resolution: f64,
    origin: [f64; 2],
    /// Run-length encoded cells, row-major from the bottom row: value, count, …
    /// (0 free, 1 occupied, 2 unknown).
    cells: Codes<'a>,
    path: Vec<[f32; 2]>,
    waypoints: Vec<[f32; 2]>,
    start: [f64; 2],
    goal: [f64; 2],
    frames: Vec<ReplayFrameOut>,
    /// Run-length ground codes (empty on flat ground) and their colours.
    ground: Codes<'a>,
    ground_colours: Vec<[u8; 3]>,
    /// crate::colours by name.
    colours: std::collections::BTreeMap<&'static str, [u8; 3]>,
    /// The robot's own map, when it built one.
    known: Option<KnownOut<'a>>,
}

#[derive(Serialize)]
struct ReplayFrameOut {
    t: f32,
    wp: usize,
    /// x, y, z of each link, flattened, mm.
    p: Vec<i32>,
    /// Map changes since the frame before (`KnownLayer::per_frame`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    m: Vec<u32>,
    /// The latest scan (`KnownLayer::per_frame`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    s: Vec<i32>,
}

/// `codes` run-length encoded as they come: value, count, value, count, …
fn run_length(codes: impl Iterator<Item = u32>) -> impl Iterator<Item = u32> {
    let mut codes = codes.peekable();
    std::iter::from_fn(move || {
        let value = codes.next()?;
        let mut count = 1;
        while codes.next_if_eq(&value).is_some() {
            count += 1;
        }
        Some([value, count])
    })
    .flatten()
}

/// Codes written run-length encoded straight into the page: a 200×200
/// maze has 36 million cells, whose encoding is not kept in memory.
enum Codes<'a> {
    /// Map cells ([`cell_code`]).
    Cells(&'a [Cell]),
    /// Ground codes ([`crate::ground::ground_codes`]).
    Ground(&'a [u8]),
    /// None (flat ground): an empty list.
    Empty,
}

impl Serialize for Codes<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            Codes::Cells(cells) => serializer.collect_seq(run_length(cells.iter().map(|&c| cell_code(c)))),
            Codes::Ground(codes) => serializer.collect_seq(run_length(codes.iter().map(|&c| c as u32))),
            Codes::Empty => serializer.collect_seq(std::iter::empty::<u32>()),
        }
    }
}

/// Passes bytes through, writing `</` as `<\/`: `</` cannot occur in JSON
/// numbers, and escaped in strings it cannot close the script element.
struct ScriptSafe<W> {
    inner: W,
    after_lt: bool,
}

impl<W: std::io::Write> std::io::Write for ScriptSafe<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let mut start = 0;
        for (k, &b) in buf.iter().enumerate() {
            if b == b'/' && self.after_lt {
                self.inner.write_all(&buf[start..k])?;
                self.inner.write_all(b"\\")?;
                start = k;
            }
            self.after_lt = b == b'<';
        }
        self.inner.write_all(&buf[start..])?;
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

const PAGE: &str = include_str!("replay.html");

/// Writes the page.
pub fn save_replay(path: &Path, replay: &ReplayPage) -> Result<()> {
    let g = replay.grid;
    let times: Vec<f64> = replay.frames.iter().map(|f| f.t).collect();
    let (changes, scans) = match &replay.known {
        Some(k) => k.per_frame(&times),
        None => (vec![Vec::new(); times.len()], vec![Vec::new(); times.len()]),
    };
    let data = Data {
        title: &replay.title,
        width: g.width,
        height: g.height,
        resolution: g.resolution_m,
        origin: [g.origin[0], g.origin[1]],
        cells: Codes::Cells(&g.cells),
        known: replay.known.map(|k| KnownOut {
            prior: Codes::Cells(&k.prior.cells),
            beams: k.beam_angles_rad.iter().map(|a| (a * 1000.0).round() as i32).collect(),
            max_range: k.max_range_m,
        }),
        ground: replay.ground.map_or(Codes::Empty, Codes::Ground),
        ground_colours: crate::ground::ground_palette(),
        colours: crate::colours::NAMED.into_iter().collect(),
        path: replay.path.iter().map(|p| [p.0 as f32, p.1 as f32]).collect(),
        waypoints: replay.waypoints.iter().map(|w| [w.x as f32, w.y as f32]).collect(),
        start: [replay.start.0, replay.start.1],
        goal: [replay.goal.0, replay.goal.1],
        frames: replay
            .frames
            .iter()
            .zip(changes)
            .zip(scans)
            .map(|((f, m), s)| ReplayFrameOut {
                t: f.t as f32,
                wp: f.waypoint,
                p: f.links.iter().flat_map(|l| l.iter().map(|v| (v * 1000.0).round() as i32)).collect(),
                m,
                s,
            })
            .collect(),
    };
    // The template split at the data's slot and each half filled in (so a
    // title cannot hold the slot), then the data streamed between them.
    let (before, after) = PAGE.split_once("/*DATA*/null").expect("the replay template has a /*DATA*/null slot");
    let fill = |half: &str| {
        let mut half = half.replace("<!--TITLE-->", &html_escape(&replay.title));
        for (name, [r, g, b]) in crate::colours::NAMED {
            half = half.replace(&format!("{{{{{name}}}}}"), &format!("{r},{g},{b}"));
        }
        half
    };
    let (before, after) = (fill(before), fill(after));
    let mut out = AtomicFile::create(path)?;
    let written = out.write_all(before.as_bytes()).and_then(|()| {
        // An error here is the file's: the data itself always serialises.
        serde_json::to_writer(ScriptSafe { inner: &mut out, after_lt: false }, &data).map_err(std::io::Error::other)?;
        out.write_all(after.as_bytes())
    });
    written.map_err(|source| out.error(source))?;
    Ok(out.finish()?)
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_length_pairs_each_value_with_its_count() {
        let codes = [0, 0, 0, 1, 2, 2, 0];
        assert_eq!(run_length(codes.into_iter()).collect::<Vec<_>>(), [0, 3, 1, 1, 2, 2, 0, 1]);
        assert_eq!(run_length(std::iter::empty()).count(), 0);
        let json = serde_json::to_string(&Codes::Cells(&[Cell::Free, Cell::Free, Cell::Occupied, Cell::Unknown])).unwrap();
        assert_eq!(json, "[0,2,1,1,2,1]");
    }

    #[test]
    fn no_closing_tag_gets_through_even_split_across_writes() {
        let mut out = Vec::new();
        let mut safe = ScriptSafe { inner: &mut out, after_lt: false };
        for piece in ["\"a</b", "<", "/script>\"", "1/2<3"] {
            safe.write_all(piece.as_bytes()).unwrap();
        }
        assert_eq!(String::from_utf8(out).unwrap(), "\"a<\\/b<\\/script>\"1/2<3");
    }
}
