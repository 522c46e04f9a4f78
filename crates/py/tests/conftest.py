"""Fixtures shared by the tests that run the `slither` binary.

The binary is target/release/slither; when it is missing it is built with
`cargo build --release -p slither-cli` (the tests skip, saying so, only
where cargo itself is unavailable)."""

import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def repo_root():
    return ROOT


@pytest.fixture(scope="session")
def slither_binary():
    binary = ROOT / "target" / "release" / "slither"
    if not binary.exists():
        cargo = shutil.which("cargo")
        if cargo is None:
            pytest.skip(f"{binary} is missing and cargo is not installed to build it (cargo build --release -p slither-cli)")
        subprocess.run([cargo, "build", "--release", "-p", "slither-cli"], cwd=ROOT, check=True)
    return binary
