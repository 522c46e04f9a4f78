//! `slither bench compare --baseline OLD_BINARY`: the same benchmark run by
//! two binaries in alternating rounds on one machine, and each figure's
//! median over the baseline's. Machines differ up to 4× and this VM's speed
//! swings from minute to minute, so only such interleaved ratios are
//! reported as speed-ups.

use std::collections::BTreeMap;

use serde::Serialize;

/// One figure: its median in each binary's rounds and their ratio.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FigureRatio {
    /// Median over the baseline's rounds.
    pub baseline: f64,
    /// Median over this binary's rounds.
    pub current: f64,
    /// `current / baseline` (a time: below 1 is faster; a rate: above 1).
    pub ratio: f64,
}

/// Every numeric figure both binaries reported, by its dotted JSON path.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BenchComparison {
    /// Rounds each binary ran.
    pub rounds: usize,
    /// Figures by path (`sim.step_us`, `learn.updates_per_s.default`, …).
    pub figures: BTreeMap<String, FigureRatio>,
}

/// The numeric leaves of a JSON value, by dotted path.
fn leaves(prefix: &str, value: &serde_json::Value, out: &mut BTreeMap<String, f64>) {
    match value {
        serde_json::Value::Number(n) => {
            if let Some(x) = n.as_f64() {
                out.insert(prefix.to_string(), x);
            }
        }
        serde_json::Value::Object(map) => {
            for (k, v) in map {
                let path = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
                leaves(&path, v, out);
            }
        }
        _ => {}
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) }
}

impl BenchComparison {
    /// The comparison of `baseline`'s and `current`'s `--json` outputs, one
    /// per round; figures only one side reports are left out.
    pub fn of(baseline: &[serde_json::Value], current: &[serde_json::Value]) -> BenchComparison {
        let collect = |runs: &[serde_json::Value]| {
            let mut by_path: BTreeMap<String, Vec<f64>> = BTreeMap::new();
            for run in runs {
                let mut flat = BTreeMap::new();
                leaves("", run, &mut flat);
                for (path, x) in flat {
                    by_path.entry(path).or_default().push(x);
                }
            }
            by_path
        };
        let (old, new) = (collect(baseline), collect(current));
        let figures = new
            .into_iter()
            .filter_map(|(path, xs)| {
                let base = old.get(&path)?;
                let (baseline, current) = (median(base.clone()), median(xs));
                let ratio = if baseline == 0.0 { f64::NAN } else { current / baseline };
                Some((path, FigureRatio { baseline, current, ratio }))
            })
            .collect();
        BenchComparison { rounds: baseline.len().min(current.len()), figures }
    }

    /// A line per figure for people.
    pub fn text(&self) -> String {
        let mut text = format!(
            "{} interleaved rounds each; medians, and this binary's over the baseline's (a time below 1× is faster):\n  {:<40} {:>12} {:>12}  {:>8}\n",
            self.rounds, "figure", "baseline", "this binary", "ratio"
        );
        for (path, f) in &self.figures {
            text += &format!("  {path:<40} {:>12.4} {:>12.4}  {:>7.3}×\n", f.baseline, f.current, f.ratio);
        }
        text
    }
}
