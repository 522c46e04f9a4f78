//! SPEC §9 end to end: navigating without the map (or with a wrong one),
//! the map it builds, and bad settings refused in one line.

mod common;

use common::{assert_refused, last_json, slither, temp};

#[test]
fn navigating_without_the_map_builds_one_that_loads_back() {
    let out = temp("knowledge-none");
    let dir = out.to_str().unwrap();
    let (ok, stdout, stderr) = slither(&["navigate", "--maze", "4x4", "--seed", "3", "--knowledge", "none", "--out", dir, "--json"]);
    assert!(ok, "{stderr}");
    let s = last_json(&stdout);
    assert_eq!(s["reason"], "reached", "{s}");
    assert_eq!(s["knowledge"], "none");
    assert!(s["map_accuracy"].as_f64().unwrap() >= 0.97, "{s}");
    assert!(s["map_cells_observed"].as_u64().unwrap() > 1000);
    assert!(s["replans_by_cause"]["blocked"].as_u64().unwrap() >= 1, "a maze seen only as it goes blocks the first plan");
    assert!(s["replan_ms_median"].as_f64().is_some() && s["replan_ms_p99"].as_f64().is_some());
    // The built map is a map_server pair that `--map` takes.
    let pgm = std::fs::read(out.join("map_built.pgm")).unwrap();
    assert!(pgm.contains(&205), "unknown cells are 205");
    let yaml = out.join("map_built.yaml");
    let (ok, _, stderr) = slither(&["plan", "--map", yaml.to_str().unwrap(), "--out", dir]);
    assert!(ok, "{stderr}");
    // Under full knowledge nothing is mapped.
    let (ok, stdout, _) = slither(&["navigate", "--maze", "3x3", "--seed", "3", "--out", dir, "--json"]);
    assert!(ok);
    let s = last_json(&stdout);
    assert_eq!(s["knowledge"], "full");
    assert!(s["map_accuracy"].is_null());
    std::fs::remove_dir_all(out).ok();
}

#[test]
fn eval_compares_each_episode_with_the_same_one_under_full_knowledge() {
    let (ok, stdout, stderr) = slither(&["eval", "--episodes", "2", "--size", "3x3", "--seed", "2", "--knowledge", "stale:1", "--json"]);
    assert!(ok, "{stderr}");
    let r = last_json(&stdout);
    assert_eq!(r["knowledge"], "stale:1");
    assert!(r["full_success_rate"].as_f64().is_some(), "{r}");
    assert!(r["min_map_accuracy"].as_f64().unwrap() > 0.9, "{r}");
    assert!(stderr.contains("the same episodes with the true map succeed"), "{stderr}");
}

#[test]
fn bad_knowledge_and_sensor_settings_are_one_line_and_exit_2() {
    let out = temp("knowledge-bad");
    let dir = out.to_str().unwrap();
    let params = out.join("bad.toml");
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["--knowledge".into(), "partial".into()], "--knowledge expects full, none or stale:K"),
        (vec!["--knowledge".into(), "stale:0".into()], "K a whole number ≥ 1"),
        (vec!["--knowledge".into(), "stale:99".into()], "K must be in 1 … "),
        (vec!["--params".into(), "SENSOR".into()], "max_range_m"),
        (vec!["--params".into(), "WORLD".into()], "world.knowledge expects"),
        (vec!["--params".into(), "MAP".into()], "map.unknown_cost must be in 0 … 252"),
    ];
    for (extra, expect) in cases {
        let text = match extra.last().map(String::as_str) {
            Some("SENSOR") => "[sensor]\nmax_range_m = -1.0\n",
            Some("WORLD") => "[world]\nknowledge = \"some\"\n",
            Some("MAP") => "[map]\nunknown_cost = 300\n",
            _ => "",
        };
        std::fs::write(&params, text).unwrap();
        let extra: Vec<String> =
            extra.into_iter().map(|a| if a.chars().all(|c| c.is_ascii_uppercase()) { params.display().to_string() } else { a }).collect();
        let mut args = vec!["navigate", "--maze", "3x3", "--out", dir];
        args.extend(extra.iter().map(String::as_str));
        if !extra.iter().any(|a| a == "--knowledge") {
            args.extend(["--knowledge", "none"]);
        }
        assert_refused(&args, expect);
    }
    std::fs::remove_dir_all(out).ok();
}
