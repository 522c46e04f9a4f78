//! SPEC §10's realism on the command line: `--realism` changes the run and
//! is recorded in provenance, `ideal` is the run without it, and a bad
//! value is one line and exit 2.

mod common;

use common::{assert_refused, last_json, slither, temp};

#[test]
fn realistic_sensing_changes_the_run_and_ideal_is_the_run_without_it() {
    let out = temp("realism");
    let dir = out.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec!["navigate", "--maze", "3x3", "--seed", "1", "--out", dir, "--json"];
        args.extend_from_slice(extra);
        let (_, stdout, stderr) = slither(&args);
        assert!(!stdout.is_empty(), "{stderr}");
        (last_json(&stdout), std::fs::read_to_string(out.join("trajectory.csv")).unwrap())
    };
    let (plain, plain_csv) = run(&[]);
    let (ideal, ideal_csv) = run(&["--realism", "ideal"]);
    let (noisy, noisy_csv) = run(&["--realism", "realistic"]);
    assert_eq!(ideal_csv, plain_csv, "ideal sensing is the paper's run");
    assert!(
        plain["provenance"]["params"]["local"].get("realism").is_none() && ideal["provenance"]["params"]["local"].get("realism").is_none()
    );
    assert_ne!(noisy_csv, plain_csv);
    let r = &noisy["provenance"]["params"]["local"]["realism"];
    assert_eq!((r["latency_ms"].as_f64(), r["imu_noise_mps2"].as_f64()), (Some(50.0), Some(0.05)), "{r}");
    let (_, stdout, stderr) = slither(&["eval", "--episodes", "2", "--size", "3x3", "--realism", "latency_ms=100", "--json"]);
    assert!(!stdout.is_empty(), "{stderr}");
    assert_eq!(last_json(&stdout)["provenance"]["params"]["local"]["realism"]["latency_ms"], 100.0);
    std::fs::remove_dir_all(out).ok();
}

#[test]
fn realism_that_cannot_be_is_one_line_and_exit_2() {
    let out = temp("realism-bad");
    let dir = out.to_str().unwrap();
    let params = out.join("noisy.toml");
    std::fs::write(&params, "[world]\nrealism = \"realistic\"\n").unwrap();
    let bad_file = out.join("bad.toml");
    std::fs::write(&bad_file, "[world]\nrealism = 3\n").unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--realism", "latency_ms=5000"], "below the 2000 ms decision period"),
        (vec!["--realism", "imu_noise=-1"], "imu_noise must be a finite number ≥ 0, got -1"),
        (vec!["--realism", "position_noise=nan"], "position_noise must be a finite number ≥ 0"),
        (vec!["--realism", "noisy"], "ideal, realistic or KEY=V"),
        (vec!["--realism", "wind=3"], "unknown realism key wind"),
        (vec!["--params", params.to_str().unwrap(), "--realism", "ideal"], "contradicts world.realism"),
        (vec!["--params", bad_file.to_str().unwrap()], "world.realism must be a string"),
    ];
    for (extra, expect) in cases {
        let mut args = vec!["navigate", "--maze", "3x3", "--out", dir];
        args.extend(extra);
        assert_refused(&args, expect);
    }
    assert!(!out.join("summary.json").exists(), "a refused run writes nothing");
    std::fs::remove_dir_all(out).ok();
}
