//! `slither demo`, `slither navigate`, `slither eval` (SPEC §7).

use std::path::{Path, PathBuf};

use anyhow::Result;
use slither_nav::recording::Ros2Recorder;
use slither_nav::{EvalOptions, EvalWorlds, NavOutcome, NavRun, Provenance, RunSetup, TrajectoryCsv, World, WorldFlags, evaluate};
use slither_viz::{KnownLayer, MapFigure, ReplayFrame, ReplayPage, save_gif, save_map_figure, save_replay, write_atomic};

use crate::commands::create_dir;

/// The map figure of a run titled `title`: its first plan (path and
/// waypoints), the CoM's trace, start and goal.
pub fn run_map(title: String, o: &NavOutcome) -> MapFigure<'static> {
    MapFigure {
        title,
        path: o.record.path.clone(),
        waypoints: o.record.plans.first().cloned().unwrap_or_default(),
        trace: o.record.com_xy.clone(),
        start: Some(o.summary.start),
        goal: Some(o.summary.goal),
        ..Default::default()
    }
}

fn write_outputs(
    out: &Path,
    world: &World,
    sim: &slither_sim::SimConfig,
    o: &NavOutcome,
    summary: &serde_json::Value,
    gif: bool,
) -> Result<()> {
    // The terrain the run had, shaded under the map (none on flat ground).
    let ground = slither_sim::Terrain::new(&sim.terrain, sim.terrain_seed)
        .map(|t| slither_viz::ground::ground_codes(&world.grid, &t, sim.ground.mu_coulomb));
    write_atomic(&out.join("summary.json"), serde_json::to_string_pretty(summary)?.as_bytes())?;
    if let Some(known) = &o.record.known_map {
        // The map as built, trinary (unknown = 205): `--map map_built.yaml` loads it.
        slither_plan::save_map(known, out, "map_built")?;
    }
    let s = &o.summary;
    let title =
        format!("{}: {} in {:.0} s, {:.1} m plan, {} replans", world.label, s.reason.name(), s.sim_time_s, s.path_length_m, s.replans);
    let fig = MapFigure { ground: ground.as_deref(), known: o.record.known_map.as_ref(), ..run_map(title, o) };
    save_map_figure(&out.join("maze.png"), &world.grid, &fig)?;
    save_map_figure(&out.join("maze.svg"), &world.grid, &fig)?;
    let replay = ReplayPage {
        title: format!("{} — {}", world.label, o.summary.reason.name()),
        grid: &world.grid,
        path: o.record.path.clone(),
        waypoints: fig.waypoints.clone(),
        start: o.summary.start,
        goal: o.summary.goal,
        frames: o.record.trajectory.iter().map(|s| ReplayFrame { t: s.t, links: s.links.clone(), waypoint: s.waypoint }).collect(),
        ground: ground.as_deref(),
        known: o.record.known.as_ref().map(|k| KnownLayer {
            prior: &k.prior,
            changes: &k.changes,
            scans: &k.scans,
            beam_angles_rad: &k.beam_angles_rad,
            max_range_m: k.max_range_m,
        }),
    };
    save_replay(&out.join("replay.html"), &replay)?;
    if gif {
        // About 5 frames per simulated second, played 4× faster than real
        // time (a long run's GIF is thinned further: `save_gif`).
        save_gif(&out.join("run.gif"), &replay, 420, 2, 50)?;
    }
    Ok(())
}

/// `navigate --plots`: the CoM path, three yaw and three pitch joints over
/// time, and the 7 CPG parameters the policy chose at each decision
/// (`com_trajectory.png`, `joints_yaw.png`, `joints_pitch.png`,
/// `cpg_params.png`, `decisions.csv`).
fn write_plots(out: &Path, o: &NavOutcome) -> Result<()> {
    use slither_viz::runs::{com_path, cpg_params, yaw_and_pitch_tracks};
    com_path("CoM path, top view", &o.record.path, &o.record.com_xy).save(&crate::figure_path(out, "com_trajectory"))?;
    for (kind, plot) in yaw_and_pitch_tracks(|kind| format!("{kind} joints: target (wide) and measured"), &o.record.joint_samples()) {
        plot.save(&crate::figure_path(out, &format!("joints_{kind}")))?;
    }
    slither_viz::save_grid(&crate::figure_path(out, "cpg_params"), &cpg_params(&o.record.decisions, o.summary.sim_time_s), 2)?;
    write_atomic(&out.join("decisions.csv"), o.record.decisions_csv().as_bytes())?;
    Ok(())
}

fn report(o: &NavOutcome, summary: &serde_json::Value, out: &Path, json_out: bool) -> Result<()> {
    crate::say!(json_out, "{}", o.summary.text());
    let built = if o.record.known_map.is_some() { ", map_built.yaml, map_built.pgm" } else { "" };
    crate::say!(json_out, "  wrote {}/{{summary.json, trajectory.csv, maze.png, maze.svg, replay.html{built}}}", out.display());
    if json_out {
        println!("{summary}");
    }
    if !o.summary.reached {
        return Err(crate::NavigationFailed(format!("navigation failed: {} ({})", o.summary.reason.name(), o.summary.detail)).into());
    }
    Ok(())
}

/// Drives `run`, streaming `trajectory.csv` into `out` as it goes (so a
/// long run's samples are never all in memory) and recording into
/// `record` if given.
fn drive(run: &NavRun, policy: &dyn slither_nav::LocalPolicy, out: &Path, record: Option<&Path>, json_out: bool) -> Result<NavOutcome> {
    create_dir(out)?;
    let recorder = record.map(|path| Ros2Recorder::create(path, &run.cfg.local.sim, 0.0).map(|r| (path, r))).transpose()?;
    let mut csv = TrajectoryCsv::create(&out.join("trajectory.csv"), run.cfg.local.sim.robot.n_links - 1)?;
    let Some((path, recorder)) = recorder else {
        let o = run.drive_observed(policy, &mut csv)?;
        csv.finish()?;
        return Ok(o);
    };
    let mut both = (csv, recorder);
    let o = run.drive_observed(policy, &mut both)?;
    let (csv, recorder) = both;
    // Both files finished before either's error is reported.
    let (written, recorded) = (csv.finish(), recorder.finish());
    written?;
    recorded?;
    crate::say!(json_out, "  recorded {} (ROS 2 topics; open it in Foxglove or play it with `ros2 bag play`)", path.display());
    Ok(o)
}

/// `slither navigate`.
#[allow(clippy::too_many_arguments)]
pub fn navigate_cmd(
    t: &crate::Target,
    policy: Option<&Path>,
    out: &Path,
    json_out: bool,
    world: &crate::WorldArgs,
    gif: bool,
    plots: bool,
    record: Option<&Path>,
) -> Result<()> {
    let RunSetup { policy, source, cfg, world: settings } = RunSetup::load(policy, world.params.as_deref(), &world.flags(), t.seed)?;
    let world = World::of(t.maze, t.map.as_deref(), t.seed, &settings, &cfg.plan, &t.given_ends())?;
    let run = NavRun::new(world, cfg, source, t.seed, t.start, t.goal)?;
    let o = drive(&run, &policy, out, record, json_out)?;
    let summary = run.summary_json(&o);
    write_outputs(out, &run.world, &run.cfg.local.sim, &o, &summary, gif)?;
    if plots {
        write_plots(out, &o)?;
        crate::say!(json_out, "  and {}/{{com_trajectory, joints_yaw, joints_pitch, cpg_params}} (figures), decisions.csv", out.display());
    }
    report(&o, &summary, out, json_out)
}

/// `slither demo`: a random maze, random start and goal, the shipped policy
/// (or `policy`).
pub fn demo(
    seed: u64,
    out: &Path,
    policy: Option<&Path>,
    json_out: bool,
    params: Option<&Path>,
    flags: &WorldFlags,
    record: Option<&Path>,
) -> Result<()> {
    let name = policy.map(|p| format!("policy {}", p.display())).unwrap_or_else(|| "the shipped policy".into());
    let RunSetup { policy, source, cfg, world } = RunSetup::load(policy, params, flags, seed)?;
    let run = NavRun::demo(cfg, source, seed, &world)?;
    let (start, goal) = (run.start, run.goal);
    crate::say!(
        json_out,
        "slither demo: {} from ({:.1}, {:.1}) to ({:.1}, {:.1}) with {name} ({} actor)",
        run.world.label,
        start.0,
        start.1,
        goal.0,
        goal.1,
        policy.header.kind()
    );
    let o = drive(&run, &policy, out, record, json_out)?;
    let summary = run.summary_json(&o);
    write_outputs(out, &run.world, &run.cfg.local.sim, &o, &summary, true)?;
    crate::say!(json_out, "  and {}/run.gif; open replay.html in a browser to watch the run", out.display());
    report(&o, &summary, out, json_out)
}

/// `slither eval` over random mazes (or random start/goal pairs on a map).
#[allow(clippy::too_many_arguments)]
pub fn eval_cmd(
    episodes: usize,
    size: Option<slither_plan::MazeSize>,
    sizes: Option<slither_plan::SideRange>,
    map: Option<&Path>,
    seed: u64,
    policy: Option<&Path>,
    json_out: bool,
    world: &crate::WorldArgs,
    record: Option<&Path>,
) -> Result<()> {
    let RunSetup { policy, source, cfg, world: settings } = RunSetup::load(policy, world.params.as_deref(), &world.flags(), seed)?;
    let worlds = match map {
        Some(p) => EvalWorlds::map(p, &settings)?,
        None => EvalWorlds::mazes(size, sizes, settings).map_err(|e| anyhow::anyhow!("--size expects {e}"))?,
    };
    let bar = crate::Progress::new(episodes as u64, "{wide_bar} {pos}/{len}");
    let options = EvalOptions { record, ..EvalOptions::default() };
    let r = evaluate(&cfg, &worlds, episodes, seed, &policy, &|| bar.show(None, String::new()), options)?;
    drop(bar);
    let text = r.text(&worlds);
    if json_out {
        eprint!("{text}");
        println!("{}", Provenance::new(seed, worlds.source(), source, &cfg).attach(&r));
    } else {
        print!("{text}");
    }
    Ok(())
}

/// `slither suite`: SPEC §10's tiers for each policy (the shipped one when
/// none is given), a table each, and where two policies differ beyond
/// their 95 % intervals.
pub fn suite_cmd(policies: &[PathBuf], tiers: &[slither_nav::suite::Tier], json_out: bool) -> Result<()> {
    use slither_nav::suite;
    let paths: Vec<Option<&Path>> = policies.iter().map(|p| Some(p.as_path())).collect();
    let bar = crate::Progress::new((suite::episodes(tiers) * paths.len().max(1)) as u64, "{wide_bar} {pos}/{len} episodes");
    let results = suite::run_files(&paths, tiers, &|| bar.show(None, String::new()), &mut |report| {
        bar.suspend(|| crate::say!(json_out, "{}", report.text().trim_end()))
    })?;
    drop(bar);
    for pair in &results.separated {
        crate::say!(json_out, "{}", pair.text());
    }
    if json_out {
        println!("{}", results.json());
    }
    Ok(())
}
