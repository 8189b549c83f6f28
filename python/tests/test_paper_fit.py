"""NEPSO as a new user meets it: no argument but the box and a seed, the
paper-fit profile, Table 5's parameters; and the same numbers as the
committed paper-fit Table 8 scenario (the Python package's promise in docs/python.md)."""

import csv

import numpy as np
import pytest

import nepso
from nepso import functions as fn

from conftest import ROOT

SCENARIO = ROOT / "scenarios/paper-fit/table8-griewank.toml"
CURVES = ROOT / "results/paper-fit/table8-griewank/curves.csv"


def test_nepso_with_no_other_argument_runs():
    opt = nepso.Optimizer("nepso", fn.griewank_paper.bounds(10), seed=1)
    x, f = opt.run(fn.griewank_paper)
    assert opt.done and x.shape == (10,) and f == opt.best_f
    assert np.isfinite(f) and f < 10.0  # the literal reading's typical result is about 40


def curve_of(opt, f):
    """The best so far at the end of every generation, as curves.csv rows."""
    out, last = [], opt.generation
    while not opt.done:
        opt.tell(f(opt.ask()))
        if opt.generation != last:  # asynchronous: an ask is one particle
            last = opt.generation
            out.append((opt.generation, opt.evaluations, opt.best_f))
    return out


def committed(method, run):
    with open(CURVES, newline="") as fh:
        return [
            (int(r["generation"]), int(r["evaluations"]), float(r["best_fitness"]))
            for r in csv.DictReader(fh)
            if r["method"] == method and int(r["run"]) == run
        ]


@pytest.mark.parametrize("run", [0, 57])
def test_the_default_nepso_is_the_paper_fit_scenarios_nepso(run):
    text = SCENARIO.read_text()
    # The scenario this compares with: the paper-fit profile in one line,
    # seed 2002, paired seeding, the standard Griewank in 10-D.
    assert 'profile = "paper-fit"' in text and "seed = 2002" in text
    assert 'seeding = "paired"' in text and 'function = "griewank"' in text
    f = fn.griewank
    bounds = f.bounds(10)
    # Seeded the same way as run `run` of its NEPSO: the method's stream,
    # and the initial swarm of paired seeding. Nothing else is given.
    opt = nepso.Optimizer(
        "nepso",
        bounds,
        seed=nepso.run_seed(2002, "NEPSO", run),
        init_seed=nepso.init_seed(2002, run, 30, bounds),
    )
    want = committed("NEPSO", run)
    assert len(want) == 51
    assert curve_of(opt, f) == want
