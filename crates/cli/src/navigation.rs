//! `slither demo`, `slither navigate`, `slither eval` (SPEC §7).

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::Path;

use anyhow::{Result, bail};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
use serde_json::json;
use slither_nav::{NavConfig, NavOutcome, Sample, World, navigate};
use slither_plan::MazeConfig;
use slither_viz::{MapFigure, Replay, ReplayFrame, save_gif, save_map, save_replay, write_atomic};

use crate::commands::{create_dir, parse_size};

pub use slither_nav::load_policy;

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

fn write_outputs(out: &Path, world: &World, o: &NavOutcome, gif: bool) -> Result<()> {
    create_dir(out)?;
    write_atomic(&out.join("summary.json"), serde_json::to_string_pretty(&o.summary_json())?.as_bytes())?;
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
        ..Default::default()
    };
    save_map(&out.join("maze.png"), &world.grid, &fig)?;
    let replay = Replay {
        title: format!("{} — {}", world.label, o.reason.name()),
        grid: &world.grid,
        path: o.path.clone(),
        waypoints,
        start: o.start,
        goal: o.goal,
        frames: o.trajectory.iter().map(|s| ReplayFrame { t: s.t, links: s.links.clone(), waypoint: s.waypoint }).collect(),
    };
    save_replay(&out.join("replay.html"), &replay)?;
    if gif {
        // About 5 frames per simulated second, played 4× faster than real time.
        save_gif(&out.join("run.gif"), &replay, 420, 2, 50)?;
    }
    Ok(())
}

fn report(o: &NavOutcome, out: &Path, json_out: bool) -> Result<()> {
    println!(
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
    println!("  wrote {}/{{summary.json, trajectory.csv, maze.png, replay.html}}", out.display());
    if json_out {
        println!("{}", o.summary_json());
    }
    if !o.reached {
        bail!("navigation failed: {} ({})", o.reason.name(), o.detail);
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
    wall_height_m: f64,
    gif: bool,
) -> Result<()> {
    let policy = load_policy(policy)?;
    let world = world(maze, map, seed, wall_height_m)?;
    // A maze's default route is corner to corner, a map's random.
    let (ds, dg) = world.default_endpoints(seed, &NavConfig::default().plan)?;
    let (start, goal) = (start.unwrap_or(ds), goal.unwrap_or(dg));
    let o = navigate(&NavConfig::default(), &world.grid, world.walls.clone(), start, goal, &policy)?;
    write_outputs(out, &world, &o, gif)?;
    report(&o, out, json_out)
}

/// `slither demo`: a random maze, random start and goal, the shipped policy.
pub fn demo(seed: u64, out: &Path) -> Result<()> {
    let policy = load_policy(None)?;
    let mut rng = StdRng::seed_from_u64(seed);
    let (w, h) = (rng.random_range(4..=6), rng.random_range(4..=6));
    let world = World::maze(w, h, seed, MazeConfig::default().wall_height_m);
    let (start, goal) = world.random_endpoints(seed, &NavConfig::default().plan)?;
    println!(
        "slither demo: {} from ({:.1}, {:.1}) to ({:.1}, {:.1}) with the shipped policy",
        world.label, start.0, start.1, goal.0, goal.1
    );
    let o = navigate(&NavConfig::default(), &world.grid, world.walls.clone(), start, goal, &policy)?;
    write_outputs(out, &world, &o, true)?;
    report(&o, out, false)?;
    println!("  and {}/run.gif; open replay.html in a browser to watch the run", out.display());
    Ok(())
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
    wall_height_m: f64,
) -> Result<()> {
    let policy = load_policy(policy)?;
    if episodes == 0 {
        bail!("--episodes must be ≥ 1");
    }
    let (lo, hi) = match (size, sizes) {
        (Some(s), _) => {
            let (w, h) = parse_size(s)?;
            ((w, h), (w, h))
        }
        (None, Some(r)) => {
            let (a, b) = r.split_once('-').ok_or_else(|| anyhow::anyhow!("--sizes expects A-B (e.g. 4-8), got '{r}'"))?;
            let parse = |v: &str| v.trim().parse::<usize>().ok().filter(|&n| (1..=200).contains(&n));
            match (parse(a), parse(b)) {
                (Some(a), Some(b)) if a <= b => ((a, a), (b, b)),
                _ => bail!("--sizes expects A-B with 1 ≤ A ≤ B ≤ 200, got '{r}'"),
            }
        }
        (None, None) => ((4, 4), (8, 8)),
    };
    let map_world = map.map(|p| world(None, Some(p), seed, wall_height_m)).transpose()?;
    let bar = std::io::stderr().is_terminal().then(|| indicatif::ProgressBar::new(episodes as u64));
    let results: Vec<Result<(u64, NavOutcome)>> = (0..episodes as u64)
        .into_par_iter()
        .map(|k| {
            let ep_seed = seed.wrapping_add(k);
            let world = match &map_world {
                Some(w) => w.clone(),
                None => {
                    let mut rng = StdRng::seed_from_u64(ep_seed ^ 0x51CE);
                    World::maze(rng.random_range(lo.0..=hi.0), rng.random_range(lo.1..=hi.1), ep_seed, wall_height_m)
                }
            };
            let (start, goal) = world.random_endpoints(ep_seed, &NavConfig::default().plan)?;
            let o = navigate(&NavConfig::default(), &world.grid, world.walls, start, goal, &policy)?;
            if let Some(b) = &bar {
                b.inc(1);
            }
            Ok((ep_seed, o))
        })
        .collect();
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let results: Vec<(u64, NavOutcome)> = results.into_iter().collect::<Result<_>>()?;
    let reached: Vec<&NavOutcome> = results.iter().map(|(_, o)| o).filter(|o| o.reached).collect();
    let median = |mut v: Vec<f64>| -> Option<f64> {
        v.sort_by(f64::total_cmp);
        (!v.is_empty()).then(|| v[v.len() / 2])
    };
    let median_time = median(reached.iter().map(|o| o.sim_time_s).collect());
    let median_per_m = median(reached.iter().map(|o| o.sim_time_s / o.path_length_m.max(1e-6)).collect());
    let over_walls = results.iter().filter(|(_, o)| o.samples_over_walls > 0).count();
    let failures: Vec<serde_json::Value> =
        results.iter().filter(|(_, o)| !o.reached).map(|(s, o)| json!({"seed": s, "reason": o.reason.name()})).collect();
    let rate = reached.len() as f64 / episodes as f64;
    let what = match &map_world {
        Some(w) => format!("random start/goal pairs on {}", w.label),
        None => format!("random mazes {}×{} to {}×{}", lo.0, lo.1, hi.0, hi.1),
    };
    println!(
        "eval: {episodes} episodes on {what}: success rate {rate:.2}, median time {} ({} per metre of plan), {} failures; {over_walls} runs had the body on top of a wall",
        median_time.map(|t| format!("{t:.0} s")).unwrap_or_else(|| "–".into()),
        median_per_m.map(|t| format!("{t:.1} s")).unwrap_or_else(|| "–".into()),
        failures.len()
    );
    if json_out {
        println!(
            "{}",
            json!({"episodes": episodes, "success_rate": rate, "median_time_s": median_time, "median_time_per_m": median_per_m, "failures": failures, "runs_over_walls": over_walls})
        );
    }
    Ok(())
}
