//! One function per subcommand.

use std::path::Path;

use anyhow::{Context, Result, bail};
use serde_json::json;
use slither_gait::{CpgParams, GaitConfig};
use slither_nav::World;
use slither_sim::SimConfig;
use slither_task::{GaitRun, run_open_loop, sweep, sweep_csv, sweep_text};
use slither_viz::{MapFigure, save_map_figure, write_atomic};

pub fn create_dir(out: &Path) -> Result<()> {
    std::fs::create_dir_all(out)
        .with_context(|| format!("cannot create output directory {} (check the path and permissions)", out.display()))
}

/// Writes com.csv, joints.csv and the three figures of an open-loop run.
fn write_gait_outputs(run: &GaitRun, out: &Path, title: &str) -> Result<()> {
    create_dir(out)?;
    write_atomic(&out.join("com.csv"), run.com_csv().as_bytes())?;
    write_atomic(&out.join("joints.csv"), run.joints_csv().as_bytes())?;
    let path: Vec<(f64, f64)> = run.com.iter().map(|c| (c.x, c.y)).collect();
    slither_viz::runs::com_path(&format!("CoM trajectory, top view — {title}"), &[], &path)
        .save(&crate::figure_path(out, "com_trajectory"))?;
    for (kind, plot) in slither_viz::runs::yaw_and_pitch_tracks(|kind| format!("{kind} joints — {title}"), &run.joint_samples()) {
        plot.save(&crate::figure_path(out, &format!("joints_{kind}")))?;
    }
    Ok(())
}

/// `slither gait`.
pub fn gait(
    preset: &str,
    params: Option<Vec<f64>>,
    seconds: f64,
    out: &Path,
    json_out: bool,
    terrain: Option<slither_sim::TerrainSpec>,
    record: Option<&Path>,
) -> Result<()> {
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
        None => (preset.to_string(), CpgParams::named(preset).map_err(anyhow::Error::msg)?),
    };
    let sim = SimConfig { terrain: terrain.unwrap_or_default(), ..SimConfig::default() };
    sim.validate()?;
    let run = match record {
        None => run_open_loop(&sim, &GaitConfig::default(), p, seconds, 0.02)?,
        Some(path) => slither_nav::recording::record_gait(&sim, &GaitConfig::default(), p, seconds, 0.02, path)?,
    };
    write_gait_outputs(&run, out, &name)?;
    crate::say!(json_out, "{}; wrote {}", run.summary.text(&name), out.display());
    if let Some(path) = record {
        crate::say!(json_out, "  recorded {} (ROS 2 topics)", path.display());
    }
    if json_out {
        println!("{}", serde_json::to_string(&run.summary)?);
    }
    Ok(())
}

/// `slither gait --sweep`: writes sweep.csv, prints the five fastest.
pub fn gait_sweep(seconds: f64, out: &Path, json_out: bool) -> Result<()> {
    let results = sweep(&SimConfig::default(), &GaitConfig::default(), seconds)?;
    create_dir(out)?;
    write_atomic(&out.join("sweep.csv"), sweep_csv(&results).as_bytes())?;
    crate::say!(json_out, "{} gaits of {seconds:.0} s each; fastest:", results.len());
    crate::say!(json_out, "{}", sweep_text(&results, 5).trim_end());
    crate::say!(json_out, "wrote {}", out.join("sweep.csv").display());
    if json_out {
        let (p, s) = &results[0];
        println!("{}", json!({"best_params": p, "best": s}));
    }
    Ok(())
}

/// `slither plan`.
pub fn plan(t: &crate::Target, out: &Path, json_out: bool, params: Option<&Path>, flags: &slither_nav::WorldFlags) -> Result<()> {
    let (nav, settings) = slither_nav::load_params(params, &slither_nav::load_policy(None)?, flags)?;
    let world = World::of(t.maze, t.map.as_deref(), t.seed, &settings, &nav.plan, &t.given_ends())?;
    // The rule navigate uses too: a maze corner to corner, a map's random pair.
    let route = world.route(t.seed, &nav.plan, t.start, t.goal)?;
    let p = &route.plan;
    create_dir(out)?;
    let fig = MapFigure::of_plan(format!("plan: {:.1} m, {} waypoints", p.length_m, p.waypoints.len()), p, &route.costs);
    save_map_figure(&out.join("plan.png"), &world.grid, &fig)?;
    save_map_figure(&out.join("plan.svg"), &world.grid, &fig)?;
    let summary = route.summary_json();
    let full = json!({"summary": summary, "path": p.path});
    write_atomic(&out.join("plan.json"), serde_json::to_string_pretty(&full)?.as_bytes())?;
    crate::say!(json_out, "{}; wrote {}/{{plan.png, plan.json}}", route.text(), out.display());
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

/// `slither bench sim|plan|learn`: runs the crates' benchmarks and prints them.
pub fn bench(what: crate::BenchWhat, json_out: bool) -> Result<()> {
    let (text, json) = bench_run(what)?;
    crate::say!(json_out, "{}", text.trim_end());
    if json_out {
        println!("{json}");
    }
    Ok(())
}

/// One benchmark's text and JSON (`all`: the three, the JSON keyed by name).
fn bench_run(what: crate::BenchWhat) -> Result<(String, serde_json::Value)> {
    use crate::BenchWhat::*;
    Ok(match what {
        Sim => {
            let b = slither_nav::bench::SimBench::run()?;
            (b.text().to_string(), serde_json::to_value(&b)?)
        }
        Plan => {
            let b = slither_plan::bench::PlanBench::run();
            (b.text(), serde_json::to_value(&b)?)
        }
        Learn => {
            let b = slither_nav::bench::LearnBench::run()?;
            (b.text(), serde_json::to_value(&b)?)
        }
        All => {
            let mut text = String::new();
            let mut json = serde_json::Map::new();
            for (name, part) in [("sim", Sim), ("plan", Plan), ("learn", Learn)] {
                let (t, j) = bench_run(part)?;
                text += &format!("{name}:\n{}\n", t.trim_end());
                json.insert(name.into(), j);
            }
            (text, serde_json::Value::Object(json))
        }
        Compare => anyhow::bail!("bench compare runs another benchmark: give --baseline OLD_BINARY (and --of sim|plan|learn|all)"),
    })
}

/// `slither bench compare`: `of` run by `baseline` and by this binary in
/// alternating rounds (the baseline first in even rounds, second in odd
/// ones), each figure's median ratio.
pub fn bench_compare(baseline: Option<&Path>, of: crate::BenchWhat, rounds: usize, json_out: bool) -> Result<()> {
    let Some(baseline) = baseline else { anyhow::bail!("bench compare needs --baseline OLD_BINARY, the binary to compare this one with") };
    if of == crate::BenchWhat::Compare {
        anyhow::bail!("--of takes sim, plan, learn or all, not compare");
    }
    let name = format!("{of:?}").to_lowercase();
    let current = std::env::current_exe()?;
    let run = |binary: &Path| -> Result<serde_json::Value> {
        let out = std::process::Command::new(binary)
            .args(["bench", &name, "--json"])
            .output()
            .map_err(|e| anyhow::anyhow!("cannot run the baseline {}: {e}", binary.display()))?;
        let stdout = String::from_utf8_lossy(&out.stdout);
        let last = stdout.lines().last().unwrap_or("");
        if !out.status.success() || !last.starts_with('{') {
            let why = String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or("no output").to_string();
            anyhow::bail!("{} bench {name} --json failed ({why}); an older binary may lack it: try --of sim", binary.display());
        }
        Ok(serde_json::from_str(last)?)
    };
    let (mut old, mut new) = (Vec::new(), Vec::new());
    for round in 0..rounds {
        crate::say!(json_out, "round {}/{rounds}", round + 1);
        if round % 2 == 0 {
            old.push(run(baseline)?);
            new.push(run(&current)?);
        } else {
            new.push(run(&current)?);
            old.push(run(baseline)?);
        }
    }
    let comparison = slither_nav::bench_compare::BenchComparison::of(&old, &new);
    crate::say!(json_out, "{}", comparison.text().trim_end());
    if json_out {
        println!("{}", serde_json::to_string(&comparison)?);
    }
    Ok(())
}
