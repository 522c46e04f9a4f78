//! `slither suite`: SPEC §10's evaluation suite. A fixed, versioned set of
//! tiers, each a few [`SuiteCase`]s with their own seeds, run through
//! [`crate::evaluate`] and summarised per case: success with its 95 %
//! Wilson interval, median time per metre, failures by reason and path
//! efficiency.
//!
//! The cases are data: changing a case's world, episode count or seed
//! changes what the suite measures, so it bumps [`SUITE_VERSION`].
//!
//! ```
//! use slither_nav::suite::{Tier, cases, wilson_interval};
//! let t0 = cases(&[Tier::T0]);
//! assert_eq!(t0.len(), 2);
//! assert_eq!(t0[0].eval_args(), "--episodes 100 --sizes 4-8 --seed 100000");
//! let (low, high) = wilson_interval(97, 100);
//! assert!(low < 0.97 && 0.97 < high);
//! assert!("T9".parse::<Tier>().is_err());
//! ```

use std::collections::BTreeMap;

use serde::Serialize;
use slither_plan::SideRange;

use crate::eval::{EvalOptions, EvalReport, EvalWorlds, evaluate};
use crate::knowledge::Knowledge;
use crate::navigator::{LocalPolicy, NavConfig};
use crate::params::{WorldFlags, load_settings};
use crate::provenance::PolicySource;

/// The suite's version: the cases below, as of the date beside it. A result
/// compares with another only under the same version.
pub const SUITE_VERSION: &str = "1 (2026-12-22)";

/// z of a two-sided 95 % interval.
const Z_95: f64 = 1.959_963_984_540_054;

/// A tier of the suite (SPEC §10).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum Tier {
    /// The paper's worlds: mazes 4–8 and 12–20.
    T0,
    /// Terrain: rough, sloped and patchy ground under the mazes.
    T1,
    /// Confined: maze cells of 2.0, 1.6 and 1.4 m for a 1.8 m body.
    T2,
    /// Cluttered, noisy and late: rocks, realistic sensing, 50 ms latency.
    T3,
    /// Unknown and stale maps, sensed with the range sensor.
    T4,
    /// All of it at once.
    T5,
}

impl Tier {
    /// Every tier, in order.
    pub const ALL: [Tier; 6] = [Tier::T0, Tier::T1, Tier::T2, Tier::T3, Tier::T4, Tier::T5];
}

impl std::fmt::Display for Tier {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{self:?}")
    }
}

impl std::str::FromStr for Tier {
    type Err = String;

    fn from_str(s: &str) -> Result<Tier, String> {
        Tier::ALL.into_iter().find(|t| t.to_string().eq_ignore_ascii_case(s.trim())).ok_or_else(|| {
            let names: Vec<String> = Tier::ALL.iter().map(Tier::to_string).collect();
            let (last, rest) = names.split_last().expect("tiers exist");
            format!("tiers among {} and {last}, comma-separated; \"{s}\" is not a tier", rest.join(", "))
        })
    }
}

/// Tiers from a comma-separated list ("T0,T2"), in suite order, each once.
pub fn parse_tiers(list: &str) -> Result<Vec<Tier>, String> {
    let mut tiers = list.split(',').map(str::parse).collect::<Result<Vec<Tier>, String>>()?;
    tiers.sort_unstable();
    tiers.dedup();
    Ok(tiers)
}

/// One evaluation of the suite: random mazes with these world flags.
#[derive(Clone, Debug)]
pub struct SuiteCase {
    /// The tier it belongs to.
    pub tier: Tier,
    /// Its name in the tables.
    pub name: &'static str,
    /// Maze sides, cells.
    pub sides: SideRange,
    /// Cell size, terrain, clutter, realism, knowledge.
    pub flags: WorldFlags,
    /// Episodes.
    pub episodes: usize,
    /// Seed of the first episode (episode k has `seed + k`).
    pub seed: u64,
    /// SPEC §10's success target for the shipped policy.
    pub target_success: f64,
}

impl SuiteCase {
    /// The `slither eval` arguments that run this case alone.
    pub fn eval_args(&self) -> String {
        let f = &self.flags;
        let mut args = format!("--episodes {} --sizes {}-{} --seed {}", self.episodes, self.sides.min, self.sides.max, self.seed);
        if let Some(cell) = f.cell_m {
            args += &format!(" --cell {cell}");
        }
        if let Some(terrain) = &f.terrain {
            args += &format!(" --terrain {terrain}");
        }
        if let Some(clutter) = f.clutter_per_100m2 {
            args += &format!(" --clutter {clutter}");
        }
        if let Some(realism) = &f.realism {
            let realistic = *realism == slither_task::Realism::realistic();
            args += &if realistic { " --realism realistic".to_string() } else { format!(" --realism {realism}") };
        }
        if let Some(knowledge) = f.knowledge {
            args += &format!(" --knowledge {knowledge}");
        }
        args
    }
}

/// The cases of `tiers`, in suite order.
pub fn cases(tiers: &[Tier]) -> Vec<SuiteCase> {
    let mazes = |min, max| SideRange { min, max };
    let terrain = |spec: &str| Some(spec.parse().expect("the suite's terrains parse"));
    let realistic = || Some(slither_task::Realism::realistic());
    let none = WorldFlags::default();
    let case =
        |tier, name, sides, flags, episodes, seed, target_success| SuiteCase { tier, name, sides, flags, episodes, seed, target_success };
    let all = vec![
        case(Tier::T0, "mazes 4–8", mazes(4, 8), none.clone(), 100, 100_000, 0.97),
        case(Tier::T0, "mazes 12–20", mazes(12, 20), none.clone(), 50, 101_000, 0.97),
        case(Tier::T1, "rough:0.03", mazes(4, 8), WorldFlags { terrain: terrain("rough:0.03"), ..none.clone() }, 100, 110_000, 0.97),
        case(Tier::T1, "rough:0.05", mazes(4, 8), WorldFlags { terrain: terrain("rough:0.05"), ..none.clone() }, 100, 111_000, 0.97),
        case(Tier::T1, "slope:10", mazes(4, 8), WorldFlags { terrain: terrain("slope:10"), ..none.clone() }, 100, 112_000, 0.97),
        case(
            Tier::T1,
            "patches:0.3-1.0",
            mazes(4, 8),
            WorldFlags { terrain: terrain("patches:0.3-1.0"), ..none.clone() },
            100,
            113_000,
            0.97,
        ),
        case(Tier::T2, "cell 2.0 m", mazes(4, 8), WorldFlags { cell_m: Some(2.0), ..none.clone() }, 100, 120_000, 0.97),
        case(Tier::T2, "cell 1.6 m", mazes(4, 8), WorldFlags { cell_m: Some(1.6), ..none.clone() }, 100, 121_000, 0.9),
        case(Tier::T2, "cell 1.4 m", mazes(4, 8), WorldFlags { cell_m: Some(1.4), ..none.clone() }, 100, 122_000, 0.8),
        case(
            Tier::T3,
            "clutter 4 + realistic",
            mazes(4, 8),
            WorldFlags { clutter_per_100m2: Some(crate::world::DEFAULT_CLUTTER_PER_100M2), realism: realistic(), ..none.clone() },
            100,
            130_000,
            0.9,
        ),
        case(Tier::T4, "knowledge none", mazes(4, 8), WorldFlags { knowledge: Some(Knowledge::None), ..none.clone() }, 100, 140_000, 0.9),
        case(
            Tier::T4,
            "knowledge stale:5",
            mazes(4, 8),
            WorldFlags { knowledge: Some(Knowledge::Stale(5)), ..none.clone() },
            100,
            141_000,
            0.9,
        ),
        case(
            Tier::T5,
            "cell 2.0 + rough:0.03 + clutter 4 + realistic + none",
            mazes(4, 8),
            WorldFlags {
                cell_m: Some(2.0),
                terrain: terrain("rough:0.03"),
                clutter_per_100m2: Some(crate::world::DEFAULT_CLUTTER_PER_100M2),
                realism: realistic(),
                knowledge: Some(Knowledge::None),
                ..none.clone()
            },
            100,
            150_000,
            0.8,
        ),
    ];
    all.into_iter().filter(|c| tiers.contains(&c.tier)).collect()
}

/// The 95 % Wilson score interval of `successes` out of `trials`.
pub fn wilson_interval(successes: usize, trials: usize) -> (f64, f64) {
    if trials == 0 {
        return (0.0, 1.0);
    }
    let n = trials as f64;
    let p = successes as f64 / n;
    let z2 = Z_95 * Z_95;
    let denominator = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denominator;
    let half = Z_95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / denominator;
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// One case's result.
#[derive(Clone, Debug, Serialize)]
pub struct SuiteRow {
    /// Its tier.
    pub tier: Tier,
    /// The case's name.
    pub case: String,
    /// `slither eval` arguments that rerun it alone.
    pub eval_args: String,
    /// Episodes run.
    pub episodes: usize,
    /// Fraction reached (`over_wall` a failure).
    pub success_rate: f64,
    /// 95 % Wilson interval of the success rate, [low, high].
    pub success_ci95: [f64; 2],
    /// Median simulated time per metre of plan of the reached runs, s/m.
    pub median_time_per_m: Option<f64>,
    /// Median path efficiency of the reached runs: plan length over the CoM
    /// path smoothed over one gait cycle.
    pub median_path_efficiency: Option<f64>,
    /// Failures by reason.
    pub failures: BTreeMap<String, usize>,
    /// SPEC §10's target for the shipped policy.
    pub target_success: f64,
    /// Wall time of the case, s (this machine's; not part of the result).
    pub wall_time_s: f64,
}

impl SuiteRow {
    /// The row of `case` from its evaluation `report`.
    pub fn of(case: &SuiteCase, report: &EvalReport, wall_time_s: f64) -> SuiteRow {
        let reached = report.runs.iter().filter(|e| e.reached).count();
        let (low, high) = wilson_interval(reached, report.episodes);
        let mut failures = BTreeMap::new();
        for f in &report.failures {
            *failures.entry(f.reason.name().to_string()).or_insert(0) += 1;
        }
        let efficiency: Vec<f64> = report.runs.iter().filter(|e| e.reached).filter_map(|e| e.path_efficiency).collect();
        SuiteRow {
            tier: case.tier,
            case: case.name.to_string(),
            eval_args: case.eval_args(),
            episodes: report.episodes,
            success_rate: report.success_rate,
            success_ci95: [low, high],
            median_time_per_m: report.median_time_per_m,
            median_path_efficiency: crate::eval::median(efficiency),
            failures,
            target_success: case.target_success,
            wall_time_s,
        }
    }

    /// Whether this row's and `other`'s 95 % intervals do not overlap.
    pub fn separated_from(&self, other: &SuiteRow) -> bool {
        self.success_ci95[1] < other.success_ci95[0] || other.success_ci95[1] < self.success_ci95[0]
    }
}

/// The suite's result for one policy: what `slither suite --json` prints
/// for it.
#[derive(Clone, Debug, Serialize)]
pub struct SuiteReport {
    /// [`SUITE_VERSION`].
    pub suite_version: &'static str,
    /// `slither` version.
    pub slither_version: &'static str,
    /// Git commit the binary was built from.
    pub git_commit: Option<&'static str>,
    /// The policy.
    pub policy: PolicySource,
    /// A row per case.
    pub rows: Vec<SuiteRow>,
    /// Wall time of the whole suite, s.
    pub wall_time_s: f64,
}

/// Runs `cases` with `policy` on `base` (the policy's own task, from
/// [`crate::nav_config_for`]); `on_episode` is called after each episode.
pub fn run(
    base: &NavConfig,
    policy: &dyn LocalPolicy,
    source: PolicySource,
    cases: &[SuiteCase],
    on_episode: &(dyn Fn() + Sync),
) -> crate::Result<SuiteReport> {
    let started = std::time::Instant::now();
    let mut rows = Vec::with_capacity(cases.len());
    for case in cases {
        let case_started = std::time::Instant::now();
        // Every episode seeds its own run (`evaluate`), so the case's seed
        // needs no setting here.
        let (cfg, world) = load_settings(None, base.clone(), &case.flags)?;
        let worlds = EvalWorlds::Mazes { min: case.sides.min, max: case.sides.max, world };
        // No rerun with the true map: a suite row reports neither of its figures.
        let options = EvalOptions { record: None, compare_to_full: false };
        let report = evaluate(&cfg, &worlds, case.episodes, case.seed, policy, on_episode, options)?;
        rows.push(SuiteRow::of(case, &report, case_started.elapsed().as_secs_f64()));
    }
    Ok(SuiteReport {
        suite_version: SUITE_VERSION,
        slither_version: env!("CARGO_PKG_VERSION"),
        git_commit: option_env!("SLITHER_GIT_COMMIT").filter(|c| !c.is_empty()),
        policy: source,
        rows,
        wall_time_s: started.elapsed().as_secs_f64(),
    })
}

impl SuiteReport {
    /// The table for people.
    pub fn text(&self) -> String {
        use std::fmt::Write as _;
        let mut text = format!(
            "suite {}: {} ({}), {:.0} s\n  {:<4} {:<52} {:>8} {:>8} {:>13} {:>6} {:>6}  failures\n",
            self.suite_version,
            self.policy.path,
            short_sha(&self.policy.sha256),
            self.wall_time_s,
            "tier",
            "case",
            "episodes",
            "success",
            "95% interval",
            "s/m",
            "eff.",
        );
        let num = |v: Option<f64>| v.map_or_else(|| "–".to_string(), |v| format!("{v:.2}"));
        for r in &self.rows {
            let failures: Vec<String> = r.failures.iter().map(|(reason, n)| format!("{reason} {n}")).collect();
            let _ = writeln!(
                text,
                "  {:<4} {:<52} {:>8} {:>8.2} {:>13} {:>6} {:>6}  {}",
                r.tier.to_string(),
                r.case,
                r.episodes,
                r.success_rate,
                format!("{:.2}–{:.2}", r.success_ci95[0], r.success_ci95[1]),
                num(r.median_time_per_m),
                num(r.median_path_efficiency),
                if failures.is_empty() { "–".to_string() } else { failures.join(", ") },
            );
        }
        text
    }
}

/// Where two policies' suites differ beyond their 95 % intervals: the
/// cases whose success intervals do not overlap.
#[derive(Clone, Debug, Serialize)]
pub struct Separation {
    /// One policy's path ("shipped" for the built-in one).
    pub a: String,
    /// The other's.
    pub b: String,
    /// "tier case" of each case where they differ.
    pub cases: Vec<String>,
    /// Cases compared.
    pub of: usize,
}

impl Separation {
    /// Between `a` and `b`, case by case.
    pub fn between(a: &SuiteReport, b: &SuiteReport) -> Separation {
        let cases = a
            .rows
            .iter()
            .zip(&b.rows)
            .filter(|(x, y)| x.case == y.case && x.separated_from(y))
            .map(|(x, _)| format!("{} {}", x.tier, x.case))
            .collect();
        Separation { a: a.policy.path.clone(), b: b.policy.path.clone(), cases, of: a.rows.len().min(b.rows.len()) }
    }

    /// One line for people.
    pub fn text(&self) -> String {
        let list = if self.cases.is_empty() { String::new() } else { format!(": {}", self.cases.join(", ")) };
        format!("{} vs {}: {} of {} cases differ beyond their 95 % intervals{list}", self.a, self.b, self.cases.len(), self.of)
    }
}

/// The suite over several policies: what `slither suite --json` prints and
/// `slither.suite` returns.
#[derive(Clone, Debug, Serialize)]
pub struct SuiteResults {
    /// [`SUITE_VERSION`].
    pub suite_version: &'static str,
    /// One report per policy, in the order given.
    pub reports: Vec<SuiteReport>,
    /// Every pair of policies, compared.
    pub separated: Vec<Separation>,
}

impl SuiteResults {
    /// As JSON, floats to 6 significant digits like every JSON result.
    pub fn json(&self) -> serde_json::Value {
        let mut value = serde_json::to_value(self).expect("suite results serialise");
        crate::provenance::round_floats(&mut value, 6);
        value
    }
}

/// Runs `tiers` for each policy file (None: the shipped policy; no file at
/// all: the shipped policy alone), every file loaded before the first
/// episode so that a bad one is refused at once.
/// `on_episode` is called after each episode and `on_report` with each
/// policy's report as it completes.
pub fn run_files(
    policies: &[Option<&std::path::Path>],
    tiers: &[Tier],
    on_episode: &(dyn Fn() + Sync),
    on_report: &mut dyn FnMut(&SuiteReport),
) -> crate::Result<SuiteResults> {
    let suite_cases = cases(tiers);
    let policies = if policies.is_empty() { &[None][..] } else { policies };
    let loaded = policies
        .iter()
        .map(|p| {
            let (policy, source) = crate::load_policy_with_source(*p)?;
            let base = crate::nav_config_for(&policy)?;
            Ok((policy, source, base))
        })
        .collect::<crate::Result<Vec<_>>>()?;
    let mut reports = Vec::with_capacity(loaded.len());
    for (policy, source, base) in &loaded {
        let report = run(base, policy, source.clone(), &suite_cases, on_episode)?;
        on_report(&report);
        reports.push(report);
    }
    let mut separated = Vec::new();
    for (i, a) in reports.iter().enumerate() {
        separated.extend(reports[i + 1..].iter().map(|b| Separation::between(a, b)));
    }
    Ok(SuiteResults { suite_version: SUITE_VERSION, reports, separated })
}

/// Episodes the suite runs over `tiers` for one policy.
pub fn episodes(tiers: &[Tier]) -> usize {
    cases(tiers).iter().map(|c| c.episodes).sum()
}

fn short_sha(sha: &str) -> &str {
    &sha[..sha.len().min(12)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_published_values() {
        // Wilson (1927) as tabulated by Newcombe (1998), Table I: 81/263 →
        // 0.2553–0.3662; 0/10 → 0–0.2775; 10/10 → 0.7225–1.
        let (l, h) = wilson_interval(81, 263);
        assert!((l - 0.2553).abs() < 1e-4 && (h - 0.3662).abs() < 1e-4, "{l} {h}");
        let (l, h) = wilson_interval(0, 10);
        assert!(l.abs() < 1e-12 && (h - 0.2775).abs() < 1e-4, "{l} {h}");
        let (l, h) = wilson_interval(10, 10);
        assert!((l - 0.7225).abs() < 1e-4 && (h - 1.0).abs() < 1e-12, "{l} {h}");
    }

    #[test]
    fn tiers_parse_in_suite_order_and_name_the_allowed_ones() {
        assert_eq!(parse_tiers("t2,T0,T2").unwrap(), vec![Tier::T0, Tier::T2]);
        let e = parse_tiers("T0,T6").unwrap_err();
        assert!(e.contains("\"T6\" is not a tier") && e.contains("T0, T1, T2, T3, T4 and T5"), "{e}");
    }

    #[test]
    fn every_case_has_its_own_seeds_and_a_tier() {
        let all = cases(&Tier::ALL);
        for tier in Tier::ALL {
            assert!(all.iter().any(|c| c.tier == tier), "{tier} has no case");
        }
        // No two cases share an episode seed.
        for (i, a) in all.iter().enumerate() {
            for b in &all[i + 1..] {
                let (a_end, b_end) = (a.seed + a.episodes as u64, b.seed + b.episodes as u64);
                assert!(a_end <= b.seed || b_end <= a.seed, "{} and {} overlap", a.name, b.name);
            }
        }
        let t5 = all.iter().find(|c| c.tier == Tier::T5).unwrap();
        assert_eq!(
            t5.eval_args(),
            "--episodes 100 --sizes 4-8 --seed 150000 --cell 2 --terrain rough:0.03 --clutter 4 --realism realistic --knowledge none"
        );
    }
}
