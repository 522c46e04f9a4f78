//! SPEC §10's clutter: `--clutter` on navigate, eval, demo and plan, in
//! params files and provenance, and refused in one line where it cannot be.

mod common;

use common::{assert_refused, last_json, slither, temp};

#[test]
fn rocks_are_in_the_run_and_its_provenance() {
    let out = temp("clutter");
    let dir = out.to_str().unwrap();
    let (ok, stdout, stderr) = slither(&["navigate", "--maze", "4x4", "--seed", "1", "--clutter", "8", "--out", dir, "--json"]);
    assert!(ok || stderr.contains("navigation failed"), "{stderr}");
    let summary = last_json(&stdout);
    assert_eq!(summary["provenance"]["world"]["clutter_per_100m2"], 8.0);
    let rocky = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    let (ok, stdout, _) = slither(&["navigate", "--maze", "4x4", "--seed", "1", "--out", dir, "--json"]);
    assert!(ok);
    assert!(last_json(&stdout)["provenance"]["world"].get("clutter_per_100m2").is_none(), "no clutter, no key");
    assert_ne!(std::fs::read_to_string(out.join("trajectory.csv")).unwrap(), rocky, "the rocks change the run");
    let (ok, stdout, stderr) = slither(&["eval", "--episodes", "2", "--size", "3x3", "--clutter", "4", "--seed", "2", "--json"]);
    assert!(ok, "{stderr}");
    assert_eq!(last_json(&stdout)["provenance"]["world"]["clutter_per_100m2"], 4.0);
    let params = out.join("rocks.toml");
    std::fs::write(&params, "[world]\nclutter = 6\n").unwrap();
    let (ok, stdout, stderr) = slither(&["plan", "--maze", "4x4", "--params", params.to_str().unwrap(), "--out", dir, "--json"]);
    assert!(ok, "{stderr}");
    assert!(last_json(&stdout)["path_length_m"].as_f64().unwrap() > 0.0);
    std::fs::remove_dir_all(out).ok();
}

#[test]
fn clutter_that_cannot_be_is_one_line_and_exit_2() {
    let out = temp("clutter-bad");
    let dir = out.to_str().unwrap();
    let params = out.join("rocks.toml");
    std::fs::write(&params, "[world]\nclutter = 6\n").unwrap();
    let bad_file = out.join("bad.toml");
    std::fs::write(&bad_file, "[world]\nclutter = \"lots\"\n").unwrap();
    for value in ["-1", "51", "nan", "many"] {
        assert_refused(&["navigate", "--maze", "3x3", "--clutter", value, "--out", dir], "expected 0 to 50 rocks per 100 m²");
    }
    assert_refused(&["eval", "--episodes", "1", "--clutter", "4", "--params", params.to_str().unwrap()], "contradicts world.clutter = 6");
    assert_refused(&["navigate", "--maze", "3x3", "--params", bad_file.to_str().unwrap(), "--out", dir], "world.clutter must be a number");
    // 1.3 m cells leave no floor far enough from the cells' centres.
    assert_refused(&["navigate", "--maze", "4x4", "--cell", "1.3", "--clutter", "50", "--out", dir], "rocks fit in");
    assert!(!out.join("summary.json").exists(), "a refused run writes nothing");
    std::fs::remove_dir_all(out).ok();
}
