//! `slither demo`, `slither navigate`, `slither eval` (SPEC §7).

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::Path;

use anyhow::{Result, bail};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use slither_nav::{
    EvalWorlds, NavOutcome, Provenance, Sample, World, WorldFlags, evaluate, load_params, load_policy_with_source, navigate,
};
use slither_viz::{MapFigure, ReplayFrame, ReplayPage, save_gif, save_map_figure, save_replay, write_atomic};

use crate::commands::{create_dir, parse_size};

fn world(maze: Option<&str>, map: Option<&Path>, seed: u64, wall_height_m: f64) -> Result<World> {
    match (maze, map) {
        (Some(size), _) => {
            let (w, h) = parse_size(size)?;
            Ok(World::maze(w, h, seed, wall_height_m))
        }
        (None, Some(path)) => World::map(path, wall_height_m),
        (None, None) => bail!("give --maze WxH or --map FILE.yaml"),
    }
}

/// The run's summary (SPEC §7's fields and more) with its provenance, floats
/// rounded to 6 significant digits.
fn summary(o: &NavOutcome, provenance: &Provenance) -> Result<serde_json::Value> {
    Ok(provenance.attach(&o.summary_json()))
}

fn write_outputs(
    out: &Path,
    world: &World,
    sim: &slither_sim::SimConfig,
    o: &NavOutcome,
    summary: &serde_json::Value,
    gif: bool,
) -> Result<()> {
    create_dir(out)?;
    // The terrain the run had, shaded under the map (none on flat ground).
    let ground = slither_sim::Terrain::new(&sim.terrain, sim.terrain_seed)?
        .map(|t| slither_viz::ground::ground_codes(&world.grid, &t, sim.ground.mu_coulomb));
    write_atomic(&out.join("summary.json"), serde_json::to_string_pretty(summary)?.as_bytes())?;
    let joints = o.trajectory.first().map(|s| s.joints.len()).unwrap_or(0);
    let mut csv = Sample::columns(joints).join(",") + "\n";
    for s in &o.trajectory {
        // Time to the millisecond, the pose and joints to 10 µm / 10 µrad, the waypoint index whole.
        let row = s.row();
        write!(csv, "{:.3}", row[0])?;
        for v in &row[1..row.len() - 1] {
            write!(csv, ",{v:.5}")?;
        }
        writeln!(csv, ",{}", s.waypoint)?;
    }
    write_atomic(&out.join("trajectory.csv"), csv.as_bytes())?;
    let waypoints = o.plans.first().cloned().unwrap_or_default();
    let fig = MapFigure {
        title: format!(
            "{}: {} in {:.0} s, {:.1} m plan, {} replans",
            world.label,
            o.reason.name(),
            o.sim_time_s,
            o.path_length_m,
            o.replans
        ),
        path: o.path.clone(),
        waypoints: waypoints.clone(),
        trace: o.trajectory.iter().map(|s| (s.com[0], s.com[1])).collect(),
        start: Some(o.start),
        goal: Some(o.goal),
        ground: ground.as_deref(),
        ..Default::default()
    };
    save_map_figure(&out.join("maze.png"), &world.grid, &fig)?;
    save_map_figure(&out.join("maze.svg"), &world.grid, &fig)?;
    let replay = ReplayPage {
        title: format!("{} — {}", world.label, o.reason.name()),
        grid: &world.grid,
        path: o.path.clone(),
        waypoints,
        start: o.start,
        goal: o.goal,
        frames: o.trajectory.iter().map(|s| ReplayFrame { t: s.t, links: s.links.clone(), waypoint: s.waypoint }).collect(),
        ground: ground.as_deref(),
    };
    save_replay(&out.join("replay.html"), &replay)?;
    if gif {
        // About 5 frames per simulated second, played 4× faster than real time.
        save_gif(&out.join("run.gif"), &replay, 420, 2, 50)?;
    }
    Ok(())
}

/// `navigate --plots`: the CoM path, three yaw and three pitch joints over
/// time, and the 7 CPG parameters the policy chose at each decision
/// (`com_trajectory.png`, `joints_yaw.png`, `joints_pitch.png`,
/// `cpg_params.png`, `decisions.csv`).
fn write_plots(out: &Path, o: &NavOutcome) -> Result<()> {
    use slither_viz::runs::{com_path, cpg_params, joint_tracks};
    let t0 = o.trajectory.first().map_or(0.0, |s| s.t);
    let com: Vec<(f64, f64)> = o.trajectory.iter().map(|s| (s.com[0], s.com[1])).collect();
    com_path("CoM path, top view", &o.path, &com).save(&crate::figure_path(out, "com_trajectory"))?;
    let samples: Vec<(f64, &[f64], &[f64])> = o.trajectory.iter().map(|s| (s.t - t0, s.joints.as_slice(), s.targets.as_slice())).collect();
    for (kind, joints) in [("yaw", [1, 5, 9]), ("pitch", [2, 6, 10])] {
        joint_tracks(&format!("{kind} joints: target (wide) and measured"), &samples, &joints)
            .save(&crate::figure_path(out, &format!("joints_{kind}")))?;
    }
    slither_viz::save_grid(&crate::figure_path(out, "cpg_params"), &cpg_params(&o.decisions, o.sim_time_s), 2)?;
    let mut csv = String::from("t_s,R_yaw_rad,R_pitch_rad,omega_rad_per_tick,lag_yaw_rad,lag_pitch_rad,offset_yaw_rad,offset_pitch_rad\n");
    for (t, p) in &o.decisions {
        let v = [p.amplitude_yaw, p.amplitude_pitch, p.omega_rad_per_tick, p.lag_yaw, p.lag_pitch, p.offset_yaw, p.offset_pitch];
        writeln!(csv, "{t:.3},{}", v.map(|x| format!("{x:.5}")).join(","))?;
    }
    write_atomic(&out.join("decisions.csv"), csv.as_bytes())?;
    Ok(())
}

fn report(o: &NavOutcome, summary: &serde_json::Value, out: &Path, json_out: bool) -> Result<()> {
    crate::say!(
        json_out,
        "{}: {} — {:.1} s simulated ({:.1} s wall), plan {:.1} m, travelled {:.1} m, {} waypoints, {} replans",
        if o.reached { "reached" } else { "failed" },
        o.detail,
        o.sim_time_s,
        o.wall_time_s,
        o.path_length_m,
        o.travelled_m,
        o.waypoints,
        o.replans
    );
    crate::say!(json_out, "  wrote {}/{{summary.json, trajectory.csv, maze.png, maze.svg, replay.html}}", out.display());
    if json_out {
        println!("{summary}");
    }
    if !o.reached {
        return Err(crate::NavigationFailed(format!("navigation failed: {} ({})", o.reason.name(), o.detail)).into());
    }
    Ok(())
}

/// `slither navigate`.
#[allow(clippy::too_many_arguments)]
pub fn navigate_cmd(
    maze: Option<&str>,
    map: Option<&Path>,
    start: Option<(f64, f64)>,
    goal: Option<(f64, f64)>,
    seed: u64,
    policy: Option<&Path>,
    out: &Path,
    json_out: bool,
    (params, flags): (Option<&Path>, WorldFlags),
    gif: bool,
    plots: bool,
) -> Result<()> {
    let (policy, source) = load_policy_with_source(policy)?;
    let (mut cfg, wall_height_m) = load_params(params, &policy, &flags)?;
    cfg.local.sim.terrain_seed = seed;
    let world = world(maze, map, seed, wall_height_m)?;
    // A maze's default route is corner to corner, a map's random (World::endpoints).
    let ends = world.endpoints(seed, &cfg.plan, start, goal, true)?;
    let (start, goal) = (ends.start, ends.goal);
    let o = navigate(&cfg, &world, start, goal, &policy)?;
    let summary = summary(&o, &Provenance::of_world(seed, &world, source, &cfg))?;
    write_outputs(out, &world, &cfg.local.sim, &o, &summary, gif)?;
    if plots {
        write_plots(out, &o)?;
        crate::say!(json_out, "  and {}/{{com_trajectory, joints_yaw, joints_pitch, cpg_params}} (figures), decisions.csv", out.display());
    }
    report(&o, &summary, out, json_out)
}

/// `slither demo`: a random maze, random start and goal, the shipped policy
/// (or `policy`).
pub fn demo(seed: u64, out: &Path, policy: Option<&Path>, json_out: bool, params: Option<&Path>, terrain: Option<String>) -> Result<()> {
    let name = policy.map(|p| format!("policy {}", p.display())).unwrap_or_else(|| "the shipped policy".into());
    let (policy, source) = load_policy_with_source(policy)?;
    let (mut cfg, wall_height_m) = load_params(params, &policy, &WorldFlags { wall_height_m: None, terrain })?;
    cfg.local.sim.terrain_seed = seed;
    let mut rng = StdRng::seed_from_u64(seed);
    let (w, h) = (rng.random_range(4..=6), rng.random_range(4..=6));
    let world = World::maze(w, h, seed, wall_height_m);
    let ends = world.random_endpoints(seed, &cfg.plan)?;
    let (start, goal) = (ends.start, ends.goal);
    crate::say!(
        json_out,
        "slither demo: {} from ({:.1}, {:.1}) to ({:.1}, {:.1}) with {name} ({} actor)",
        world.label,
        start.0,
        start.1,
        goal.0,
        goal.1,
        policy.header.kind
    );
    let o = navigate(&cfg, &world, start, goal, &policy)?;
    let summary = summary(&o, &Provenance::of_world(seed, &world, source, &cfg))?;
    write_outputs(out, &world, &cfg.local.sim, &o, &summary, true)?;
    crate::say!(json_out, "  and {}/run.gif; open replay.html in a browser to watch the run", out.display());
    report(&o, &summary, out, json_out)
}

/// `slither eval` over random mazes (or random start/goal pairs on a map).
#[allow(clippy::too_many_arguments)]
pub fn eval_cmd(
    episodes: usize,
    size: Option<&str>,
    sizes: Option<&str>,
    map: Option<&Path>,
    seed: u64,
    policy: Option<&Path>,
    json_out: bool,
    (params, flags): (Option<&Path>, WorldFlags),
) -> Result<()> {
    let (policy, source) = load_policy_with_source(policy)?;
    let (mut cfg, wall_height_m) = load_params(params, &policy, &flags)?;
    cfg.local.sim.terrain_seed = seed;
    let worlds = match map {
        Some(p) => EvalWorlds::Map(Box::new(world(None, Some(p), seed, wall_height_m)?)),
        None => EvalWorlds::mazes(size.map(parse_size).transpose()?, sizes, wall_height_m)
            .map_err(|e| anyhow::anyhow!("{} expects {e}", if size.is_some() { "--size" } else { "--sizes" }))?,
    };
    let bar = std::io::stderr().is_terminal().then(|| indicatif::ProgressBar::new(episodes as u64));
    let tick = || {
        if let Some(b) = &bar {
            b.inc(1);
        }
    };
    let r = evaluate(&cfg, &worlds, episodes, seed, &policy, &tick)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let text = r.text(&worlds);
    if json_out {
        eprint!("{text}");
        println!("{}", Provenance::new(seed, worlds.source(), source, &cfg).attach(&r));
    } else {
        print!("{text}");
    }
    Ok(())
}
