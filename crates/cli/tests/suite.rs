//! `slither suite` on the command line: tiers are parsed once, at the
//! edge, and a bad tier or policy is one line and exit 2 before any
//! episode runs.

mod common;

use common::assert_refused;

#[test]
fn an_unknown_tier_or_a_missing_policy_is_refused_before_anything_runs() {
    assert_refused(
        &["suite", "--tiers", "T0,T9"],
        "--tiers expects tiers among T0, T1, T2, T3, T4 and T5, comma-separated; \"T9\" is not a tier",
    );
    assert_refused(&["suite", "--tiers", ""], "\"\" is not a tier");
    // A valid list parses; the second policy's file is missing, so nothing runs.
    let shipped = concat!(env!("CARGO_MANIFEST_DIR"), "/../../policies/local-nav.safetensors");
    assert_refused(
        &["suite", "--tiers", "t0,T5", "--policy", shipped, "--policy", "no-such.safetensors"],
        "no-such.safetensors: No such file",
    );
}
