//! The suite (SPEC §10): a case's row is its evaluation's result, with a
//! Wilson interval around the success rate, failures that add up, and a
//! path efficiency from the smoothed CoM path.

use slither_nav::suite::{self, SuiteCase, Tier};
use slither_nav::{EvalOptions, EvalWorlds, WorldFlags, evaluate, load_params, load_policy_with_source, nav_config_for};
use slither_plan::SideRange;

#[test]
fn a_case_row_is_its_evaluation_summed_up() {
    let (policy, source) = load_policy_with_source(None).unwrap();
    let base = nav_config_for(&policy).unwrap();
    let case = SuiteCase {
        tier: Tier::T2,
        name: "cell 1.4 m, 3×3",
        sides: SideRange { min: 3, max: 3 },
        flags: WorldFlags { cell_m: Some(1.4), ..WorldFlags::default() },
        episodes: 6,
        seed: 7,
        target_success: 0.8,
    };
    let report = suite::run(&base, &policy, source, std::slice::from_ref(&case), &|| {}).unwrap();
    let row = &report.rows[0];
    assert_eq!((row.episodes, row.tier, row.eval_args.as_str()), (6, Tier::T2, "--episodes 6 --sizes 3-3 --seed 7 --cell 1.4"));
    let [low, high] = row.success_ci95;
    assert!(low <= row.success_rate && row.success_rate <= high && high - low > 0.2, "{low}–{high}");
    let reached = (row.success_rate * 6.0).round() as usize;
    assert_eq!(reached + row.failures.values().sum::<usize>(), 6, "{:?}", row.failures);
    if reached > 0 {
        let e = row.median_path_efficiency.expect("reached runs have a path efficiency");
        // A CoM path shorter than the plan would mean the smoothing cut
        // corners the walls do not allow.
        assert!(e > 0.0 && e <= 1.2, "path efficiency {e}");
    }

    // The row is what `slither eval` with its arguments reports.
    let (mut cfg, world) = load_params(None, &policy, &case.flags).unwrap();
    cfg.seed_run(case.seed);
    let worlds = EvalWorlds::Mazes { min: 3, max: 3, world };
    let direct = evaluate(&cfg, &worlds, 6, 7, &policy, &|| {}, EvalOptions::default()).unwrap();
    assert_eq!((direct.success_rate, direct.median_time_per_m), (row.success_rate, row.median_time_per_m));
    assert!(report.text().contains("cell 1.4 m, 3×3"), "{}", report.text());
}

#[test]
fn the_suite_has_spec_tiers_with_the_episodes_they_need() {
    let all = suite::cases(&Tier::ALL);
    // T1's terrains need 100 episodes each to tell 0.90 from 0.97.
    let t1: Vec<&SuiteCase> = all.iter().filter(|c| c.tier == Tier::T1).collect();
    assert_eq!(t1.iter().map(|c| c.name).collect::<Vec<_>>(), ["rough:0.03", "rough:0.05", "slope:10", "patches:0.3-1.0"]);
    assert!(t1.iter().all(|c| c.episodes == 100 && c.sides == SideRange { min: 4, max: 8 }));
    let (l90, h90) = suite::wilson_interval(90, 100);
    let (l97, _) = suite::wilson_interval(97, 100);
    assert!(h90 < 0.97 && l97 > 0.90, "90/100 → {l90}–{h90}; 97/100 → {l97}");
    let t2: Vec<f64> = all.iter().filter(|c| c.tier == Tier::T2).map(|c| c.flags.cell_m.unwrap()).collect();
    assert_eq!(t2, [2.0, 1.6, 1.4]);
}

#[test]
fn without_the_comparison_to_the_true_map_an_evaluation_reports_the_same_episodes() {
    let (policy, _) = load_policy_with_source(None).unwrap();
    let flags = WorldFlags { knowledge: Some(slither_nav::Knowledge::None), ..WorldFlags::default() };
    let (cfg, world) = load_params(None, &policy, &flags).unwrap();
    let worlds = EvalWorlds::Mazes { min: 3, max: 3, world };
    let compared = evaluate(&cfg, &worlds, 3, 11, &policy, &|| {}, EvalOptions::default()).unwrap();
    let alone = evaluate(&cfg, &worlds, 3, 11, &policy, &|| {}, EvalOptions { record: None, compare_to_full: false }).unwrap();
    assert_eq!((alone.success_rate, alone.median_time_per_m), (compared.success_rate, compared.median_time_per_m));
    assert!(compared.full_success_rate.is_some() && compared.median_time_ratio_to_full.is_some());
    assert_eq!((alone.full_success_rate, alone.median_time_ratio_to_full), (None, None));
}
