"""examples/python/pycma_biped.py end to end on a tiny problem (the
adoption scenario's robot with t_pre = 0.2 s, 2 runs, 3 generations): its
files, its seeds, the best's round trip through nepso.biped.evaluate, and
byte-identical CSVs after a clean stop and after a kill -9. Skipped where
pycma (`cma`) is not installed."""

import csv
import os
import re
import signal
import subprocess
import sys
import time
import warnings

import pytest

import nepso
from nepso import biped

from conftest import ROOT

with warnings.catch_warnings():
    warnings.filterwarnings("ignore", message="Could not import matplotlib")
    pytest.importorskip("cma")

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

SCRIPT = ROOT / "examples" / "python" / "pycma_biped.py"
SCENARIO = ROOT / "scenarios" / "cpg-study" / "adoption-context.toml"
GENERATIONS, POPSIZE = 3, 13
CSVS = ["runs.csv", "curves.csv", "run-bests.csv"]


@pytest.fixture(scope="module")
def scenario(tmp_path_factory):
    text = SCENARIO.read_text()
    for old, new in [(r"(?m)^t_pre = .*$", "t_pre = 0.2"), (r"(?m)^runs = .*$", "runs = 2")]:
        text, n = re.subn(old, new, text)
        assert n == 1, old
    path = tmp_path_factory.mktemp("scenario") / "tiny.toml"
    path.write_text(text)
    return path


def command(scenario, out, *extra):
    return [sys.executable, str(SCRIPT), "--scenario", str(scenario), "--out", str(out),
            "--generations", str(GENERATIONS), "--quiet", *extra]


def run(scenario, out, *extra, rc=0):
    p = subprocess.run(command(scenario, out, *extra), capture_output=True, text=True, timeout=300)
    assert p.returncode == rc, f"{p.stdout}\n{p.stderr}"
    return p


def outputs(out):
    return {name: (out / name).read_bytes() for name in CSVS}


@pytest.fixture(scope="module")
def whole(scenario, tmp_path_factory):
    out = tmp_path_factory.mktemp("whole")
    run(scenario, out)
    return out


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_files_columns_and_seeds(scenario, whole):
    config = tomllib.loads(scenario.read_text())["biped"]
    names = biped.parameter_names(config)
    assert sorted(p.name for p in whole.iterdir()) == [
        "checkpoints", "curves.csv", "environment.txt", "run-bests.csv", "runs", "runs.csv"]
    assert list((whole / "checkpoints").iterdir()) == []
    assert sorted(p.name for p in (whole / "runs").iterdir()) == ["run-00.json", "run-01.json"]
    assert (whole / "runs.csv").read_text().splitlines()[0] == "run,seed,pycma_seed,evaluations,final,tag,torso_x,s_max"
    assert (whole / "curves.csv").read_text().splitlines()[0] == "run,generation,evaluations,best_fitness"
    assert (whole / "run-bests.csv").read_text().splitlines()[0] == "run," + ",".join(names)
    env = (whole / "environment.txt").read_text()
    assert [line.split()[0] for line in env.splitlines()] == ["python", "numpy", "cma", "nepso"]

    runs, curves = rows(whole / "runs.csv"), rows(whole / "curves.csv")
    assert [int(r["run"]) for r in runs] == [0, 1]
    for r in runs:
        i = int(r["run"])
        seed = nepso.run_seed(1444, "pycma", i)
        assert int(r["seed"]) == seed and int(r["pycma_seed"]) == seed % (2**32 - 1) + 1
        assert int(r["evaluations"]) == GENERATIONS * POPSIZE
        curve = [c for c in curves if int(c["run"]) == i]
        assert [int(c["generation"]) for c in curve] == list(range(1, GENERATIONS + 1))
        assert [int(c["evaluations"]) for c in curve] == [POPSIZE * g for g in range(1, GENERATIONS + 1)]
        best = [float(c["best_fitness"]) for c in curve]
        assert best == sorted(best)
        assert float(r["final"]) == max(best)
        assert r["tag"] in ("eq27", "eq28") or r["tag"].startswith("failed:")


def test_best_params_round_trip(scenario, whole):
    config = tomllib.loads(scenario.read_text())["biped"]
    names = biped.parameter_names(config)
    lo_hi = dict(zip(names, biped.parameter_bounds(config)))
    runs = {r["run"]: r for r in rows(whole / "runs.csv")}
    for p in rows(whole / "run-bests.csv"):
        params = {n: float(p[n]) for n in names}
        assert all(lo_hi[n][0] <= v <= lo_hi[n][1] for n, v in params.items())
        got = biped.evaluate(params, config)
        r = runs[p["run"]]
        assert repr(got["fitness"]) == r["final"]
        assert got["branch"] == r["tag"]
        for k in ["torso_x", "s_max"]:
            assert ("" if got[k] is None else repr(got[k])) == r[k]


def test_clean_stop_and_resume_give_the_same_bytes(scenario, whole, tmp_path):
    out = tmp_path / "stopped"
    # Two generations, then stop as after a Ctrl-C: run 0 checkpointed.
    p = run(scenario, out, "--stop-after", "2", rc=130)
    assert "run the same command again to continue" in p.stderr
    assert sorted(q.name for q in (out / "checkpoints").iterdir()) == ["run-00.pkl"]
    assert list((out / "runs").iterdir()) == []
    # Resumed: run 0 ends, run 1 stops after its first generation (a
    # checkpoint written by a resumed process).
    run(scenario, out, "--stop-after", "2", rc=130)
    assert sorted(q.name for q in (out / "checkpoints").iterdir()) == ["run-01.pkl"]
    assert [r["run"] for r in rows(out / "runs.csv")] == ["0"]
    run(scenario, out)
    assert list((out / "checkpoints").iterdir()) == []
    assert outputs(out) == outputs(whole)
    # A finished folder is left as it is.
    run(scenario, out)
    assert outputs(out) == outputs(whole)


def test_kill_and_resume_give_the_same_bytes(scenario, whole, tmp_path):
    out = tmp_path / "killed"
    child = subprocess.Popen(command(scenario, out), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    start = time.monotonic()
    while not any((out / "checkpoints").glob("run-*.pkl")) and child.poll() is None:
        assert time.monotonic() - start < 120, "no checkpoint"
        time.sleep(0.001)
    os.kill(child.pid, signal.SIGKILL)
    child.wait()
    # Resumed from whatever the kill left (almost always a checkpoint).
    run(scenario, out)
    assert outputs(out) == outputs(whole)


def test_a_different_budget_is_refused(scenario, whole):
    cmd = [sys.executable, str(SCRIPT), "--scenario", str(scenario), "--out", str(whole), "--generations", "4"]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert p.returncode != 0 and "generations" in p.stderr and "use another --out" in p.stderr
