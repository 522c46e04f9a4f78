//! `slither figures`: every figure group of the paper remade with a policy
//! (the runs are `slither_nav::figures`, the drawing `slither_viz`), each as
//! PNG and SVG, with figures.json holding the numbers behind them.

use std::path::Path;

use anyhow::{Context, Result};
use serde_json::json;
use slither_nav::figures::{FigureRun, corner_turn, corridor, layouts};
use slither_nav::{World, load_params, load_policy_with_source};
use slither_plan::{OccupancyGrid, plan_on};
use slither_viz::runs::{ComparePoint, compare, cpg_params, joint_tracks};
use slither_viz::{LinePlot, MapFigure, SchemeLayer, save_grid, save_map_panels, save_scheme, write_atomic};

use crate::commands::create_dir;

/// Writes `name`.png and `name`.svg with `draw`, and returns both names.
fn both(out: &Path, name: &str, draw: impl Fn(&Path) -> Result<()>) -> Result<Vec<String>> {
    let files = [format!("{name}.png"), format!("{name}.svg")];
    for f in &files {
        draw(&out.join(f))?;
    }
    Ok(files.to_vec())
}

/// The paper's Fig. 1 with the crate of each layer.
fn scheme_layers() -> Vec<SchemeLayer> {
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
            "crates/plan",
            "A* on the inflated occupancy grid → waypoints 1–2.5 m apart",
            "once, and on each replan",
            "next waypoint (x, y, heading)",
        ),
        layer(
            "Local navigation (RL)",
            "crates/nav + crates/learn",
            "actor 21 → 7 CPG parameters (TD3 with prior data; DDPG preset)",
            "0.5 Hz: one decision per 2 s",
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

/// Yaw joints are odd, pitch joints even (1-based); three of each.
fn joint_panels(run: &FigureRun, what: &str) -> Vec<LinePlot> {
    let o = &run.outcome;
    let t0 = o.trajectory.first().map_or(0.0, |s| s.t);
    let (a, b) = run.window_s;
    let samples: Vec<(f64, &[f64], &[f64])> =
        o.trajectory.iter().map(|s| (s.t - t0, s.joints.as_slice(), s.targets.as_slice())).filter(|s| s.0 >= a && s.0 <= b).collect();
    [("yaw", [1, 5, 9]), ("pitch", [2, 6, 10])]
        .into_iter()
        .map(|(kind, joints)| {
            let mut p = joint_tracks(&format!("{kind} joints, {what}: target (wide) and measured"), &samples, &joints);
            p.size = (900, 420);
            p
        })
        .collect()
}

fn com_trace(run: &FigureRun) -> Vec<(f64, f64)> {
    run.outcome.trajectory.iter().map(|s| (s.com[0], s.com[1])).collect()
}

/// Reads `slither compare`'s CSV (agent, env_steps, updates, wall_s, success_rate).
fn read_compare(path: &Path) -> Result<Vec<ComparePoint>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let rows = slither_nav::CompareRow::read_csv(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    Ok(rows
        .into_iter()
        .map(|r| ComparePoint { agent: r.agent, env_steps: r.env_steps, wall_s: r.wall_s, success_rate: r.success_rate })
        .collect())
}

/// `slither figures`.
pub fn figures(out: &Path, policy: Option<&Path>, compare_csv: &Path, seed: u64) -> Result<()> {
    let (policy, source) = load_policy_with_source(policy)?;
    let (cfg, wall_height_m) = load_params(None, &policy, &slither_nav::WorldFlags::default())?;
    create_dir(out)?;
    let mut written = Vec::new();
    let mut numbers = serde_json::Map::new();

    // Fig. 1: the four layers.
    let layers = scheme_layers();
    let feedback = "IMU + joint encoders\n→ observation;\nCoM → progress\nmonitor, replan";
    written.extend(both(out, "scheme", |p| save_scheme(p, "slither: the paper's four-layer hierarchy", &layers, feedback, 1))?);
    numbers.insert(
        "scheme".into(),
        json!(layers.iter().map(|l| json!({"layer": l.name, "crate": l.home, "rate": l.rate})).collect::<Vec<_>>()),
    );

    // The maze scenario and its A* path, with the planner's inflation shading.
    let world = World::maze(8, 8, seed, wall_height_m);
    let ends = world.endpoints(seed, &cfg.plan, None, None, true)?;
    let costs = world.costs(&cfg.plan);
    let plan = plan_on(&world.grid, &costs, ends.start, ends.goal, &cfg.plan)?;
    let title = format!("{}: A* plan {:.1} m, {} waypoints", world.label, plan.length_m, plan.waypoints.len());
    let fig = MapFigure::of_plan(title, &plan, &costs);
    written.extend(both(out, "maze_plan", |p| save_map_panels(p, &[(&world.grid, fig.clone())], 1, (1000, 990)))?);
    numbers.insert(
        "maze_plan".into(),
        json!({"world": world.label, "path_length_m": plan.length_m, "waypoints": plan.waypoints, "path": plan.path}),
    );

    // Random layouts and sizes.
    let mazes = layouts(&cfg, wall_height_m, seed)?;
    let panels: Vec<(&OccupancyGrid, MapFigure)> = mazes
        .iter()
        .map(|m| {
            let fig = MapFigure {
                title: format!("{0}×{0} (seed {1}): {2:.0} m plan", m.side, m.seed, m.path_length_m),
                path: m.path.clone(),
                start: Some(m.start),
                goal: Some(m.goal),
                ..Default::default()
            };
            (&m.grid, fig)
        })
        .collect();
    written.extend(both(out, "layouts", |p| save_map_panels(p, &panels, 3, (600, 590)))?);
    numbers.insert("layouts".into(), serde_json::to_value(&mazes)?);

    // Sidewinding under the policy along a straight corridor.
    let straight = corridor(&cfg, wall_height_m, &policy)?;
    let o = &straight.outcome;
    let map = MapFigure {
        title: format!("sidewinding under the policy: {}, {:.1} m in {:.0} s", o.reason.name(), o.path_length_m, o.sim_time_s),
        path: o.path.clone(),
        trace: com_trace(&straight),
        start: Some(o.start),
        goal: Some(o.goal),
        ..Default::default()
    };
    written.extend(both(out, "sidewind_com", |p| save_map_panels(p, &[(&straight.world.grid, map.clone())], 1, (1200, 420)))?);
    let joints = joint_panels(&straight, "sidewinding");
    written.extend(both(out, "sidewind_joints", |p| save_grid(p, &joints, 1))?);

    // A corner turn under the policy.
    let turn = corner_turn(&cfg, wall_height_m, &policy, seed)?;
    let o = &turn.run.outcome;
    let map = MapFigure {
        title: format!(
            "corner turn under the policy: {:.0}° → {:.0}°, {} in {:.0} s",
            turn.headings_deg.0,
            turn.headings_deg.1,
            o.reason.name(),
            o.sim_time_s
        ),
        path: o.path.clone(),
        waypoints: o.plans.first().cloned().unwrap_or_default(),
        trace: com_trace(&turn.run),
        start: Some(o.start),
        goal: Some(o.goal),
        highlight: Some(("corner cell".into(), turn.corner)),
        ..Default::default()
    };
    written.extend(both(out, "turn_com", |p| save_map_panels(p, &[(&turn.run.world.grid, map.clone())], 1, (800, 800)))?);
    let (a, b) = turn.run.window_s;
    let joints = joint_panels(&turn.run, &format!("in the corner cell ({a:.0}–{b:.0} s)"));
    written.extend(both(out, "turn_joints", |p| save_grid(p, &joints, 1))?);
    let params = cpg_params(&o.decisions, o.sim_time_s);
    written.extend(both(out, "turn_cpg_params", |p| save_grid(p, &params, 2))?);

    let figure_run = |r: &FigureRun| {
        json!({
            "world": r.label, "summary": r.outcome.summary_json(), "window_s": r.window_s,
            "mean_speed_mps": r.mean_speed_mps, "primitives": r.primitives,
            "decisions": r.outcome.decisions,
            // The CoM every 0.1 s (the figures draw every CPG tick).
            "com": com_trace(r).into_iter().step_by(5).collect::<Vec<_>>(),
        })
    };
    numbers.insert("sidewind".into(), figure_run(&straight));
    let mut turn_json = figure_run(&turn.run);
    turn_json["corner"] = json!(turn.corner);
    turn_json["headings_deg"] = json!(turn.headings_deg);
    numbers.insert("turn".into(), turn_json);

    // RL-CPG vs joint space, from the committed comparison run.
    match read_compare(compare_csv) {
        Ok(points) => {
            let plots = compare(&points, "TD3, from compare.csv");
            written.extend(both(out, "compare", |p| save_grid(p, &plots, 2))?);
            numbers.insert("compare".into(), json!({"source": compare_csv.display().to_string(), "rows": points.iter().map(|p| json!([p.agent, p.env_steps, p.wall_s, p.success_rate])).collect::<Vec<_>>()}));
        }
        Err(e) => {
            eprintln!("skipping the RL-CPG vs joint-space figure: {e:#} (run `slither compare` or pass --compare FILE)");
            numbers.insert("compare".into(), json!({"skipped": format!("{e:#}")}));
        }
    }
    let mut doc = json!({"figures": numbers, "files": written, "policy": serde_json::to_value(&source)?, "seed": seed});
    slither_nav::round_floats(&mut doc, 6);
    write_atomic(&out.join("figures.json"), serde_json::to_string_pretty(&doc)?.as_bytes())?;
    println!("wrote {} figures and figures.json into {}", written.len(), out.display());
    Ok(())
}
