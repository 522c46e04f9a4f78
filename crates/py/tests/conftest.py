"""Fixtures shared by the tests that run the `slither` binary.

The binary is target/release/slither; when it is missing it is built with
`cargo build --release -p slither-cli` (the tests skip, saying so, only
where cargo itself is unavailable)."""

import functools
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def repo_root():
    return ROOT


@functools.cache
def _built_binary():
    """target/release/slither, built once per pytest run if missing; None without cargo."""
    binary = ROOT / "target" / "release" / "slither"
    if not binary.exists():
        cargo = shutil.which("cargo")
        if cargo is None:
            return None
        subprocess.run([cargo, "build", "--release", "-p", "slither-cli"], cwd=ROOT, check=True)
    return binary


@pytest.fixture(scope="module")
def slither_binary():
    binary = _built_binary()
    if binary is None:
        pytest.skip("target/release/slither is missing and cargo is not installed to build it (cargo build --release -p slither-cli)")
    return binary
