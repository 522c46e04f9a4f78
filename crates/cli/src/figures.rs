//! `slither figures`: every figure group of the paper remade with a policy
//! (the runs are `slither_nav::figures`, the drawing `slither_viz`), each as
//! PNG and SVG, with figures.json holding the numbers behind them.

use std::path::Path;

use anyhow::Result;
use serde_json::json;
use slither_nav::figures::{FigureRun, corner_turn, corridor, layouts};
use slither_nav::{RunSetup, World};
use slither_plan::OccupancyGrid;
use slither_viz::runs::{compare, cpg_params, yaw_and_pitch_tracks};
use slither_viz::{LinePlot, MapFigure, SchemeLayer, save_grid, save_map_panels, save_scheme, write_atomic};

use crate::commands::create_dir;
use crate::navigation::run_map;

/// The files written so far and the numbers behind them (figures.json).
struct Written<'a> {
    out: &'a Path,
    files: Vec<String>,
    numbers: serde_json::Map<String, serde_json::Value>,
}

impl Written<'_> {
    /// Writes `name`.png and `name`.svg with `draw`.
    fn both(&mut self, name: &str, draw: impl Fn(&Path) -> slither_viz::Result<()>) -> Result<()> {
        for f in [format!("{name}.png"), format!("{name}.svg")] {
            draw(&self.out.join(&f))?;
            self.files.push(f);
        }
        Ok(())
    }
}

/// Yaw joints are odd, pitch joints even (1-based); three of each.
fn joint_panels(run: &FigureRun, what: &str) -> Vec<LinePlot> {
    let (a, b) = run.window_s;
    let mut samples = run.outcome.record.joint_samples();
    samples.retain(|s| s.0 >= a && s.0 <= b);
    yaw_and_pitch_tracks(|kind| format!("{kind} joints, {what}: target (wide) and measured"), &samples)
        .into_iter()
        .map(|(_, mut p)| {
            p.size = (900, 420);
            p
        })
        .collect()
}

/// `slither figures`.
pub fn figures(out: &Path, policy: Option<&Path>, compare_csv: &Path, seed: u64) -> Result<()> {
    let setup = RunSetup::load(policy, None, &slither_nav::WorldFlags::default(), seed)?;
    create_dir(out)?;
    let mut w = Written { out, files: Vec::new(), numbers: serde_json::Map::new() };
    scheme_and_plans(&mut w, &setup, seed)?;
    policy_runs(&mut w, &setup, seed)?;
    comparison(&mut w, compare_csv)?;
    let mut doc = json!({"figures": w.numbers, "files": w.files, "policy": serde_json::to_value(&setup.source)?, "seed": seed});
    slither_nav::round_floats(&mut doc, 6);
    write_atomic(&out.join("figures.json"), serde_json::to_string_pretty(&doc)?.as_bytes())?;
    println!("wrote {} figures and figures.json into {}", w.files.len(), out.display());
    Ok(())
}

/// Fig. 1 (the four layers), a maze's A* plan, and random layouts.
fn scheme_and_plans(w: &mut Written, setup: &RunSetup, seed: u64) -> Result<()> {
    let (cfg, wall_height_m) = (&setup.cfg, setup.world.wall_height_m);
    let layers = SchemeLayer::slither();
    let feedback = "IMU + joint encoders\n→ observation;\nCoM → progress\nmonitor, replan";
    w.both("scheme", |p| save_scheme(p, "slither: the paper's four-layer hierarchy", &layers, feedback, 1))?;
    let rows: Vec<_> = layers.iter().map(|l| json!({"layer": l.name, "crate": l.home, "rate": l.rate})).collect();
    w.numbers.insert("scheme".into(), json!(rows));

    // The maze scenario and its A* path, with the planner's inflation shading.
    let world = World::maze(8, 8, seed, wall_height_m);
    let route = world.route(seed, &cfg.plan, None, None)?;
    let plan = &route.plan;
    let title = format!("{}: A* plan {:.1} m, {} waypoints", world.label, plan.length_m, plan.waypoints.len());
    let fig = MapFigure::of_plan(title, plan, &route.costs);
    w.both("maze_plan", |p| save_map_panels(p, &[(&world.grid, fig.clone())], 1, (1000, 990)))?;
    let numbers = json!({"world": world.label, "path_length_m": plan.length_m, "waypoints": plan.waypoints, "path": plan.path});
    w.numbers.insert("maze_plan".into(), numbers);

    // Random layouts and sizes.
    let mazes = layouts(cfg, wall_height_m, seed)?;
    let panels: Vec<(&OccupancyGrid, MapFigure)> = mazes
        .iter()
        .map(|m| {
            let title = format!("{0}×{0} (seed {1}): {2:.0} m plan", m.side, m.seed, m.path_length_m);
            (&m.grid, MapFigure { title, path: m.path.clone(), start: Some(m.start), goal: Some(m.goal), ..Default::default() })
        })
        .collect();
    w.both("layouts", |p| save_map_panels(p, &panels, 3, (600, 590)))?;
    w.numbers.insert("layouts".into(), serde_json::to_value(&mazes)?);
    Ok(())
}

/// Sidewinding along a corridor and a corner turn, under the policy.
fn policy_runs(w: &mut Written, setup: &RunSetup, seed: u64) -> Result<()> {
    let (cfg, wall_height_m, policy) = (&setup.cfg, setup.world.wall_height_m, &setup.policy);
    let straight = corridor(cfg, wall_height_m, policy)?;
    let s = &straight.outcome.summary;
    let title = format!("sidewinding under the policy: {}, {:.1} m in {:.0} s", s.reason.name(), s.path_length_m, s.sim_time_s);
    let map = MapFigure { waypoints: vec![], ..run_map(title, &straight.outcome) };
    w.both("sidewind_com", |p| save_map_panels(p, &[(&straight.world.grid, map.clone())], 1, (1200, 420)))?;
    let joints = joint_panels(&straight, "sidewinding");
    w.both("sidewind_joints", |p| save_grid(p, &joints, 1))?;

    let turn = corner_turn(cfg, wall_height_m, policy, seed)?;
    let (o, (into, out_of)) = (&turn.run.outcome, turn.headings_deg);
    let title =
        format!("corner turn under the policy: {into:.0}° → {out_of:.0}°, {} in {:.0} s", o.summary.reason.name(), o.summary.sim_time_s);
    let map = MapFigure { highlight: Some(("corner cell".into(), turn.corner)), ..run_map(title, o) };
    w.both("turn_com", |p| save_map_panels(p, &[(&turn.run.world.grid, map.clone())], 1, (800, 800)))?;
    let (a, b) = turn.run.window_s;
    let joints = joint_panels(&turn.run, &format!("in the corner cell ({a:.0}–{b:.0} s)"));
    w.both("turn_joints", |p| save_grid(p, &joints, 1))?;
    let params = cpg_params(&o.record.decisions, o.summary.sim_time_s);
    w.both("turn_cpg_params", |p| save_grid(p, &params, 2))?;

    w.numbers.insert("sidewind".into(), straight.json());
    let mut turn_json = turn.run.json();
    turn_json["corner"] = json!(turn.corner);
    turn_json["headings_deg"] = json!(turn.headings_deg);
    w.numbers.insert("turn".into(), turn_json);
    Ok(())
}

/// RL-CPG against joint space, from the committed comparison run (skipped
/// when there is none).
fn comparison(w: &mut Written, compare_csv: &Path) -> Result<()> {
    match slither_train::CompareRow::read(compare_csv).map(|rows| crate::learning::compare_points(&rows)) {
        Ok(points) => {
            let plots = compare(&points, "TD3, from compare.csv");
            w.both("compare", |p| save_grid(p, &plots, 2))?;
            let rows: Vec<_> = points.iter().map(|p| json!([p.agent, p.env_steps, p.wall_s, p.success_rate])).collect();
            w.numbers.insert("compare".into(), json!({"source": compare_csv.display().to_string(), "rows": rows}));
        }
        Err(e) => {
            eprintln!("skipping the RL-CPG vs joint-space figure: {e:#} (run `slither compare` or pass --compare FILE)");
            w.numbers.insert("compare".into(), json!({"skipped": format!("{e:#}")}));
        }
    }
    Ok(())
}
