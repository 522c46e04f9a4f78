#!/usr/bin/env python3
"""Measures again every committed evaluation of a policy, with the command each JSON's provenance records.

    python3 docs/remeasure.py                                  # list the shipped policy's evaluations and commands
    python3 docs/remeasure.py --run target/release/slither     # run them, rewriting the committed JSONs in place
    python3 docs/remeasure.py --run BIN --policy P --out DIR   # the same evaluations of another policy, under DIR
    python3 docs/remeasure.py --only 'docs/eval/terrain/*'     # a subset (shell-style patterns on the paths)

Which files: every JSON under docs/ whose `provenance.policy.sha256` is the shipped policy's, but the arms of
ablations that measured it as one arm (`ABLATION_ARMS`), plus the shipped policy's suite (`docs/suite/shipped.json`, `slither suite --json`). The
command is the one docs/report.py prints beside each figure (`eval_args`), so a table row and its rerun cannot
disagree. A result changes only if the binary or the policy does: this is how a change that moves the last bits of
the physics or the learner, or a new shipped policy, re-measures what the docs publish. Afterwards commit the
JSONs, then run `python3 docs/report.py`. To change the shipped policy, measure the new one with `--policy NEW
--out DIR` first (the files are found by the shipped policy's hash), then move NEW and DIR's files into place.

One evaluation at a time, in path order; a file is written only when its command succeeds (an evaluation that
fails leaves the committed file as it was and is reported at the end). Standard library only.
"""

from __future__ import annotations

import argparse
import fnmatch
import hashlib
import json
import shlex
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import report  # noqa: E402  (the generator: its command rebuilding and the policy names)

REPO = report.REPO
SUITE = "docs/suite/shipped.json"
# Arms of an ablation whose seed 1 is the shipped recipe's: they measure that policy as an arm, so they keep it
# when another policy ships.
ABLATION_ARMS = ["docs/eval/rate/*", "docs/eval/terrain/frame-*"]
# World keys that older binaries did not record, with the value they implied (SPEC §5's 3 m cells).
IMPLIED_WORLD = {"cell_m": 3.0}


def measured_files(policy_sha: str) -> list[str]:
    """Committed JSONs measured with the policy of this sha256, in path order."""
    out = []
    for f in sorted((REPO / "docs").rglob("*.json")):
        try:
            d = json.loads(f.read_text(encoding="utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError):
            continue
        p = d.get("provenance") if isinstance(d, dict) else None
        rel = str(f.relative_to(REPO))
        if any(fnmatch.fnmatch(rel, arm) for arm in ABLATION_ARMS):
            continue
        if isinstance(p, dict) and isinstance(p.get("policy"), dict) and p["policy"].get("sha256") == policy_sha:
            out.append(rel)
    return out


def commands(policy: str | None) -> list[tuple[str, list[str]]]:
    """(file, slither arguments) of every evaluation to run: the shipped policy's files, with `policy` in its place."""
    shipped = hashlib.sha256((REPO / report.SHIPPED_POLICY).read_bytes()).hexdigest()
    use = policy or report.SHIPPED_POLICY
    jobs = [(rel, shlex.split(report.eval_args(rel)) + ["--policy", use, "--json"]) for rel in measured_files(shipped)]
    jobs.append((SUITE, ["suite", "--json", "--policy", use]))
    return jobs


def same_measurement(committed: dict, fresh: dict) -> str | None:
    """What differs between a committed evaluation and its rerun beyond the policy and the binary (None: nothing)."""
    if "reports" in committed:  # a suite: the same cases with the same arguments

        def cases(d: dict) -> list | None:
            return [(r["tier"], r["case"], r["eval_args"]) for r in d["reports"][0]["rows"]] if d.get("reports") else None

        return None if cases(committed) == cases(fresh) else "set of cases"
    a, b = committed.get("provenance", {}), fresh.get("provenance", {})
    # A newer binary may record more of the world (`cell_m` since it became an option): every key the committed
    # file records must be the same, and a key it lacks must hold the value that was then implied.
    world_a, world_b = a.get("world") or {}, b.get("world") or {}
    if any(world_b.get(key) != value for key, value in world_a.items()):
        return "world"
    if any(key not in world_a and IMPLIED_WORLD.get(key, object()) != value for key, value in world_b.items()):
        return "world"
    if a.get("seed") != b.get("seed"):
        return "seed"
    return None if committed.get("episodes") == fresh.get("episodes") else "number of episodes"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--run", metavar="BINARY", help="the slither binary to run them with (default: only list them)")
    ap.add_argument("--policy", help="evaluate this policy file instead of the shipped one")
    ap.add_argument("--out", type=Path, help="write under this folder, same relative paths (default: in place)")
    ap.add_argument("--only", action="append", default=[], metavar="GLOB", help="only these paths (repeatable)")
    args = ap.parse_args(argv)
    report.DATA = REPO
    if args.policy and args.out is None:
        ap.error("--policy needs --out: the committed files are the shipped policy's")
    if args.policy:
        args.policy = str(Path(args.policy).resolve())  # the runs start in the repository
    if args.run and not Path(args.run).is_file():
        ap.error(f"--run {args.run}: no such binary (build it with `cargo build --release`)")
    try:
        jobs = commands(args.policy)
    except report.ReportError as e:
        print(f"docs/remeasure.py: {e}", file=sys.stderr)
        return 2
    if args.only:
        jobs = [(rel, a) for rel, a in jobs if any(fnmatch.fnmatch(rel, g) for g in args.only)]
    failed = []
    for rel, slither_args in jobs:
        line = f"slither {shlex.join(slither_args)} > {rel}"
        if not args.run:
            print(line)
            continue
        print(f"docs/remeasure.py: {line}", file=sys.stderr, flush=True)
        done = subprocess.run([args.run, *slither_args], capture_output=True, text=True, cwd=REPO)
        # `navigate` exits 1 when the robot does not arrive; its JSON is still the measurement.
        last = done.stdout.strip().splitlines()[-1:] or [""]
        try:
            fresh = json.loads(last[0])
        except json.JSONDecodeError:
            why = (done.stderr.strip().splitlines()[-1:] or [""])[0]
            failed.append(f"{rel}: exit {done.returncode}, no JSON: {why}")
            continue
        moved = same_measurement(report.load_json(rel), fresh)
        if moved:
            failed.append(f"{rel}: the rerun measured another {moved}; not written")
            continue
        target = (args.out or REPO) / rel
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_text(last[0] + "\n", encoding="utf-8")
    for line in failed:
        print(f"docs/remeasure.py: {line}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
