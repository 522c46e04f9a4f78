"""slither.suite reaches the same library as `slither suite`: tiers are
checked before anything runs, and a bad one names the allowed ones."""

import pytest

import slither


def test_an_unknown_tier_is_refused_naming_the_tiers():
    with pytest.raises(ValueError, match=r'tiers among T0, T1, T2, T3, T4 and T5, comma-separated; "T7" is not a tier'):
        slither.suite(tiers=["T0", "T7"])


def test_a_missing_policy_file_is_refused_before_any_episode():
    with pytest.raises(ValueError, match="no-such.safetensors"):
        slither.suite(policies=[None, "no-such.safetensors"], tiers="T0")
