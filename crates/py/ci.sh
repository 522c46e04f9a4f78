#!/usr/bin/env bash
# The Python package's tests on a clean machine: a fresh virtualenv, maturin
# and the test dependencies from PyPI, the module built in release mode,
# then pytest. Run by .ci/run; run it yourself the same way:
#   crates/py/ci.sh
set -euo pipefail
cd "$(dirname "$0")"
root="$(cd ../.. && pwd)"
venv="$root/target/py-venv"
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/pip" install -q --disable-pip-version-check "maturin>=1.5,<2" numpy "gymnasium>=1.1" pytest "mujoco>=3.2" "moviepy>=2" "rosbags>=0.10" "mcap>=1.2" "ray[tune]>=2.40"
# The workspace's target folder: the crates whose features match are reused.
VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" CARGO_TARGET_DIR="$root/target" maturin develop --release -q
# The README's examples are doctests: they run with the tests.
SLITHER_REQUIRE_MUJOCO=1 "$venv/bin/python" -m pytest -q --doctest-glob='README.md' README.md tests
