"""nepso.biped against `nepso evaluate`, and its errors."""

import re
import sys

import numpy as np
import pytest

import nepso
from nepso import biped

from conftest import ROOT, run_cli

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

GAIT = ROOT / "scenarios" / "gaits" / "walker-es-seed3.toml"


@pytest.fixture(scope="module")
def gait():
    data = tomllib.loads(GAIT.read_text())
    return data["params"], data["biped"]


def short(config, t_pre=2.0):
    c = {k: (dict(v) if isinstance(v, dict) else v) for k, v in config.items()}
    c.setdefault("sim", {})["t_pre"] = t_pre
    return c


def test_fitness_is_exactly_the_clis(gait):
    params, config = gait
    out = run_cli("evaluate", str(GAIT))
    cli = {m.group(1): m.group(2) for m in re.finditer(r"^(\w+)\s+(\S+)", out, re.M)}
    r = biped.evaluate(params, config)
    assert r["fitness"] == float(cli["fitness"])
    assert r["branch"] == cli["branch"] == "eq28"
    assert r["stayed_up"] is True and r["error"] is None
    for k in ["torso_x", "left_foot_x", "right_foot_x", "torso_z", "s_max"]:
        # The CLI prints these rounded to 6 decimals.
        assert f"{r[k]:.6f}" == cli[k], k
    # The same episode in a sandboxed child gives the same bits.
    iso = biped.evaluate(params, dict(config, isolate=True))
    assert iso["fitness"] == r["fitness"]


def test_trajectory_arrays(gait):
    params, config = gait
    c = short(config, 0.5)
    r = biped.evaluate(params, c, trajectory=True)
    t = r["trajectory"]
    n = t["time"].shape[0]
    assert n >= 400
    assert t["torso"].shape == (n, 3) and t["left_foot"].shape == (n, 3)
    assert t["anchors"].shape == (n, 6, 3)
    assert t["angles"].shape == (n, 10) and t["targets"].shape == (n, 10)
    assert t["contacts"].shape == (n,)
    assert np.all(np.diff(t["time"]) > 0)
    assert r["fitness"] == biped.evaluate(params, c)["fitness"]
    assert "trajectory" not in biped.evaluate(params, c)
    # Sandboxed, with the trajectory sent back from the child.
    r2 = biped.evaluate(params, dict(c, isolate=True), trajectory=True)
    assert r2["fitness"] == r["fitness"]
    assert np.array_equal(r2["trajectory"]["torso"], t["torso"])


def test_evaluate_many_keeps_input_order(gait):
    params, config = gait
    c = short(config)
    names = biped.parameter_names(c)
    bounds = dict(zip(names, biped.parameter_bounds(c)))
    rng = np.random.default_rng(1)
    batch = [params]
    for _ in range(3):
        p = {}
        for k, v in params.items():
            lo, hi = bounds[k]
            p[k] = float(np.clip(v + rng.normal(0, 0.05) * (hi - lo), lo, hi))
        batch.append(p)
    many = biped.evaluate_many(batch, dict(c, isolate=True))
    one = [biped.evaluate(p, c)["fitness"] for p in batch]
    assert [m["fitness"] for m in many] == one
    assert len(set(one)) > 1


def test_bad_input_gives_the_clis_message(gait):
    params, config = gait
    with pytest.raises(ValueError, match=r"unknown parameter `nope` \(known: "):
        biped.evaluate(dict(params, nope=1.0), config)
    p = dict(params)
    missing = next(iter(p))
    del p[missing]
    with pytest.raises(ValueError, match=rf"parameter `{missing}` missing"):
        biped.evaluate(p, config)
    with pytest.raises(ValueError, match="pass unchecked=True"):
        biped.evaluate(dict(params, **{missing: 1e6}), config)
    with pytest.raises(ValueError, match=r"biped config: unknown field `bogus`"):
        biped.evaluate(params, dict(config, bogus=1))
    with pytest.raises(ValueError, match=r"biped field `sim.dt`"):
        biped.evaluate(params, short(dict(config, sim={"dt": -1.0})))
    with pytest.raises(ValueError, match=r"params\[1\]: unknown parameter `nope`"):
        biped.evaluate_many([params, {"nope": 1.0}], config)
    with pytest.raises(ValueError, match="on_crash"):
        biped.evaluate_many([params], config, on_crash="ignore")
    with pytest.raises(ValueError, match="params must be a dict"):
        biped.evaluate([1.0, 2.0], config)


def test_a_crashed_child_is_an_exception(gait):
    # A child killed by the sandbox's time limit is a crash, as an ODE
    # abort would be: the caller survives and is told.
    params, config = gait
    c = dict(config, isolate=True)
    biped.set_timeout(1)
    try:
        with pytest.raises(nepso.EvaluationCrashed, match="failed:crashed"):
            biped.evaluate(params, c)
        with pytest.raises(nepso.EvaluationCrashed, match=r"params\[0\]"):
            biped.evaluate_many([params, params], c)
        worst = biped.evaluate_many([params], c, on_crash="worst")
        assert worst[0]["branch"] == "failed:crashed" and worst[0]["fitness"] == -100.0
    finally:
        biped.set_timeout(600_000)
    assert biped.evaluate(params, short(c))["branch"].startswith("eq")
    with pytest.raises(ValueError):
        biped.set_timeout(0)
