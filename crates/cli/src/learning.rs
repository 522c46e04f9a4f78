//! `slither train`, `slither eval --local`, `slither bench learn`.

use std::path::Path;

use anyhow::Result;
use slither_nav::LocalReport;
use slither_train::{Method, MetricsRow, TrainConfig};
use slither_viz::runs::{ComparePoint, CurvePoint};
use slither_viz::{LinePlot, Series, save_grid, write_atomic};

/// Success and return against wall time and env steps, as four panels.
pub fn learning_curve(rows: &[MetricsRow], title: &str, path: &Path) -> Result<()> {
    let points: Vec<CurvePoint> = rows
        .iter()
        .map(|r| CurvePoint {
            wall_min: r.wall_s / 60.0,
            decisions: r.env_steps as f64,
            success_rate: r.success_rate,
            episode_return: r.episode_return,
        })
        .collect();
    Ok(save_grid(path, &slither_viz::runs::learning_curve(title, &points), 2)?)
}

/// The rows of `slither compare` as its figure takes them.
pub fn compare_points(rows: &[slither_train::CompareRow]) -> Vec<ComparePoint> {
    rows.iter()
        .map(|r| ComparePoint { agent: r.agent.clone(), env_steps: r.env_steps, wall_s: r.wall_s, success_rate: r.success_rate })
        .collect()
}

/// `slither train`.
pub fn train(
    config: Option<&Path>,
    method: Option<Method>,
    seed: Option<u64>,
    minutes: Option<f64>,
    out: &Path,
    resume: bool,
) -> Result<()> {
    let cfg = TrainConfig::for_run(config, out, resume, method, seed, minutes)?;
    let bar = crate::Progress::new((cfg.schedule.max_minutes * 60.0) as u64, "{elapsed_precise} [{bar:30}] {msg}");
    let title = format!("{:?} seed {}", cfg.method, cfg.seed).to_lowercase();
    let curve = crate::figure_path(out, "learning_curve");
    eprintln!("training {title} for up to {:.0} min into {}", cfg.schedule.max_minutes, out.display());
    let outcome = slither_train::train(&cfg, out, resume, |rows| {
        let r = rows.last().expect("a row per evaluation");
        bar.show(Some(r.wall_s as u64), r.progress_line());
        if let Err(e) = learning_curve(rows, &title, &curve) {
            eprintln!("warning: learning curve not drawn: {e:#}");
        }
    })?;
    drop(bar);
    eprintln!("best local success {:.2}; policy in {}", outcome.best_success, outcome.policy_path.display());
    Ok(())
}

/// `slither eval --local`, on the task the policy's header records.
pub fn eval_local(policy: Option<&Path>, episodes: usize, seed: u64, json_out: bool) -> Result<()> {
    let (policy, source) = slither_nav::load_policy_with_source(policy)?;
    let nav = slither_nav::nav_config_for(&policy)?;
    let report = LocalReport::run(&policy, &nav, episodes, seed)?;
    if json_out {
        println!("{}", slither_nav::Provenance::new(seed, LocalReport::task(), source, &nav).attach(&report));
    } else {
        println!("{}", report.text());
    }
    Ok(())
}

/// `slither curves`: success against wall time and env steps for several
/// training runs on one figure (each run named by its directory; an argument
/// `NAME=DIR1,DIR2,…` draws several seeds of one method as their median with
/// the range shaded); for one run, its four-panel learning curve as
/// `slither train` draws it.
pub fn curves(runs: &[std::path::PathBuf], out: &Path, title: &str) -> Result<()> {
    if let [run] = runs
        && !run.to_string_lossy().contains('=')
    {
        return learning_curve(&MetricsRow::read_run(run)?, title, out);
    }
    let mut by_time = LinePlot::new(format!("{title}: local success vs wall time"), "wall time, min", "success rate (SPEC §4 eval)");
    let mut by_steps = LinePlot::new(format!("{title}: local success vs env decisions"), "env decisions", "success rate (SPEC §4 eval)");
    for (i, arg) in runs.iter().enumerate() {
        let (name, seeds) = MetricsRow::read_named_runs(&arg.to_string_lossy())?;
        if let [rows] = seeds.as_slice() {
            by_time.series.push(Series::new(name.clone(), rows.iter().map(|r| (r.wall_s / 60.0, r.success_rate)).collect()).colored(i));
            by_steps.series.push(Series::new(name, rows.iter().map(|r| (r.env_steps as f64, r.success_rate)).collect()).colored(i));
            continue;
        }
        let label = format!("{name} (median of {} seeds, range shaded)", seeds.len());
        let (line, band) = MetricsRow::seed_band(&seeds, |r| r.wall_s / 60.0);
        by_time.series.push(Series::new(label.clone(), line).colored(i).with_band(band));
        let (line, band) = MetricsRow::seed_band(&seeds, |r| r.env_steps as f64);
        by_steps.series.push(Series::new(label, line).colored(i).with_band(band));
    }
    by_time.size = (800, 500);
    by_steps.size = (800, 500);
    Ok(save_grid(out, &[by_time, by_steps], 2)?)
}

/// `slither compare`: RL over CPG parameters vs RL in joint space (paper Fig. 22).
#[allow(clippy::too_many_arguments)]
pub fn compare(
    budget_minutes: f64,
    seed: u64,
    out: &Path,
    evaluations: usize,
    eval_episodes: usize,
    n_step: usize,
    cpg_recipe: Option<TrainConfig>,
) -> Result<()> {
    use slither_train::{CompareConfig, CompareRow};
    let mut cfg = CompareConfig { budget_minutes, seed, evaluations, eval_episodes, ..CompareConfig::default() };
    cfg.rollout.n_step = n_step;
    cfg.validate()?;
    crate::commands::create_dir(out)?;
    let shipped_cpg_agent = cpg_recipe.is_some();
    // A recipe's evaluations come at its own `eval_every`, not `evaluations` times.
    cfg.cpg_recipe = cpg_recipe.map(|recipe| (recipe, out.join("rl-cpg-train")));
    // The agents train one after the other (RL-CPG first), each for the budget: the bar counts seconds.
    let budget_s = (budget_minutes * 60.0) as u64;
    let bar = crate::Progress::new(2 * budget_s, "{elapsed_precise} [{bar:30}] {msg}");
    let cpg = if shipped_cpg_agent { "its recipe (rlpd, its evaluations counted)" } else { "TD3 as well" };
    eprintln!(
        "training the joint-space agent with TD3 ({n_step}-step returns, evaluations not counted) and the CPG agent with {cpg}, {budget_minutes} min each"
    );
    // Rewritten after every evaluation so a long run leaves its partial curve behind.
    let mut partial = Vec::new();
    let (rows, summaries) = slither_train::compare(&cfg, |r: &CompareRow| {
        partial.push(r.clone());
        if let Err(e) = write_atomic(&out.join("compare.csv"), CompareRow::csv(&partial).as_bytes()) {
            eprintln!("warning: could not write the partial compare.csv: {e}");
        }
        let line = format!("{}: {:.1} min, {} steps, local success {:.2}", r.agent, r.wall_s / 60.0, r.env_steps, r.success_rate);
        bar.show(Some(if r.agent == "rl-cpg" { 0 } else { budget_s } + r.wall_s as u64), line);
    })?;
    drop(bar);
    write_atomic(&out.join("compare.csv"), CompareRow::csv(&rows).as_bytes())?;
    write_atomic(&out.join("compare.json"), serde_json::to_string_pretty(&slither_train::compare_json(&cfg, &summaries))?.as_bytes())?;
    let plots = slither_viz::runs::compare(&compare_points(&rows), &format!("TD3, {n_step}-step"));
    save_grid(&crate::figure_path(out, "compare"), &plots, 2)?;
    for s in &summaries {
        println!("{}", s.text());
    }
    println!("wrote {}/{{compare.csv, compare.json, compare.png}}", out.display());
    Ok(())
}

/// `slither probe`: each run's actor and critic on the states all of them share.
pub fn probe(runs: &[std::path::PathBuf], states_per_run: usize, json: bool) -> Result<()> {
    use slither_train::probe::{OMEGA_INDEX, OMEGA_SWEEP, ProbedRun, probe, shared_states};
    let loaded = runs.iter().map(|dir| ProbedRun::load(dir, states_per_run)).collect::<Result<Vec<_>, _>>()?;
    let states = shared_states(&loaded)?;
    if states.is_empty() {
        anyhow::bail!("no states to probe: the runs' replay data is empty (probe a run after its first evaluation)");
    }
    let probes: Vec<_> = loaded.iter().map(|run| probe(run, &states)).collect();
    let list = |v: &[f32]| v.iter().map(|x| format!("{x:+.2}")).collect::<Vec<_>>().join(" ");
    let taken: Vec<String> = loaded.iter().map(|r| r.states.len().to_string()).collect();
    println!(
        "{} states ({} from the runs' replay data); actions normalised to [-1, 1], ω at index {OMEGA_INDEX} (from 0)",
        states.len(),
        taken.join(" + ")
    );
    for p in &probes {
        println!("{} ({}, {} decisions):", p.label, p.dir, p.decisions);
        println!("  action mean    {}", list(&p.action_mean));
        println!("  action std     {}", list(&p.action_std));
        println!("  pinned (>0.99) {}", list(&p.pinned_share));
        println!(
            "  mean |ω| {:.2}; the critic prefers full ω to none in {:.0} % of the states; its best ω is {:.2} from the actor's",
            p.omega_abs_mean,
            100.0 * p.prefers_motion,
            p.omega_gap
        );
        let sweep: Vec<String> = OMEGA_SWEEP.iter().zip(&p.q_by_omega).map(|(w, q)| format!("{w:+.2}: {q:.2}")).collect();
        println!("  Q by ω         {}", sweep.join(", "));
    }
    if json {
        println!("{}", serde_json::json!({ "states": states.len(), "omega_sweep": OMEGA_SWEEP, "runs": probes }));
    }
    Ok(())
}
