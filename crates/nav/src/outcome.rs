//! What a navigation run reports ([`NavSummary`]: summary.json) and what it
//! records as it goes ([`NavRecord`]: trajectory, decisions, plans).

use crate::trajectory::Sample;
use serde::{Deserialize, Serialize};
use slither_gait::CpgParams;
use slither_plan::Waypoint;

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reason {
    /// The goal was reached.
    Reached,
    /// No collision-free path exists.
    Unreachable,
    /// The start or goal is in an obstacle or off the map.
    InvalidEndpoint,
    /// No progress despite every replan and recovery.
    Stuck,
    /// Out of time.
    TimeLimit,
    /// The simulation became non-finite.
    Diverged,
    /// Part of the body got on top of a wall (SPEC §5: a failure at any
    /// wall height; the run stops there).
    OverWall,
}

impl Reason {
    /// The snake_case name used in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Reason::Reached => "reached",
            Reason::Unreachable => "unreachable",
            Reason::InvalidEndpoint => "invalid_endpoint",
            Reason::Stuck => "stuck",
            Reason::TimeLimit => "time_limit",
            Reason::Diverged => "diverged",
            Reason::OverWall => "over_wall",
        }
    }
}

/// What a navigation run reports: `slither navigate --json`'s fields and
/// `summary.json` (SPEC §7), the same from the CLI, `demo` and Python.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NavSummary {
    /// Whether the goal was reached.
    pub reached: bool,
    /// Why the run ended.
    pub reason: Reason,
    /// A sentence for people.
    pub detail: String,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall time, s.
    pub wall_time_s: f64,
    /// Length of the first A* path, m.
    pub path_length_m: f64,
    /// Wall time of the first A* plan (inflation excluded), ms.
    pub plan_ms: f64,
    /// Distance the CoM travelled, m.
    pub travelled_m: f64,
    /// Waypoints of the first plan.
    pub waypoints: usize,
    /// Replans done.
    pub replans: u32,
    /// Trajectory samples with a contact sphere on top of a wall box (see
    /// `slither_sim::Sim::wall_report`); any makes the run fail `over_wall`.
    pub samples_over_walls: u32,
    /// Deepest penetration of a contact sphere into a wall over the run, m.
    pub max_wall_penetration_m: f64,
    /// Height of the walls, m (None without walls).
    pub wall_height_m: Option<f64>,
    /// Start and goal used (after snapping), m.
    pub start: (f64, f64),
    /// See `start`.
    pub goal: (f64, f64),
    /// What the robot knew of the world before it moved (SPEC §9).
    pub knowledge: String,
    /// Cells of the built map that a beam reached and whose state is known
    /// (None under `full` knowledge, where nothing is mapped).
    pub map_cells_observed: Option<usize>,
    /// The fraction of those whose state is the true world's.
    pub map_accuracy: Option<f64>,
    /// Replans by what caused them.
    pub replans_by_cause: ReplanCounts,
    /// Median wall time of a replan, ms (None without replans).
    pub replan_ms_median: Option<f64>,
    /// 99th percentile of the replans' wall times, ms.
    pub replan_ms_p99: Option<f64>,
    /// The first plan's length over the length of the CoM's path smoothed
    /// over one gait cycle ([`NavRecord::smoothed_com_path_m`]); None
    /// before the robot moved.
    pub path_efficiency: Option<f64>,
}

/// Why the navigator replanned.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReplanCause {
    /// The plan ahead crosses cells the sensor has just found occupied.
    Blocked,
    /// No progress for `stall_s`: the first replan since the last waypoint.
    Stuck,
    /// A further stall before the next waypoint, after a recovery manoeuvre.
    Recovery,
}

/// Replans counted by cause.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ReplanCounts {
    /// See [`ReplanCause::Blocked`].
    pub blocked: u32,
    /// See [`ReplanCause::Stuck`].
    pub stuck: u32,
    /// See [`ReplanCause::Recovery`].
    pub recovery: u32,
}

/// One replan.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Replan {
    /// Simulated time since the robot settled, s.
    pub t_s: f64,
    /// What caused it.
    pub cause: ReplanCause,
    /// Wall time of the search, ms.
    pub latency_ms: f64,
    /// Whether it found a plan (else the old one is kept).
    pub found: bool,
}

/// What a navigation run recorded as it went: what the figures, the
/// replay, the GIF and the CSV files are drawn from.
#[derive(Clone, Debug, Default)]
pub struct NavRecord {
    /// Every plan made (the first, then each replan): its waypoints.
    pub plans: Vec<Vec<Waypoint>>,
    /// The path of the first plan, m.
    pub path: Vec<(f64, f64)>,
    /// Samples every `sample_s`, as [`crate::trajectory::Thinned`] kept
    /// them: every one in a run of at most
    /// [`crate::trajectory::KEPT_SAMPLES`], else every k-th (k a power of
    /// 2) and the last (`trajectory.csv` has them all).
    pub trajectory: Vec<Sample>,
    /// The CoM's (x, y) at every sample, m: the trace the map figures draw
    /// and the path [`NavRecord::smoothed_com_path_m`] measures.
    pub com_xy: Vec<(f64, f64)>,
    /// Every decision of the local policy: (simulated time it started, s;
    /// the CPG parameters it chose), for plots of what the policy did.
    pub decisions: Vec<(f64, CpgParams)>,
    /// Every replan, in order.
    pub replans: Vec<Replan>,
    /// The map as the robot knew it at the end (None under `full` knowledge).
    pub known_map: Option<slither_plan::OccupancyGrid>,
    /// How it came to know it (None under `full` knowledge).
    pub known: Option<KnownRecord>,
}

/// How the robot's map grew: the map it was given, every change of a
/// cell's state, and its scans, for the replay and the GIF to play back.
#[derive(Clone, Debug)]
pub struct KnownRecord {
    /// The map it was given (all unknown under `none`).
    pub prior: slither_plan::OccupancyGrid,
    /// (simulated time, s; cell index; new state), in time order.
    pub changes: Vec<(f64, u32, slither_plan::Cell)>,
    /// The scans in time order: every one in a run of at most
    /// [`crate::trajectory::KEPT_SAMPLES`], else an evenly spaced set and the last.
    pub scans: Vec<slither_sim::Scan>,
    /// Each beam's angle from the head's heading, rad.
    pub beam_angles_rad: Vec<f64>,
    /// The sensor's range, m.
    pub max_range_m: f64,
}

/// The result of one navigation run: its summary and its record.
#[derive(Clone, Debug)]
pub struct NavOutcome {
    /// What the run reports.
    pub summary: NavSummary,
    /// What it recorded.
    pub record: NavRecord,
}

impl NavOutcome {
    /// The run's summary: what `slither navigate` writes to summary.json and
    /// prints with `--json` (SPEC §7's fields, then start, goal, detail and
    /// `samples_over_walls`).
    pub fn summary_json(&self) -> serde_json::Value {
        serde_json::to_value(&self.summary).expect("a NavSummary serialises")
    }
}

impl NavSummary {
    /// One line for people: reached or failed, why, times, lengths, waypoints, replans.
    pub fn text(&self) -> String {
        format!(
            "{}: {} — {:.1} s simulated ({:.1} s wall), plan {:.1} m, travelled {:.1} m, {} waypoints, {} replans",
            if self.reached { "reached" } else { "failed" },
            self.detail,
            self.sim_time_s,
            self.wall_time_s,
            self.path_length_m,
            self.travelled_m,
            self.waypoints,
            self.replans
        )
    }
}

impl NavSummary {
    /// Counts `replans` by cause and sets their latency's median and p99.
    pub(crate) fn tally_replans(&mut self, replans: &[Replan]) {
        let mut counts = ReplanCounts::default();
        for r in replans {
            *match r.cause {
                ReplanCause::Blocked => &mut counts.blocked,
                ReplanCause::Stuck => &mut counts.stuck,
                ReplanCause::Recovery => &mut counts.recovery,
            } += 1;
        }
        self.replans_by_cause = counts;
        let mut ms: Vec<f64> = replans.iter().map(|r| r.latency_ms).collect();
        ms.sort_by(f64::total_cmp);
        self.replan_ms_median = quantile(&ms, 0.5);
        self.replan_ms_p99 = quantile(&ms, 0.99);
    }
}

/// The `q` quantile of sorted values (nearest rank), None when empty.
pub fn quantile(sorted: &[f64], q: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    Some(sorted[rank - 1])
}

impl NavRecord {
    /// (time from the start, measured, target) joint angles of every kept
    /// sample (`trajectory`), as the joint plots take them.
    pub fn joint_samples(&self) -> Vec<(f64, &[f64], &[f64])> {
        let t0 = self.trajectory.first().map_or(0.0, |s| s.t);
        self.trajectory.iter().map(|s| (s.t - t0, s.joints.as_slice(), s.targets.as_slice())).collect()
    }

    /// The length of the CoM's (x, y) path with its sway within a gait cycle
    /// averaged out, m: a moving average over one gait cycle at the run's
    /// median CPG frequency (`cpg_tick_s` a CPG tick), so that the
    /// undulation is not counted as distance; the window is clamped to
    /// 0.2–10 s, and to the plain path where the robot never moved its gait.
    pub fn smoothed_com_path_m(&self, cpg_tick_s: f64) -> f64 {
        let com = &self.com_xy;
        if com.len() < 2 || self.trajectory.len() < 2 {
            return 0.0;
        }
        let mut omegas: Vec<f64> = self.decisions.iter().map(|(_, p)| p.omega_rad_per_tick.abs()).collect();
        omegas.sort_by(f64::total_cmp);
        let (first, last) = (&self.trajectory[0], &self.trajectory[self.trajectory.len() - 1]);
        let sample_s = (last.t - first.t) / (com.len() - 1) as f64;
        let window = match quantile(&omegas, 0.5) {
            Some(omega) if omega > 0.0 && sample_s > 0.0 => {
                let cycle_s = (std::f64::consts::TAU / omega * cpg_tick_s).clamp(0.2, 10.0);
                (cycle_s / sample_s).round().max(1.0) as usize
            }
            _ => 1,
        };
        // Prefix sums make each window's mean O(1).
        let mut sums = vec![(0.0, 0.0); com.len() + 1];
        for (k, &(x, y)) in com.iter().enumerate() {
            sums[k + 1] = (sums[k].0 + x, sums[k].1 + y);
        }
        let mean = |lo: usize| {
            let hi = lo + window;
            ((sums[hi].0 - sums[lo].0) / window as f64, (sums[hi].1 - sums[lo].1) / window as f64)
        };
        // Exactly one cycle per window, the ends pinned where the robot was;
        // a run shorter than a cycle counts as the straight line between them.
        let mut points = vec![com[0]];
        points.extend((0..(com.len() + 1).saturating_sub(window)).map(mean));
        points.push(com[com.len() - 1]);
        points.windows(2).map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1)).sum()
    }

    /// `decisions.csv`: the 7 CPG parameters the policy chose, a row per decision.
    pub fn decisions_csv(&self) -> String {
        let mut csv =
            String::from("t_s,R_yaw_rad,R_pitch_rad,omega_rad_per_tick,lag_yaw_rad,lag_pitch_rad,offset_yaw_rad,offset_pitch_rad\n");
        for (t, p) in &self.decisions {
            csv += &format!("{t:.3},{}\n", p.as_array().map(|x| format!("{x:.5}")).join(","));
        }
        csv
    }
}

impl NavOutcome {
    /// A run that has not started: `unreachable` until the planner says otherwise.
    pub(crate) fn new(start: (f64, f64), goal: (f64, f64), wall_height_m: Option<f64>) -> NavOutcome {
        let summary = NavSummary {
            reached: false,
            reason: Reason::Unreachable,
            detail: String::new(),
            sim_time_s: 0.0,
            wall_time_s: 0.0,
            path_length_m: 0.0,
            plan_ms: 0.0,
            travelled_m: 0.0,
            waypoints: 0,
            replans: 0,
            samples_over_walls: 0,
            max_wall_penetration_m: 0.0,
            wall_height_m,
            start,
            goal,
            knowledge: "full".into(),
            map_cells_observed: None,
            map_accuracy: None,
            replans_by_cause: ReplanCounts::default(),
            replan_ms_median: None,
            replan_ms_p99: None,
            path_efficiency: None,
        };
        NavOutcome { summary, record: NavRecord::default() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A record of a CoM that moves along x at `speed_mps` while swaying
    /// ±`sway_m` in y once per gait cycle at `omega` rad/tick.
    fn swaying(speed_mps: f64, sway_m: f64, omega: f64, duration_s: f64) -> NavRecord {
        let cycle_s = std::f64::consts::TAU / omega * 0.02;
        let trajectory: Vec<Sample> = (0..=(duration_s * 10.0) as usize)
            .map(|k| {
                let t = k as f64 * 0.1;
                Sample {
                    t,
                    com: [speed_mps * t, sway_m * (std::f64::consts::TAU * t / cycle_s).sin(), 0.05],
                    head: [0.0; 3],
                    head_ypr: [0.0; 3],
                    joints: vec![],
                    targets: vec![],
                    waypoint: 0,
                    links: vec![],
                }
            })
            .collect();
        let params = CpgParams { omega_rad_per_tick: -omega, ..CpgParams::REST };
        let com_xy = trajectory.iter().map(|s| (s.com[0], s.com[1])).collect();
        NavRecord { trajectory, com_xy, decisions: vec![(0.0, params)], ..NavRecord::default() }
    }

    #[test]
    fn smoothing_over_a_gait_cycle_removes_the_sway_but_not_the_progress() {
        let record = swaying(0.1, 0.2, 0.05, 60.0);
        let straight_m = 0.1 * 60.0;
        let raw_m: f64 = record.com_xy.windows(2).map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1)).sum();
        let smoothed_m = record.smoothed_com_path_m(0.02);
        assert!(raw_m > 1.5 * straight_m, "the sway adds length: {raw_m}");
        assert!((smoothed_m - straight_m).abs() < 0.03 * straight_m, "{smoothed_m} m against {straight_m} m");
    }

    #[test]
    fn a_body_that_never_moved_its_gait_keeps_its_plain_path() {
        let mut record = swaying(0.1, 0.0, 0.05, 10.0);
        record.decisions.clear();
        assert!((record.smoothed_com_path_m(0.02) - 1.0).abs() < 1e-9);
        assert_eq!(NavRecord::default().smoothed_com_path_m(0.02), 0.0);
    }
}
