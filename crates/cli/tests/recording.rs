//! `--record`: MCAP files of ROS 2 topics from navigate, eval and gait,
//! and the bad inputs refused before a run starts (a missing folder) or
//! reported when it ends (a full disk). What ROS 2 tools read of them is
//! checked by crates/py/tests/test_recording.py with `rosbags` and `mcap`.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use common::{assert_refused, slither, temp};

/// Messages per topic and the first and last log time of `/joint_states`, ns.
fn topics(path: &Path) -> (BTreeMap<String, usize>, (u64, u64)) {
    let bytes = std::fs::read(path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
    let stats = summary.stats.expect("statistics");
    let counts = summary.channels.values().map(|c| (c.topic.clone(), stats.channel_message_counts[&c.id] as usize)).collect();
    let joint_times: Vec<u64> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(|m| m.unwrap())
        .filter(|m| m.channel.topic == "/joint_states")
        .map(|m| m.log_time)
        .collect();
    (counts, (joint_times[0], *joint_times.last().unwrap()))
}

#[test]
fn navigate_records_one_joint_state_per_trajectory_row_and_every_topic() {
    let d = temp("record-navigate");
    let rec = d.join("run.mcap");
    let (ok, _, err) =
        slither(&["navigate", "--maze", "3x3", "--seed", "1", "--out", d.to_str().unwrap(), "--record", rec.to_str().unwrap()]);
    assert!(ok, "{err}");
    let rows = std::fs::read_to_string(d.join("trajectory.csv")).unwrap().lines().count() - 1;
    let (counts, (first, last)) = topics(&rec);
    assert_eq!(counts["/joint_states"], rows);
    for topic in ["/tf", "/imu", "/odom"] {
        assert!(counts[topic] >= rows, "{topic}: {counts:?}");
    }
    // Under full knowledge the map is the true one, once; no sensor runs.
    assert_eq!(counts["/map"], 1);
    assert!(!counts.contains_key("/scan"));
    assert!(counts["/cpg_params"] >= 2 && counts["/plan"] >= 1 && counts["/waypoint"] >= 2, "{counts:?}");
    let csv = std::fs::read_to_string(d.join("trajectory.csv")).unwrap();
    let plain = d.join("plain");
    assert!(slither(&["navigate", "--maze", "3x3", "--seed", "1", "--out", plain.to_str().unwrap()]).0);
    assert_eq!(std::fs::read_to_string(plain.join("trajectory.csv")).unwrap(), csv, "recording does not change the run");
    let t = |line: &str| line.split(',').next().unwrap().parse::<f64>().unwrap();
    let (t0, t1) = (t(csv.lines().nth(1).unwrap()), t(csv.lines().last().unwrap()));
    assert!((first as f64 * 1e-9 - t0).abs() < 1e-6 && (last as f64 * 1e-9 - t1).abs() < 1e-6, "{first} {last} vs {t0} {t1}");
}

#[test]
fn the_map_as_built_is_recorded_at_most_every_five_simulated_seconds_and_at_the_end() {
    let d = temp("record-map-interval");
    let rec = d.join("run.mcap");
    let (ok, _, err) = slither(&[
        "navigate",
        "--maze",
        "4x4",
        "--seed",
        "2",
        "--knowledge",
        "none",
        "--out",
        d.to_str().unwrap(),
        "--record",
        rec.to_str().unwrap(),
    ]);
    assert!(ok, "{err}");
    let bytes = std::fs::read(&rec).unwrap();
    let stamps = |topic: &str| -> Vec<f64> {
        mcap::MessageStream::new(&bytes)
            .unwrap()
            .map(|m| m.unwrap())
            .filter(|m| m.channel.topic == topic)
            .map(|m| m.log_time as f64 * 1e-9)
            .collect()
    };
    let (maps, joints) = (stamps("/map"), stamps("/joint_states"));
    let end_s = *joints.last().unwrap();
    assert!(end_s > 4.0 * slither_nav::MAP_INTERVAL_S, "a run long enough to throttle: {end_s} s");
    assert!(maps.len() >= 3, "the map as built is recorded as it grows: {maps:?}");
    // Every gap is the interval or more, but the last: the map at the end.
    let (last, earlier) = maps.split_last().unwrap();
    assert!(earlier.windows(2).all(|w| w[1] - w[0] >= slither_nav::MAP_INTERVAL_S - 1e-9), "{maps:?}");
    assert!((last - end_s).abs() < 0.1, "the final map at {last} s, the run ended at {end_s} s");
    // The scans came at 10 Hz all along, far more often than the maps.
    assert!(stamps("/scan").len() as f64 > 5.0 * maps.len() as f64);
}

#[test]
fn eval_records_each_episode_in_its_own_file() {
    let d = temp("record-eval");
    let dir = d.join("episodes");
    let (ok, _, err) = slither(&["eval", "--episodes", "2", "--size", "3x3", "--seed", "4", "--record", dir.to_str().unwrap()]);
    assert!(ok, "{err}");
    for seed in [4, 5] {
        let (counts, _) = topics(&dir.join(format!("seed_{seed}.mcap")));
        assert!(counts["/joint_states"] > 10, "{counts:?}");
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
}

#[test]
fn gait_records_from_the_end_of_settling() {
    let d = temp("record-gait");
    let rec = d.join("gait.mcap");
    let (ok, _, err) = slither(&["gait", "--seconds", "2", "--out", d.to_str().unwrap(), "--record", rec.to_str().unwrap()]);
    assert!(ok, "{err}");
    let (counts, (first, last)) = topics(&rec);
    // A sample every 20 ms from 0 to 2 s, and the gait's one decision.
    assert_eq!(counts["/joint_states"], 101);
    assert_eq!(counts["/cpg_params"], 1);
    assert_eq!((first, last), (0, 2_000_000_000));
}

#[test]
fn a_recording_in_a_missing_folder_is_refused_before_the_run() {
    let d = temp("record-missing");
    let rec = d.join("no-such-folder").join("run.mcap");
    let out = d.join("out");
    assert_refused(
        &["navigate", "--maze", "3x3", "--out", out.to_str().unwrap(), "--record", rec.to_str().unwrap()],
        "no-such-folder does not exist",
    );
    assert!(!out.exists(), "nothing is written for a refused run");
    assert_refused(&["gait", "--record", rec.to_str().unwrap()], "does not exist");
}

#[test]
fn a_full_disk_is_one_line_naming_the_file() {
    // /dev/full takes the file's creation and refuses every write: ENOSPC.
    if !Path::new("/dev/full").exists() {
        return;
    }
    let d = temp("record-full");
    assert_refused(&["navigate", "--maze", "3x3", "--out", d.to_str().unwrap(), "--record", "/dev/full"], "/dev/full: ");
    assert_refused(&["gait", "--seconds", "1", "--out", d.to_str().unwrap(), "--record", "/dev/full"], "No space left on device");
}
