//! End to end through the real binary with the shipped policy: navigation
//! in a maze and on a map file, failure reasons, the replay page in a real
//! headless browser, evaluations and their provenance.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::{last_json, slither, temp};

/// A 6 m × 5 m room (0.1 m cells) with a wall at x = 3 m from the bottom up
/// to `wall_top` cells (50 closes it off completely).
fn room_map(dir: &Path, wall_top: usize) -> PathBuf {
    let (w, h) = (60, 50);
    let mut pgm = format!("P2\n{w} {h}\n255\n");
    for row in 0..h {
        let j = h - 1 - row; // PGM rows run top to bottom
        for i in 0..w {
            let border = i == 0 || j == 0 || i == w - 1 || j == h - 1;
            let wall = (29..31).contains(&i) && j < wall_top;
            pgm.push_str(if border || wall { "0 " } else { "254 " });
        }
        pgm.push('\n');
    }
    std::fs::write(dir.join("room.pgm"), pgm).unwrap();
    let yaml = "image: room.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
    std::fs::write(dir.join("room.yaml"), yaml).unwrap();
    dir.join("room.yaml")
}

/// `slither navigate --json` in a room map from (1.2, 1.2) to `goal`.
fn navigate_room(map: &Path, goal: &str, out: &Path) -> (bool, String, String) {
    slither(&["navigate", "--map", map.to_str().unwrap(), "--start", "1.2,1.2", "--goal", goal, "--out", out.to_str().unwrap(), "--json"])
}

#[test]
fn shipped_policy_crosses_a_3x3_maze_corner_to_corner_visiting_waypoints_in_order() {
    let dir = temp("maze");
    let (ok, stdout, stderr) = slither(&["navigate", "--maze", "3x3", "--seed", "1", "--out", dir.to_str().unwrap(), "--json", "--plots"]);
    assert!(ok, "{stdout}\n{stderr}");
    let s = last_json(&stdout);
    assert_eq!(s["reached"], true, "{s}");
    assert_eq!(s["reason"], "reached");
    for key in ["sim_time_s", "wall_time_s", "path_length_m", "travelled_m", "waypoints", "replans"] {
        assert!(s[key].is_number(), "{key} in {s}");
    }
    for f in [
        "summary.json",
        "trajectory.csv",
        "maze.png",
        "replay.html",
        "com_trajectory.png",
        "joints_yaw.png",
        "joints_pitch.png",
        "cpg_params.png",
    ] {
        assert!(dir.join(f).metadata().unwrap().len() > 100, "{f}");
    }
    // --plots: one row per decision of the policy, 7 CPG parameters within SPEC §4's ranges.
    let decisions = std::fs::read_to_string(dir.join("decisions.csv")).unwrap();
    let rows: Vec<Vec<f64>> = decisions.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert!(!rows.is_empty());
    for r in &rows {
        assert_eq!(r.len(), 8);
        assert!((0.0..=1.5).contains(&r[1]) && (-0.1..=0.1).contains(&r[3]) && r[4].abs() <= std::f64::consts::PI, "{r:?}");
    }
    // The waypoint column only moves forward between replans, and ends at the last waypoint.
    let csv = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert_eq!(header.len(), 1 + 3 + 3 + 3 + 11 + 11 + 1, "time, CoM, head position, head angles, 11 joints, their 11 targets, waypoint");
    assert_eq!((header[1], header[10], header[21], header[31]), ("com_x_m", "q1_rad", "q1_target_rad", "q11_target_rad"));
    // The PID tracks the targets: measured and target angles stay close on average.
    let rows: Vec<Vec<f64>> = csv.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    let tracking = rows.iter().map(|r| (0..11).map(|j| (r[10 + j] - r[21 + j]).abs()).sum::<f64>() / 11.0).sum::<f64>() / rows.len() as f64;
    assert!(tracking < 0.3, "mean |target − measured| {tracking:.3} rad");
    let moving = rows.iter().map(|r| r[21..32].iter().map(|v| v.abs()).sum::<f64>()).sum::<f64>();
    assert!(moving > 0.0, "targets are recorded, not zeros");
    let wps: Vec<usize> = csv.lines().skip(1).map(|l| l.rsplit(',').next().unwrap().parse().unwrap()).collect();
    // This seeded run needs no replan, so one plan's waypoints run in order.
    assert_eq!(s["replans"], 0, "{s}");
    assert!(wps.windows(2).all(|w| w[1] == w[0] || w[1] == w[0] + 1), "waypoints out of order");
    assert_eq!(*wps.last().unwrap() as u64 + 1, s["waypoints"].as_u64().unwrap());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn shipped_policy_navigates_a_map_file_around_a_wall() {
    let dir = temp("map");
    let map = room_map(&dir, 28);
    let out = dir.join("out");
    let (ok, stdout, stderr) = navigate_room(&map, "4.8,1.2", &out);
    assert!(ok, "{stdout}\n{stderr}");
    let s = last_json(&stdout);
    assert_eq!(s["reached"], true, "{s}");
    assert!(s["path_length_m"].as_f64().unwrap() > 5.0, "the plan goes over the wall's end: {s}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn unreachable_goal_and_goal_in_a_wall_fail_with_their_reason() {
    let dir = temp("fail");
    let map = room_map(&dir, 50);
    let out = dir.join("out");
    let (ok, stdout, stderr) = navigate_room(&map, "4.8,1.2", &out);
    assert!(!ok, "an unreachable goal must not exit 0");
    let summary: serde_json::Value = serde_json::from_str(stdout.trim()).expect("with --json, stdout is exactly one JSON object");
    assert_eq!(summary["reason"], "unreachable", "{stdout}");
    let error = stderr.lines().last().unwrap_or_default();
    assert!(error.starts_with("error:") && error.contains("unreachable"), "one error line: {stderr}");
    // Exit status 1: the robot did not reach the goal; 2: bad input.
    let status = |args: &[&str]| common::bin().args(args).output().unwrap().status.code();
    let m = map.to_str().unwrap();
    let o = out.to_str().unwrap();
    assert_eq!(status(&["navigate", "--map", m, "--start", "1.2,1.2", "--goal", "4.8,1.2", "--out", o, "--json"]), Some(1));
    assert_eq!(status(&["navigate", "--map", m, "--wall-height", "-1", "--out", o]), Some(2));
    assert_eq!(status(&["navigate", "--map", &format!("{m}.missing"), "--out", o]), Some(2));
    let (ok, stdout, _) = slither(&["plan", "--map", m, "--start", "1.2,1.2", "--goal", "1.2,3.8", "--out", o, "--json"]);
    assert!(ok);
    serde_json::from_str::<serde_json::Value>(stdout.trim()).expect("plan --json: stdout is one JSON object");
    let (ok, stdout, stderr) = navigate_room(&map, "3.0,1.2", &out);
    assert!(!ok);
    assert_eq!(last_json(&stdout)["reason"], "invalid_endpoint", "{stdout}");
    assert!(stderr.contains("inside an obstacle"), "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn replay_page_loads_in_headless_chromium_with_frames_and_a_drawn_canvas() {
    let browser = ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|b| Command::new(b).arg("--version").output().is_ok_and(|o| o.status.success()));
    let Some(browser) = browser else {
        // .ci/run installs Chromium and sets this, so CI cannot skip.
        assert!(std::env::var_os("SLITHER_REQUIRE_BROWSER").is_none(), "Chromium is required here but not installed");
        eprintln!("skipped: no chromium on this machine (apt-get install chromium)");
        return;
    };
    for knowledge in ["full", "none"] {
        check_replay_page(browser, knowledge);
    }
}

/// Loads the replay page of a 3×3 run with `knowledge` in `browser`.
fn check_replay_page(browser: &str, knowledge: &str) {
    let dir = temp(&format!("replay-{knowledge}"));
    let args = ["navigate", "--maze", "3x3", "--seed", "1", "--out", dir.to_str().unwrap(), "--json", "--plots", "--knowledge", knowledge];
    let (ok, stdout, stderr) = slither(&args);
    assert!(ok, "{stdout}\n{stderr}");
    let samples = std::fs::read_to_string(dir.join("trajectory.csv")).unwrap().lines().count() - 1;
    let page = format!("file://{}", dir.join("replay.html").display());
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=2000",
            "--dump-dom",
            &page,
        ])
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&out.stdout);
    let log = String::from_utf8_lossy(&out.stderr);
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    assert!(console.is_empty(), "console output (errors?) from the page: {console:?}");
    let attr = |name: &str| -> usize {
        let key = format!("{name}=\"");
        let at = dom.find(&key).unwrap_or_else(|| panic!("page did not set {name}: {dom:.300}"));
        dom[at + key.len()..].split('"').next().unwrap().parse().unwrap()
    };
    assert_eq!(attr("data-frames"), samples, "one frame per trajectory sample");
    assert!(attr("data-drawn") > 5000, "canvas nearly blank");
    if knowledge == "none" {
        // The page replays the map the robot built: by the last frame it knows walls.
        assert!(attr("data-known-walls") > 100, "no mapped walls replayed");
    } else {
        assert!(!dom.contains("data-known-walls"), "a full-knowledge run has no map of its own");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn maze_eval_reports_per_size_rows_and_counts_over_wall_as_failure() {
    let (ok, stdout, stderr) = slither(&["eval", "--episodes", "4", "--sizes", "2-3", "--seed", "11", "--json"]);
    assert!(ok, "{stdout}\n{stderr}");
    let r: serde_json::Value = serde_json::from_str(stdout.trim()).expect("stdout is exactly one JSON object");
    assert_eq!(r["episodes"], 4);
    assert_eq!(r["wall_height_m"], 1.0, "SPEC §5's default walls");
    let rows = r["by_size"].as_array().expect("by_size");
    assert!(!rows.is_empty() && rows.len() <= 2, "{r}");
    let total: u64 = rows.iter().map(|row| row["episodes"].as_u64().unwrap()).sum();
    assert_eq!(total, 4, "every episode in one size row");
    for row in rows {
        assert!((2..=3).contains(&row["size"].as_u64().unwrap()), "{row}");
    }
    assert_eq!(r["rejected_draws"], 0, "maze cells are all connected");
    let failures = r["failures"].as_array().unwrap().len() as f64;
    assert!((r["success_rate"].as_f64().unwrap() - (1.0 - failures / 4.0)).abs() < 1e-12);
    // The table goes to stderr with --json.
    assert!(stderr.contains("size") && stderr.contains("success"), "{stderr}");
    // Low walls: each run that got on top of one is a failure with its reason.
    let (_, stdout, _) = slither(&["eval", "--episodes", "3", "--size", "3x3", "--seed", "2", "--wall-height", "0.05", "--json"]);
    let r: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    let over = r["runs_over_walls"].as_u64().unwrap();
    let over_reasons = r["failures"].as_array().unwrap().iter().filter(|f| f["reason"] == "over_wall").count() as u64;
    assert_eq!(over, over_reasons, "{r}");
    assert!(over >= 1, "a 5 cm wall is crossed: {r}");
}

#[test]
fn outputs_say_which_version_seed_world_policy_and_params_made_them() {
    let dir = temp("provenance");
    let (_, stdout, _) = slither(&["navigate", "--maze", "2x3", "--seed", "9", "--out", dir.to_str().unwrap(), "--json"]);
    let printed: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    let written: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    assert_eq!(printed, written, "summary.json is what --json prints");
    let p = &written["provenance"];
    assert_eq!(p["slither_version"], env!("CARGO_PKG_VERSION"));
    assert!(p.get("git_commit").is_some());
    assert_eq!(p["seed"], 9);
    assert_eq!(
        (p["world"]["kind"].as_str(), p["world"]["width"].as_u64(), p["world"]["height"].as_u64()),
        (Some("maze"), Some(2), Some(3))
    );
    assert_eq!(p["world"]["seed"], 9);
    assert_eq!(p["policy"]["sha256"], slither_nav::sha256_hex(slither_nav::SHIPPED_POLICY));
    assert_eq!(p["policy"]["method"], "rlpd");
    assert_eq!(p["params"]["switch_m"], 0.5, "the effective navigator parameters");
    // Floats are rounded (6 significant digits), not printed to 17.
    let t = written["sim_time_s"].to_string();
    assert!(t.len() <= 9, "{t}");
    // On a map: its path and the hashes of both files.
    let map = room_map(&dir, 28);
    let (_, stdout, _) = slither(&["eval", "--map", map.to_str().unwrap(), "--episodes", "1", "--seed", "3", "--json"]);
    let r: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    let w = &r["provenance"]["world"];
    assert_eq!(w["kind"], "map");
    assert_eq!(w["yaml_sha256"], slither_nav::sha256_hex(&std::fs::read(&map).unwrap()));
    assert_eq!(w["image_sha256"], slither_nav::sha256_hex(&std::fs::read(dir.join("room.pgm")).unwrap()));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn local_eval_reports_a_success_rate() {
    let (ok, stdout, stderr) = slither(&["eval", "--local", "--episodes", "6", "--seed", "3", "--json"]);
    assert!(ok, "{stderr}");
    let s = last_json(&stdout);
    assert_eq!(s["episodes"], 6);
    let rate = s["success_rate"].as_f64().unwrap();
    assert!(rate >= 0.5, "the shipped policy reaches most nearby goals: {rate}");
}
