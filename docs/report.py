#!/usr/bin/env python3
"""Writes the results tables of README.md and docs/BENCHMARKS.md from the committed data.

    python3 docs/report.py            # rewrite every generated block in place
    python3 docs/report.py --check    # exit 1 and print a unified diff if a block is stale

A generated block sits between `<!-- report:begin NAME -->` and
`<!-- report:end NAME -->`; everything outside the markers is hand-written and
left alone. Every number inside a block is computed from a committed file:
the evaluation JSONs under docs/eval/, the metrics and configs under
docs/learning/ and policies/, the comparison files under docs/compare/. Each
row names the command that measured it (rebuilt from the JSON's `provenance`
where there is one), the date (`git log` of the data file), the commit (the
measuring binary's, `provenance.git_commit`, where the JSON records it, else
the commit that last added or changed the file) and the machine (as the data
records it, else from MACHINES below).

Deterministic: fixed rounding (half up), no clock, no network. Needs `git`
and the full history (a shallow clone gives wrong dates), and every data file
committed: commit new data first, then run this and commit the rewritten
docs (an uncommitted data file is an error). Standard library only, Python
>= 3.11 (tomllib). `--root DIR` checks or rewrites DIR/README.md and
DIR/docs/BENCHMARKS.md instead of the repository's (the data are always read
from the repository this script lives in, or `--data DIR`).

Exit status: 0 up to date (or rewritten), 1 a block differs (--check) or is
missing, 2 an error (missing data, no git history).
"""

from __future__ import annotations

import argparse
import csv
import difflib
import fnmatch
import functools
import hashlib
import json
import math
import re
import statistics
import subprocess
import sys
import tomllib
from decimal import ROUND_HALF_UP, Decimal
from pathlib import Path

REPO = Path(__file__).resolve().parent.parent
DATA = REPO  # set by main(): where the committed data are read


class ReportError(Exception):
    """Missing or inconsistent data: nothing is written."""


# Machines of the data files that do not record their own, as
# docs/BENCHMARKS.md named them when its tables were written by hand (first
# match wins). All of them are 2-core x86_64 VMs.
MACHINES = [
    ("docs/eval/gait12-*", "Intel Xeon"),
    ("docs/eval/*", "AMD EPYC"),  # rl-*.json and docs/eval/terrain/*
    ("docs/learning/rlpd-*", "AMD EPYC"),
    ("docs/learning/rate-*", "AMD EPYC"),
    ("docs/compare/*", "AMD EPYC"),
    ("docs/suite/*", "AMD EPYC"),
    ("docs/learning/ddpg-paper-nets/*", "2 cores shared with evaluations and builds, CPU not recorded"),
    ("docs/learning/ddpg-paper-nets-4h/*", "AMD EPYC, at low priority beside evaluations, builds and other runs"),
    ("docs/learning/ddpg-paper-lillicrap/*", "AMD EPYC, 2 cores shared with other runs at low priority"),
    ("docs/learning/ddpg-paper-lillicrap-seed*", "AMD EPYC, at low priority beside evaluations and builds"),
    ("*", "CPU not recorded"),
]

# Control periods of the two agents of `slither compare` (definitions, not
# measurements; docs/SPEC.md §4.1 and §4.10): a CPG decision holds for 2 s
# (checked against the committed config's `decision_s`), a joint-space action
# for 20 ms (`JointSpaceEnv`).
CPG_DECISION_S = Decimal("2.0")
JOINT_SPACE_STEP_S = Decimal("0.02")

# The shipped recipe's three seeds: the decision-rate ablation's 5 Hz runs,
# each alone on its machine; seed 1's run is the one the shipped policy came
# from (rerun by `train --config policies/local-nav.toml`: equal in every value
# but wall time).
SHIPPED_RUNS = [f"docs/learning/rate-5hz-seed{s}" for s in (1, 2, 3)]
# The recipe shipped until 2026-12-24, deciding at 0.5 Hz, and its policy.
PREVIOUS_POLICY = "policies/local-nav-0.5hz.safetensors"

SHIPPED_POLICY = "policies/local-nav.safetensors"
BASELINE_POLICY = "policies/dagger-discrete.safetensors"
MINUS = "\u2212"


# ---------------------------------------------------------------- numbers


def dec(x) -> Decimal:
    """A Decimal of a float, int, str or Decimal (floats by their shortest repr)."""
    if isinstance(x, Decimal):
        return x
    if isinstance(x, float):
        return Decimal(repr(x))
    return Decimal(str(x))


def fixed(x, places: int) -> str:
    """x rounded half up to `places` decimals; integers get thousands commas."""
    q = dec(x).quantize(Decimal(1).scaleb(-places), rounding=ROUND_HALF_UP)
    if places == 0:
        s = f"{int(q):,}"
    else:
        s = format(q, "f")
    return s.replace("-", MINUS)


def sig(x, digits: int = 3) -> str:
    """x to `digits` significant figures (half up), trailing zeros kept: 4.90, 11.8."""
    d = dec(x)
    if d == 0:
        return "0"
    r = d.quantize(Decimal(1).scaleb(d.adjusted() - digits + 1), rounding=ROUND_HALF_UP)
    if r.adjusted() != d.adjusted():  # 9.996 -> 10.0
        r = d.quantize(Decimal(1).scaleb(r.adjusted() - digits + 1), rounding=ROUND_HALF_UP)
    if r.adjusted() >= digits - 1:
        return f"{int(r):,}".replace("-", MINUS)
    return format(r, "f").replace("-", MINUS)


def signed(x, places: int) -> str:
    s = fixed(x, places)
    return s if s.startswith(MINUS) else "+" + s


def rate(x) -> str:
    """A success rate: two decimals."""
    return fixed(x, 2)


def minutes(seconds) -> str:
    return fixed(dec(seconds) / 60, 1)


def span(values, fmt) -> str:
    """'a–b' of the formatted min and max, or 'a' when they agree."""
    lo, hi = fmt(min(values)), fmt(max(values))
    return lo if lo == hi else f"{lo}–{hi}"


def ordinal(n: int) -> str:
    return f"{n}{'th' if 10 <= n % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(n % 10, 'th')}"


# ---------------------------------------------------------------- data files


def path(rel: str) -> Path:
    p = DATA / rel
    if not p.is_file():
        raise ReportError(f"missing data file: {rel}")
    return p


@functools.cache
def load_json(rel: str):
    return json.loads(path(rel).read_text(encoding="utf-8"))


@functools.cache
def load_toml(rel: str) -> dict:
    return tomllib.loads(path(rel).read_text(encoding="utf-8"))


@functools.cache
def load_csv(rel: str) -> tuple:
    with path(rel).open(newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ReportError(f"no rows in {rel}")
    return tuple(rows)


def git(*args: str) -> str:
    try:
        out = subprocess.run(["git", "-C", str(DATA), *args], capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError) as e:
        raise ReportError(f"git {' '.join(args)} failed: {e}") from e
    return out.stdout


@functools.cache
def check_history() -> None:
    if git("rev-parse", "--is-shallow-repository").strip() == "true":
        raise ReportError("a shallow clone: dates and commits need the full history (git fetch --unshallow)")


@functools.cache
def uncommitted() -> frozenset[str]:
    """Paths with changes not yet committed (staged, unstaged or untracked)."""
    fields = iter(git("status", "--porcelain", "--untracked-files=all", "-z").split("\0"))
    paths = set()
    for entry in fields:
        if len(entry) > 3:
            paths.add(entry[3:])
            if entry[0] in "RC":  # a rename or copy: its source path follows
                paths.add(next(fields, ""))
    return frozenset(paths)


@functools.cache
def file_commit(rel: str) -> tuple[str, str]:
    """(date, commit) of the last commit that added or changed the file's content (renames followed)."""
    check_history()
    path(rel)
    if rel in uncommitted():
        raise ReportError(f"{rel} has uncommitted changes: commit the data first, then run docs/report.py")
    out = git("log", "--follow", "--diff-filter=AM", "-1", "--format=%ad %H", "--date=short", "--", rel).split()
    if len(out) != 2:
        raise ReportError(f"{rel} is not committed: commit the data first, then run docs/report.py")
    return out[0], out[1][:7]


def provenance(rel: str) -> dict | None:
    d = load_json(rel) if rel.endswith(".json") else None
    if isinstance(d, dict) and "reports" in d:  # `slither suite --json`: the binary of its first report
        return {"git_commit": d["reports"][0]["git_commit"]}
    return d.get("provenance") if isinstance(d, dict) else None


def machine(rel: str, recorded: str | None = None) -> str:
    if recorded:
        return recorded
    for pattern, name in MACHINES:
        if fnmatch.fnmatch(rel, pattern):
            return name
    raise AssertionError("MACHINES ends with '*'")


def measured(rel: str, recorded_machine: str | None = None) -> str:
    """'date · commit · machine' of one data file."""
    date, commit = file_commit(rel)
    p = provenance(rel)
    if p and p.get("git_commit"):
        commit = p["git_commit"][:7]
    m = recorded_machine or (p or {}).get("machine")
    return f"{date} · {commit} · {machine(rel, m)}"


def measured_many(items: list[tuple[str, str]], recorded: dict | None = None) -> str:
    """'label date · commit · machine; …' for (label, file) pairs, equal sources merged."""
    recorded = recorded or {}
    groups: dict[str, list[str]] = {}
    for label, rel in items:
        groups.setdefault(measured(rel, recorded.get(rel)), []).append(label)
    if len(groups) == 1:
        return next(iter(groups))
    return "; ".join(f"{', '.join(dict.fromkeys(labels))}: {src}" for src, labels in groups.items())


# ---------------------------------------------------------------- policies and commands


@functools.cache
def policy_names() -> dict[str, str]:
    """sha256 -> how to name the file: the committed policies, and earlier shipped ones."""
    names: dict[str, str] = {}
    for h in git("log", "--format=%H", "--", SHIPPED_POLICY).split():
        blob = subprocess.run(["git", "-C", str(DATA), "show", f"{h}:{SHIPPED_POLICY}"], capture_output=True)
        if blob.returncode == 0:
            names.setdefault(hashlib.sha256(blob.stdout).hexdigest(), f"{SHIPPED_POLICY} of {h[:7]}")
    for rel in (SHIPPED_POLICY, BASELINE_POLICY, PREVIOUS_POLICY):
        names[hashlib.sha256(path(rel).read_bytes()).hexdigest()] = rel
    return names


def with_policy(args: str, rel: str) -> str:
    """A command cell: `args --policy FILE` for the policy the JSON names by sha256 where that
    file is committed today, else `args` and a note on the policy."""
    p = provenance(rel)
    name = policy_names().get(p["policy"]["sha256"]) if p else None
    if name is None:
        return f"`{args}` (its policy file is not committed)"
    if " of " in name:
        file, commit = name.split(" of ")
        return f"`{args}` with the `{file}` of {commit}"
    return f"`{args} --policy {name}`"


def terrain_of(p: dict) -> str:
    return p.get("params", {}).get("local", {}).get("sim", {}).get("terrain") or "flat"


def same_terrain(a: str, b: str) -> bool:
    """Whether two terrain specs name the same ground (`patches:0.3-1.0` is `patches:0.3-1`)."""
    def canonical(t: str) -> str:
        return re.sub(r"\d+(\.\d+)?", lambda m: format(Decimal(m.group()).normalize(), "f"), t)
    return canonical(a) == canonical(b)


def eval_args(rel: str) -> str:
    """The `slither` command line (without `--json` and `--policy`) rebuilt from a JSON's provenance."""
    d = load_json(rel)
    p = provenance(rel)
    if p is None:
        raise ReportError(f"{rel} has no provenance: pass its command explicitly")
    w = p["world"]
    kind = w["kind"]
    cell = "" if float(w.get("cell_m", 3.0)) == 3.0 else f" --cell {w['cell_m']}"
    if kind == "maze":  # `navigate`
        return f"navigate --maze {w['width']}x{w['height']}{cell} --seed {p['seed']}" + terrain_arg(p)
    args = ["eval"]
    if kind == "local":
        args.append("--local")
    args.append(f"--episodes {d['episodes']}")
    if kind == "mazes":
        a, b = w["sides"]
        args.append(f"--size {a}x{a}" if a == b else f"--sizes {a}-{b}")
        if cell:
            args.append(cell.strip())
    elif kind == "map":
        args.append(f"--map {w['path']}")
    elif kind != "local":
        raise ReportError(f"{rel}: unknown world kind {kind!r}")
    args.append(f"--seed {p['seed']}")
    if d.get("knowledge", "full") != "full":
        args.append(f"--knowledge {d['knowledge']}")
    if w.get("clutter_per_100m2"):
        args.append(f"--clutter {number(w['clutter_per_100m2'])}")
    realism = realism_spec(p)
    if realism:
        args.append(f"--realism {realism}")
    guidance = p["params"].get("guidance", "waypoints")
    if guidance != "waypoints":
        params = GUIDANCE_PARAMS.get(guidance)
        if params is None or load_toml(params).get("guidance") != guidance:
            raise ReportError(f"{rel}: no committed params file sets guidance = {guidance!r}")
        args.append(f"--params {params}")
    return " ".join(args) + terrain_arg(p)


# The committed params file of each non-default guidance.
GUIDANCE_PARAMS = {"goal_only": "configs/goal-only.toml"}


REALISM_KEYS = [("imu_noise", "imu_noise_mps2"), ("imu_bias", "imu_bias_mps2"), ("attitude_noise", "attitude_noise_rad"),
                ("position_noise", "position_noise_m"), ("latency_ms", "latency_ms")]
REALISTIC = {"imu_noise_mps2": 0.05, "imu_bias_mps2": 0.05, "attitude_noise_rad": 0.02, "position_noise_m": 0.05, "latency_ms": 50.0}


def number(v) -> str:
    """A number as the command line takes it: 4.0 → 4."""
    return str(int(v)) if float(v) == int(float(v)) else str(v)


def realism_spec(p: dict) -> str:
    """The `--realism` value a run's provenance records ("" for ideal sensing)."""
    r = p.get("params", {}).get("local", {}).get("realism")
    if not r:
        return ""
    if {k: float(r.get(k, 0.0)) for k in REALISTIC} == REALISTIC:
        return "realistic"
    return ",".join(f"{key}={number(r[field])}" for key, field in REALISM_KEYS if r.get(field))


def terrain_arg(p: dict) -> str:
    t = terrain_of(p)
    return "" if t == "flat" else f" --terrain {t}"


def same_episodes(rl: str, baseline: str) -> str:
    """The command of a baseline JSON without provenance: its shipped counterpart's (same episodes)."""
    a, b = load_json(rl), load_json(baseline)
    if a["episodes"] != b["episodes"]:
        raise ReportError(f"{rl} and {baseline} do not have the same episodes")
    return eval_args(rl)


# ---------------------------------------------------------------- learning curves


def metrics(rel: str) -> list[dict]:
    """metrics.csv rows with numbers as Decimals."""
    return [{k: dec(v) for k, v in row.items()} for row in load_csv(rel)]


def first_at(rows: list[dict], threshold) -> dict | None:
    t = dec(threshold)
    return next((r for r in rows if r["success_rate"] >= t), None)


def best_after(rows: list[dict], prior: int) -> dict:
    """The best evaluation after `prior` decisions: highest success, ties to the fastest median."""
    later = [r for r in rows if r["env_steps"] > prior]
    return min(later, key=lambda r: (-r["success_rate"], r["median_time_s"], r["env_steps"]))


def prior_decisions(config_rel: str) -> int:
    return int(load_toml(config_rel).get("prior", {}).get("decisions", 0))


def decisions(x) -> str:
    return fixed(x, 0)


# ---------------------------------------------------------------- markdown


def table(header: list[str], rows: list[list[str]]) -> list[str]:
    for row in rows:
        if len(row) != len(header):
            raise AssertionError(f"row of {len(row)} cells under {len(header)} columns: {row}")
        for cell in row:
            if "|" in cell.replace("\\|", ""):
                raise AssertionError(f"unescaped | in {cell!r}")
    out = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    out += ["| " + " | ".join(row) + " |" for row in rows]
    return out


def code(s: str) -> str:
    return f"`{s}`"


# ---------------------------------------------------------------- the navigation evaluations

NAV = [  # (name, shipped JSON, 12-gait JSON)
    ("local", "docs/eval/rl-local300.json", "docs/eval/gait12-local300.json"),
    ("m4-8", "docs/eval/rl-m4-8.json", "docs/eval/gait12-m4-8.json"),
    ("m12-20", "docs/eval/rl-m12-20.json", "docs/eval/gait12-m12-20.json"),
    ("m50", "docs/eval/rl-m50.json", "docs/eval/gait12-m50.json"),
    ("warehouse", "docs/eval/rl-warehouse.json", "docs/eval/gait12-warehouse.json"),
    ("office", "docs/eval/rl-office.json", "docs/eval/gait12-office.json"),
]
NAVIGATE = ("docs/eval/rl-navigate-100x100.json", "docs/eval/gait12-navigate-100x100.json")


def cell_m() -> Decimal:
    """Maze cell side, as the 100×100 navigate run records it (eval mazes use the same default)."""
    return dec(provenance(NAVIGATE[0])["world"]["cell_m"])


def maze_span(rel: str) -> str:
    a, b = provenance(rel)["world"]["sides"]
    if a == b:
        return f"{a}×{a}"
    return f"{a}×{a}–{b}×{b}"


def maze_metres(rel: str) -> str:
    a, b = provenance(rel)["world"]["sides"]
    lo, hi = fixed(a * cell_m(), 0), fixed(b * cell_m(), 0)
    return f"{lo} m" if lo == hi else f"{lo}–{hi} m"


def nav_result(rel: str, bold: bool = False) -> str:
    d = load_json(rel)
    if "median_time_per_m" in d:
        s = f"{rate(d['success_rate'])}, {sig(d['median_time_per_m'])} s/m"
    else:
        s = f"{rate(d['success_rate'])}, median {sig(d['median_time_s'])} s"
    return f"**{s}**" if bold else s


def failures(rel: str, reason: str) -> int:
    return sum(1 for f in load_json(rel).get("failures", []) if f["reason"] == reason)


def per_metre_gain(rl: str, gait: str) -> Decimal:
    """Per cent less time per metre of plan (navigate: same plan, so simulated time)."""
    a, b = load_json(rl), load_json(gait)
    key = "median_time_per_m" if "median_time_per_m" in a else "sim_time_s"
    return (1 - dec(a[key]) / dec(b[key])) * 100


# ---------------------------------------------------------------- terrain

TERRAINS = ["flat", "rough:0.03", "rough:0.05", "slope:10", "patches:0.3-1.0"]
TERRAIN_DIR = "docs/eval/terrain"


def terrain_file(name: str, terrain: str) -> str:
    return f"{TERRAIN_DIR}/{name}-{terrain.replace(':', '_')}.json"


def terrain_cell(rel: str, bold: bool) -> str:
    d = load_json(rel)
    s = f"{rate(d['success_rate'])} ({sig(d['median_time_per_m'])})"
    return f"**{s}**" if bold else s


def gait_key(g: tuple) -> str:
    return ",".join(str(x) for x in g)


def gait_label(g: tuple) -> str:
    return "(" + ", ".join(str(x) for x in g) + ")"


SPEC_GAIT = (1.0, 0.5, 1.0, 1.0)  # SPEC §4's teacher shape (R_yaw, R_pitch, θ_yaw, θ_pitch)


def shipped_gaits() -> list[tuple]:
    """The shipped teacher's gait shapes, from the shipped policy's header."""
    config = load_json("policies/local-nav.json")["extra"]["config"]
    gaits = config["teacher"]["gaits"] if "teacher" in config else config["teacher_gaits"]
    return [tuple(float(x) for x in g) for g in gaits]


# ---------------------------------------------------------------- README


def block_readme_results() -> list[str]:
    version = load_toml("Cargo.toml")["workspace"]["package"]["version"]
    rl_local, g_local = NAV[0][1], NAV[0][2]
    used: list[str] = []

    rows = []

    def pair_row(what: str, result: str, rl: str, gait: str) -> None:
        """A row measured alike on the shipped actor and the 12-gait baseline."""
        rows.append([what, result, code(eval_args(rl)), measured_many([("shipped", rl), ("12-gait", gait)])])
        used.extend([rl, gait])

    # local navigation
    p = provenance(rl_local)
    d, g = load_json(rl_local), load_json(g_local)
    pair_row(
        f"local navigation ({p['world']['task']}; {d['episodes']} fresh goals)",
        f"{rate(d['success_rate'])} (median {sig(d['median_time_s'])} s); "
        f"12-gait {rate(g['success_rate'])} (median {sig(g['median_time_s'])} s)",
        rl_local, g_local,
    )

    # training cost
    seeds = SHIPPED_RUNS
    firsts, after, whole, seed_nums = [], [], [], []
    for folder in seeds:
        rows_ = metrics(f"{folder}/metrics.csv")
        seed_nums.append(int(load_toml(f"{folder}/config.toml")["seed"]))
        f = first_at(rows_, "0.95")
        if f is None:
            raise ReportError(f"{folder}: no evaluation at >= 0.95")
        firsts.append(f)
        prior = prior_decisions(f"{folder}/config.toml")
        after += [r["success_rate"] for r in rows_ if r["env_steps"] > prior]
        whole.append(rows_[-1])
        used.append(f"{folder}/metrics.csv")
    at = {decisions(f["env_steps"]) for f in firsts}
    at_text = f"after {at.pop()} decisions in all three" if len(at) == 1 else \
        "after " + " / ".join(decisions(f["env_steps"]) for f in firsts) + " decisions"
    labels = {decisions(f["labels"]) for f in firsts}
    rows.append([
        f"training cost ({len(seeds)} seeds, each alone on its machine)",
        f"local success ≥ 0.95 {at_text} ({span([f['success_rate'] for f in firsts], rate)}; "
        f"{span([f['wall_s'] for f in firsts], minutes)} min, {' / '.join(sorted(labels))} of them teacher-labelled); "
        f"the whole run, {decisions(whole[0]['env_steps'])} decisions, {span([r['wall_s'] for r in whole], minutes)} min; "
        f"RL holds {span(after, rate)}",
        code("train --config policies/local-nav.toml --seed S") + f", S = {', '.join(map(str, seed_nums))}",
        measured_many([(f"seed {s}", f"{folder}/metrics.csv") for s, folder in zip(seed_nums, seeds)],
                      {f"{seeds[0]}/metrics.csv": shipped_machine(seeds[0])}),
    ])

    # mazes, the 100×100 maze, the maps
    for name, rl, gait in NAV[1:4]:
        d = load_json(rl)
        what = f"mazes {maze_span(rl)} ({maze_metres(rl)}; {d['episodes']} episodes)"
        if name == "m4-8":
            what = "zero-shot " + what
        pair_row(what, f"{nav_result(rl)}; 12-gait {nav_result(gait)}", rl, gait)
    rl, gait = NAVIGATE
    a, b = load_json(rl), load_json(gait)
    w = provenance(rl)["world"]
    pair_row(
        f"`navigate --maze {w['width']}x{w['height']}` ({fixed(a['path_length_m'], 0)} m of plan)",
        f"{navigate_outcome(a)} ({fixed(a['wall_time_s'], 0)} s wall); 12-gait {navigate_outcome(b, short=True)}; "
        f"A* {fixed(dec(a['plan_ms']) / 1000, 1)} s on this machine",
        rl, gait,
    )
    for name, rl, gait in NAV[4:]:
        d = load_json(rl)
        world = provenance(rl)["world"]["path"]
        if name == "warehouse":
            w_m, h_m = warehouse_size()
            what = f"`{world}` ({w_m} m × {h_m} m, two unreachable offices; {d['episodes']} random pairs)"
            extra = ", no `unreachable`" if failures(rl, "unreachable") == 0 else \
                f", {failures(rl, 'unreachable')} `unreachable`"
        else:
            what = f"`{world}` ({d['episodes']} random pairs)"
            extra = ""
        pair_row(what, f"{nav_result(rl)}{extra}; 12-gait {nav_result(gait)}", rl, gait)

    # the RL actor against the 12 gaits
    pairs = [(rl, gait) for _, rl, gait in NAV[1:]] + [NAVIGATE]
    gains = [per_metre_gain(rl, gait) for rl, gait in pairs]
    worse = [rl for rl, gait in pairs if success_of(rl) < success_of(gait)]
    success = "as often successful or more" if not worse else f"less successful on {len(worse)} worlds"
    rows.append([
        "RL actor vs the 12 fixed gaits",
        f"{success}, and {span(gains, lambda x: fixed(x, 0))} % faster per metre on every maze and map above",
        "the rows above",
        "the rows above",
    ])

    # plain RL
    td3, ddpg, paper = (f"docs/learning/{r}" for r in ("td3-1-update", "ddpg", "ddpg-paper-nets-4h"))
    t = metrics(f"{td3}/metrics.csv")
    t90 = first_at(t, "0.9")
    dd, pp = metrics(f"{ddpg}/metrics.csv"), metrics(f"{paper}/metrics.csv")
    rows.append([
        "plain RL, no teacher",
        f"TD3 (`configs/td3.toml`) {rate(t90['success_rate'])} local success after {decisions(t90['env_steps'])} "
        f"decisions ({minutes(t90['wall_s'])} min), its first ≥ 0.9; "
        f"DDPG (`configs/ddpg.toml`) at best {rate(max(r['success_rate'] for r in dd))} in "
        f"{decisions(dd[-1]['env_steps'])} decisions; the paper's DDPG networks (`configs/ddpg-paper-nets.toml`) at best "
        f"{rate(max(r['success_rate'] for r in pp))} in {decisions(pp[-1]['env_steps'])} decisions "
        f"({minutes(pp[-1]['wall_s'])} min) — [methods figure](docs/learning/methods.png)",
        "`train --config docs/learning/{td3-1-update,ddpg,ddpg-paper-nets-4h}/config.toml`",
        measured_many([("TD3", f"{td3}/metrics.csv"), ("DDPG", f"{ddpg}/metrics.csv"),
                       ("paper DDPG", f"{paper}/metrics.csv")]),
    ])
    used += [f"{td3}/metrics.csv", f"{ddpg}/metrics.csv", f"{paper}/metrics.csv"]

    # RL-CPG vs joint space
    c = compare("docs/compare")
    rows.append([
        "RL over CPG parameters vs RL in joint space (paper Fig. 22)",
        f"TD3 both, {fixed(c['budget'], 0)} min each: RL-CPG ≥ 0.9 in {minutes(c['cpg']['time_to_90'])} min, final "
        f"{rate(c['cpg']['final_success'])}; joint space never above {rate(c['joint_max'])} (random level)"
        " — [figure](docs/compare/compare.png)",
        code(c["command"]),
        measured("docs/compare/compare.json"),
    ])
    s = compare("docs/compare/shipped")
    rows.append([
        "the same with the default recipe of its binary for the CPG agent (0.5 Hz)",
        f"{fixed(s['budget'], 0)} min each: RL-CPG {rate(s['cpg_rows'][0]['success_rate'])} at its first evaluation "
        f"({minutes(s['cpg_rows'][0]['wall_s'])} min), {span([r['success_rate'] for r in s['cpg_rows']], rate)} "
        f"throughout; joint-space TD3 never above {rate(s['joint_max'])}"
        " — [figure](docs/compare/shipped/compare.png)",
        code(s["command"]) + (" by that binary" if s["then"] else ""),
        measured("docs/compare/shipped/compare.json"),
    ])
    used += ["docs/compare/compare.json", "docs/compare/shipped/compare.json"]

    # terrain
    tr, tr_used = readme_terrain()
    rows.append(tr)
    used += tr_used

    # without the map
    kn, kn_used = readme_knowledge()
    rows.append(kn)
    used += kn_used

    # over walls, in every maze and map run above
    worlds = [r for r in used if r.endswith(".json") and "wall_height_m" in load_json(r)]
    heights = {fixed(load_json(r)["wall_height_m"], 1) for r in worlds}
    if len(heights) != 1:
        raise ReportError(f"wall heights differ: {sorted(heights)}")
    over: dict[str, list[str]] = {}
    for rel in worlds:
        d = load_json(rel)
        n = d.get("runs_over_walls", 0) + (1 if d.get("reason") == "over_wall" else 0)
        if n:
            over.setdefault(policy_group(rel), []).append((n, rel))
    clean = [g for g in ("shipped actor", "12-gait baseline") if g not in over]
    if not over:
        over_text = "none did"
    else:
        parts = []
        for g, found in over.items():
            n = sum(k for k, _ in found)
            files = ", ".join(code(rel) for _, rel in found)
            parts.append(f"{n} of the {g}'s did ({files})")
        over_text = "; ".join(parts)
        if clean:
            owners = " or the ".join(g + "'s" for g in clean)
            over_text = f"none of the {owners} did, " + over_text

    date = max(file_commit(r)[0] for r in used)
    nav_commits = sorted({provenance(rl)["git_commit"][:7] for _, rl, _ in NAV})
    lines = [
        f"Measured on v{version} ({date}): the shipped actor's navigation rows by the binary of commit "
        f"{', '.join(nav_commits)} with the policy committed in {file_commit(SHIPPED_POLICY)[1]}, the 12-gait "
        f"baseline's from the JSON committed in {', '.join(sorted({file_commit(g)[1] for _, _, g in NAV}))} on the same "
        "episodes; each row names its date, commit and machine (details in docs/BENCHMARKS.md).",
        "",
    ]
    lines += table(["what (shipped RL actor; 12-gait baseline)", "measured", "command (`slither …`)",
                    "date · commit · machine"], rows)
    lines += [
        "",
        f"Every maze and map run has walls {heights.pop()} m high, and one in which the body gets on top of a "
        f"wall fails (`over_wall`): {over_text}.",
    ]
    return lines


def success_of(rel: str) -> Decimal:
    d = load_json(rel)
    return dec(d["success_rate"]) if "success_rate" in d else dec(1 if d["reached"] else 0)


def policy_group(rel: str) -> str:
    """Whose run an evaluation JSON is, for people."""
    name = Path(rel).name
    if name.startswith("rl-") or name.startswith("shipped-") or name.startswith("knowledge-"):
        return "shipped actor"
    if name.startswith("gait12-"):
        return "12-gait baseline"
    if name.startswith("flat-trained-"):
        return "previous actor"
    if name.startswith("flat-fast-"):
        return "flat-ground recipe"
    return f"`{Path(rel).stem}`"


def without_wall_time(rows: tuple) -> list[dict]:
    return [{k: v for k, v in r.items() if k != "wall_s"} for r in rows]


def is_shipped_run(folder: str) -> bool:
    """Whether `folder` holds the training run the shipped policy came from: the same seed and every
    evaluation equal but its wall time (the shipped file may come from a rerun of the same config)."""
    header = load_json("policies/local-nav.json")["extra"]
    return without_wall_time(load_csv(f"{folder}/metrics.csv")) == without_wall_time(load_csv("policies/local-nav-metrics.csv")) \
        and int(load_toml(f"{folder}/config.toml")["seed"]) == int(header["seed"])


def shipped_machine(folder: str) -> str | None:
    """The machine the shipped policy's header records, if `folder` is the run it came from."""
    return load_json("policies/local-nav.json")["extra"].get("machine") if is_shipped_run(folder) else None


def navigate_outcome(d: dict, short: bool = False) -> str:
    if not d["reached"]:
        return f"not reached (`{d['reason']}`)"
    t = fixed(d["sim_time_s"], 0)
    return f"{t} s" if short else f"reached in {t} s simulated"


def warehouse_size() -> tuple[str, str]:
    """The building's size as maps/make_warehouse.py (which wrote the map) sets it."""
    text = path("maps/make_warehouse.py").read_text(encoding="utf-8")
    m = re.search(r"^W_M, H_M = ([0-9.]+), ([0-9.]+)", text, re.M)
    if not m:
        raise ReportError("maps/make_warehouse.py: no `W_M, H_M = …` line")
    return sig(dec(m.group(1)), 2), sig(dec(m.group(2)), 2)


def compare(folder: str) -> dict:
    j = load_json(f"{folder}/compare.json")
    rows = [{k: (v if k == "agent" else dec(v)) for k, v in r.items()} for r in load_csv(f"{folder}/compare.csv")]
    agents = {a["agent"]: a for a in j["agents"]}
    cpg_rows = [r for r in rows if r["agent"] == "rl-cpg"]
    joint_rows = [r for r in rows if r["agent"] == "joint-space"]
    shipped = str(j.get("cpg_agent", "td3")).startswith("shipped")
    args = [f"compare --budget-minutes {fixed(j['budget_minutes'], 0)}"]
    if int(j["n_step"]) != 1:
        args.append(f"--n-step {j['n_step']}")
    args.append(f"--evaluations {len(joint_rows)}")
    args.append(f"--cpg-agent {'shipped' if shipped else 'td3'}")
    if int(j["seed"]) != 1:
        args.append(f"--seed {j['seed']}")
    args.append(f"--out {folder}")
    return {
        "json": j, "rows": rows, "cpg_rows": cpg_rows, "joint_rows": joint_rows,
        "cpg": agents["rl-cpg"], "joint": agents["joint-space"], "shipped": shipped,
        "budget": dec(j["budget_minutes"]), "joint_max": max(r["success_rate"] for r in joint_rows),
        "command": " ".join(args),
        # A shipped-recipe run trains the default recipe of its binary, which decided at 0.5 Hz until 2026-12-24.
        "then": shipped and dec(load_toml(f"{folder}/rl-cpg-train/config.toml")["env"]["decision_s"]) == CPG_DECISION_S,
    }


def readme_terrain() -> tuple[list[str], list[str]]:
    shipped = {t: terrain_file("shipped", t) for t in TERRAINS}
    used = list(shipped.values())
    flat = load_json(shipped["flat"])
    hard = ["rough:0.05", "slope:10"]
    parts = [f"flat {rate(flat['success_rate'])} ({sig(flat['median_time_per_m'])} s/m)"]
    parts += [f"`{t}` {rate(load_json(shipped[t])['success_rate'])}" for t in TERRAINS[1:] if t not in hard]
    parts += [f"`{t}` {rate(load_json(shipped[t])['success_rate'])}" for t in hard]
    failed = []
    for t in hard:
        reasons = sorted({f["reason"] for f in load_json(shipped[t]).get("failures", [])})
        failed += [f"`{t}` {', '.join(f'{failures(shipped[t], r)} `{r}`' for r in reasons)}"] if reasons else []
    limit_text = f" ({'; '.join(failed)})" if failed else ""
    prev = [terrain_file("flat-trained", t) for t in hard]
    base = [terrain_file("gait12", t) for t in hard]
    fast = [terrain_file("flat-fast", t) for t in hard]
    # The randomisation's cost, measured at 0.5 Hz: the same recipe with and without it.
    half = [terrain_file("local-nav-0.5hz", t) for t in hard]
    half_flat = load_json(terrain_file("local-nav-0.5hz", "flat"))
    used += prev + base + fast + half + [terrain_file("flat-fast", "flat"), terrain_file("local-nav-0.5hz", "flat")]
    slash = lambda files: " / ".join(rate(load_json(f)["success_rate"]) for f in files)  # noqa: E731
    sweep = load_json(f"{TERRAIN_DIR}/gait_sweep.json")
    rough = sweep["speed_mps"]["rough:0.05"]
    gain = max(dec(rough[gait_key(g)]) / dec(rough[gait_key(SPEC_GAIT)]) for g in shipped_gaits())
    slopes = load_json(f"{TERRAIN_DIR}/slopes.json")
    climbs = all(slopes[f"teacher {gait_key(g)}"]["10 up"][2] > 0 for g in shipped_gaits())
    ff = load_json(terrain_file("flat-fast", "flat"))
    faster = (1 - dec(ff["median_time_per_m"]) / dec(half_flat["median_time_per_m"])) * 100
    used += [f"{TERRAIN_DIR}/gait_sweep.json", f"{TERRAIN_DIR}/slopes.json"]
    episodes = {load_json(f)["episodes"] for f in shipped.values()}
    sides = maze_span(shipped["flat"])
    text = (
        ", ".join(parts) + limit_text +
        f"; the previous actor (SPEC §4's teacher shape, trained on flat ground) {slash(prev)} and the 12-gait "
        f"{slash(base)} on the last two. What made the difference: teacher gaits with the pitch lag half the yaw "
        f"lag, up to {fixed(gain, 1)}× faster on rough ground{' and able to climb 10°' if climbs else ''}. At 0.5 Hz "
        f"the recipe trained on flat ground did as well there ({slash(fast)}; randomised {slash(half)}) and was "
        f"{fixed(faster, 0)} % faster on flat, so the randomisation costs on flat ground and bought nothing "
        f"measurable in {episodes.pop()} episodes — [terrain](docs/BENCHMARKS.md)"
    )
    return [
        f"terrain (mazes {sides}, {load_json(shipped['flat'])['episodes']} episodes each; the shipped policy, "
        "trained with domain randomisation)",
        text,
        code(eval_args(shipped["rough:0.05"]).replace("rough:0.05", "T")),
        measured_many([("shipped", shipped["flat"]), ("previous actor", prev[0]), ("12-gait", base[0]),
                       ("flat-ground recipe", fast[0]), ("0.5 Hz", half[0])]),
    ], used


# ---------------------------------------------------------------- BENCHMARKS: learning


def learning_row(label: str, folder: str, metrics_rel: str, kept: int | None, command: str,
                 recorded_machine: str | None) -> list[str]:
    rows = metrics(metrics_rel)
    prior = prior_decisions(f"{folder}/config.toml")
    f = first_at(rows, "0.95")
    if f is None:
        first = "not reached"
    else:
        first = f"{decisions(f['env_steps'])} decisions, {minutes(f['wall_s'])} min ({rate(f['success_rate'])}"
        if prior and f["env_steps"] <= prior:
            first += ", the prior phase's clone"
        first += ")"
        if rows[0] is not f:
            first += (f"; {rate(rows[0]['success_rate'])} at its first evaluation, {decisions(rows[0]['env_steps'])} "
                      f"decisions, {minutes(rows[0]['wall_s'])} min")
            # where the shipped recipe has its first evaluation, for comparison
            mark = prior_decisions(f"{SHIPPED_RUNS[0]}/config.toml")
            at = next((r for r in rows if r["env_steps"] == mark), None)
            if at is not None and at is not rows[0] and at is not f:
                first += f"; {rate(at['success_rate'])} at {decisions(mark)}, {minutes(at['wall_s'])} min"
    if prior:
        b = best_after(rows, prior)
    else:  # no RL phase: the first evaluation at the highest success
        top = max(r["success_rate"] for r in rows)
        b = next(r for r in rows if r["success_rate"] == top)
    best = (f"{rate(b['success_rate'])}, median {sig(b['median_time_s'])} s, at {decisions(b['env_steps'])} "
            f"decisions, {minutes(b['wall_s'])} min")
    if kept is not None:
        if int(b["env_steps"]) != kept:
            raise ReportError(f"{metrics_rel}: the kept policy ({kept} decisions) is not the best evaluation")
        best += " (**shipped**)" if folder in SHIPPED_RUNS else " (kept: the baseline's policy)"
    last = rows[-1]
    later = [r["success_rate"] for r in rows if r["env_steps"] > prior] if prior else []
    last_text = rate(last["success_rate"]) + (f" ({span(later, rate)} after the prior phase)" if later else "")
    run = (f"{decisions(last['env_steps'])} decisions, {minutes(last['wall_s'])} min, {decisions(last['labels'])} "
           f"labels, {decisions(last['updates'])} updates")
    return [label, first, best, last_text, run, code(command), measured(metrics_rel, recorded_machine)]


LEARNING_HEADER = ["run", "first ≥ 0.95", "best (after the prior phase, if any)", "last", "the whole run",
                   "command (`slither …`)", "date · commit · machine"]


def block_bench_learning_shipped() -> list[str]:
    header = load_json("policies/local-nav.json")["extra"]
    rows = []
    for folder in SHIPPED_RUNS:
        seed = int(load_toml(f"{folder}/config.toml")["seed"])
        kept = int(header["decisions"]) if is_shipped_run(folder) else None
        rows.append(learning_row(f"seed {seed}", folder, f"{folder}/metrics.csv", kept,
                                 f"train --config policies/local-nav.toml --seed {seed}", shipped_machine(folder)))
    return table(LEARNING_HEADER, rows)


def block_bench_learning_baseline() -> list[str]:
    header = load_json("policies/dagger-discrete.json")["extra"]
    folder = "docs/learning/dagger-discrete-shipped-2-updates"
    if load_csv(f"{folder}/metrics.csv") != load_csv("policies/dagger-discrete-metrics.csv"):
        raise ReportError(f"{folder}/metrics.csv differs from policies/dagger-discrete-metrics.csv")
    row = learning_row("12-gait DAgger", folder, f"{folder}/metrics.csv", int(header["env_steps"]),
                       "train --config configs/dagger-discrete.toml", header.get("machine"))
    return table(LEARNING_HEADER, [row])


METHODS = [  # (run folder, the committed config that pins it today)
    ("td3-1-update", "configs/td3.toml"),
    ("td3-2-updates", None),
    ("td3", None),
    ("td3-3-step", None),
    ("ddpg", "configs/ddpg.toml"),
    ("ddpg-paper-nets-4h", "configs/ddpg-paper-nets.toml"),
    ("ddpg-paper-lillicrap", "configs/ddpg-paper-lillicrap.toml"),
    ("ddpg-paper-lillicrap-seed2", "configs/ddpg-paper-lillicrap.toml"),
    ("ddpg-paper-lillicrap-seed3", "configs/ddpg-paper-lillicrap.toml"),
]


def method_label(run: str, pinned: str | None) -> str:
    c = load_toml(f"docs/learning/{run}/config.toml")
    agent, rollout = c["agent"], c.get("rollout") or c.get("loop")
    parts = [str(c["method"]).upper()]
    n = int(rollout["n_step"])
    u = dec(rollout["updates_per_step"]).normalize()
    parts.append(f"{n}-step" if n == 1 else f"{n}-step returns")
    parts.append(f"{u} update{'s' if u != 1 else ''} per decision")
    noise = rollout["noise"]
    if noise["kind"] == "ou":
        parts.append(f"OU noise σ {noise['sigma']} θ {noise['theta']}")
    if agent.get("critic_action_layer") or agent.get("critic_weight_decay"):
        parts.append(f"the DDPG paper's settings (learning rates {agent['actor_lr']}/{agent['critic_lr']}, "
                     f"τ {agent['tau']}, batch {agent['batch_size']}, critic L2 {agent['critic_weight_decay']}, "
                     f"the action into the critic's layer {int(agent['critic_action_layer']) + 1})")
    widths = lambda k: "-".join(str(x) for x in agent[k])  # noqa: E731
    if agent["actor_hidden"] != [128, 128] or agent["critic_hidden"] != [128, 128]:
        parts.append(f"actor {widths('actor_hidden')}, critic {widths('critic_hidden')}")
    goals = int(c["schedule"]["eval_episodes"])
    if goals != 50:
        parts.append(f"{goals}-goal evaluations")
    label = ", ".join(parts)
    return f"{label} (`{pinned}`)" if pinned else label


def block_bench_learning_methods() -> list[str]:
    rows = []
    for run, pinned in METHODS:
        rel = f"docs/learning/{run}/metrics.csv"
        m = metrics(rel)
        f50, f90 = first_at(m, "0.5"), first_at(m, "0.9")
        best = max(r["success_rate"] for r in m)
        rows.append([
            method_label(run, pinned), code(run), decisions(m[-1]["env_steps"]), f"{minutes(m[-1]['wall_s'])} min",
            f"{minutes(f50['wall_s'])} min" if f50 else "–",
            f"**{minutes(f90['wall_s'])} min**" if f90 else "–",
            f"{rate(best)} / {rate(m[-1]['success_rate'])}",
            code(f"train --config docs/learning/{run}/config.toml"), measured(rel),
        ])
    return table(["method", "run (`docs/learning/…`)", "decisions", "wall", "first ≥ 0.5", "first ≥ 0.9",
                  "best / last", "command (`slither …`)", "date · commit · machine"], rows)


# ---------------------------------------------------------------- BENCHMARKS: compare


def to_time(v) -> str:
    return "not reached" if isinstance(v, str) else f"{minutes(v)} min"


def block_bench_compare_td3() -> list[str]:
    c = compare("docs/compare")
    if c["shipped"]:
        raise ReportError("docs/compare/compare.json is not the TD3-for-both run")
    rel = "docs/compare/compare.json"
    src = measured(rel)
    cpg, joint = c["cpg"], c["joint"]
    full = next(r for r in c["cpg_rows"] if r["success_rate"] >= 1)
    after = [r["success_rate"] for r in c["cpg_rows"] if r["wall_s"] >= full["wall_s"]]
    dips = [x for x in after if x < 1]
    final = (f"**{rate(cpg['final_success'])}** (from {minutes(full['wall_s'])} min on"
             + (f", {span(dips, rate)} {len(dips) if len(dips) > 1 else 'once'}{' times' if len(dips) > 1 else ''}"
                if dips else "") + ")")
    jr = [r["success_rate"] for r in c["joint_rows"]]
    rows = [
        [f"RL-CPG (7 CPG parameters every {fixed(CPG_DECISION_S, 0)} s)", decisions(cpg["env_steps"]),
         f"{fixed(dec(cpg['env_steps']) * CPG_DECISION_S / 3600, 0)} h", decisions(cpg["updates"]),
         f"**{to_time(cpg['time_to_50'])}**", f"**{to_time(cpg['time_to_90'])}**", final, code(c["command"]), src],
        [f"joint space (11 joint targets every {fixed(JOINT_SPACE_STEP_S * 1000, 0)} ms)", decisions(joint["env_steps"]),
         f"{fixed(dec(joint['env_steps']) * JOINT_SPACE_STEP_S / 3600, 1)} h", decisions(joint["updates"]),
         to_time(joint["time_to_50"]), to_time(joint["time_to_90"]),
         f"{rate(joint['final_success'])} ({span(jr, rate)} throughout)", code(c["command"]), src],
    ]
    return table(["agent", "env steps", "simulated time", "updates", "first ≥ 50 %", "first ≥ 90 %",
                  "final success", "command (`slither …`)", "date · commit · machine"], rows)


def block_bench_compare_shipped() -> list[str]:
    folder = "docs/compare/shipped"
    c = compare(folder)
    if not c["shipped"]:
        raise ReportError(f"{folder}/compare.json is not the shipped-recipe run")
    cfg = load_toml(f"{folder}/rl-cpg-train/config.toml")
    if dec(cfg["env"]["decision_s"]) != CPG_DECISION_S:
        raise ReportError(f"{folder}: decision_s is not {CPG_DECISION_S}")
    train = metrics(f"{folder}/rl-cpg-train/metrics.csv")
    src = measured(f"{folder}/compare.json")
    cpg, joint = c["cpg"], c["joint"]
    first = c["cpg_rows"][0]
    cs = [r["success_rate"] for r in c["cpg_rows"]]
    jr = [r["success_rate"] for r in c["joint_rows"]]
    note50 = ""
    if not isinstance(cpg["time_to_50"], str) and first["wall_s"] == dec(cpg["time_to_50"]):
        note50 = f" ({rate(first['success_rate'])} at {decisions(first['env_steps'])} decisions)"
    command = code(c["command"]) + (f" by that binary, whose default recipe it trained (`{folder}/rl-cpg-train/config.toml`)"
                                    if c["then"] else "")
    rows = [
        ["RL-CPG, the default recipe of its binary (0.5 Hz)", f"{decisions(cpg['env_steps'])} decisions ({decisions(train[-1]['labels'])} labelled)",
         decisions(cpg["updates"]), f"**{to_time(cpg['time_to_50'])}**{note50}", f"**{to_time(cpg['time_to_90'])}**",
         f"**{rate(cpg['final_success'])}** ({span(cs, rate)} at every evaluation)", command, src],
        ["joint space, TD3",
         f"{decisions(joint['env_steps'])} steps ({fixed(dec(joint['env_steps']) * JOINT_SPACE_STEP_S / 60, 0)} min "
         "simulated)", decisions(joint["updates"]), to_time(joint["time_to_50"]), to_time(joint["time_to_90"]),
         f"{rate(joint['final_success'])} (never above {rate(max(jr))})", command, src],
    ]
    return table([f"agent", f"env steps in {fixed(c['budget'], 0)} min", "updates", "first ≥ 50 %", "first ≥ 90 %",
                  "final success", "command (`slither …`)", "date · commit · machine"], rows)


# ---------------------------------------------------------------- BENCHMARKS: navigation


def block_bench_navigation() -> list[str]:
    labels = {
        "local": lambda rl: f"local, {load_json(rl)['episodes']} fresh goals",
        "m4-8": lambda rl: f"mazes {maze_span(rl)}, {load_json(rl)['episodes']}",
        "m12-20": lambda rl: f"mazes {maze_span(rl)}, {load_json(rl)['episodes']}",
        "m50": lambda rl: f"mazes {maze_span(rl)} ({maze_metres(rl)}), {load_json(rl)['episodes']}",
        "warehouse": lambda rl: f"warehouse map, {load_json(rl)['episodes']}",
        "office": lambda rl: f"office map, {load_json(rl)['episodes']}",
    }
    rows = []
    for name, rl, gait in NAV:
        rows.append([labels[name](rl), code(same_episodes(rl, gait)), nav_result(rl, bold=True), nav_result(gait),
                     measured_many([("shipped", rl), ("12-gait", gait)])])
    return table(["episodes", "command (`slither …`)", "shipped RL actor", "12-gait baseline",
                  "date · commit · machine"], rows)


def block_bench_navigate() -> list[str]:
    rows = []
    for label, rel, command in (("shipped", NAVIGATE[0], eval_args(NAVIGATE[0])),
                                ("12-gait", NAVIGATE[1], eval_args(NAVIGATE[0]))):
        d = load_json(rel)
        sim = fixed(d["sim_time_s"], 0) + " s"
        rows.append([
            label, code(command + f" --policy {SHIPPED_POLICY if label == 'shipped' else BASELINE_POLICY}"),
            measured(rel), d["reason"], f"**{sim}**" if label == "shipped" else sim,
            f"{fixed(d['travelled_m'], 0)} m", str(d["replans"]),
            f"{fixed(d['path_length_m'], 0)} m, {decisions(d['waypoints'])} waypoints, {fixed(d['plan_ms'], 0)} ms",
            f"{fixed(d['wall_time_s'], 1)} s",
        ])
    a, b = (load_json(r) for r in NAVIGATE)
    if a["path_length_m"] != b["path_length_m"] and fixed(a["path_length_m"], 1) != fixed(b["path_length_m"], 1):
        raise ReportError("the two 100×100 runs planned different paths")
    return table(["policy", "command (`slither …`)", "date · commit · machine", "outcome", "simulated",
                  "travelled", "replans", "plan (length, waypoints, A*)", "wall (`wall_time_s`)"], rows)


# ---------------------------------------------------------------- BENCHMARKS: terrain


def block_bench_terrain_gaits() -> list[str]:
    rel = f"{TERRAIN_DIR}/gait_sweep.json"
    sweep = load_json(rel)
    flat, rough = sweep["speed_mps"]["flat"], sweep["speed_mps"]["rough:0.05"]
    climb = sweep["best_climb_mps_and_azimuth"]
    src = measured(rel)
    cmd = code("python3 docs/eval/terrain/gait_sweep.py")

    def rank(table_, key, value=lambda v: v):
        order = sorted(table_, key=lambda k: (-value(table_[k]), k))
        return order.index(key) + 1

    best_flat = max(flat, key=lambda k: (flat[k], k))
    best_rough = max(rough, key=lambda k: (rough[k], k))
    best_climb = max(climb, key=lambda k: (climb[k][0], k))
    rows = []
    gaits = [(SPEC_GAIT, "SPEC §4's teacher shape, the 12-gait baseline's")] + [(g, None) for g in shipped_gaits()]
    for g, note in gaits:
        k = gait_key(g)
        if note is None:
            notes = []
            if k == best_rough:
                notes.append(f"the fastest on rough:0.05 of all {len(rough)}")
            if k == best_flat:
                notes.append(f"the fastest on flat ground of all {len(flat)}")
            if not notes:
                notes.append(f"{ordinal(rank(flat, k))} of {len(flat)} on flat, {ordinal(rank(rough, k))} on rough:0.05")
            note = "; ".join(notes)
        f_ = f"{fixed(flat[k], 3)} m/s"
        r_ = f"{fixed(rough[k], 3)} m/s"
        c_ = f"{fixed(climb[k][0], 3)} m/s"
        if k == best_flat:
            f_ = f"**{f_}**"
        if k == best_rough:
            r_ = f"**{r_}**"
        cr = rank(climb, k, lambda v: v[0])
        if cr <= 3:
            c_ = f"**{c_}**"
            if k != best_climb:
                c_ += (f" ({ordinal(cr)} of {len(climb)}; the best, {gait_label(tuple(float(x) for x in best_climb.split(',')))}"
                       f", {fixed(climb[best_climb][0], 3)})")
        rows.append([f"{gait_label(g)}: {note}", f_, r_, c_, cmd, src])
    return table(["gait (R_yaw, R_pitch, θ_yaw, θ_pitch; ω 0.1)", f"flat ({len(flat)} gaits)",
                  f"rough:0.05 ({len(rough)} gaits)", f"best climb on 10°, vertical ({len(climb)} gaits)",
                  "command", "date · commit · machine"], rows)


def block_bench_terrain_slopes() -> list[str]:
    rel = f"{TERRAIN_DIR}/slopes.json"
    s = load_json(rel)
    src = measured(rel)
    cmd = code("python3 docs/eval/terrain/slopes.py")
    names = ["sidewind"] + [f"teacher {gait_key(g)}" for g in shipped_gaits()]
    missing = [n for n in names if n not in s]
    if missing:
        raise ReportError(f"{rel}: no {missing}")

    def up(v):
        speed, _, dz = v
        if dz > 0:
            return f"climbs **{signed(dz, 2)} m** ({fixed(speed, 3)} m/s)"
        return f"slides back {fixed(dz, 2)} m"

    def across(v):
        speed, _, dz = v
        return f"{fixed(speed, 3)} m/s ({fixed(-dz, 2)} m down)" if dz <= 0 else \
            f"{fixed(speed, 3)} m/s ({fixed(dz, 2)} m up)"

    rows = []
    for n in names:
        g = s[n]
        label = "preset sidewind" if n == "sidewind" else gait_label(tuple(float(x) for x in n.split()[1].split(",")))
        rows.append([label, f"{fixed(g['flat'][0], 3)} m/s", up(g["10 up"]), f"{fixed(g['10 down'][0], 3)} m/s",
                     across(g["10 across"]), up(g["15 up"]), cmd, src])
    return table(["gait", "0°", "10° up", "10° down", "10° across", "15° up", "command", "date · commit · machine"],
                 rows)


TERRAIN_ROWS = ["shipped", "local-nav-0.5hz", "dr8-prior", "dr8-last", "flat-fast", "flat-trained", "gait12"]


def terrain_label(name: str) -> str:
    if name == "shipped":
        h = load_json("policies/local-nav.json")["extra"]
        return f"**shipped** (`shipped`; `{Path(SHIPPED_RUNS[0]).name}`, best after RL at {decisions(h['decisions'])} decisions)"
    if name == "local-nav-0.5hz":
        h = load_json("policies/local-nav-0.5hz.json")["extra"]
        return (f"the 0.5 Hz recipe, shipped until 2026-12-24 (`local-nav-0.5hz`; `rlpd-seed1`, best after RL at "
                f"{decisions(h['decisions'])} decisions)")
    if name == "dr8-prior":
        return (f"the same run's prior-phase clone, {decisions(prior_decisions('docs/learning/terrain-dr8/config.toml'))}"
                " decisions (`dr8-prior`; `terrain-dr8`)")
    if name == "dr8-last":
        last = metrics("docs/learning/terrain-dr8/metrics.csv")[-1]
        return f"the same run's last evaluation, {decisions(last['env_steps'])} decisions (`dr8-last`)"
    if name == "flat-fast":
        folder = "docs/learning/rlpd-flat-fast"
        b = best_after(metrics(f"{folder}/metrics.csv"), prior_decisions(f"{folder}/config.toml"))
        loc = load_json(f"{TERRAIN_DIR}/flat-fast-local300.json")
        return (f"the 0.5 Hz recipe on flat ground only (`flat-fast`; `rlpd-flat-fast`, best at "
                f"{decisions(b['env_steps'])}; local {rate(loc['success_rate'])}, median {sig(loc['median_time_s'])} s)")
    if name == "flat-trained":
        return "the previous actor: SPEC §4's teacher shape, flat ground (`flat-trained`; `rlpd-flat-seed1`)"
    if name == "gait12":
        d = load_json("docs/eval/gait12-m4-8.json")
        return f"12-gait baseline (`gait12`; flat from `docs/eval/gait12-m4-8.json`, {d['episodes']} episodes)"
    raise AssertionError(name)


def block_bench_terrain_mazes() -> list[str]:
    rows = []
    for name in TERRAIN_ROWS:
        cells, files, commands = [], [], set()
        for t in TERRAINS:
            rel = terrain_file(name, t)
            if name == "gait12" and t == "flat":
                rel = "docs/eval/gait12-m4-8.json"
                if not (DATA / rel).is_file():
                    raise ReportError(f"missing data file: {rel}")
                cells.append(terrain_cell(rel, False))
                files.append(rel)
                continue
            if not (DATA / rel).is_file():
                cells.append("—")
                continue
            cells.append(terrain_cell(rel, name == "shipped"))
            files.append(rel)
            p = provenance(rel)
            if not same_terrain(terrain_of(p), t):
                raise ReportError(f"{rel} was run on {terrain_of(p)}, not {t}")
            commands.add(with_policy(eval_args(rel).replace(f" --terrain {terrain_of(p)}", "") + " --terrain T", rel))
        if len(commands) != 1:
            raise ReportError(f"terrain row {name}: the runs differ in more than the terrain: {commands}")
        sources = measured_many([(f"`{Path(f).stem}`", f) for f in files])
        rows.append([terrain_label(name)] + cells + [commands.pop(), sources])
    return table(["policy (JSON name)"] + TERRAINS + ["command (`slither …`; `--terrain` per column)",
                                                      "date · commit · machine"], rows)



# The observation-frame comparison (DECISIONS, "Deviations from the paper": the rule fixed before the runs).
FRAME_TERRAINS = ["flat", "slope:10", "rough:0.05"]
FRAME_ARMS = [("robot", "the robot frame (`configs/decision-rate-0.5hz.toml`)", "docs/learning/rlpd-seed{s}"),
              ("head", "the head frame (`configs/head-frame.toml`)", "docs/learning/headframe-seed{s}")]
FRAME_SEEDS = (1, 2, 3)


def wilson(successes: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """The 95 % Wilson score interval of a success rate."""
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def successes(d: dict) -> tuple[int, int]:
    """(successes, episodes) of an evaluation JSON."""
    return round(float(d["success_rate"]) * d["episodes"]), d["episodes"]


def frame_pool(arm: str, terrains: list[str]) -> tuple[int, int, list[str]]:
    """Successes and episodes pooled over the seeds and `terrains`, and the files read."""
    wins = n = 0
    files = []
    for s in FRAME_SEEDS:
        for t in terrains:
            rel = terrain_file(f"frame-{arm}-s{s}", t)
            d = load_json(rel)
            if not same_terrain(terrain_of(provenance(rel)), t):
                raise ReportError(f"{rel} was run on {terrain_of(provenance(rel))}, not {t}")
            won, episodes = successes(d)
            wins, n = wins + won, n + episodes
            files.append(rel)
    return wins, n, files


def frame_median_spm(arm: str, terrain: str) -> float:
    """The median over the seeds of each seed's median s/m."""
    return statistics.median(float(load_json(terrain_file(f"frame-{arm}-s{s}", terrain))["median_time_per_m"])
                             for s in FRAME_SEEDS)


def block_bench_terrain_frames() -> list[str]:
    rows, files, pooled = [], [], {}
    for arm, label, run in FRAME_ARMS:
        cells = []
        for t in FRAME_TERRAINS:
            wins, n, used = frame_pool(arm, [t])
            lo, hi = wilson(wins, n)
            per_seed = " / ".join(rate(load_json(terrain_file(f"frame-{arm}-s{s}", t))["success_rate"]) for s in FRAME_SEEDS)
            cells.append(f"{fixed(wins / n, 2)} [{fixed(lo, 2)}, {fixed(hi, 2)}] ({per_seed}; {sig(frame_median_spm(arm, t))})")
            files += used
        wins, n, _ = frame_pool(arm, FRAME_TERRAINS[1:])
        pooled[arm] = (wins, n, wilson(wins, n))
        lo, hi = pooled[arm][2]
        bests = []
        for s in FRAME_SEEDS:
            folder = run.format(s=s)
            b = best_after(metrics(f"{folder}/metrics.csv"), prior_decisions(f"{folder}/config.toml"))
            bests.append(f"{rate(b['success_rate'])}, {sig(b['median_time_s'])} s")
            files.append(f"{folder}/metrics.csv")
        rows.append([label, *cells, f"{fixed(wins / n, 2)} [{fixed(lo, 2)}, {fixed(hi, 2)}]", "; ".join(bests)])
    commands = {with_policy(eval_args(f).replace(f" --terrain {terrain_of(provenance(f))}", "") + " --terrain T", f)
                .split(" --policy")[0].split("`")[1] for f in files if f.endswith(".json")}
    if len(commands) != 1:
        raise ReportError(f"the frame runs differ in more than terrain and policy: {commands}")
    (rw, rn, (rlo, rhi)), (hw, hn, (hlo, hhi)) = pooled["robot"], pooled["head"]
    flat_r, flat_h = frame_pool("robot", ["flat"]), frame_pool("head", ["flat"])
    (frlo, frhi), (fhlo, fhhi) = wilson(*flat_r[:2]), wilson(*flat_h[:2])
    terrain_better = hlo > rhi
    terrain_word = "above" if terrain_better else "below" if hhi < rlo else "within"
    flat_success_ok = not fhhi < frlo
    flat_speed_ok = frame_median_spm("head", "flat") <= 1.1 * frame_median_spm("robot", "flat")
    flat_ok = flat_success_ok and flat_speed_ok
    flat_text = ("no worse" if flat_ok else "below in success" if not flat_success_ok else
                 "as successful but slower than the 10 % allowed")
    verdict = ("the head frame becomes the default" if terrain_better and flat_ok else "the robot frame stays the default")
    lines = table(["observation frame, seeds 1–3", "flat: pooled [95 %] (per seed; median s/m)", "slope:10", "rough:0.05",
                   "both terrains, pooled", "local, best after the prior phase (per seed)"], rows)
    return lines + [
        "",
        f"`{commands.pop()} --policy P`, 30 episodes per seed and terrain; "
        f"{measured_many([(Path(f).stem, f) for f in files if f.endswith('.json')])}. By the rule fixed before "
        f"the runs (DECISIONS, \"Deviations from the paper\"): on terrain the head frame is {terrain_word} the robot "
        f"frame{'' if terrain_word == 'within' else ' beyond the intervals'}; on flat ground it is {flat_text} "
        f"(median s/m, the median of the seeds', {sig(frame_median_spm('head', 'flat'))} against "
        f"{sig(frame_median_spm('robot', 'flat'))}): {verdict}.",
    ]

# ---------------------------------------------------------------- the decision-rate ablation

# DECISIONS, "The decision-rate ablation": the rates, the seeds, and where each run's files are.
RATES_HZ = ["0.25", "0.5", "1", "2", "5"]
PAPER_RATE_HZ = "0.5"
SHIPPED_RATE_HZ = "5"
RATE_SEEDS = (1, 2, 3)
RATE_FIGURE = "docs/eval/rate/decision-rate.svg"


def rate_files(hz: str, seed: int) -> tuple[str, str, str]:
    """(training folder, local evaluation, maze evaluation) of one run."""
    stem = f"rate-{hz}hz-seed{seed}"
    return f"docs/learning/{stem}", f"docs/eval/rate/{stem}-local300.json", f"docs/eval/rate/{stem}-m4-8.json"


def rate_arm(hz: str) -> dict:
    """One rate's runs: pooled successes with their intervals, per-seed values and medians."""
    arm = {"local": [], "maze": [], "spm": [], "local_s": [], "wall_s": [], "decisions": [], "files": []}
    decision_s = None
    for s in RATE_SEEDS:
        folder, local, maze = rate_files(hz, s)
        config = load_toml(f"{folder}/config.toml")
        ds = dec(config["env"]["decision_s"])
        if dec(1) / ds != dec(hz):
            raise ReportError(f"{folder} decides every {ds} s, not at {hz} Hz")
        decision_s = ds
        last = metrics(f"{folder}/metrics.csv")[-1]
        arm["wall_s"].append(last["wall_s"])
        arm["decisions"].append(last["env_steps"])
        if provenance(local)["policy"]["sha256"] != provenance(maze)["policy"]["sha256"]:
            raise ReportError(f"{local} and {maze} evaluate different policies")
        for key, rel in (("local", local), ("maze", maze)):
            d = load_json(rel)
            arm[key].append(successes(d))
        if load_json(local)["median_time_s"] is None or load_json(maze)["median_time_per_m"] is None:
            raise ReportError(f"{local} or {maze} reached no goal: the table needs a median")
        arm["local_s"].append(dec(load_json(local)["median_time_s"]))
        arm["spm"].append(dec(load_json(maze)["median_time_per_m"]))
        arm["files"] += [f"{folder}/metrics.csv", local, maze]
    for key in ("local", "maze"):
        wins, n = sum(w for w, _ in arm[key]), sum(n for _, n in arm[key])
        arm[f"{key}_pooled"] = (wins, n, wilson(wins, n))
    arm["spm_median"] = statistics.median(arm["spm"])
    if len(set(arm["decisions"])) != 1:
        raise ReportError(f"the {hz} Hz runs stopped at different decisions: {arm['decisions']}")
    arm["simulated_s"] = arm["decisions"][0] * decision_s
    return arm


def better_rates(arms: dict) -> list[str]:
    """The rates better than the paper's, fastest in mazes first."""
    paper = arms[PAPER_RATE_HZ]
    return sorted((h for h in RATES_HZ if h != PAPER_RATE_HZ and rate_verdict(arms[h], paper) == "better"),
                  key=lambda h: arms[h]["spm_median"])


def rate_verdict(arm: dict, paper: dict) -> str:
    """better / worse / alike than 0.5 Hz, by the rule in DECISIONS."""
    below = any(arm[f"{k}_pooled"][2][1] < paper[f"{k}_pooled"][2][0] for k in ("local", "maze"))
    if below or arm["spm_median"] >= dec("1.1") * paper["spm_median"]:
        return "worse"
    if arm["spm_median"] <= dec("0.9") * paper["spm_median"]:
        return "better"
    return "alike"


def pooled_cell(pooled: tuple, per_seed: list[tuple[int, int]]) -> str:
    wins, n, (lo, hi) = pooled
    return f"{fixed(wins / n, 2)} [{fixed(lo, 2)}, {fixed(hi, 2)}] ({' / '.join(rate(w / m) for w, m in per_seed)})"


def measured_summary(files: list[str]) -> str:
    """'dates · commits · machines' of many files, each part its distinct values in order."""
    parts = [measured(f).split(" · ") for f in files]
    return " · ".join(", ".join(sorted(set(column))) for column in zip(*parts))


def rate_suite_file(hz: str) -> str:
    return f"docs/suite/rate-{hz}hz-seed1.json"


def suite_against(rel: str, base_rel: str) -> tuple[Decimal, int, list[str], list[str], dict]:
    """A one-policy suite file against another's, as the suite tests of DECISIONS read it: the median over the
    cases of its time per metre over the base's, how many cases have both, the cases whose success is below and
    above the base's beyond the 95 % intervals, and its report."""
    reports = load_json(rel)["reports"]
    if len(reports) != 1:
        raise ReportError(f"{rel} holds {len(reports)} reports; the suite test takes one policy")
    candidate, (base_report,) = reports[0], load_json(base_rel)["reports"]
    key = lambda r: (r["tier"], r["case"], r["eval_args"])  # noqa: E731
    base = {key(r): r for r in base_report["rows"]}
    rows = candidate["rows"]
    if candidate["suite_version"] != base_report["suite_version"] or sorted(map(key, rows)) != sorted(base):
        raise ReportError(f"{rel} and {base_rel} are not the same suite: rerun one of them")
    below = [r["case"] for r in rows if r["success_ci95"][1] < base[key(r)]["success_ci95"][0]]
    above = [r["case"] for r in rows if r["success_ci95"][0] > base[key(r)]["success_ci95"][1]]
    ratios = [dec(r["median_time_per_m"]) / dec(base[key(r)]["median_time_per_m"]) for r in rows
              if r["median_time_per_m"] is not None and base[key(r)]["median_time_per_m"] is not None]
    if not ratios:
        raise ReportError(f"{rel}: no case has a time per metre on both policies")
    return statistics.median(ratios), len(ratios), below, above, candidate


def rate_suite_test(hz: str) -> str:
    """The suite test of DECISIONS for seed 1 of `hz`, in words (or that it has not run)."""
    rel = rate_suite_file(hz)
    if not (DATA / rel).is_file():
        return f"Its seed 1 has not run the suite yet (`{rel}`)."
    # Against the policy it would replace: the 0.5 Hz one, shipped until 2026-12-24.
    ratio, cases, below, above, candidate = suite_against(rel, PREVIOUS_SUITE)
    if candidate["policy"]["sha256"] != provenance(rate_files(hz, 1)[1])["policy"]["sha256"]:
        raise ReportError(f"{rel} ran another policy than {hz} Hz seed 1's evaluations")
    passes = not below and ratio <= dec("0.9")
    return (f"Its seed 1 on the suite (`suite --json --policy P`, `{rel}`; {measured(rel)}): the median time per "
            f"metre over the {cases} cases is {fixed(ratio, 2)}× the 0.5 Hz policy's (`{PREVIOUS_SUITE}`); success below it beyond "
            f"the intervals in {', '.join(below) if below else 'no case'}, above it in "
            f"{', '.join(above) if above else 'no case'}: it {'passes' if passes else 'fails'} the suite test.")


def block_bench_decision_rate() -> list[str]:
    arms = {hz: rate_arm(hz) for hz in RATES_HZ}
    paper = arms[PAPER_RATE_HZ]
    rows, files = [], []
    for hz, arm in arms.items():
        label = {PAPER_RATE_HZ: f"**{hz} Hz** (the paper's, shipped until 2026-12-24)",
                 SHIPPED_RATE_HZ: f"**{hz} Hz** (shipped)"}.get(hz, f"{hz} Hz")
        verdict = "—" if hz == PAPER_RATE_HZ else rate_verdict(arm, paper)
        rows.append([label, decisions(arm["decisions"][0]), " / ".join(minutes(w) for w in arm["wall_s"]),
                     pooled_cell(arm["local_pooled"], arm["local"]) + f"; {sig(statistics.median(arm['local_s']))} s",
                     pooled_cell(arm["maze_pooled"], arm["maze"]),
                     f"{sig(arm['spm_median'])} ({' / '.join(sig(v) for v in arm['spm'])})", verdict])
        files += arm["files"]
    sims = {fixed(a["simulated_s"], 0) for a in arms.values()}
    if len(sims) != 1:
        raise ReportError(f"the rates' runs simulate different times: {sims}")
    local_cmd = {eval_args(f) for f in files if f.endswith("-local300.json")}
    maze_cmd = {eval_args(f) for f in files if f.endswith("-m4-8.json")}
    if len(local_cmd) != 1 or len(maze_cmd) != 1:
        raise ReportError(f"the rates' evaluations differ in more than the policy: {local_cmd}, {maze_cmd}")
    better = better_rates(arms)
    where = (f"0.5 Hz is where it should be: no rate is better" if not better else
             f"{better[0]} Hz is where it should be: better than 0.5 Hz and the fastest of the better rates "
             f"({', '.join(f'{h} Hz' for h in better)})")
    suite_test = f" {rate_suite_test(better[0])}" if better else ""
    lines = table(["decision rate, seeds 1–3", f"decisions in {sims.pop()} s simulated", "wall min (per seed)",
                   "local, 300 goals: pooled [95 %] (per seed); median s", "mazes 4–8, 50: pooled [95 %] (per seed)",
                   "maze s/m, median (per seed)", "against 0.5 Hz"], rows)
    return lines + [
        "",
        f"Each run's policy is its best local evaluation after the prior phase (the shipped rule), evaluated by "
        f"`{local_cmd.pop()} --policy P` and `{maze_cmd.pop()} --policy P` (`docs/eval/rate/`); training "
        f"`train --config configs/decision-rate-<R>hz.toml --seed S` (5 Hz: `policies/local-nav.toml` as well; "
        f"`docs/learning/rate-<R>hz-seed<S>/`); "
        f"training {measured_summary([f for f in files if f.endswith('.csv')])}; evaluations "
        f"{measured_summary([f for f in files if f.endswith('.json')])}. "
        f"By the rule fixed before seeds 2 and 3 (DECISIONS, \"The decision-rate ablation\"): {where}.{suite_test} "
        f"Figure: [`{RATE_FIGURE}`]({Path(RATE_FIGURE).relative_to('docs')}).",
    ]


# ---------------------------------------------------------------- figures (SVG, drawn from the committed data)


def svg_number(x: float) -> str:
    return f"{x:.1f}"


PANEL_W, PANEL_H, PANEL_LEFT, PANEL_BOTTOM, PANEL_TOP, PANEL_RIGHT = 260.0, 190.0, 48.0, 34.0, 22.0, 12.0


def svg_axes(x0: float, y0: float, title: str, x_label: str, y_label: str, x_range: tuple[float, float],
             y_range: tuple[float, float], x_ticks: list[tuple[float, str]], y_ticks: list[tuple[float, str]],
             x_scale=lambda v: v) -> tuple:
    """A panel's frame, title, grid and tick labels at (x0, y0): (elements, x_of, y_of), the maps from data
    to drawing coordinates (`x_scale` first, e.g. log2)."""
    (xlo, xhi), (ylo, yhi) = (x_scale(x_range[0]), x_scale(x_range[1])), y_range
    px0, px1 = x0 + PANEL_LEFT, x0 + PANEL_W - PANEL_RIGHT
    py0, py1 = y0 + PANEL_H - PANEL_BOTTOM, y0 + PANEL_TOP
    x_of = lambda v: px0 + (x_scale(v) - xlo) / (xhi - xlo) * (px1 - px0)  # noqa: E731
    y_of = lambda v: py0 - (v - ylo) / (yhi - ylo) * (py0 - py1)  # noqa: E731
    n = svg_number
    out = [f'<text x="{n(x0 + PANEL_W / 2)}" y="{n(y0 + 12)}" text-anchor="middle" font-weight="bold">{title}</text>',
           f'<rect x="{n(px0)}" y="{n(py1)}" width="{n(px1 - px0)}" height="{n(py0 - py1)}" fill="none" stroke="#888"/>']
    for v, label in y_ticks:
        out.append(f'<line x1="{n(px0)}" y1="{n(y_of(v))}" x2="{n(px1)}" y2="{n(y_of(v))}" stroke="#eee"/>')
        out.append(f'<text x="{n(px0 - 4)}" y="{n(y_of(v) + 4)}" text-anchor="end">{label}</text>')
    for v, label in x_ticks:
        out.append(f'<text x="{n(x_of(v))}" y="{n(py0 + 14)}" text-anchor="middle">{label}</text>')
    out.append(f'<text x="{n((px0 + px1) / 2)}" y="{n(py0 + 28)}" text-anchor="middle">{x_label}</text>')
    out.append(f'<text transform="translate({n(x0 + 12)},{n((py0 + py1) / 2)}) rotate(-90)" '
               f'text-anchor="middle">{y_label}</text>')
    return out, x_of, y_of


def svg_document(width: int, height: int, source: str, body: list[str], caption: str) -> str:
    return "\n".join([
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" viewBox="0 0 {width} {height}" '
        'font-family="DejaVu Sans, Arial, sans-serif" font-size="11">',
        f"<!-- generated by docs/report.py from {source}; do not edit -->",
        f'<rect width="{width}" height="{height}" fill="white"/>', *body,
        f'<text x="{width // 2}" y="{height - 8}" text-anchor="middle" fill="#555">{caption}</text>', "</svg>", ""])


def svg_panel(x0: float, title: str, y_label: str, y_range: tuple[float, float], y_ticks: list[tuple[float, str]],
              series: list[tuple[float, list[float], float, tuple[float, float] | None]]) -> list[str]:
    """One panel over the decision rates (log axis): per-seed dots, the arm's value joined by a line, its interval."""
    rates = [float(r) for r in RATES_HZ]
    out, x_of, y_of = svg_axes(x0, 0, title, "decisions per second (Hz)", y_label, (rates[0], rates[-1]), y_range,
                               [(float(r), r) for r in RATES_HZ], y_ticks, math.log2)
    n = svg_number
    px = x_of(float(PAPER_RATE_HZ))
    out.append(f'<line x1="{n(px)}" y1="{n(y_of(y_range[0]))}" x2="{n(px)}" y2="{n(y_of(y_range[1]))}" '
               'stroke="#c33" stroke-dasharray="4 3"/>')
    line = " ".join(f"{n(x_of(x))},{n(y_of(c))}" for x, _, c, _ in series)
    out.append(f'<polyline points="{line}" fill="none" stroke="#1f5fa8" stroke-width="2"/>')
    for x, per_seed, centre, interval in series:
        cx = x_of(x)
        if interval:
            out.append(f'<line x1="{n(cx)}" y1="{n(y_of(interval[0]))}" x2="{n(cx)}" y2="{n(y_of(interval[1]))}" '
                       'stroke="#1f5fa8"/>')
        for i, v in enumerate(per_seed):
            out.append(f'<circle cx="{n(cx + (i - 1) * 5)}" cy="{n(y_of(v))}" r="2.5" fill="#999"/>')
        out.append(f'<circle cx="{n(cx)}" cy="{n(y_of(centre))}" r="4" fill="#1f5fa8"/>')
    return out


def figure_decision_rate() -> str:
    arms = {hz: rate_arm(hz) for hz in RATES_HZ}

    def success(key):
        return [(float(h), [w / n for w, n in a[key]], a[f"{key}_pooled"][0] / a[f"{key}_pooled"][1],
                 a[f"{key}_pooled"][2]) for h, a in arms.items()]

    spm = [(float(h), [float(v) for v in a["spm"]], float(a["spm_median"]), None) for h, a in arms.items()]
    cost = [(float(h), [float(w) / 60 for w in a["wall_s"]], statistics.median(float(w) / 60 for w in a["wall_s"]), None)
            for h, a in arms.items()]
    floor = min(0.8, min(min(min(s[1]), s[3][0]) for s in success("local") + success("maze")))
    floor = math.floor(floor * 20) / 20
    success_ticks = [(round(floor + 0.05 * i, 2), f"{floor + 0.05 * i:.2f}") for i in range(round((1.0 - floor) / 0.05) + 1)]
    top_spm = math.ceil(max(max(s[1]) for s in spm))
    top_cost = 5 * math.ceil(max(max(s[1]) for s in cost) / 5)
    body = (svg_panel(0, "local success, 300 goals", "success (pooled, 95 %)", (floor, 1.0), success_ticks, success("local"))
            + svg_panel(270, "maze success, mazes 4–8", "success (pooled, 95 %)", (floor, 1.0), success_ticks,
                        success("maze"))
            + svg_panel(540, "maze time per metre", "s/m (median of seeds)", (0.0, float(top_spm)),
                        [(float(t), str(t)) for t in range(0, top_spm + 1)], spm)
            + svg_panel(810, "training cost", "wall minutes, 2 cores", (0.0, float(top_cost)),
                        [(float(t), str(t)) for t in range(0, top_cost + 1, 5)], cost))
    return svg_document(1080, 220, "the decision-rate ablation's committed data", body,
                        "big dots: the 3 seeds pooled (success) or their median; small dots: each seed; "
                        "bars: 95 % Wilson intervals; dashed: the paper's 0.5 Hz.")


# Fig. 22's comparison, TD3 for both agents, one `slither compare` run per seed (`--seed S`).
FIG22_RUNS = [(1, "docs/compare/compare.csv")]
FIG22_FIGURE = "docs/compare/fig22.svg"
FIG22_AGENTS = [("rl-cpg", "RL-CPG", "#1f5fa8"), ("joint-space", "joint space", "#d9822b")]


def figure_fig22() -> str:
    runs = [(seed, load_csv(rel)) for seed, rel in FIG22_RUNS]
    hours = {a: [PAPER_STEPS / (float(rows_of[-1]["env_steps"]) / float(rows_of[-1]["wall_s"])) / 3600
                 for rows_of in ([r for r in rows if r["agent"] == a] for _, rows in runs)] for a, _, _ in FIG22_AGENTS}
    top = math.ceil(max(max(v) for v in hours.values()))
    n = svg_number
    left, x_of, y_of = svg_axes(0, 0, "the paper's protocol: 3M steps", "", "hours (extrapolated)",
                                (0.0, 2.0), (0.0, float(top)), [(k + 0.5, label) for k, (_, label, _) in enumerate(FIG22_AGENTS)],
                                [(float(t), str(t)) for t in range(0, top + 1)])
    for k, (agent, label, colour) in enumerate(FIG22_AGENTS):
        mean = statistics.mean(hours[agent])
        x = x_of(k + 0.25)
        left.append(f'<rect x="{n(x)}" y="{n(y_of(mean))}" width="{n(x_of(k + 0.75) - x)}" '
                    f'height="{n(y_of(0.0) - y_of(mean))}" fill="{colour}" opacity="0.8"/>')
        left.append(f'<text x="{n(x_of(k + 0.5))}" y="{n(y_of(mean) - 4)}" text-anchor="middle">{mean:.1f} h</text>')
        for i, h in enumerate(hours[agent]):
            left.append(f'<circle cx="{n(x_of(k + 0.5) + (i - 1) * 6)}" cy="{n(y_of(h))}" r="2.5" fill="#333"/>')
    budget = max(float(r["wall_s"]) for _, rows in runs for r in rows) / 60
    right, x_of, y_of = svg_axes(290, 0, "ours: equal wall time", "wall minutes (evaluations not counted)",
                                 "local success, 50 goals", (0.0, 5 * math.ceil(budget / 5)), (0.0, 1.0),
                                 [(float(t), str(t)) for t in range(0, 5 * math.ceil(budget / 5) + 1, 5)],
                                 [(t / 5, f"{t / 5:.1f}") for t in range(6)])
    for agent, label, colour in FIG22_AGENTS:
        for seed, rows in runs:
            points = " ".join(f"{n(x_of(float(r['wall_s']) / 60))},{n(y_of(float(r['success_rate'])))}"
                              for r in rows if r["agent"] == agent)
            right.append(f'<polyline points="{points}" fill="none" stroke="{colour}" stroke-width="1.5"/>')
    for k, (_, label, colour) in enumerate(FIG22_AGENTS):
        right.append(f'<rect x="{n(x_of(1.0))}" y="{n(y_of(0.93 - 0.08 * k) - 8)}" width="10" height="10" fill="{colour}"/>')
        right.append(f'<text x="{n(x_of(1.0) + 14)}" y="{n(y_of(0.93 - 0.08 * k) + 1)}">{label}</text>')
    seeds = ", ".join(str(seed) for seed, _ in runs)
    return svg_document(560, 220, "docs/compare/ (TD3 for both agents)", left + right,
                        f"TD3 for both, 30 min each, seed{'s' if len(runs) > 1 else ''} {seeds}; "
                        f"left: 3M steps at each run's rate (dots: seeds).")


FIGURES = {RATE_FIGURE: figure_decision_rate, FIG22_FIGURE: figure_fig22}


KNOWLEDGE_ROWS = [
    ("knowledge-none-4-8", "mazes 4×4–8×8, 50"),
    ("knowledge-none-12-20", "mazes 12×12–20×20, 20"),
    ("knowledge-none-50", "mazes 50×50, 5"),
    ("knowledge-none-warehouse", "warehouse map, 30 pairs"),
    ("knowledge-stale5-6-12", "mazes 6×6–12×12, 50"),
    ("knowledge-stale20-warehouse", "warehouse map, 30 pairs"),
]


def readme_knowledge() -> tuple[list[str], list[str]]:
    """The README row of the knowledge modes: success and time ratio per world, from KNOWLEDGE_ROWS."""
    parts, used = {}, []
    for stem, worlds in KNOWLEDGE_ROWS:
        rel = f"docs/eval/{stem}.json"
        d = load_json(rel)
        ratio = d["median_time_ratio_to_full"]
        times = "" if ratio is None else f" ({fixed(ratio, 2)}× the time with the map)"
        parts.setdefault(d["knowledge"], []).append(f"{worlds.split(',')[0]} {rate(d['success_rate'])}{times}")
        used.append(rel)
    accuracy = min(load_json(r)["min_map_accuracy"] for r in used)
    p99 = max(p for r in used if (p := load_json(r)["replan_ms_p99"]) is not None)  # None: a run without replans
    measured_text = "; ".join(f"`{k}`: " + ", ".join(v) for k, v in parts.items())
    full = {rate(load_json(r)["full_success_rate"]) for r in used}
    full_text = "all succeed" if full == {"1.00"} else f"succeed {span(sorted(full), str)}"
    measured_text += (f"; with the true map the same episodes {full_text}; map accuracy ≥ {fixed(accuracy, 3)}, "
                      f"replans ≤ {sig(p99)} ms (p99) — [details](docs/BENCHMARKS.md)")
    commits = measured_many([(f"`{Path(r).stem.removeprefix('knowledge-')}`", r) for r in used])
    return ([
        "without the map (SPEC §9: `--knowledge none`, only the world's bounds; `stale:K`, a map wrong in K places; "
        "the robot maps with a 36-beam range sensor and replans with D\\* Lite)",
        measured_text,
        "`eval … --knowledge K` (docs/BENCHMARKS.md)",
        commits,
    ], used)


def block_bench_knowledge() -> list[str]:
    rows = []
    for stem, worlds in KNOWLEDGE_ROWS:
        rel = f"docs/eval/{stem}.json"
        d = load_json(rel)
        ratio = d["median_time_ratio_to_full"]
        rows.append([
            f"`{d['knowledge']}`",
            worlds,
            with_policy(eval_args(rel), rel),
            f"**{rate(d['success_rate'])}**",
            rate(d["full_success_rate"]),
            "—" if ratio is None else f"{fixed(ratio, 2)}×",
            fixed(d["min_map_accuracy"], 3),
            "no replans" if d["replan_ms_median"] is None else f"{sig(d['replan_ms_median'])} / {sig(d['replan_ms_p99'])}",
            measured(rel),
        ])
    return table(["knowledge", "episodes", "command (`slither …`)", "success", "with the true map",
                  "median time ÷ true map's", "lowest map accuracy", "replan ms, median / p99",
                  "date · commit · machine"], rows)


# SPEC §10's suite, one committed `slither suite --json` per policy: (file, name in the tables,
# the `--policy` argument that reran it, "" for the shipped policy).
PREVIOUS_SUITE = "docs/suite/local-nav-0.5hz.json"
SUITE = [("docs/suite/shipped.json", "shipped RL actor", ""),
         ("docs/suite/gait12.json", "12-gait baseline", "policies/dagger-discrete.safetensors"),
         ("docs/suite/td3.json", "plain TD3", "policies/td3.safetensors"),
         (PREVIOUS_SUITE, "0.5 Hz RL actor", PREVIOUS_POLICY)]


def suite_reports() -> list[tuple[str, str, str, dict]]:
    """(file, name, --policy, report) of every committed suite run, all of one suite version and one case list."""
    out = []
    for rel, name, policy in SUITE:
        d = load_json(rel)
        if len(d["reports"]) != 1:
            raise ReportError(f"{rel} holds {len(d['reports'])} reports; the tables take one policy per file")
        out.append((rel, name, policy, d["reports"][0]))
    versions = {r["suite_version"] for _, _, _, r in out}
    cases = {tuple((row["tier"], row["case"]) for row in r["rows"]) for _, _, _, r in out}
    if len(versions) != 1 or len(cases) != 1:
        raise ReportError(f"the committed suites differ in version or cases ({sorted(versions)}): rerun them with one binary")
    return out


def suite_cell(row: dict, bold: bool = False) -> str:
    """'0.97 [0.92, 0.99], 3.76 s/m' of one suite row."""
    lo, hi = row["success_ci95"]
    value = f"**{rate(row['success_rate'])}**" if bold else rate(row["success_rate"])
    per_m = "" if row["median_time_per_m"] is None else f", {sig(row['median_time_per_m'])} s/m"
    return f"{value} [{fixed(lo, 2)}, {fixed(hi, 2)}]{per_m}"


def suite_separated(reports) -> list[str]:
    """'tier case' of the rows where the first two policies' 95 % intervals do not overlap."""
    (_, _, _, a), (_, _, _, b) = reports[0], reports[1]
    return [f"{x['tier']} {x['case']}" for x, y in zip(a["rows"], b["rows"])
            if x["success_ci95"][1] < y["success_ci95"][0] or y["success_ci95"][1] < x["success_ci95"][0]]


def block_readme_suite() -> list[str]:
    reports = suite_reports()
    names = [name for _, name, _, _ in reports]
    rows = []
    for k, row in enumerate(reports[0][3]["rows"]):
        target = f"≥ {fixed(row['target_success'], 2)}"
        met = "met" if dec(row["success_rate"]) >= dec(row["target_success"]) else "**missed**"
        rows.append([row["tier"], row["case"]] + [suite_cell(r["rows"][k], bold=(i == 0)) for i, (_, _, _, r) in enumerate(reports)]
                    + [f"{target}: {met}"])
    separated = suite_separated(reports)
    lines = [f"Suite version {reports[0][3]['suite_version']}; success with its 95 % Wilson interval and the median time "
             f"per metre of the reached runs; {reports[0][3]['rows'][0]['episodes']} episodes a case unless BENCHMARKS says "
             f"otherwise; measured {measured_many([(n, rel) for rel, n, _, _ in reports])}.", ""]
    lines += table(["tier", "case"] + names + ["target (shipped)"], rows)
    lines += ["", f"The shipped actor and the 12-gait baseline differ beyond their intervals on {len(separated)} of "
              f"{len(rows)} cases" + (f" ({', '.join(separated)})." if separated else ".")]
    return lines


CONFINED_SUITE = "docs/suite/confined-seed1.json"  # configs/confined.toml, seed 1 (DECISIONS, "A policy for confined spaces")


def confined_suite_test() -> str:
    """The confined-space candidate's suite against the shipped policy's, by the rule in DECISIONS, in words."""
    if not (DATA / CONFINED_SUITE).is_file():
        return ""
    ratio, _, below, above, candidate = suite_against(CONFINED_SUITE, "docs/suite/shipped.json")
    replaces = not below and (ratio <= dec("0.9") or bool(above))
    weakest = min(candidate["rows"], key=lambda r: dec(r["success_rate"]))
    return (f" The confined-space candidate (`configs/confined.toml`, seed 1, `{CONFINED_SUITE}`; {measured(CONFINED_SUITE)}): "
            f"its median time per metre is {fixed(ratio, 2)}× the shipped policy's; success below it beyond the intervals "
            f"in {', '.join(below) if below else 'no case'}, above in {', '.join(above) if above else 'no case'}; its "
            f"weakest case {weakest['tier']} {weakest['case']} {rate(weakest['success_rate'])}: by the rule in DECISIONS it "
            f"{'replaces' if replaces else 'does not replace'} the shipped policy"
            + ("." if replaces else "; it is kept as a named baseline, `--policy policies/confined.safetensors`."))


def block_bench_suite() -> list[str]:
    reports = suite_reports()
    rows = []
    for k, row in enumerate(reports[0][3]["rows"]):
        cells = []
        for _, _, _, r in reports:
            x = r["rows"][k]
            failures = ", ".join(f"{reason} {n}" for reason, n in x["failures"].items()) or "–"
            eff = "–" if x["median_path_efficiency"] is None else fixed(x["median_path_efficiency"], 2)
            cells.append(f"{suite_cell(x)}, eff. {eff}; {failures}")
        rows.append([f"{row['tier']} {row['case']}", code(f"eval {row['eval_args']}")] + cells)
    names = [f"{name}" for _, name, _, _ in reports]
    wall = "; ".join(f"{name} {minutes(r['wall_time_s'])} min" for _, name, _, r in reports)
    commands = ", ".join(code(f"suite --json{' --policy ' + pol if pol else ''}") for _, _, pol, _ in reports)
    wall += " (builds or tests ran beside each run, so these are bounds, not benchmarks)"
    lines = table(["case", "alone (`slither …`)"] + names, rows)
    lines += ["", f"Commands: {commands} (one file each in docs/suite/). Wall time of the whole suite: {wall}. "
              f"Measured {measured_many([(n, rel) for rel, n, _, _ in reports])}.{confined_suite_test()}"]
    return lines


# The paper's claims (quoted from its text) beside what slither measured.
GOAL_ONLY = "docs/eval/goal-only-m4-8.json"  # the shipped actor without A* waypoints, NAV's m4-8 episodes
# The end-to-end arm's policies on the same episodes: configs/end-to-end.toml's (the shipped 5 Hz recipe; the verdict's
# arm) and configs/end-to-end-0.5hz.toml's (the recipe shipped when the arm first ran), reported beside it.
END_TO_END = "docs/eval/end-to-end/e2e5-seed{s}-m4-8.json"
END_TO_END_05HZ = "docs/eval/end-to-end/e2e-seed{s}-m4-8.json"
E2E_SEEDS = (1, 2, 3)
COMPARE_TD3 = "docs/compare/compare.csv"
# The 4-hour rerun of configs/ddpg-paper-nets.toml (`--minutes 240`); its rows equal the first run's
# (docs/learning/ddpg-paper-nets, 60 min) as far as that went.
DDPG_PAPER = "docs/learning/ddpg-paper-nets-4h/metrics.csv"
# configs/ddpg-paper-lillicrap.toml, by seed (`train --config … --seed S`).
DDPG_LILLICRAP = [(1, "docs/learning/ddpg-paper-lillicrap/metrics.csv"), (2, "docs/learning/ddpg-paper-lillicrap-seed2/metrics.csv"),
                  (3, "docs/learning/ddpg-paper-lillicrap-seed3/metrics.csv")]
PAPER_STEPS = 3_000_000  # Fig. 22's "3M running steps"


def suite_row(case: str) -> dict:
    """The shipped policy's suite row of `case`."""
    report = load_json("docs/suite/shipped.json")["reports"][0]
    return next(r for r in report["rows"] if r["case"] == case)


def block_readme_claims() -> list[str]:
    rows = []
    # Training time.
    seed1 = metrics(f"{SHIPPED_RUNS[0]}/metrics.csv")
    first = first_at(seed1, "0.95")
    if first is None:
        raise ReportError(f"{SHIPPED_RUNS[0]}/metrics.csv never reaches 0.95: the training row needs rewriting")
    t0 = [r for r in load_json("docs/suite/shipped.json")["reports"][0]["rows"] if r["tier"] == "T0"]
    within_hour = dec(first["wall_s"]) < 3600
    rows.append(["\"our method learns to navigate in complex mazes within hours\"",
                 f"local success {rate(first['success_rate'])} after {decisions(first['env_steps'])} decisions, "
                 f"{minutes(first['wall_s'])} min on 2 cores; then the suite's T0 mazes "
                 + ", ".join(f"{r['case'].removeprefix('mazes ')} {rate(r['success_rate'])}" for r in t0),
                 code("train --config policies/local-nav.toml"), "holds, in minutes" if within_hour else "holds"])
    # Zero-shot deployment.
    shipped_rows = load_json("docs/suite/shipped.json")["reports"][0]["rows"]
    maps = [load_json(rl) for name, rl, _ in NAV if name in ("warehouse", "office")]
    papers = [r["success_rate"] for r in t0] + [m["success_rate"] for m in maps]
    weak = [r for r in shipped_rows if dec(r["success_rate"]) < dec("0.9")]
    rest = [r for r in shipped_rows if r["tier"] != "T0" and r not in weak]
    rows.append(["\"can be directly deployed to arbitrary new environments in a zero-shot fashion\"",
                 f"the paper's mazes (T0) and the committed maps {span(papers, rate)}; the suite's other cases "
                 f"{span([r['success_rate'] for r in rest], rate)}, except "
                 + ", ".join(f"{r['tier']} {r['case']} {rate(r['success_rate'])}" for r in weak),
                 code("suite"),
                 ("holds on the paper's worlds; " if all(dec(p) >= dec("0.97") for p in papers) else "does not hold on the paper's worlds; ")
                 + "not in " + ", ".join(f"{r['tier']} {r['case']}" for r in weak) if weak else "holds"])
    # The planner's value.
    planned, direct = load_json(NAV[1][1]), load_json(GOAL_ONLY)
    reasons = {}
    for f in direct["failures"]:
        reasons[f["reason"]] = reasons.get(f["reason"], 0) + 1
    why = ", ".join(f"{n} `{r}`" for r, n in sorted(reasons.items()))
    direct_speed = "" if direct["median_time_per_m"] is None else f", {sig(direct['median_time_per_m'])} s/m"
    # The rule (DECISIONS, "The planner's value"): it holds when each arm
    # without a plan is below the hierarchy beyond the 95 % intervals.
    planned_lo = wilson(*successes(planned))[0]
    holds = wilson(*successes(direct))[1] < planned_lo

    def pooled(pattern: str) -> tuple[list, str, float]:
        """The arm's files, '0.42 [0.34, 0.50], 7.20 s/m' pooled over its seeds, and its upper bound."""
        files = [(seed, pattern.format(s=seed)) for seed in E2E_SEEDS if (DATA / pattern.format(s=seed)).is_file()]
        if not files:
            return [], "", 1.0
        wins, n = map(sum, zip(*(successes(load_json(f)) for _, f in files)))
        lo, hi = wilson(wins, n)
        speeds = [load_json(f)["median_time_per_m"] for _, f in files if load_json(f)["median_time_per_m"] is not None]
        return files, (f"{fixed(wins / n, 2)} [{fixed(lo, 2)}, {fixed(hi, 2)}]"
                       + (f", {sig(statistics.median(speeds))} s/m" if speeds else "")), hi

    e2e, e2e_result, e2e_hi = pooled(END_TO_END)
    e2e_half, half_result, _ = pooled(END_TO_END_05HZ)
    e2e_text = ""
    if e2e:
        e2e_text = (f"; an end-to-end policy trained on whole mazes with the scan's sector minima "
                    f"(`configs/end-to-end.toml`, seed{'s' if len(e2e) > 1 else ''} "
                    f"{', '.join(str(seed) for seed, _ in e2e)}, the same goal alone) {e2e_result}"
                    + (f"; on the 0.5 Hz recipe {half_result}" if e2e_half else ""))
        holds = holds and e2e_hi < planned_lo
    rows.append(["\"the global planning module decomposes complex navigation problems into reusable simple local "
                 "navigation problems\"",
                 f"mazes {maze_span(GOAL_ONLY)}, {direct['episodes']} episodes: with A* waypoints {nav_result(NAV[1][1])}; "
                 f"the same policy steering for the goal alone {rate(direct['success_rate'])}{direct_speed}"
                 + (f" ({why})" if why else "") + e2e_text,
                 code(eval_args(GOAL_ONLY)), "holds" if holds else "does not hold here"])
    # 0.5 Hz.
    arms = {hz: rate_arm(hz) for hz in RATES_HZ}
    paper = arms[PAPER_RATE_HZ]
    better = better_rates(arms)
    wall = {h: statistics.median(a["wall_s"]) for h, a in arms.items()}
    per_rate = "; ".join(
        f"{h} Hz {rate(a['local_pooled'][0] / a['local_pooled'][1])} / {rate(a['maze_pooled'][0] / a['maze_pooled'][1])}"
        f" / {sig(a['spm_median'])} s/m / {minutes(wall[h])} min" for h, a in arms.items())
    if better:
        best = better[0]
        verdict = (f"does not hold here: the cost is per simulated second ({span(list(wall.values()), minutes)} min at "
                   f"every rate), and {best} Hz learns as well and navigates mazes "
                   f"{fixed(paper['spm_median'] / arms[best]['spm_median'], 1)}× faster")
    else:
        verdict = "holds: no other rate does better"
    rows.append(["\"we let RL algorithm learn at a frequency of 0.5Hz … this design enables the RL algorithm to run "
                 "more efficiently by reducing the rolling out length\"",
                 f"the 0.5 Hz recipe at 0.25–5 Hz, the same per simulated second, seeds 1–3 (local success / maze "
                 f"success / maze s/m / median training minutes): {per_rate} — [figure]({RATE_FIGURE})",
                 code("train --config configs/decision-rate-<R>hz.toml --seed S"), verdict])
    # Fig. 22.
    curves = load_csv(COMPARE_TD3)
    rate_of = {}
    for agent in ("rl-cpg", "joint-space"):
        last = [r for r in curves if r["agent"] == agent][-1]
        rate_of[agent] = (dec(last["env_steps"]) / dec(last["wall_s"]), dec(last["wall_s"]))
    cpg_first = next((r for r in curves if r["agent"] == "rl-cpg" and dec(r["success_rate"]) >= dec("0.9")), None)
    joint_best = max(dec(r["success_rate"]) for r in curves if r["agent"] == "joint-space")
    hours = {a: fixed(PAPER_STEPS / r / 3600, 1) for a, (r, _) in rate_of.items()}
    reached = f"RL-CPG reaches 0.9 local success in {minutes(cpg_first['wall_s'])} min" if cpg_first else \
        "RL-CPG never reaches 0.9 local success"
    cheaper = "joint-space" if rate_of["joint-space"][0] > rate_of["rl-cpg"][0] else "RL-CPG"

    rows.append(["\"we compare the training time of both schemes … with 3M running steps … the RL-CPG method "
                 "significantly reduces the training time\" (Fig. 22)",
                 f"3M steps, extrapolated from the rates of a {minutes(rate_of['rl-cpg'][1])}-min run each: RL-CPG "
                 f"{hours['rl-cpg']} h (a step is a 2 s decision), joint space {hours['joint-space']} h (a step is 20 ms): "
                 f"per step the {cheaper} agent is the cheaper; at equal wall time {reached}, joint space never passes "
                 f"{fixed(joint_best, 2)} — [figure]({FIG22_FIGURE})",
                 code("compare --budget-minutes 30 --n-step 3 --evaluations 20 --cpg-agent td3"),
                 ("holds in kind: less time to learn the task, not less time per step" if cheaper == "joint-space" else "holds")
                 if cpg_first and dec(joint_best) < dec("0.9") else "does not hold here"])
    # DDPG: the paper's networks with slither's settings, and with the DDPG paper's.
    ddpg = metrics(DDPG_PAPER)
    best = max(r["success_rate"] for r in ddpg)
    runs = [(seed, metrics(rel)) for seed, rel in DDPG_LILLICRAP]
    firsts = [(seed, first_at(m, "0.5"), first_at(m, "0.9"), m) for seed, m in runs]

    def seed_reached(seed: int, l50: dict | None, l90: dict | None, m: list[dict]) -> str:
        text = f"seed {seed}: 0.5 after {decisions(l50['env_steps'])} decisions" if l50 else f"seed {seed}: never 0.5"
        return text + (f", 0.9 after {decisions(l90['env_steps'])} ({minutes(l90['wall_s'])} min, "
                       f"{fixed(dec(l90['env_steps']) / dec(40_000 * 80) * 100, 1)} % of 40k episodes of 80 decisions)"
                       if l90 else f", at best {fixed(max(r['success_rate'] for r in m), 2)}")
    reached = "; ".join(seed_reached(*f) for f in firsts)
    l90s = [l90 for _, _, l90, _ in firsts]
    all90 = all(l90s)
    rows.append(["\"The total number of episodes is 40k that can be trained in a few hours. DDPG algorithm is "
                 "adopted\"",
                 f"DDPG on the paper's networks with the DDPG paper's settings, {reached}; with slither's settings "
                 f"(`configs/ddpg-paper-nets.toml`) at best {fixed(best, 2)} in {decisions(ddpg[-1]['env_steps'])} "
                 f"decisions ({minutes(ddpg[-1]['wall_s'])} min)",
                 code("train --config configs/ddpg-paper-lillicrap.toml"),
                 "holds, in minutes" if all90 and all(dec(l["wall_s"]) < 3600 for l in l90s) else "holds" if all90 else
                 "not shown here: the runs stopped early"])
    # Ego-centric sensing.
    t3 = suite_row("clutter 4 + realistic")
    rows.append(["\"the robot uses ego-centric perception in training, which can be collected directly from on-body "
                 "sensors\"",
                 f"with realistic IMU noise and bias, attitude and position errors and 50 ms latency, among rocks: "
                 f"{rate(t3['success_rate'])} [{fixed(t3['success_ci95'][0], 2)}, {fixed(t3['success_ci95'][1], 2)}] (T3)",
                 code(f"eval {t3['eval_args']}"), "holds" if dec(t3["success_rate"]) >= dec("0.9") else "does not hold here"])
    lines = table(["the paper says", "measured here", "command (`slither …`)", "verdict"], rows)
    sources = [("training", f"{SHIPPED_RUNS[0]}/metrics.csv"), ("suite", "docs/suite/shipped.json"),
               ("goal only", GOAL_ONLY)]
    rate_evals = [f for a in arms.values() for f in a["files"] if f.endswith(".json")]
    summaries = {"decision rate": measured_summary(rate_evals)} | ({"end to end": measured_summary([f for _, f in e2e + e2e_half])} if e2e else {})
    sources += [("Fig. 22", COMPARE_TD3), ("DDPG", DDPG_PAPER), ] + [(f"DDPG, the DDPG paper's settings, seed {seed}", rel) for seed, rel in DDPG_LILLICRAP]
    extra = "; ".join(f"{what}: {src}" for what, src in summaries.items())
    return lines + ["", f"Measured {measured_many(sources)}; {extra}."]


# ---------------------------------------------------------------- blocks and files

BLOCKS = {
    "README.md": {
        "readme-results": block_readme_results,
        "readme-suite": block_readme_suite,
        "readme-claims": block_readme_claims,
    },
    "docs/BENCHMARKS.md": {
        "bench-learning-shipped": block_bench_learning_shipped,
        "bench-learning-baseline": block_bench_learning_baseline,
        "bench-learning-methods": block_bench_learning_methods,
        "bench-compare-td3": block_bench_compare_td3,
        "bench-compare-shipped": block_bench_compare_shipped,
        "bench-navigation": block_bench_navigation,
        "bench-navigate-100x100": block_bench_navigate,
        "bench-terrain-gaits": block_bench_terrain_gaits,
        "bench-terrain-slopes": block_bench_terrain_slopes,
        "bench-terrain-mazes": block_bench_terrain_mazes,
        "bench-terrain-frames": block_bench_terrain_frames,
        "bench-decision-rate": block_bench_decision_rate,
        "bench-knowledge": block_bench_knowledge,
        "bench-suite": block_bench_suite,
    },
}

MARKER = re.compile(r"^<!-- report:(begin|end) ([a-z0-9-]+) -->$")


def regenerate(text: str, blocks: dict, name: str) -> tuple[str, list[str]]:
    """The file with every block rewritten, and the problems (missing or unknown markers)."""
    lines = text.split("\n")
    out, problems, seen = [], [], set()
    i = 0
    while i < len(lines):
        m = MARKER.match(lines[i])
        if not m:
            out.append(lines[i])
            i += 1
            continue
        kind, block = m.groups()
        if kind == "end":
            problems.append(f"{name}:{i + 1}: `report:end {block}` without its begin")
            out.append(lines[i])
            i += 1
            continue
        end = next((j for j in range(i + 1, len(lines)) if lines[j] == f"<!-- report:end {block} -->"), None)
        if end is None:
            problems.append(f"{name}:{i + 1}: `report:begin {block}` without its end")
            out.append(lines[i])
            i += 1
            continue
        if block not in blocks:
            problems.append(f"{name}:{i + 1}: unknown block {block!r}")
            out += lines[i:end + 1]
        else:
            seen.add(block)
            out += [lines[i]] + blocks[block]() + [lines[end]]
        i = end + 1
    for block in blocks:
        if block not in seen:
            problems.append(f"{name}: block {block!r} is missing (add its report:begin/end markers)")
    return "\n".join(out), problems


def main(argv: list[str] | None = None) -> int:
    global DATA
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="exit 1 with a diff if a generated block is stale")
    ap.add_argument("--root", type=Path, default=REPO, help="where README.md and docs/BENCHMARKS.md are")
    ap.add_argument("--data", type=Path, default=REPO, help="the repository the data are read from")
    args = ap.parse_args(argv)
    DATA = args.data.resolve()
    for f in (load_json, load_toml, load_csv, file_commit, policy_names, check_history, uncommitted):
        f.cache_clear()
    stale = False
    try:
        results = []
        for rel, blocks in BLOCKS.items():
            target = args.root / rel
            if not target.is_file():
                raise ReportError(f"missing {target}")
            old = target.read_text(encoding="utf-8")
            new, problems = regenerate(old, blocks, rel)
            results.append((rel, target, old, new, problems))
        for rel, draw in FIGURES.items():
            target = args.root / rel
            old = target.read_text(encoding="utf-8") if target.is_file() else ""
            results.append((rel, target, old, draw(), []))
    except ReportError as e:
        print(f"docs/report.py: {e}", file=sys.stderr)
        return 2
    for rel, target, old, new, problems in results:
        for p in problems:
            print(f"docs/report.py: {p}", file=sys.stderr)
            stale = True
        if new == old:
            continue
        if args.check and rel in FIGURES:
            stale = True
            print(f"docs/report.py: the figure {rel} differs from the one the data draw", file=sys.stderr)
        elif args.check:
            stale = True
            sys.stdout.writelines(difflib.unified_diff(
                old.splitlines(keepends=True), new.splitlines(keepends=True),
                fromfile=f"{rel} (committed)", tofile=f"{rel} (generated from the data)"))
        else:
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(new, encoding="utf-8")
            print(f"docs/report.py: rewrote {rel}", file=sys.stderr)
    if stale and args.check:
        print("docs/report.py: generated blocks are stale; run `python3 docs/report.py` and commit the result",
              file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
