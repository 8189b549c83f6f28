"""NEPSO, our four PSOs and (where installed) pyswarms' GlobalBestPSO and
nevergrad's PSO at the same budget on the paper's four functions.

Budget: the paper's Table 5, 30 particles x 50 generations = 1500
evaluations per run. Our methods run with the package's defaults: Table
5's parameters under the paper-fit profile (the random swarm is then an
extra generation 0: 1530 evaluations); `--profile literal` runs the paper
as printed (1500). Prints one table: mean best over the runs and the time
per run (ms of this thread's CPU time, the whole run including Python;
CPU time rather than wall time, so that other jobs on the machine do not
count).

    python examples/python/compare.py [--runs 10] [--seed 1] [--profile literal]

pyswarms and nevergrad are optional (pip install pyswarms nevergrad); the
rows of what is not installed are left out and said so.
"""

import argparse
import statistics
import time

import numpy as np

import nepso
from nepso import functions as fn

SWARM, GENERATIONS = 30, 50
BUDGET = SWARM * GENERATIONS

# The paper's four problems, in its dimensions and boxes (eqs. 23-26).
PROBLEMS = [("rosenbrock-paper", 2), ("sphere", 3), ("griewank-paper", 10), ("rastrigin", 10)]

# Every parameter is the package's default (Table 5: swarm 30, 50
# generations, c1 = c2 = 1.7, K = 10, M = 300, variant 1's alpha the
# profile's).
OURS = [
    ("NEPSO", "nepso"),
    ("Canonical PSO", "canonical"),
    ("PSO Variant 1", "variant1"),
    ("PSO Variant 2", "variant2"),
    ("PSO Variant 3", "variant3"),
]


def ours(alg, profile):
    def run(f, bounds, seed):
        return nepso.Optimizer(alg, bounds, seed=seed, profile=profile).run(f)[1]

    return run


def pyswarms_gbest():
    try:
        import logging

        import pyswarms

        logging.getLogger("pyswarms").setLevel(logging.ERROR)
    except ImportError:
        return None

    def run(f, bounds, seed):
        np.random.seed(seed)
        lo, hi = np.array(bounds).T
        opt = pyswarms.single.GlobalBestPSO(
            n_particles=SWARM,
            dimensions=len(bounds),
            options={"c1": 1.7, "c2": 1.7, "w": 0.7},
            bounds=(lo, hi),
        )
        best, _ = opt.optimize(f, iters=GENERATIONS, verbose=False)
        return float(best)

    return run


def nevergrad_pso():
    try:
        import nevergrad as ng
    except ImportError:
        return None

    def run(f, bounds, seed):
        lo, hi = np.array(bounds).T
        param = ng.p.Array(shape=(len(bounds),)).set_bounds(lo, hi)
        param.random_state = np.random.RandomState(seed)
        opt = ng.families.ConfPSO(popsize=SWARM)(parametrization=param, budget=BUDGET)
        best = np.inf
        for _ in range(BUDGET):
            cand = opt.ask()
            v = float(f(cand.value))
            best = min(best, v)
            opt.tell(cand, v)
        return best

    return run


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--profile", choices=nepso.profiles(), default=nepso.DEFAULT_PROFILE,
                    help="the profile of our methods (default: the package's, paper-fit)")
    args = ap.parse_args()

    methods = [(f"{name} ({args.profile})", ours(alg, args.profile)) for name, alg in OURS]
    missing = []
    for name, make in [
        ("pyswarms GlobalBestPSO (w 0.7)", pyswarms_gbest),
        ("nevergrad ConfPSO", nevergrad_pso),
    ]:
        run = make()
        (methods.append((name, run)) if run else missing.append(name))

    # Under paper-fit the random swarm is an extra generation 0 (30 more
    # evaluations than the other libraries get).
    ours_evals = SWARM * (GENERATIONS + 1) if args.profile == "paper-fit" else BUDGET
    print(f"budget {BUDGET} evaluations per run ({SWARM} x {GENERATIONS}; ours under {args.profile}: "
          f"{ours_evals}), {args.runs} runs each")
    head = f"{'method':<32}" + "".join(f"{p} {d}D".rjust(26) for p, d in PROBLEMS)
    print(head)
    print(f"{'':<32}" + "".join("mean best    ms/run".rjust(26) for _ in PROBLEMS))
    for name, run in methods:
        cells = []
        for p, d in PROBLEMS:
            f = fn.by_name(p)
            bounds = f.bounds(d)
            bests, times = [], []
            for r in range(args.runs):
                t0 = time.thread_time()
                bests.append(run(f, bounds, nepso.run_seed(args.seed, name, r) % 2**32))
                times.append(time.thread_time() - t0)
            cells.append(f"{statistics.fmean(bests):>14.6g} {1e3 * statistics.fmean(times):>9.2f}")
        print(f"{name:<32}" + "".join(c.rjust(26) for c in cells))
    for m in missing:
        print(f"(not installed: {m})")


if __name__ == "__main__":
    main()
