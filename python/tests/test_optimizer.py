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


def make(method="nepso", dim=4, swarm=12, generations=15, seed=5, **kw):
    params = dict(TABLE5[method])
    params.update(kw)
    return nepso.Optimizer(
        method, [(-400.0, 400.0)] * dim, swarm=swarm, generations=generations, seed=seed, **params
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


@pytest.mark.parametrize("method", ["nepso", "canonical", "cmaes"])
@pytest.mark.parametrize("between_ask_and_tell", [False, True])
def test_pickle_resume_equals_uninterrupted(method, between_ask_and_tell):
    f = fn.rastrigin
    ref = make(method)
    curve_ref = []
    while not ref.done:
        ref.tell(f(ref.ask()))
        curve_ref.append(ref.best_f)

    opt = make(method)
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
    with pytest.raises(ValueError, match=r"field `k`: required"):
        nepso.Optimizer("nepso", [(0, 1)], swarm=5, generations=2, seed=0, m=10)
    with pytest.raises(ValueError, match=r"field `alpha`: not used by algorithm Canonical"):
        make("canonical", alpha=1.0)
    with pytest.raises(ValueError, match=r"field `swarm`: got 1"):
        make(swarm=1)
    with pytest.raises(ValueError, match=r"bounds: component 0: need finite lower < upper"):
        nepso.Optimizer("random", [(1, 0)], swarm=5, generations=2, seed=0)
    with pytest.raises(ValueError, match=r"bounds: a search box needs at least one dimension"):
        nepso.Optimizer("random", [], swarm=5, generations=2, seed=0)
    with pytest.raises(TypeError):
        nepso.Optimizer("random", [(0, 1)], swarm=5, generations=2)  # no seed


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
