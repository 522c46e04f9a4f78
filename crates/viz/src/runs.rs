//! Figures of one navigation run from its plain data: the CoM path, joint
//! angles against their targets, and the CPG parameters the policy chose
//! (`navigate --plots` and `slither figures` draw the same ones).

use slither_gait::CpgParams;

use crate::plot::{LinePlot, Series};

/// Top view of the CoM path over the A* plan (none: an empty `plan`),
/// metres square.
pub fn com_path(title: &str, plan: &[(f64, f64)], com: &[(f64, f64)]) -> LinePlot {
    let mut top = LinePlot::new(title, "x (m)", "y (m)");
    if !plan.is_empty() {
        top.series.push(Series::thin("A* plan", plan.to_vec()).colored(1));
    }
    top.series.push(Series::new("CoM", com.to_vec()).colored(0));
    top.equal_aspect = true;
    top
}

/// Joints `joints` (1-based) over time: the target as a wide faded line and
/// the measured angle as a solid line in the same colour, one colour per
/// joint. `samples` are (t, measured angles, target angles).
pub fn joint_tracks(title: &str, samples: &[(f64, &[f64], &[f64])], joints: &[usize]) -> LinePlot {
    let mut plot = LinePlot::new(title, "time (s)", "angle (rad)");
    for (k, &j) in joints.iter().enumerate() {
        let col = |target: bool| -> Vec<(f64, f64)> {
            samples.iter().filter_map(|s| if target { s.2 } else { s.1 }.get(j - 1).map(|&q| (s.0, q))).collect()
        };
        plot.series.push(Series::thin(format!("joint {j} target"), col(true)).colored(k));
        plot.series.push(Series::new(format!("joint {j} measured"), col(false)).colored(k));
    }
    plot
}

/// One evaluation of a training run, as [`learning_curve`] draws it.
#[derive(Clone, Copy, Debug)]
pub struct CurvePoint {
    /// Training wall time so far, min.
    pub wall_min: f64,
    /// Env decisions so far.
    pub decisions: f64,
    /// Local success rate.
    pub success_rate: f64,
    /// Mean training return.
    pub episode_return: f64,
}

/// A training run's success and return against wall time and decisions,
/// four panels for [`crate::save_grid`] (two columns).
pub fn learning_curve(title: &str, points: &[CurvePoint]) -> Vec<LinePlot> {
    let pts = |x: fn(&CurvePoint) -> f64, y: fn(&CurvePoint) -> f64| points.iter().map(|p| (x(p), y(p))).collect::<Vec<_>>();
    let panel = |t: &str, xl: &str, yl: &str, s: Series| {
        let mut p = LinePlot::new(format!("{title}: {t}"), xl, yl).with(s);
        p.size = (700, 450);
        p
    };
    let (minutes, decisions) = (|p: &CurvePoint| p.wall_min, |p: &CurvePoint| p.decisions);
    let (success, ret) = (|p: &CurvePoint| p.success_rate, |p: &CurvePoint| p.episode_return);
    vec![
        panel("local success", "wall time, min", "success rate (SPEC §4 eval)", Series::new("success", pts(minutes, success))),
        panel("local success", "env decisions", "success rate (SPEC §4 eval)", Series::new("success", pts(decisions, success))),
        panel("episode return", "wall time, min", "mean training return", Series::new("return", pts(minutes, ret)).colored(1)),
        panel("episode return", "env decisions", "mean training return", Series::new("return", pts(decisions, ret)).colored(1)),
    ]
}

/// Three yaw joints (1, 5, 9: odd, 1-based) and three pitch joints (2, 6,
/// 10) as two [`joint_tracks`] plots, `("yaw", …)` then `("pitch", …)`,
/// each titled `title(kind)`.
pub fn yaw_and_pitch_tracks(title: impl Fn(&str) -> String, samples: &[(f64, &[f64], &[f64])]) -> [(&'static str, LinePlot); 2] {
    [("yaw", [1, 5, 9]), ("pitch", [2, 6, 10])].map(|(kind, joints)| (kind, joint_tracks(&title(kind), samples, &joints)))
}

/// The 7 CPG parameters held at each decision as step curves, in four
/// panels (amplitudes, frequency, lags, offsets) ending at `end_s`.
pub fn cpg_params(decisions: &[(f64, CpgParams)], end_s: f64) -> Vec<LinePlot> {
    // Held values as steps: each decision's value from its start to the next.
    let steps = |f: &dyn Fn(&CpgParams) -> f64| -> Vec<(f64, f64)> {
        decisions
            .iter()
            .enumerate()
            .flat_map(|(k, (t, p))| {
                let next = decisions.get(k + 1).map_or(end_s, |d| d.0);
                [(*t, f(p)), (next, f(p))]
            })
            .collect()
    };
    let panel = |title: &str, unit: &str, series: Vec<(&str, Vec<(f64, f64)>)>| {
        let mut plot = LinePlot::new(title, "time (s)", unit);
        for (k, (name, pts)) in series.into_iter().enumerate() {
            plot.series.push(Series::new(name, pts).colored(k));
        }
        plot.size = (700, 380);
        plot
    };
    vec![
        panel("amplitudes R", "rad", vec![("R_yaw", steps(&|p| p.amplitude_yaw)), ("R_pitch", steps(&|p| p.amplitude_pitch))]),
        panel("frequency ω", "rad per CPG tick", vec![("ω", steps(&|p| p.omega_rad_per_tick))]),
        panel("phase lags θ", "rad", vec![("θ_yaw", steps(&|p| p.lag_yaw)), ("θ_pitch", steps(&|p| p.lag_pitch))]),
        panel("offsets δ", "rad", vec![("δ_yaw", steps(&|p| p.offset_yaw)), ("δ_pitch", steps(&|p| p.offset_pitch))]),
    ]
}

/// One evaluation of `slither compare`: agent, env steps, wall s, success.
#[derive(Clone, Debug)]
pub struct ComparePoint {
    /// "rl-cpg" or "joint-space".
    pub agent: String,
    /// Env steps so far.
    pub env_steps: u64,
    /// Training wall time so far, s.
    pub wall_s: f64,
    /// Local success rate.
    pub success_rate: f64,
}

/// Paper Fig. 22: local success of each agent against wall time and against
/// env steps (log10), side by side.
pub fn compare(points: &[ComparePoint], what: &str) -> [LinePlot; 2] {
    let mut by_time =
        LinePlot::new(format!("RL-CPG vs joint-space RL ({what}): local success vs wall time"), "training wall time, min", "success rate");
    let mut by_steps =
        LinePlot::new(format!("RL-CPG vs joint-space RL ({what}): local success vs env steps"), "env steps (log10)", "success rate");
    for (i, name) in ["rl-cpg", "joint-space"].into_iter().enumerate() {
        let mine: Vec<&ComparePoint> = points.iter().filter(|r| r.agent == name).collect();
        by_time.series.push(Series::new(name, mine.iter().map(|r| (r.wall_s / 60.0, r.success_rate)).collect()).colored(i));
        by_steps
            .series
            .push(Series::new(name, mine.iter().map(|r| ((r.env_steps.max(1) as f64).log10(), r.success_rate)).collect()).colored(i));
    }
    by_time.size = (800, 500);
    by_steps.size = (800, 500);
    [by_time, by_steps]
}
