"""Optimizer: ask/tell, run, pickle and resume, errors."""

import pickle

import numpy as np
import pytest

import nepso
from nepso import functions as fn

TABLE5 = {
    "canonical": dict(c1=1.7, c2=1.7),
    "variant1": dict(c1=1.7, c2=1.7, alpha=1.66),
    "variant2": dict(c1=1.7, c2=1.7),
    "variant3": dict(),
    "nepso": dict(k=10, m=300),
    "cmaes": dict(),
    "random": dict(),
}


def make(method="nepso", dim=4, swarm=12, generations=15, seed=5, profile="literal", **kw):
    # The literal profile unless told: one ask is the whole swarm and the
    # initial swarm is generation 1, which the counting below assumes.
    params = dict(TABLE5[method])
    params.update(kw)
    return nepso.Optimizer(
        method, [(-400.0, 400.0)] * dim, swarm=swarm, generations=generations, seed=seed,
        profile=profile, **params
    )


def test_algorithms_are_the_scenario_names():
    assert nepso.ALGORITHMS == list(TABLE5)


@pytest.mark.parametrize("method", list(TABLE5))
def test_ask_tell_loop(method):
    opt = make(method)
    f = fn.griewank_paper
    assert opt.best_f is None and opt.best_x is None and opt.generation == 0
    told = 0
    seen = []
    while not opt.done:
        x = opt.ask()
        assert x.dtype == np.float64 and x.ndim == 2 and x.shape[1] == 4
        assert opt.pending == x.shape[0]
        assert np.all(x >= -400.0) and np.all(x <= 400.0)
        v = f(x)
        opt.tell(v)
        seen.extend(v)
        assert opt.best_f == min(seen)
        told += x.shape[0]
        assert opt.evaluations == told
    assert opt.generation == 15
    assert opt.best_f == pytest.approx(f(opt.best_x), abs=0.0)
    assert opt.best_f < seen[0]


def test_run_equals_ask_tell_and_per_row_mode():
    a, b, c = make(), make(), make()
    xa, fa = a.run(fn.griewank_paper)
    while not b.done:
        x = b.ask()
        b.tell([fn.griewank_paper(row) for row in x])
    xc, fc = c.run(lambda row: float(fn.griewank_paper(row)), vectorized=False)
    assert fa == b.best_f == fc
    assert np.array_equal(xa, b.best_x) and np.array_equal(xa, xc)


def test_maximize():
    opt = make("variant3", maximize=True)
    _, best = opt.run(lambda x: -fn.sphere(x))
    ref = make("variant3")
    _, ref_best = ref.run(fn.sphere)
    assert best == -ref_best


def test_seed_changes_the_run_and_same_seed_repeats_it():
    assert make(seed=1).run(fn.sphere)[1] == make(seed=1).run(fn.sphere)[1]
    assert make(seed=1).run(fn.sphere)[1] != make(seed=2).run(fn.sphere)[1]


@pytest.mark.parametrize("profile", ["literal", "paper-fit"])
@pytest.mark.parametrize("method", ["nepso", "canonical", "cmaes"])
@pytest.mark.parametrize("between_ask_and_tell", [False, True])
def test_pickle_resume_equals_uninterrupted(method, between_ask_and_tell, profile):
    f = fn.rastrigin
    ref = make(method, profile=profile)
    curve_ref = []
    while not ref.done:
        ref.tell(f(ref.ask()))
        curve_ref.append(ref.best_f)

    opt = make(method, profile=profile)
    curve = []
    for _ in range(6):
        opt.tell(f(opt.ask()))
        curve.append(opt.best_f)
    if between_ask_and_tell:
        x = opt.ask()
        opt = pickle.loads(pickle.dumps(opt))
        assert opt.pending == x.shape[0]
        opt.tell(f(x))
        curve.append(opt.best_f)
    else:
        opt = pickle.loads(pickle.dumps(opt))
    while not opt.done:
        opt.tell(f(opt.ask()))
        curve.append(opt.best_f)
    assert curve == curve_ref
    assert np.array_equal(opt.best_x, ref.best_x)


def test_getstate_setstate():
    a = make()
    a.tell(fn.sphere(a.ask()))
    b = make(seed=99)
    b.__setstate__(a.__getstate__())
    assert b.generation == 1 and b.best_f == a.best_f
    assert np.array_equal(a.ask(), b.ask())
    with pytest.raises(ValueError, match="not a saved nepso session"):
        b.__setstate__(b"junk")


def test_interpretation_dict():
    plain = make("nepso").run(fn.sphere)[1]
    same = make("nepso", interpretation={}).run(fn.sphere)[1]
    other = make("nepso", interpretation={"e_best": "per_particle", "bounds": "reflect"})
    assert plain == same
    assert other.run(fn.sphere)[1] != plain


def test_bad_input_gives_the_library_message():
    with pytest.raises(ValueError, match=r"unknown variant `pso`, expected one of"):
        nepso.Optimizer("pso", [(0, 1)], swarm=5, generations=2, seed=0)
    with pytest.raises(ValueError, match=r"unknown field `bogus`"):
        make(interpretation={"bogus": 1})
    with pytest.raises(ValueError, match=r"unknown variant `sideways`"):
        make(interpretation={"bounds": "sideways"})
    with pytest.raises(ValueError, match=r"velocity_clamp"):
        make(interpretation={"velocity_clamp": -1.0})
    with pytest.raises(ValueError, match=r"field `alpha`: not used by algorithm Canonical"):
        make("canonical", alpha=1.0)
    with pytest.raises(ValueError, match=r"field `swarm`: 1 is below the minimum 2"):
        make(swarm=1)
    with pytest.raises(ValueError, match=r"bounds: component 0: need finite lower < upper"):
        nepso.Optimizer("random", [(1, 0)], swarm=5, generations=2, seed=0)
    with pytest.raises(ValueError, match=r"bounds: a search box needs at least one dimension"):
        nepso.Optimizer("random", [], swarm=5, generations=2, seed=0)
    with pytest.raises(ValueError, match=r"field `c1`: got NaN, which is not finite"):
        make("canonical", c1=float("nan"))
    with pytest.raises(ValueError, match=r"field `alpha`: got inf, which is not finite"):
        make("variant1", alpha=float("inf"))
    with pytest.raises(ValueError, match=r"unknown profile `paper_fit`"):
        make(profile="paper_fit")
    with pytest.raises(ValueError, match=r"`literal` given, but the interpretation names `paper-fit`"):
        make(interpretation={"profile": "paper-fit"})
    with pytest.raises(TypeError):
        nepso.Optimizer("random", [(0, 1)], 5)  # the sizes are keyword arguments


def test_misuse_is_an_exception_not_a_panic():
    opt = make("canonical", generations=2)
    with pytest.raises(RuntimeError, match="tell called without a pending ask"):
        opt.tell([1.0])
    x = opt.ask()
    with pytest.raises(RuntimeError, match="ask called twice"):
        opt.ask()
    with pytest.raises(ValueError, match=f"tell expects {x.shape[0]} values"):
        opt.tell([1.0, 2.0])
    with pytest.raises(ValueError, match="1-D sequence"):
        opt.tell(np.zeros((x.shape[0], 1)))
    opt.tell([np.nan] * x.shape[0])  # non-finite counts as the worst value
    opt.tell(fn.sphere(opt.ask()))
    assert opt.done
    with pytest.raises(RuntimeError, match="budget is used up"):
        opt.ask()
    with pytest.raises(ValueError):
        make().run(lambda x: np.zeros(3))  # wrong number of values


def test_run_seed_is_the_cli_derivation():
    # nepso::seed::run_seed pinned: splitmix64(splitmix64(s ^ fnv1a(label)) + run).
    def splitmix(z):
        m = (1 << 64) - 1
        z = (z + 0x9E3779B97F4A7C15) & m
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & m
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & m
        return z ^ (z >> 31)

    def fnv(label):
        h = 0xCBF29CE484222325
        for b in label.encode():
            h = ((h ^ b) * 0x100000001B3) & ((1 << 64) - 1)
        return h

    for s, label, r in [(0, "NEPSO", 0), (8, "Canonical PSO", 3), (2**63, "x", 7)]:
        want = splitmix((splitmix(s ^ fnv(label)) + r) & ((1 << 64) - 1))
        assert nepso.run_seed(s, label, r) == want


def test_every_parameter_has_the_papers_default():
    b = fn.griewank_paper.bounds(10)
    opt = nepso.Optimizer("nepso", b, seed=1)
    assert opt.profile == nepso.DEFAULT_PROFILE == "paper-fit"
    assert opt.method_config == dict(name="nepso", algorithm="nepso", swarm=30, generations=50, k=10, m=300)
    _, best = opt.run(fn.griewank_paper)
    # Paper-fit: the random swarm is generation 0, then 50 generations.
    assert (opt.generation, opt.evaluations) == (51, 1530)
    # The same as every default spelled out.
    spelled = nepso.Optimizer(
        "nepso", b, swarm=30, generations=50, seed=1, k=10, m=300, profile="paper-fit",
        interpretation={"update": "asynchronous", "velocity_clamp": 0.5, "bounds": "reflect"},
    )
    assert spelled.run(fn.griewank_paper)[1] == best
    # Literal is one argument away, and is another run.
    lit = nepso.Optimizer("nepso", b, seed=1, profile="literal")
    assert len(lit.interpretation) == 14  # every field, spelled out
    assert lit.profile == "literal" and lit.interpretation["update"] == "synchronous"
    assert lit.run(fn.griewank_paper)[1] != best
    assert (lit.generation, lit.evaluations) == (50, 1500)
    # The profile decides variant 1's alpha; c1 = c2 = 1.7 either way.
    v1 = nepso.Optimizer("variant1", b, seed=1)
    assert (v1.method_config["alpha"], v1.method_config["c1"], v1.method_config["c2"]) == (0.66, 1.7, 1.7)
    assert nepso.Optimizer("variant1", b, profile="literal").method_config["alpha"] == 1.66
    # A field beside the profile overrides it, and the profile is then custom.
    own = nepso.Optimizer("nepso", b, interpretation={"bounds": "clip"})
    assert own.interpretation["bounds"] == "clip" and own.profile is None
    assert own.interpretation["update"] == "asynchronous"
    # The seed's default is 0: the same call is the same run.
    assert nepso.Optimizer("nepso", b).run(fn.griewank_paper)[1] == nepso.Optimizer(
        "nepso", b, seed=0).run(fn.griewank_paper)[1]
    assert sorted(nepso.profiles()) == ["literal", "paper-fit"]
