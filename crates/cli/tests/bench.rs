//! `slither bench all` and `slither bench compare --baseline`: every figure
//! in one object, and two binaries' figures side by side as ratios.

mod common;

use common::{assert_refused, last_json, slither};

#[test]
fn compare_runs_both_binaries_and_reports_every_figure_as_a_ratio() {
    let me = env!("CARGO_BIN_EXE_slither");
    let (ok, stdout, stderr) = slither(&["bench", "compare", "--baseline", me, "--of", "plan", "--rounds", "2", "--json"]);
    assert!(ok, "{stderr}");
    let r = last_json(&stdout);
    assert_eq!(r["rounds"], 2);
    let figures = r["figures"].as_object().unwrap();
    for name in ["astar_ms", "astar_1201_ms", "inflate_ms", "maze_ms"] {
        let f = &figures[name];
        let (base, cur, ratio) = (f["baseline"].as_f64().unwrap(), f["current"].as_f64().unwrap(), f["ratio"].as_f64().unwrap());
        assert!(base > 0.0 && cur > 0.0, "{name}: {f}");
        assert!((ratio - cur / base).abs() < 1e-9, "{name}: {f}");
    }
}

#[test]
fn compare_without_a_usable_baseline_is_one_line_and_exit_2() {
    for (args, expect) in [
        (vec!["bench", "compare"], "needs --baseline"),
        (vec!["bench", "compare", "--baseline", "/nonexistent/slither"], "cannot run the baseline"),
        (vec!["bench", "compare", "--baseline", "/bin/true", "--of", "plan"], "bench plan --json failed"),
        (vec!["bench", "compare", "--baseline", "/bin/true", "--of", "compare"], "--of takes sim, plan, learn or all"),
    ] {
        assert_refused(&args, expect);
    }
}
