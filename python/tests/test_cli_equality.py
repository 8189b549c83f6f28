"""The same method, seed and settings give bit-identical numbers from Python
and from `nepso run` (curves.csv), and the functions give the CLI's values.

Assumption (noted for the merge): `nepso run` seeds run r of the method
labelled `name` with `nepso::seed::run_rng(scenario_seed, name, r)`, one
stream per run for init, ask and tell, which is `nepso.run_seed`. If the
scenario format gains a seeding mode (e.g. `[experiment] seeding =
"paired"`), the scenario written below must name the mode that keeps this
derivation.
"""

import csv
import math

import numpy as np
import pytest

import nepso
from nepso import functions as fn

from conftest import run_cli

METHODS = [
    ("Canonical PSO", "canonical", dict(c1=1.7, c2=1.7)),
    ("PSO Variant 1", "variant1", dict(c1=1.7, c2=1.7, alpha=1.66)),
    ("PSO Variant 2", "variant2", dict(c1=1.7, c2=1.7)),
    ("PSO Variant 3", "variant3", dict()),
    ("NEPSO", "nepso", dict(k=10, m=300)),
    ("CMA-ES", "cmaes", dict(sigma0=0.3)),
    ("Random", "random", dict()),
]


def toml_value(v):
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, float):
        return repr(v)
    return str(v)


def scenario(seed, function, dim, runs, swarm, generations, interpretation, methods):
    lines = [
        "[experiment]",
        'name = "python-equality"',
        f"seed = {seed}",
        f"runs = {runs}",
        "",
        "[problem]",
        'kind = "function"',
        f'function = "{function}"',
        f"dimension = {dim}",
        "",
        "[interpretation]",
    ]
    lines += [f"{k} = {toml_value(v)}" for k, v in interpretation.items()]
    for name, alg, params in methods:
        lines += ["", "[[methods]]", f'name = "{name}"', f'algorithm = "{alg}"']
        lines += [f"swarm = {swarm}", f"generations = {generations}"]
        lines += [f"{k} = {toml_value(v)}" for k, v in params.items()]
    return "\n".join(lines) + "\n"


def cli_curves(tmp_path, text):
    path = tmp_path / "scenario.toml"
    path.write_text(text)
    out = tmp_path / "out"
    run_cli("run", str(path), "--out", str(out), "--no-timing", "--quiet")
    curves = {}
    with open(out / "curves.csv", newline="") as f:
        for row in csv.DictReader(f):
            key = (row["method"], int(row["run"]))
            curves.setdefault(key, []).append(
                (int(row["generation"]), int(row["evaluations"]), float(row["best_fitness"]))
            )
    return curves


def python_curve(seed, name, alg, params, run, function, swarm, generations, interpretation):
    f = fn.by_name(function)
    dim = 5
    # A scenario that names no profile is literal; Python's default is
    # paper-fit, so the literal runs say so.
    profile = None if "profile" in interpretation else "literal"
    opt = nepso.Optimizer(
        alg,
        f.bounds(dim),
        swarm=swarm,
        generations=generations,
        seed=nepso.run_seed(seed, name, run),
        interpretation=interpretation,
        profile=profile,
        **params,
    )
    curve = []
    while not opt.done:
        last = opt.generation
        opt.tell(f(opt.ask()))
        # curves.csv has a row per generation; under asynchronous updates
        # a generation is one ask per particle.
        if opt.generation != last:
            curve.append((opt.generation, opt.evaluations, opt.best_f))
    return curve


@pytest.mark.parametrize(
    "interpretation,with_params",
    [
        ({}, True),
        ({"bounds": "reflect", "e_best": "per_particle", "initial_swarm": "extra", "velocity_clamp": 0.3}, True),
        # The paper-fit profile in the scenario and in Python, and every
        # method parameter left to Table 5's defaults on both sides.
        ({"profile": "paper-fit"}, False),
    ],
    ids=["defaults", "variant-interpretation", "paper-fit-and-table5-defaults"],
)
def test_curves_are_bit_identical_to_nepso_run(tmp_path, interpretation, with_params):
    seed, function, runs, swarm, generations = 11, "griewank-paper", 2, 10, 8
    methods = METHODS if with_params else [(n, a, {}) for n, a, _ in METHODS]
    text = scenario(seed, function, 5, runs, swarm, generations, interpretation, methods)
    curves = cli_curves(tmp_path, text)
    assert len(curves) == len(methods) * runs
    for name, alg, params in methods:
        for r in range(runs):
            py = python_curve(seed, name, alg, params, r, function, swarm, generations, interpretation)
            cli = curves[(name, r)]
            assert len(py) == len(cli)
            for a, b in zip(py, cli):
                assert a[:2] == b[:2], (name, r)
                # Bit-identical: the CSV prints the shortest round-trip decimal.
                assert a[2] == b[2] and math.copysign(1, a[2]) == math.copysign(1, b[2]), (name, r, a, b)


@pytest.mark.parametrize("function", fn.names())
def test_functions_give_the_cli_values(tmp_path, function):
    # One generation of random search: the CLI's best is the minimum of the
    # Rust function over the points Python is asked for with the same seed.
    f = fn.by_name(function)
    dim = 2 if function == "rosenbrock-paper" else 5
    method = [("Random", "random", {})]
    text = scenario(3, function, dim, 1, 40, 1, {}, method)
    cli = cli_curves(tmp_path, text)[("Random", 0)]
    opt = nepso.Optimizer(
        "random", f.bounds(dim), swarm=40, generations=1, seed=nepso.run_seed(3, "Random", 0)
    )
    x = opt.ask()
    values = f(x)
    assert values.shape == (40,)
    assert values.min() == cli[0][2]
    # Row by row and vectorised agree.
    assert all(f(row) == v for row, v in zip(x, values))


def numpy_reference(name, x):
    i = np.arange(1, x.shape[1] + 1)
    if name == "rosenbrock-paper":
        return 100 * (x[:, 0] ** 2 - x[:, 1]) ** 2 + (1 - x[:, 0]) ** 2
    if name == "sphere":
        return (x**2).sum(1)
    if name in ("griewank-paper", "griewank", "griewank-4000-paper-box"):
        div = 400.0 if name == "griewank-paper" else 4000.0
        return (x**2).sum(1) / div - np.cos(x / np.sqrt(i)).prod(1) + 1
    if name == "rastrigin":
        return (x**2 - 10 * np.cos(2 * np.pi * x) + 10).sum(1)
    if name == "rosenbrock":
        return (100 * (x[:, 1:] - x[:, :-1] ** 2) ** 2 + (1 - x[:, :-1]) ** 2).sum(1)
    if name == "ackley":
        n = x.shape[1]
        return (
            -20 * np.exp(-0.2 * np.sqrt((x**2).sum(1) / n))
            - np.exp(np.cos(2 * np.pi * x).sum(1) / n)
            + 20
            + np.e
        )
    if name == "schwefel":
        return 418.9828872724338 * x.shape[1] - (x * np.sin(np.sqrt(np.abs(x)))).sum(1)
    raise KeyError(name)


@pytest.mark.parametrize("function", fn.names())
def test_functions_match_their_formulas(function):
    f = fn.by_name(function)
    assert getattr(fn, function.replace("-", "_")).name == function
    dim = f.default_dim
    lo, hi = np.array(f.bounds()).T
    x = np.random.default_rng(0).uniform(lo, hi, size=(50, dim))
    np.testing.assert_allclose(f(x), numpy_reference(function, x), rtol=1e-12, atol=1e-9)


def test_function_errors():
    with pytest.raises(ValueError, match="needs exactly dimension 2, got dimension 3"):
        fn.rosenbrock_paper(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="unknown test function `nope`"):
        fn.by_name("nope")
    with pytest.raises(ValueError, match="2-D array"):
        fn.sphere(np.zeros((2, 2, 2)))
    assert fn.sphere(np.zeros((0, 3))).shape == (0,)
    assert fn.sphere([3.0, 4.0]) == 25.0


def test_stub_lists_every_function():
    import pathlib

    stub = (pathlib.Path(fn.__file__).with_suffix(".pyi")).read_text()
    for name in fn.names():
        assert f"\n{name.replace('-', '_')}: TestFunction" in stub
