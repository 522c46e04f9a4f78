"""Tests of docs/report.py, the generator of the results tables (no Rust needed).

    python3 -m pytest -q docs/test_report.py    # where pytest is installed
    python3 docs/test_report.py                 # anywhere: runs the same tests

Standard library only besides pytest, which is optional.
"""

import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

DOCS = Path(__file__).resolve().parent
REPO = DOCS.parent
REPORT = DOCS / "report.py"
sys.path.insert(0, str(DOCS))
FIGURES = list(__import__("report").FIGURES)  # the generated figures, relative to the repository
BLOCK = re.compile(r"<!-- report:begin readme-results -->\n(.*?)<!-- report:end readme-results -->", re.S)


def report(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(REPORT), *args], capture_output=True, text=True, cwd=REPO)


def copy_docs(root: Path) -> None:
    """README.md, docs/BENCHMARKS.md and the generated figures of the repository, under `root`."""
    (root / "docs").mkdir()
    shutil.copy(REPO / "README.md", root / "README.md")
    shutil.copy(DOCS / "BENCHMARKS.md", root / "docs" / "BENCHMARKS.md")
    for rel in FIGURES:
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(REPO / rel, root / rel)


def test_committed_blocks_are_up_to_date():
    r = report("--check")
    assert r.returncode == 0, f"--check failed (exit {r.returncode}):\n{r.stdout}\n{r.stderr}"
    assert r.stdout == "", r.stdout


def test_generation_is_deterministic():
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        copy_docs(root)
        r = report("--root", str(root))
        assert r.returncode == 0, r.stderr
        first = (root / "README.md").read_text(encoding="utf-8"), (root / "docs" / "BENCHMARKS.md").read_text(encoding="utf-8")
        r = report("--root", str(root))
        assert r.returncode == 0, r.stderr
        second = (root / "README.md").read_text(encoding="utf-8"), (root / "docs" / "BENCHMARKS.md").read_text(encoding="utf-8")
        assert first == second


def test_check_fails_on_an_altered_number_and_the_rewrite_restores_it():
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        copy_docs(root)
        readme = root / "README.md"
        text = readme.read_text(encoding="utf-8")
        block = BLOCK.search(text)
        assert block, "README.md has no readme-results block"
        # The first success rate or time per metre in the generated table, one digit changed.
        number = re.search(r"\d+\.\d\d s/m", block.group(1))
        assert number, "no 's/m' figure in the generated block"
        old = number.group(0)
        new = old[:-5] + str((int(old[-5]) + 1) % 10) + old[-4:]
        start = block.start(1) + number.start()
        altered = text[:start] + new + text[start + len(old):]
        assert altered != text
        readme.write_text(altered, encoding="utf-8")

        r = report("--check", "--root", str(root))
        assert r.returncode == 1, f"--check passed on an altered number ({old} -> {new}):\n{r.stdout}{r.stderr}"
        diff = r.stdout.splitlines()
        assert any(line.startswith("-") and new in line for line in diff), r.stdout
        assert any(line.startswith("+") and old in line for line in diff), r.stdout
        assert readme.read_text(encoding="utf-8") == altered, "--check must not write"

        r = report("--root", str(root))
        assert r.returncode == 0, r.stderr
        assert readme.read_text(encoding="utf-8") == text
        assert report("--check", "--root", str(root)).returncode == 0


def test_check_fails_on_an_altered_figure_and_the_rewrite_restores_it():
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        copy_docs(root)
        figure = root / FIGURES[0]
        text = figure.read_text(encoding="utf-8")
        dot = re.search(r'<circle cx="([0-9.]+)"', text)
        assert dot, "no dot in the figure"
        altered = text[:dot.start(1)] + str(float(dot.group(1)) + 1.0) + text[dot.end(1):]
        figure.write_text(altered, encoding="utf-8")
        r = report("--check", "--root", str(root))
        assert r.returncode == 1 and FIGURES[0] in r.stderr, r.stderr
        assert figure.read_text(encoding="utf-8") == altered, "--check must not write"
        r = report("--root", str(root))
        assert r.returncode == 0, r.stderr
        assert figure.read_text(encoding="utf-8") == text
        assert report("--check", "--root", str(root)).returncode == 0


def test_check_fails_when_a_block_is_missing():
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        copy_docs(root)
        bench = root / "docs" / "BENCHMARKS.md"
        text = bench.read_text(encoding="utf-8")
        assert "<!-- report:begin bench-navigation -->" in text
        bench.write_text(text.replace("<!-- report:begin bench-navigation -->", ""), encoding="utf-8")
        r = report("--check", "--root", str(root))
        assert r.returncode == 1
        assert "bench-navigation" in r.stderr


def test_benchmarks_stays_within_400_lines():
    lines = (DOCS / "BENCHMARKS.md").read_text(encoding="utf-8").count("\n")
    assert lines <= 400, f"docs/BENCHMARKS.md has {lines} lines; merge or move text to keep it a reference of 400"


def test_the_decision_rate_verdict_is_the_rule_in_decisions():
    import report as generator
    from decimal import Decimal

    def arm(local: tuple, maze: tuple, spm: str) -> dict:
        return {"local_pooled": (0, 1, local), "maze_pooled": (0, 1, maze), "spm_median": Decimal(spm)}

    paper = arm((0.95, 1.0), (0.93, 1.0), "4.0")
    same = ((0.95, 1.0), (0.93, 1.0))
    # Time per metre: at most 0.9× is better, at least 1.1× worse, between alike (bounds included).
    assert generator.rate_verdict(arm(*same, "3.6"), paper) == "better"
    assert generator.rate_verdict(arm(*same, "3.61"), paper) == "alike"
    assert generator.rate_verdict(arm(*same, "4.39"), paper) == "alike"
    assert generator.rate_verdict(arm(*same, "4.4"), paper) == "worse"
    # A pooled success below beyond the intervals is worse however fast; touching intervals are not below.
    assert generator.rate_verdict(arm((0.80, 0.949), (0.93, 1.0), "1.0"), paper) == "worse"
    assert generator.rate_verdict(arm((0.95, 1.0), (0.80, 0.929), "1.0"), paper) == "worse"
    assert generator.rate_verdict(arm((0.80, 0.95), (0.80, 0.93), "1.0"), paper) == "better"


def remeasure(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(DOCS / "remeasure.py"), *args], capture_output=True, text=True, cwd=REPO)


def test_remeasure_lists_every_committed_evaluation_of_the_shipped_policy():
    import hashlib
    shipped = hashlib.sha256((REPO / "policies/local-nav.safetensors").read_bytes()).hexdigest()
    expected = set()
    for f in (REPO / "docs").rglob("*.json"):
        d = json.loads(f.read_text(encoding="utf-8"))
        p = d.get("provenance") if isinstance(d, dict) else None
        rel = str(f.relative_to(REPO))
        if isinstance(p, dict) and (p.get("policy") or {}).get("sha256") == shipped and not rel.startswith(
                ("docs/eval/rate/", "docs/eval/terrain/frame-")):
            expected.add(rel)
    r = remeasure()
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    # The ablation arms that measured the shipped policy as one arm keep it.
    for kept in ("docs/eval/rate/rate-0.5hz-seed1-m4-8.json", "docs/eval/terrain/frame-robot-s1-flat.json"):
        assert (REPO / kept).is_file() and not any(line.endswith(f"> {kept}") for line in lines), kept
    listed = {line.rsplit(" > ", 1)[1] for line in lines}
    assert listed == expected | {"docs/suite/shipped.json"}, listed ^ (expected | {"docs/suite/shipped.json"})
    for line in lines:
        assert re.match(r"slither (eval|navigate|suite) ", line), line
        assert " --policy policies/local-nav.safetensors" in line and " --json" in line, line
    # The local evaluation's command is the one BENCHMARKS prints for it.
    assert "slither eval --local --episodes 300 --seed 7 --policy policies/local-nav.safetensors --json > " \
           "docs/eval/rl-local300.json" in lines


def test_remeasure_writes_what_the_binary_prints_and_keeps_a_file_whose_run_failed():
    with tempfile.TemporaryDirectory() as tmp:
        fake = Path(tmp) / "slither"
        # Prints the committed mazes 4-8 evaluation with its arguments added (for any mazes call, so the
        # 12-20 one comes back with another world), and fails without output for the local evaluation.
        fake.write_text("#!/usr/bin/env python3\nimport json, sys\n"
                        "if '--local' in sys.argv: sys.exit(2)\n"
                        "d = json.load(open('docs/eval/rl-m4-8.json')); d['args'] = sys.argv[1:]\n"
                        "print('progress for people'); print(json.dumps(d))\n", encoding="utf-8")
        fake.chmod(0o755)
        out = Path(tmp) / "out"
        r = remeasure("--run", str(fake), "--policy", "other.safetensors", "--out", str(out),
                      "--only", "docs/eval/rl-m4-8.json", "--only", "docs/eval/rl-local300.json",
                      "--only", "docs/eval/rl-m12-20.json")
        assert r.returncode == 1 and "rl-local300.json: exit 2" in r.stderr, r.stderr
        assert "rl-m12-20.json: the rerun measured another world; not written" in r.stderr, r.stderr
        written = json.loads((out / "docs/eval/rl-m4-8.json").read_text(encoding="utf-8"))
        assert written["args"][-3:] == ["--policy", str(REPO / "other.safetensors"), "--json"], written["args"]
        assert not (out / "docs/eval/rl-local300.json").exists() and not (out / "docs/eval/rl-m12-20.json").exists()
    r = remeasure("--policy", "other.safetensors")
    assert r.returncode == 2 and "--policy needs --out" in r.stderr


def test_remeasure_takes_a_world_the_newer_binary_records_more_of_as_the_same():
    sys.path.insert(0, str(DOCS))
    import remeasure as rm
    old = {"episodes": 20, "provenance": {"seed": 0, "world": {"kind": "mazes", "sides": [12, 20]}}}
    more = {"episodes": 20, "provenance": {"seed": 0, "world": {"kind": "mazes", "sides": [12, 20], "cell_m": 3.0}}}
    assert rm.same_measurement(old, more) is None
    other = {"episodes": 20, "provenance": {"seed": 0, "world": {"kind": "mazes", "sides": [4, 8], "cell_m": 3.0}}}
    assert rm.same_measurement(old, other) == "world"
    smaller = {"episodes": 20, "provenance": {"seed": 0, "world": {"kind": "mazes", "sides": [12, 20], "cell_m": 2.0}}}
    assert rm.same_measurement(old, smaller) == "world", "a key the old file lacks must hold its implied value"
    assert rm.same_measurement(old, {**more, "episodes": 50}) == "number of episodes"
    assert rm.same_measurement(old, {**more, "provenance": {**more["provenance"], "seed": 1}}) == "seed"


if __name__ == "__main__":
    tests = [(name, f) for name, f in sorted(globals().items()) if name.startswith("test_") and callable(f)]
    failed = 0
    for name, f in tests:
        try:
            f()
        except Exception as e:  # noqa: BLE001 - report every failure, then exit 1
            failed += 1
            print(f"FAIL {name}: {type(e).__name__}: {e}")
        else:
            print(f"ok   {name}")
    print(f"{len(tests) - failed} passed, {failed} failed")
    sys.exit(1 if failed else 0)
