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
# RLlib (tests/test_rllib.py) with Debian's CPU torch (`apt-get install
# python3-torch`; .ci/run installs it), in a virtualenv of Debian's python3
# that sees it. That torch (1.13) is built against numpy 1.x, so pyarrow
# (< 18) and pandas (< 2.3) are the last that run on it, and Ray 2.44 the
# last that runs with them. Its RLlib asks for gymnasium 1.0 and runs on
# the 1.1 or later that slither needs (pip says so when maturin installs
# it).
if /usr/bin/python3 -c "import torch" >/dev/null 2>&1; then
  rllib_venv="$root/target/py-rllib-venv"
  rm -rf "$rllib_venv"
  /usr/bin/python3 -m venv --system-site-packages "$rllib_venv"
  "$rllib_venv/bin/pip" install -q --disable-pip-version-check "maturin>=1.5,<2" pytest "numpy<2" "pyarrow<18" "pandas<2.3" "ray[rllib,tune]==2.44.1"
  VIRTUAL_ENV="$rllib_venv" PATH="$rllib_venv/bin:$PATH" CARGO_TARGET_DIR="$root/target" maturin develop --release -q
  SLITHER_REQUIRE_RLLIB=1 "$rllib_venv/bin/python" -m pytest -q tests/test_rllib.py
else
  echo "crates/py/ci.sh: no torch for /usr/bin/python3 (apt-get install python3-torch): the RLlib test is skipped" >&2
fi
