//! `slither train` and `slither compare` end to end: their outputs, resume,
//! and the recipe compare trains with.

mod common;

use std::path::Path;

use common::{slither, temp};

#[test]
fn train_writes_metrics_policy_and_curve_then_resumes() {
    let dir = temp("train");
    let cfg = dir.join("tiny.toml");
    std::fs::write(&cfg, "method = \"dagger\"\nseed = 5\n[rollout]\nn_envs = 2\n[schedule]\nmax_decisions = 8\neval_every = 4\neval_episodes = 2\neval_seconds = 4.0\n").unwrap();
    let out = dir.join("run");
    let (ok, _, stderr) = slither(&["train", "--config", cfg.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    for f in ["metrics.csv", "policy.safetensors", "policy.json", "learning_curve.png", "config.toml", "state.safetensors"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let rows = |p: &Path| std::fs::read_to_string(p.join("metrics.csv")).unwrap().lines().count() - 1;
    assert_eq!(rows(&out), 2, "an evaluation every 4 of 8 decisions");
    // TensorBoard events beside metrics.csv carry the same evaluations.
    let events: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().starts_with("events.out.tfevents."))
        .collect();
    assert_eq!(events.len(), 1, "one event file");
    let scalars = slither_io::tensorboard::read_scalars(&events[0].path()).unwrap();
    let success: Vec<i64> = scalars.iter().filter(|s| s.1 == "eval/success_rate").map(|s| s.0).collect();
    assert_eq!(success, vec![4, 8], "one success_rate per evaluation, at its decision count");
    // The policy it wrote drives the local evaluation.
    let (ok, _, stderr) = slither(&["eval", "--local", "--episodes", "2", "--policy", out.join("policy.safetensors").to_str().unwrap()]);
    assert!(ok, "{stderr}");
    // --resume continues from the checkpoint with a larger budget.
    std::fs::write(
        out.join("config.toml"),
        std::fs::read_to_string(out.join("config.toml")).unwrap().replace("max_decisions = 8", "max_decisions = 16"),
    )
    .unwrap();
    let (ok, _, stderr) = slither(&["train", "--out", out.to_str().unwrap(), "--resume"]);
    assert!(ok, "{stderr}");
    assert_eq!(rows(&out), 4, "resumed at decision 8, two more evaluations");
    let csv = std::fs::read_to_string(out.join("metrics.csv")).unwrap();
    let steps: Vec<u64> = csv.lines().skip(1).map(|l| l.split(',').next().unwrap().parse().unwrap()).collect();
    assert_eq!(steps, vec![4, 8, 12, 16]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn compare_smoke_run_writes_both_agents_curves() {
    let dir = temp("compare");
    let (ok, stdout, stderr) = slither(&[
        "compare",
        "--budget-minutes",
        "0.02",
        "--evaluations",
        "2",
        "--eval-episodes",
        "2",
        "--cpg-agent",
        "td3",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(ok, "{stdout}\n{stderr}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("compare.json")).unwrap()).unwrap();
    let agents = json["agents"].as_array().unwrap();
    assert_eq!(agents.len(), 2);
    for a in agents {
        assert!(a["env_steps"].as_u64().unwrap() > 0, "{a}");
        for key in ["time_to_50", "time_to_90"] {
            assert!(a[key].is_number() || a[key] == "not reached", "{key}: {a}");
        }
    }
    let csv = std::fs::read_to_string(dir.join("compare.csv")).unwrap();
    assert_eq!(csv.lines().filter(|l| l.starts_with("rl-cpg")).count(), 2);
    assert_eq!(csv.lines().filter(|l| l.starts_with("joint-space")).count(), 2);
    assert!(dir.join("compare.png").metadata().unwrap().len() > 1000);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn compare_trains_the_cpg_agent_with_the_shipped_recipe_by_default() {
    let dir = temp("compare-shipped");
    let (ok, stdout, stderr) =
        slither(&["compare", "--budget-minutes", "0.02", "--evaluations", "2", "--eval-episodes", "2", "--out", dir.to_str().unwrap()]);
    assert!(ok, "{stdout}\n{stderr}");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("compare.json")).unwrap()).unwrap();
    assert!(json["cpg_agent"].as_str().unwrap().contains("shipped recipe"), "{json}");
    // The CPG agent is a `slither train` run of the default recipe in OUT/rl-cpg-train.
    let config = std::fs::read_to_string(dir.join("rl-cpg-train/config.toml")).unwrap();
    assert!(config.contains("method = \"rlpd\"") && config.contains("lag_signs = \"positive\""), "{config}");
    let metrics = std::fs::read_to_string(dir.join("rl-cpg-train/metrics.csv")).unwrap();
    let csv = std::fs::read_to_string(dir.join("compare.csv")).unwrap();
    let cpg_rows = csv.lines().filter(|l| l.starts_with("rl-cpg")).count();
    assert!(cpg_rows >= 1 && cpg_rows == metrics.lines().count() - 1, "one compare row per evaluation of the run:\n{csv}\n{metrics}");
    assert_eq!(csv.lines().filter(|l| l.starts_with("joint-space")).count(), 2);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn probe_reads_two_runs_and_refuses_one_without_a_critic() {
    let dir = temp("probe");
    let run = |method: &str, algo: &str| {
        let cfg = dir.join(format!("{method}.toml"));
        let text = format!(
            "method = \"{method}\"\nseed = 5\n[rollout]\nn_envs = 2\nwarmup_steps = 4\n[agent]\nalgo = \"{algo}\"\nbatch_size = 8\n\
             actor_hidden = [16]\ncritic_hidden = [16]\n[schedule]\nmax_decisions = 16\neval_every = 16\neval_episodes = 1\neval_seconds = 2.0\n"
        );
        std::fs::write(&cfg, text).unwrap();
        let out = dir.join(method);
        let (ok, _, stderr) = slither(&["train", "--config", cfg.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert!(ok, "{stderr}");
        out.to_str().unwrap().to_string()
    };
    let (ddpg, td3) = (run("ddpg", "ddpg"), run("td3", "td3"));
    let (ok, stdout, stderr) = slither(&["probe", &ddpg, &td3, "--states-per-run", "6", "--json"]);
    assert!(ok, "{stderr}");
    assert!(stdout.starts_with("12 states (6 + 6 from the runs' replay data)"), "{stdout}");
    let json: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    let labels: Vec<&str> = json["runs"].as_array().unwrap().iter().map(|r| r["label"].as_str().unwrap()).collect();
    assert_eq!(labels, ["ddpg seed 5", "td3 seed 5"]);
    assert_eq!(json["runs"][1]["q_by_omega"].as_array().unwrap().len(), json["omega_sweep"].as_array().unwrap().len());
    let dagger = run("dagger", "td3");
    let (ok, _, stderr) = slither(&["probe", &td3, &dagger]);
    assert!(!ok && stderr.contains("trains no critic") && stderr.trim().lines().count() == 1, "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}
