//! SPEC §10's cell size: `--cell` on plan, navigate, eval and demo, in
//! params files, and refused in one line where it cannot hold the robot.

mod common;

use common::{assert_refused, last_json, slither, temp};

#[test]
fn smaller_cells_make_a_smaller_maze_the_robot_still_crosses() {
    let out = temp("cells");
    let dir = out.to_str().unwrap();
    let run = |cell: &str| {
        let (ok, stdout, stderr) = slither(&["navigate", "--maze", "3x3", "--seed", "1", "--cell", cell, "--out", dir, "--json"]);
        assert!(ok, "{stderr}");
        last_json(&stdout)
    };
    let (wide, narrow) = (run("3.0"), run("2.0"));
    assert_eq!(narrow["reason"], "reached", "{narrow}");
    assert_eq!(narrow["provenance"]["world"]["cell_m"], 2.0);
    let length = |s: &serde_json::Value| s["path_length_m"].as_f64().unwrap();
    assert!(length(&narrow) < 0.8 * length(&wide), "{} vs {}", length(&narrow), length(&wide));
    let (ok, stdout, stderr) = slither(&["eval", "--episodes", "2", "--size", "3x3", "--cell", "2.5", "--seed", "4", "--json"]);
    assert!(ok, "{stderr}");
    assert_eq!(last_json(&stdout)["provenance"]["world"]["cell_m"], 2.5);
    let (ok, stdout, _) = slither(&["plan", "--maze", "4x4", "--cell", "2.0", "--out", dir, "--json"]);
    assert!(ok);
    let goal = last_json(&stdout)["goal"].clone();
    assert!((goal[0].as_f64().unwrap() - 7.0).abs() < 0.2, "the far corner of 2 m cells: {goal}");
    std::fs::remove_dir_all(out).ok();
}

#[test]
fn cells_that_cannot_hold_the_robot_are_one_line_and_exit_2() {
    let out = temp("cells-bad");
    let dir = out.to_str().unwrap();
    let params = out.join("cell.toml");
    std::fs::write(&params, "[world]\ncell_m = 2.5\n").unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["navigate", "--maze", "3x3", "--cell", "0.05"], "larger than the 0.1 m walls"),
        (vec!["navigate", "--maze", "3x3", "--cell", "nan"], "larger than the 0.1 m walls"),
        (vec!["navigate", "--maze", "3x3", "--cell", "1.0"], "leaves 0.90 m between walls"),
        (vec!["eval", "--size", "3x3", "--episodes", "1", "--cell", "1.05"], "use cells over 1.10 m"),
        (vec!["navigate", "--maze", "3x3", "--cell", "2.0", "--params", params.to_str().unwrap()], "contradicts world.cell_m = 2.5"),
    ];
    for (mut args, expect) in cases {
        if args[0] == "navigate" {
            args.extend(["--out", dir]);
        }
        assert_refused(&args, expect);
    }
    std::fs::remove_dir_all(out).ok();
}
