//! A run's peak memory does not grow with its length: the same corridor
//! driven twice, to a goal 150 m away and to one 597 m away, both long
//! enough that the trajectory is kept only as a bounded sample
//! ([`slither_nav::KEPT_SAMPLES`]), with every output written, the GIF
//! included.
//!
//! A test binary of its own, with one test: the probe is the peak resident
//! memory of this process's children (`getrusage(RUSAGE_CHILDREN)`), which
//! covers every child it has waited for.

mod common;

use common::{last_json, slither, temp};

/// The largest peak resident memory of any child waited for so far, MiB.
#[cfg(target_os = "linux")]
fn children_peak_mib() -> f64 {
    // SAFETY: getrusage only writes the struct it is handed.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    assert_eq!(unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) }, 0);
    usage.ru_maxrss as f64 / 1024.0 // kB on Linux
}

#[cfg(target_os = "linux")]
#[test]
fn peak_memory_does_not_grow_with_the_length_of_a_run() {
    let dir = temp("memory");
    // A sample every CPG tick (20 ms) rather than every 0.1 s, so that a
    // few minutes of simulated time are tens of thousands of samples.
    let params = dir.join("params.toml");
    std::fs::write(&params, "sample_s = 0.02\n").unwrap();
    let drive = |goal_y: f64, name: &str| {
        let out = dir.join(name);
        let goal = format!("1.5,{goal_y}");
        let args = ["navigate", "--maze", "1x200", "--seed", "1", "--start", "1.5,1.5", "--goal", &goal];
        let (ok, stdout, stderr) =
            slither(&[&args[..], &["--params", params.to_str().unwrap(), "--gif", "--out", out.to_str().unwrap(), "--json"]].concat());
        assert!(ok, "{stdout}\n{stderr}");
        let summary = last_json(&stdout);
        let samples = std::fs::read_to_string(out.join("trajectory.csv")).unwrap().lines().count() - 1;
        (summary["sim_time_s"].as_f64().unwrap(), samples, children_peak_mib())
    };
    // The shipped policy crosses about 0.9 m/s: 150 m is over 8,192
    // samples, so the short run keeps every second one. The long run, four
    // times as long and over 32,768, keeps every eighth: about as many
    // (what the replay page and the GIF are drawn from), so any growth
    // left is the run's own.
    let (short_s, short_samples, short_mib) = drive(151.5, "short");
    let (long_s, long_samples, peak_mib) = drive(598.5, "long");
    eprintln!("{short_samples} samples: {short_mib:.1} MiB; {long_samples} samples: {peak_mib:.1} MiB ({short_s:.0} s, {long_s:.0} s)");
    assert!(short_samples > 8192 && long_samples > 3 * short_samples, "{short_samples} and {long_samples} samples");
    assert!(long_s > 3.0 * short_s, "{short_s} s and {long_s} s simulated");
    // The CoM's (x, y) of every sample is kept (16 bytes a sample), and
    // allocators do not return every page: a few MiB of slack, against
    // the tens a trajectory held whole would add.
    assert!(peak_mib <= short_mib + 4.0, "peak {peak_mib:.1} MiB over both runs, {short_mib:.1} MiB over the short one");
    std::fs::remove_dir_all(&dir).ok();
}
