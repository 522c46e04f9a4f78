//! The real binary: outputs exist, bad input gives a one-line error and a
//! non-zero exit, never a panic.

use std::process::Command;

fn slither(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_slither")).args(args).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into_owned(), String::from_utf8_lossy(&out.stderr).into_owned())
}

fn temp(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("slither-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn gait_writes_its_files_and_json() {
    let dir = temp("gait");
    let (ok, stdout, stderr) = slither(&["gait", "--preset", "sidewind", "--seconds", "3", "--out", dir.to_str().unwrap(), "--json"]);
    assert!(ok, "{stderr}");
    let last: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    for key in ["distance_m", "mean_speed_mps", "heading_change_deg"] {
        assert!(last[key].is_number(), "{key} in {last}");
    }
    for f in ["com.csv", "joints.csv", "com_trajectory.png", "joints_yaw.png", "joints_pitch.png"] {
        assert!(dir.join(f).metadata().unwrap().len() > 100, "{f}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn plan_writes_png_and_json_and_loads_its_own_map_files() {
    let dir = temp("plan");
    let (ok, stdout, stderr) = slither(&["plan", "--maze", "3x3", "--seed", "2", "--out", dir.to_str().unwrap(), "--json"]);
    assert!(ok, "{stderr}");
    let last: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert!(last["path_length_m"].as_f64().unwrap() >= 6.0);
    assert!(dir.join("plan.png").exists() && dir.join("plan.json").exists());
    // A map written by the planner crate loads back through --map.
    let maze = slither_plan::Maze::kruskal(3, 3, 2, Default::default());
    let grid = slither_plan::OccupancyGrid::from_maze(&maze, 0.1);
    let yaml = slither_plan::save_map(&grid, &dir, "m").unwrap();
    let (ok, _, stderr) =
        slither(&["plan", "--map", yaml.to_str().unwrap(), "--start", "1.5,1.5", "--goal", "7.5,7.5", "--out", dir.to_str().unwrap()]);
    assert!(ok, "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_ends_with_one_line_error_and_nonzero_exit() {
    let dir = temp("bad");
    std::fs::write(dir.join("broken.yaml"), "image: nowhere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n").unwrap();
    let blocked = dir.join("blocked");
    std::fs::write(&blocked, "a file where a directory should be").unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["gait".into(), "--preset".into(), "moonwalk".into()], "unknown preset"),
        (vec!["gait".into(), "--seconds".into(), "-1".into()], "--seconds"),
        (vec!["gait".into(), "--params".into(), "1,0.5".into()], "exactly 7 numbers"),
        (vec!["plan".into(), "--maze".into(), "0x3".into()], "maze size"),
        (vec!["plan".into(), "--maze".into(), "3x3".into(), "--goal".into(), "100,100".into()], "outside the map"),
        (vec!["plan".into(), "--maze".into(), "3x3".into(), "--goal".into(), "0.0,1.5".into()], "goal (0.00, 1.50) is inside an obstacle"),
        (vec!["plan".into(), "--map".into(), dir.join("none.yaml").to_string_lossy().into()], "cannot read map file"),
        (vec!["plan".into(), "--map".into(), dir.join("broken.yaml").to_string_lossy().into()], "cannot read the map image"),
        (
            vec!["gait".into(), "--seconds".into(), "1".into(), "--out".into(), blocked.join("x").to_string_lossy().into()],
            "cannot create output directory",
        ),
    ];
    for (mut args, expect) in cases {
        // Should a case ever succeed, its outputs land in the temporary folder.
        if !args.contains(&"--out".to_string()) {
            args.extend(["--out".to_string(), dir.join("out").to_string_lossy().into_owned()]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (ok, _, stderr) = slither(&args);
        assert!(!ok, "{args:?} should fail");
        assert!(!stderr.contains("panicked"), "{args:?} panicked: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "{args:?}: one line, got {stderr}");
        assert!(stderr.contains(expect), "{args:?}: '{stderr}' should mention '{expect}'");
    }
    std::fs::remove_dir_all(&dir).ok();
}
