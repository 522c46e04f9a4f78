//! A layered block diagram (the paper's Fig. 1): one box per layer, top to
//! bottom, arrows for what each layer hands the next and one feedback
//! arrow from the bottom layer back up.

use std::path::Path;

use plotters::prelude::*;

use crate::plot::palette;
use crate::{DrawingFailed, Figure, Result, drawing_failed, save_panels};

/// One layer of the diagram.
#[derive(Clone, Debug)]
pub struct SchemeLayer {
    /// What the layer does ("Global planning").
    pub name: String,
    /// Where it lives (a crate name), drawn in the box's corner.
    pub home: String,
    /// One line of detail ("A* on the inflated occupancy grid").
    pub detail: String,
    /// How often it acts ("per replan", "5 Hz").
    pub rate: String,
    /// What the arrow to the next layer carries (unused for the last).
    pub hands_down: String,
}

impl SchemeLayer {
    /// The paper's Fig. 1 as slither builds it, top to bottom, with the
    /// crate of each layer.
    pub fn slither() -> Vec<SchemeLayer> {
        let layer = |name: &str, home: &str, detail: &str, rate: &str, hands_down: &str| SchemeLayer {
            name: name.into(),
            home: home.into(),
            detail: detail.into(),
            rate: rate.into(),
            hands_down: hands_down.into(),
        };
        vec![
            layer(
                "Global planning",
                "crates/plan + crates/nav",
                "A* on the inflated occupancy grid → waypoints 1–2.5 m apart",
                "once, and on each replan",
                "next waypoint (x, y, heading)",
            ),
            layer(
                "Local navigation (RL)",
                "crates/task + crates/learn",
                "actor 21 → 7 CPG parameters (TD3 with prior data; DDPG preset)",
                "5 Hz: a decision per 0.2 s (the paper: 2 s)",
                "R, ω, θ, δ for yaw and pitch",
            ),
            layer(
                "Gait generation",
                "crates/gait",
                "two CPGs (pitch, yaw) → 11 joint targets; PID → torques",
                "50 Hz CPG, PID every physics step",
                "joint torques",
            ),
            layer("Physics", "crates/sim", "12 rigid links, compliant ground, Stribeck friction, walls", "1 kHz (dt 1 ms)", ""),
        ]
    }
}

/// Writes the diagram of `layers`, with `feedback` labelling the arrow from
/// the last layer back to layer `feedback_to` (0-based); `.svg` gives SVG.
pub fn save_scheme(path: &Path, title: &str, layers: &[SchemeLayer], feedback: &str, feedback_to: usize) -> Result<()> {
    let scheme = Scheme { title, layers, feedback, feedback_to, box_h: 110, gap: 60 };
    save_panels(path, &[scheme], 1, (1000, (90 + layers.len() as i32 * (scheme.box_h + scheme.gap)) as u32))
}

/// The diagram and its layout, px.
#[derive(Clone, Copy)]
struct Scheme<'a> {
    title: &'a str,
    layers: &'a [SchemeLayer],
    feedback: &'a str,
    feedback_to: usize,
    box_h: i32,
    gap: i32,
}

impl Figure for Scheme<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, plotters::coord::Shift>) -> Result<(), DrawingFailed>
    where
        DB::ErrorType: 'static,
    {
        let Scheme { title, layers, feedback, feedback_to, box_h, gap } = *self;
        let err = drawing_failed;
        let font = |px: u32| ("sans-serif", px).into_font();
        root.draw(&Text::new(title.to_string(), (30, 22), font(24))).map_err(err)?;
        let (left, right) = (60, 760);
        let top = |k: usize| 70 + k as i32 * (box_h + gap);
        let arrow = |from: (i32, i32), to: (i32, i32), color: RGBColor| -> Vec<PathElement<(i32, i32)>> {
            // A shaft and a two-stroke head at `to`.
            let (dx, dy) = ((to.0 - from.0) as f64, (to.1 - from.1) as f64);
            let len = (dx * dx + dy * dy).sqrt().max(1.0);
            let (ux, uy) = (dx / len, dy / len);
            let head = |sign: f64| {
                let (px, py) = (-uy * sign, ux * sign);
                (to.0 - (12.0 * ux - 7.0 * px) as i32, to.1 - (12.0 * uy - 7.0 * py) as i32)
            };
            vec![
                PathElement::new(vec![from, to], color.stroke_width(3)),
                PathElement::new(vec![head(1.0), to, head(-1.0)], color.stroke_width(3)),
            ]
        };
        for (k, layer) in layers.iter().enumerate() {
            let y = top(k);
            let colour = palette(k);
            root.draw(&Rectangle::new([(left, y), (right, y + box_h)], colour.mix(0.12).filled())).map_err(err)?;
            root.draw(&Rectangle::new([(left, y), (right, y + box_h)], colour.stroke_width(3))).map_err(err)?;
            root.draw(&Text::new(layer.name.clone(), (left + 18, y + 14), font(24))).map_err(err)?;
            root.draw(&Text::new(layer.detail.clone(), (left + 18, y + 52), font(17))).map_err(err)?;
            root.draw(&Text::new(layer.rate.clone(), (left + 18, y + 80), font(16).color(&RGBColor(90, 90, 90)))).map_err(err)?;
            let home = font(18).color(&colour);
            let w = root.estimate_text_size(&layer.home, &home).map_err(err)?.0 as i32;
            root.draw(&Text::new(layer.home.clone(), (right - 16 - w, y + 16), home)).map_err(err)?;
            if k + 1 < layers.len() {
                let x = (left + right) / 2;
                for e in arrow((x, y + box_h), (x, top(k + 1)), BLACK) {
                    root.draw(&e).map_err(err)?;
                }
                root.draw(&Text::new(layer.hands_down.clone(), (x + 14, y + box_h + gap / 2 - 9), font(16))).map_err(err)?;
            }
        }
        if feedback_to < layers.len() {
            let grey = RGBColor(110, 110, 110);
            let (x, y0, y1) = (right + 60, top(layers.len() - 1) + box_h / 2, top(feedback_to) + box_h / 2);
            root.draw(&PathElement::new(vec![(right, y0), (x, y0), (x, y1)], grey.stroke_width(3))).map_err(err)?;
            for e in arrow((x, y1), (right, y1), grey) {
                root.draw(&e).map_err(err)?;
            }
            for (n, line) in feedback.split('\n').enumerate() {
                root.draw(&Text::new(line.to_string(), (x + 12, (y0 + y1) / 2 - 20 + 22 * n as i32), font(16).color(&grey)))
                    .map_err(err)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_every_layer_and_its_home() {
        let layer = |n: &str, h: &str| SchemeLayer {
            name: n.into(),
            home: h.into(),
            detail: "detail".into(),
            rate: "1 Hz".into(),
            hands_down: "data".into(),
        };
        let dir = std::env::temp_dir().join(format!("slither-viz-scheme-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let layers = [layer("Planning", "crates/plan"), layer("Physics", "crates/sim")];
        save_scheme(&dir.join("s.svg"), "scheme", &layers, "state", 0).unwrap();
        let svg = std::fs::read_to_string(dir.join("s.svg")).unwrap();
        for text in ["Planning", "crates/plan", "Physics", "crates/sim", "state"] {
            assert!(svg.contains(text), "{text} drawn");
        }
        save_scheme(&dir.join("s.png"), "scheme", &layers, "state", 0).unwrap();
        assert_eq!(&std::fs::read(dir.join("s.png")).unwrap()[1..4], b"PNG");
        std::fs::remove_dir_all(&dir).ok();
    }
}
