//! One function per subcommand.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result, bail};
use serde_json::json;
use slither_gait::{CpgParams, GaitConfig};
use slither_nav::{GaitRun, World, maze_walls, run_open_loop, sweep, time_gait_layer};
use slither_plan::{Maze, MazeConfig, plan_on};
use slither_sim::SimConfig;
use slither_viz::{MapFigure, save_map_figure, write_atomic};

pub fn create_dir(out: &Path) -> Result<()> {
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create output directory {} (check the path and permissions)", out.display()))
}

/// Writes com.csv, joints.csv and the three figures of an open-loop run.
fn write_gait_outputs(run: &GaitRun, out: &Path, title: &str) -> Result<()> {
    create_dir(out)?;
    let mut com = String::from("time_s,x_m,y_m,z_m\n");
    for (t, c) in run.times.iter().zip(&run.com) {
        writeln!(com, "{t:.3},{:.5},{:.5},{:.5}", c.x, c.y, c.z)?;
    }
    write_atomic(&out.join("com.csv"), com.as_bytes())?;
    let nj = run.joint_pos.first().map_or(0, Vec::len);
    let mut joints = String::from("time_s");
    for j in 1..=nj {
        write!(joints, ",target_{j}_rad")?;
    }
    for j in 1..=nj {
        write!(joints, ",measured_{j}_rad")?;
    }
    joints.push('\n');
    for ((t, target), measured) in run.times.iter().zip(&run.joint_target).zip(&run.joint_pos) {
        write!(joints, "{t:.3}")?;
        for v in target.iter().chain(measured) {
            write!(joints, ",{v:.5}")?;
        }
        joints.push('\n');
    }
    write_atomic(&out.join("joints.csv"), joints.as_bytes())?;

    let path: Vec<(f64, f64)> = run.com.iter().map(|c| (c.x, c.y)).collect();
    slither_viz::runs::com_path(&format!("CoM trajectory, top view — {title}"), &[], &path)
        .save(&crate::figure_path(out, "com_trajectory"))?;
    let samples: Vec<(f64, &[f64], &[f64])> =
        run.times.iter().zip(&run.joint_pos).zip(&run.joint_target).map(|((&t, q), target)| (t, q.as_slice(), target.as_slice())).collect();
    // Joint j (1-based) is yaw when odd, pitch when even; plot three of each.
    for (kind, joints) in [("yaw", [1, 5, 9]), ("pitch", [2, 6, 10])] {
        slither_viz::runs::joint_tracks(&format!("{kind} joints — {title}"), &samples, &joints)
            .save(&crate::figure_path(out, &format!("joints_{kind}")))?;
    }
    Ok(())
}

/// `slither gait`.
pub fn gait(preset: &str, params: Option<Vec<f64>>, seconds: f64, out: &Path, json_out: bool, terrain: Option<&str>) -> Result<()> {
    if !(seconds.is_finite() && seconds > 0.0 && seconds <= 3600.0) {
        bail!("--seconds must be in (0, 3600], got {seconds}");
    }
    let (name, p) = match params {
        Some(v) => {
            if v.iter().any(|x| !x.is_finite()) {
                bail!("--params must be 7 finite numbers");
            }
            let values: [f64; 7] = v.try_into().map_err(|_| anyhow::anyhow!("--params takes exactly 7 numbers"))?;
            ("custom".to_string(), CpgParams::from_array(values))
        }
        None => {
            let p = CpgParams::preset(preset).with_context(|| {
                let names: Vec<&str> = CpgParams::PRESETS.iter().map(|(n, _)| *n).collect();
                format!("unknown preset '{preset}'; choose one of {}", names.join(", "))
            })?;
            (preset.to_string(), p)
        }
    };
    let sim = SimConfig { terrain: terrain.unwrap_or("flat").into(), ..SimConfig::default() };
    sim.validate()?;
    let run = run_open_loop(&sim, &GaitConfig::default(), p, seconds, 0.02)?;
    write_gait_outputs(&run, out, &name)?;
    let s = run.summary;
    crate::say!(
        json_out,
        "{name}: {:.2} m in {:.0} s ({:.3} m/s), heading of travel {:+.1}°; wrote {}",
        s.distance_m,
        s.seconds,
        s.mean_speed_mps,
        s.heading_change_deg,
        out.display()
    );
    if json_out {
        println!("{}", serde_json::to_string(&s)?);
    }
    Ok(())
}

/// `slither gait --sweep`: writes sweep.csv, prints the five fastest.
pub fn gait_sweep(seconds: f64, out: &Path, json_out: bool) -> Result<()> {
    let results = sweep(&SimConfig::default(), &GaitConfig::default(), seconds)?;
    create_dir(out)?;
    let mut csv =
        String::from("r_yaw,r_pitch,omega,lag_yaw,lag_pitch,offset_yaw,offset_pitch,distance_m,mean_speed_mps,heading_change_deg\n");
    for (p, s) in &results {
        let v = p.as_array();
        writeln!(
            csv,
            "{},{},{},{},{},{},{},{:.4},{:.4},{:.1}",
            v[0], v[1], v[2], v[3], v[4], v[5], v[6], s.distance_m, s.mean_speed_mps, s.heading_change_deg
        )?;
    }
    write_atomic(&out.join("sweep.csv"), csv.as_bytes())?;
    crate::say!(json_out, "{} gaits of {seconds:.0} s each; fastest:", results.len());
    for (p, s) in results.iter().take(5) {
        crate::say!(
            json_out,
            "  R_yaw {:.2} R_pitch {:.2} θ {:.2}: {:.3} m/s, heading {:+.0}°",
            p.amplitude_yaw,
            p.amplitude_pitch,
            p.lag_yaw,
            s.mean_speed_mps,
            s.heading_change_deg
        );
    }
    crate::say!(json_out, "wrote {}", out.join("sweep.csv").display());
    if json_out {
        let (p, s) = &results[0];
        println!("{}", json!({"best_params": p, "best": s}));
    }
    Ok(())
}

/// `slither bench sim`.
pub fn bench_sim(json_out: bool) -> Result<()> {
    use slither_sim::bench::time_steps;
    let (batches, steps) = (41, 500);
    let flat = time_steps(vec![], 0.0, 0.0, batches, steps)?;
    let mut maze_us = Vec::new();
    for n in [5usize, 20, 50] {
        let maze = Maze::kruskal(n, n, 7, MazeConfig::default());
        let walls = maze_walls(&maze);
        let boxes = walls.len();
        // Start in the middle cell, close to the walls of a corridor.
        let (x, y) = maze.cell_centre(n / 2, n / 2);
        let t = time_steps(walls, x + 0.6, y + 1.0, batches, steps)?;
        crate::say!(json_out, "maze {n}×{n} ({boxes} wall boxes): {:.3} µs/step, {:.1} contacts/step", t.median_step_us, t.mean_contacts);
        maze_us.push(t.median_step_us);
    }
    crate::say!(
        json_out,
        "flat ground: {:.3} µs/step ({:.1} contacts/step), realtime factor {:.0}×",
        flat.median_step_us,
        flat.mean_contacts,
        flat.realtime_factor
    );
    let gait_us = time_gait_layer(20_000)?;
    let gait_overhead_pct = 100.0 * gait_us / flat.median_step_us;
    crate::say!(json_out, "gait layer (CPG + 11 PIDs): {gait_us:.3} µs per physics step = {gait_overhead_pct:.1}% of a step");
    // Terrain against flat ground, interleaved in rounds so drift in the
    // machine's speed hits both alike; medians of the rounds.
    let mut ratios: std::collections::BTreeMap<&str, Vec<f64>> = Default::default();
    for _ in 0..5 {
        let base = slither_sim::bench::time_steps(vec![], 0.0, 0.0, 11, steps)?.median_step_us;
        for spec in ["slope:0", "rough:0.05", "slope:10", "patches:0.3-1.0"] {
            let t = slither_sim::bench::time_steps_on(spec, vec![], 0.0, 0.0, 11, steps)?.median_step_us;
            ratios.entry(spec).or_default().push(t / base);
        }
    }
    let terrain: serde_json::Map<String, serde_json::Value> = ratios
        .into_iter()
        .map(|(spec, mut r)| {
            r.sort_by(f64::total_cmp);
            let median = r[r.len() / 2];
            crate::say!(json_out, "terrain {spec}: {median:.3} × the flat-ground step time");
            (spec.to_string(), json!(median))
        })
        .collect();
    if json_out {
        let j = json!({
            "step_us": flat.median_step_us,
            "maze_step_us": maze_us[1],
            "maze5_step_us": maze_us[0],
            "maze50_step_us": maze_us[2],
            "realtime_factor": flat.realtime_factor,
            "gait_us": gait_us,
            "gait_overhead_pct": gait_overhead_pct,
            "terrain_vs_flat": terrain,
        });
        println!("{j}");
    }
    Ok(())
}

/// Parses "WxH" (cells).
pub fn parse_size(s: &str) -> Result<(usize, usize)> {
    let (w, h) = s.split_once(['x', 'X']).with_context(|| format!("maze size must look like 8x8, got '{s}'"))?;
    let parse = |v: &str| v.trim().parse::<usize>().ok().filter(|&n| (1..=200).contains(&n));
    match (parse(w), parse(h)) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => bail!("maze size must be two whole numbers from 1 to 200 like 8x8, got '{s}'"),
    }
}

/// `slither plan`.
#[allow(clippy::too_many_arguments)]
pub fn plan(
    maze: Option<&str>,
    map: Option<&Path>,
    start: Option<(f64, f64)>,
    goal: Option<(f64, f64)>,
    seed: u64,
    out: &Path,
    json_out: bool,
    params: Option<&Path>,
) -> Result<()> {
    let (nav, wall_height_m) = slither_nav::load_params(params, &slither_nav::load_policy(None)?, &slither_nav::WorldFlags::default())?;
    let cfg = nav.plan;
    let world = match (maze, map) {
        (Some(size), _) => {
            let (w, h) = parse_size(size)?;
            World::maze(w, h, seed, wall_height_m)
        }
        (None, Some(path)) => World::map(path, wall_height_m)?,
        (None, None) => bail!("give --maze WxH or --map FILE.yaml"),
    };
    // The rule navigate uses too: a maze corner to corner, a map's random pair.
    let ends = world.endpoints(seed, &cfg, start, goal, true)?;
    let (start, goal) = (ends.start, ends.goal);
    // The map's endpoints already inflated it: the same cost map plans.
    let costs = world.costs(&cfg);
    let grid = &world.grid;
    let started = std::time::Instant::now();
    let p = plan_on(grid, &costs, start, goal, &cfg)?;
    let plan_ms = started.elapsed().as_secs_f64() * 1e3;
    create_dir(out)?;
    let fig = MapFigure::of_plan(format!("plan: {:.1} m, {} waypoints", p.length_m, p.waypoints.len()), &p, &costs);
    save_map_figure(&out.join("plan.png"), grid, &fig)?;
    save_map_figure(&out.join("plan.svg"), grid, &fig)?;
    let summary = json!({
        "start": p.start, "goal": p.goal, "path_length_m": p.length_m,
        "waypoints": p.waypoints, "plan_ms": plan_ms,
    });
    let full = json!({"summary": summary, "path": p.path});
    write_atomic(&out.join("plan.json"), serde_json::to_string_pretty(&full)?.as_bytes())?;
    crate::say!(
        json_out,
        "plan: {:.1} m from ({:.2}, {:.2}) to ({:.2}, {:.2}), {} waypoints, {plan_ms:.1} ms; wrote {}/{{plan.png, plan.json}}",
        p.length_m,
        p.start.0,
        p.start.1,
        p.goal.0,
        p.goal.1,
        p.waypoints.len(),
        out.display()
    );
    if json_out {
        println!("{summary}");
    }
    Ok(())
}

/// `slither export mjcf|urdf`: the robot a policy runs on (the shipped
/// policy's by default) for MuJoCo or any URDF consumer.
pub fn export(mjcf: bool, out: Option<&Path>, policy: Option<&Path>) -> Result<()> {
    let cfg = slither_nav::nav_config_for(&slither_nav::load_policy(policy)?)?.local.sim;
    let text = if mjcf { slither_sim::export::mjcf(&cfg)? } else { slither_sim::export::urdf(&cfg)? };
    match out {
        Some(path) => {
            write_atomic(path, text.as_bytes()).with_context(|| format!("cannot write {}", path.display()))?;
            eprintln!("wrote {}", path.display());
        }
        None => print!("{text}"),
    }
    Ok(())
}

/// `slither bench plan`: median of 9 runs each (slither_plan::bench).
pub fn bench_plan(json_out: bool) -> Result<()> {
    use slither_plan::bench::{grid_timing, maze_ms};
    let maze_ms = maze_ms();
    // A* corner to corner through a 33×33 maze (991×991 cells at 0.1 m: the
    // SPEC's 1000×1000 grid) and a 40×40 one (1201×1201).
    let mut rows = Vec::new();
    for n in [33usize, 40] {
        let t = grid_timing(n);
        crate::say!(
            json_out,
            "grid {0}×{0} ({n}×{n} maze at 0.1 m): inflation {1:.1} ms, A* corner to corner {2:.1} ms ({3:.0} m path)",
            t.side_cells,
            t.inflate_ms,
            t.astar_ms,
            t.path_m
        );
        rows.push((t.astar_ms, t.inflate_ms));
    }
    crate::say!(json_out, "maze 50×50 (Kruskal + walls): {maze_ms:.2} ms");
    if json_out {
        println!("{}", json!({"astar_ms": rows[0].0, "inflate_ms": rows[0].1, "astar_1201_ms": rows[1].0, "maze_ms": maze_ms}));
    }
    Ok(())
}
