//! `slither train`, `slither eval --local`, `slither bench learn`.

use std::io::IsTerminal;
use std::path::Path;

use anyhow::Result;
use serde_json::json;
use slither_nav::{Method, MetricsRow, OBS_DIM, TrainConfig, local_eval};
use slither_viz::{LinePlot, Series, save_grid, write_atomic};

/// Success and return against wall time and env steps, as four panels.
pub fn learning_curve(rows: &[MetricsRow], title: &str, path: &Path) -> Result<()> {
    let pts = |x: fn(&MetricsRow) -> f64, y: fn(&MetricsRow) -> f64| rows.iter().map(|r| (x(r), y(r))).collect::<Vec<_>>();
    let minutes = |r: &MetricsRow| r.wall_s / 60.0;
    let steps = |r: &MetricsRow| r.env_steps as f64;
    let success = |r: &MetricsRow| r.success_rate;
    let ret = |r: &MetricsRow| r.episode_return;
    let panel = |t: &str, xl: &str, yl: &str, s: Series| {
        let mut p = LinePlot::new(format!("{title}: {t}"), xl, yl).with(s);
        p.size = (700, 450);
        p
    };
    let plots = [
        panel("local success", "wall time, min", "success rate (SPEC §4 eval)", Series::new("success", pts(minutes, success))),
        panel("local success", "env decisions", "success rate (SPEC §4 eval)", Series::new("success", pts(steps, success))),
        panel("episode return", "wall time, min", "mean training return", Series::new("return", pts(minutes, ret)).colored(1)),
        panel("episode return", "env decisions", "mean training return", Series::new("return", pts(steps, ret)).colored(1)),
    ];
    save_grid(path, &plots, 2)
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
    // A resumed run keeps the config it started with unless told otherwise.
    let saved = out.join("config.toml");
    let config = if resume && config.is_none() && saved.exists() { Some(saved.as_path()) } else { config };
    let mut cfg = TrainConfig::load(config)?;
    if let Some(m) = method {
        cfg.method = m;
    }
    if let Some(s) = seed {
        cfg.seed = s;
    }
    if let Some(m) = minutes {
        cfg.schedule.max_minutes = m;
    }
    cfg.validate()?;
    let state = out.join("state.safetensors");
    if resume && !state.exists() {
        anyhow::bail!("--resume: no checkpoint at {}; train without --resume first", state.display());
    }
    crate::commands::create_dir(out)?;
    let tty = std::io::stderr().is_terminal();
    let bar = tty.then(|| {
        let bar = indicatif::ProgressBar::new((cfg.schedule.max_minutes * 60.0) as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:30}] {msg}")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let title = format!("{:?} seed {}", cfg.method, cfg.seed).to_lowercase();
    let curve = crate::figure_path(out, "learning_curve");
    eprintln!("training {title} for up to {:.0} min into {}", cfg.schedule.max_minutes, out.display());
    let outcome = slither_nav::train(&cfg, out, resume, |rows| {
        let r = rows.last().expect("a row per evaluation");
        let line = format!(
            "{} decisions, {:.1} min: local success {:.2} (median {:.1} s), return {:.1}, loss {:.4}",
            r.env_steps,
            r.wall_s / 60.0,
            r.success_rate,
            r.median_time_s,
            r.episode_return,
            r.loss
        );
        match &bar {
            Some(b) => {
                b.set_position(r.wall_s as u64);
                b.set_message(line);
            }
            None => eprintln!("{line}"),
        }
        if let Err(e) = learning_curve(rows, &title, &curve) {
            eprintln!("warning: learning curve not drawn: {e:#}");
        }
    })?;
    if let Some(b) = bar {
        b.finish();
    }
    eprintln!("best local success {:.2}; policy in {}", outcome.best_success, outcome.policy_path.display());
    Ok(())
}

/// `slither eval --local`, on the task the policy's header records.
pub fn eval_local(policy: Option<&Path>, episodes: usize, seed: u64, json_out: bool) -> Result<()> {
    let (policy, source) = slither_nav::load_policy_with_source(policy)?;
    let nav = slither_nav::nav_config_for(&policy)?;
    let act = |obs: &[f32]| policy.act(obs);
    let start = std::time::Instant::now();
    let e = local_eval(&nav.local, &act, episodes, seed, 60.0)?;
    if json_out {
        let task = json!({"kind": "local", "task": "SPEC §4: open ground, goals 1–4 m away, 60 s each"});
        let result = json!({"episodes": e.episodes, "success_rate": e.success_rate, "median_time_s": e.median_time_s, "wall_time_s": start.elapsed().as_secs_f64()});
        println!("{}", slither_nav::Provenance::new(seed, task, source, &nav).attach(&result));
    } else {
        println!(
            "local evaluation: {} goals 1–4 m away, 60 s each: success rate {:.2}, median time {}",
            e.episodes,
            e.success_rate,
            e.median_time_s.map(|t| format!("{t:.1} s")).unwrap_or_else(|| "–".into())
        );
    }
    Ok(())
}

/// `slither bench learn`: learner updates per second (batch 256, one
/// thread) for the default and the paper networks, and local-navigation
/// env decisions per second on one core.
pub fn bench_learn(json_out: bool) -> Result<()> {
    use slither_learn::bench::updates_per_s;
    use slither_learn::{AgentConfig, Algo};
    let (obs_dim, act_dim) = (OBS_DIM, slither_gait::ACTION_DIM);
    let default = updates_per_s(obs_dim, act_dim, AgentConfig::default(), 3.0)?;
    let paper_ddpg = updates_per_s(obs_dim, act_dim, AgentConfig::paper(), 5.0)?;
    let paper_td3 = updates_per_s(obs_dim, act_dim, AgentConfig { algo: Algo::Td3, ..AgentConfig::paper() }, 5.0)?;
    let decisions_per_s = slither_nav::bench::decisions_per_s(3.0)?;
    if json_out {
        println!(
            "{}",
            json!({"updates_per_s": {"default": default, "paper": paper_ddpg, "paper_td3": paper_td3}, "decisions_per_s": decisions_per_s})
        );
    } else {
        println!(
            "updates/s, batch 256, one thread: default (TD3, 128-128) {default:.0}, paper (DDPG, actor 512-256-128, critic 512-512-256) {paper_ddpg:.0}, paper with TD3 {paper_td3:.0}"
        );
        println!("local-navigation decisions (2 s simulated) per second, one core: {decisions_per_s:.0}");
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
        let arg = arg.to_string_lossy();
        let (name, dirs): (String, Vec<&str>) = match arg.split_once('=') {
            Some((name, dirs)) => (name.to_string(), dirs.split(',').collect()),
            None => {
                let name =
                    Path::new(arg.as_ref()).file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_else(|| format!("run {i}"));
                (name, vec![arg.as_ref()])
            }
        };
        let seeds: Vec<Vec<MetricsRow>> = dirs.iter().map(|d| MetricsRow::read_run(Path::new(d))).collect::<Result<_>>()?;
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
    save_grid(out, &[by_time, by_steps], 2)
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
    shipped_cpg_agent: bool,
) -> Result<()> {
    use slither_nav::{CompareConfig, CompareRow};
    if evaluations == 0 || eval_episodes == 0 || n_step == 0 {
        anyhow::bail!("--evaluations, --eval-episodes and --n-step must be ≥ 1");
    }
    let mut cfg = CompareConfig { budget_minutes, seed, evaluations, eval_episodes, ..CompareConfig::default() };
    cfg.rollout.n_step = n_step;
    crate::commands::create_dir(out)?;
    if shipped_cpg_agent {
        // Its evaluations come every 2,000 decisions (the recipe's), not `evaluations` times.
        cfg.cpg_recipe = Some((TrainConfig::default(), out.join("rl-cpg-train")));
    }
    let total = 2 * cfg.evaluations as u64;
    let bar = std::io::stderr().is_terminal().then(|| indicatif::ProgressBar::new(total));
    let cpg = if shipped_cpg_agent { "the shipped recipe (its evaluations counted)" } else { "TD3 as well" };
    eprintln!(
        "training the joint-space agent with TD3 ({n_step}-step returns, evaluations not counted) and the CPG agent with {cpg}, {budget_minutes} min each"
    );
    // Rewritten after every evaluation so a long run leaves its partial curve behind.
    let mut partial = Vec::new();
    let (rows, summaries) = slither_nav::compare(&cfg, |r: &CompareRow| {
        partial.push(r.clone());
        if let Err(e) = write_atomic(&out.join("compare.csv"), CompareRow::csv(&partial).as_bytes()) {
            eprintln!("warning: could not write the partial compare.csv: {e}");
        }
        let line = format!("{}: {:.1} min, {} steps, local success {:.2}", r.agent, r.wall_s / 60.0, r.env_steps, r.success_rate);
        match &bar {
            Some(b) => {
                b.inc(1);
                b.set_message(line);
            }
            None => eprintln!("{line}"),
        }
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    write_atomic(&out.join("compare.csv"), CompareRow::csv(&rows).as_bytes())?;
    write_atomic(
        &out.join("compare.json"),
        serde_json::to_string_pretty(
            &json!({"budget_minutes": budget_minutes, "seed": seed, "algorithm": "td3", "n_step": n_step,
                "cpg_agent": if shipped_cpg_agent { "shipped recipe (rlpd, slither train's default)" } else { "td3, as the joint-space agent" },
                "agents": summaries}),
        )?
        .as_bytes(),
    )?;
    let points: Vec<slither_viz::runs::ComparePoint> = rows
        .iter()
        .map(|r| slither_viz::runs::ComparePoint {
            agent: r.agent.clone(),
            env_steps: r.env_steps,
            wall_s: r.wall_s,
            success_rate: r.success_rate,
        })
        .collect();
    save_grid(&crate::figure_path(out, "compare"), &slither_viz::runs::compare(&points, &format!("TD3, {n_step}-step")), 2)?;
    let minutes = |v: &serde_json::Value| v.as_f64().map(|s| format!("{:.1} min", s / 60.0)).unwrap_or_else(|| "not reached".into());
    for s in &summaries {
        println!(
            "{}: {} env steps, {} updates, {:.1} min; 50 % at {}, 90 % at {}; final success {:.2}",
            s.agent,
            s.env_steps,
            s.updates,
            s.wall_time_s / 60.0,
            minutes(&s.time_to_50),
            minutes(&s.time_to_90),
            s.final_success
        );
    }
    println!("wrote {}/{{compare.csv, compare.json, compare.png}}", out.display());
    Ok(())
}
