"""Per-run time of NEPSO and canonical PSO driven from Python against the
Rust benchmark on the same configuration (Griewank-10D, eq. 25, box
+-400, 30 particles x 50 generations), and against pyswarms' GlobalBestPSO
(same swarm, same budget, w = 0.7) in one run of this script.

    python examples/python/bench.py [--rust PATH] [--rounds 15] [--batch 20]

--rust is the compiled `optimisers` benchmark (`cargo bench --bench
optimisers --no-run` prints its path); without it only the Python side and
the pyswarms ratio are printed. Like the Rust benchmark, this measures
thread CPU time, median over rounds of a batch of runs, methods interleaved.
Prints the ratios: Python / Rust (the binding's overhead) and pyswarms /
nepso, for `run(f)` with a nepso.functions function (the loop stays in
Rust) and for an ask/tell loop written in Python.
"""

import argparse
import re
import statistics
import subprocess
import time

import numpy as np

import nepso
from nepso import functions as fn

F = fn.griewank_paper
BOUNDS = [(-400.0, 400.0)] * 10
METHODS = {
    "Canonical PSO": ("canonical", dict(c1=1.7, c2=1.7)),
    "NEPSO": ("nepso", dict(k=10, m=300)),
}


# The literal profile: the configuration of the Rust `optimisers`
# benchmark this compares with (the package's default is paper-fit).
PROFILE = "literal"


def ours(alg, params, seed):
    # run() with a nepso.functions function: the loop stays in Rust.
    opt = nepso.Optimizer(alg, BOUNDS, swarm=30, generations=50, seed=seed, profile=PROFILE, **params)
    return opt.run(F)[1]


def ours_ask_tell(alg, params, seed):
    # The user's own loop in Python: ask, a Python callable, tell.
    opt = nepso.Optimizer(alg, BOUNDS, swarm=30, generations=50, seed=seed, profile=PROFILE, **params)
    while not opt.done:
        x = opt.ask()
        opt.tell(F(x))
    return opt.best_f


def pyswarms_run(seed):
    import pyswarms

    np.random.seed(seed)
    lo, hi = np.array(BOUNDS).T
    opt = pyswarms.single.GlobalBestPSO(
        n_particles=30, dimensions=10, options={"c1": 1.7, "c2": 1.7, "w": 0.7}, bounds=(lo, hi)
    )
    return opt.optimize(F, iters=50, verbose=False)[0]


def rust_bench(path, rounds, batch):
    out = subprocess.run(
        [path, str(rounds), str(batch)], capture_output=True, text=True, check=True
    ).stdout
    got = {}
    for name in METHODS:
        m = re.search(rf"^\s+{re.escape(name)}\s+([0-9.]+)\s", out, re.M)
        got[name] = float(m.group(1))
    return got


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rust")
    ap.add_argument("--rounds", type=int, default=15)
    ap.add_argument("--batch", type=int, default=20)
    args = ap.parse_args()
    cases = {name: (lambda s, a=alg, p=params: ours(a, p, s)) for name, (alg, params) in METHODS.items()}
    for name, (alg, params) in METHODS.items():
        cases[f"{name} (ask/tell loop)"] = lambda s, a=alg, p=params: ours_ask_tell(a, p, s)
    try:
        import logging

        import pyswarms  # noqa: F401

        logging.getLogger("pyswarms").setLevel(logging.ERROR)
        cases["pyswarms GlobalBestPSO"] = pyswarms_run
    except ImportError:
        print("(pyswarms not installed: no pyswarms ratio)")
    times = {k: [] for k in cases}
    for rnd in range(args.rounds + 1):
        for name, run in cases.items():
            t0 = time.thread_time()
            for r in range(args.batch):
                run(r)
            if rnd > 0:  # round 0 warms up, as in the Rust benchmark
                times[name].append((time.thread_time() - t0) * 1e6 / args.batch)
    med = {k: statistics.median(v) for k, v in times.items()}
    print(f"Griewank-10D (eq. 25), 30 x 50; thread CPU time, median of {args.rounds} rounds x {args.batch} runs")
    for k, v in med.items():
        print(f"  {k:<28} {v:>10.1f} us/run (Python)")
    if args.rust:
        rust = rust_bench(args.rust, args.rounds, args.batch)
        for k in METHODS:
            print(f"  {k:<28} {rust[k]:>10.1f} us/run (Rust benchmark)")
        for k in METHODS:
            print(f"  ratio Python / Rust, {k}, run(f): {med[k] / rust[k]:.3f}  (target <= 1.2)")
            loop = med[f"{k} (ask/tell loop)"]
            print(f"  ratio Python / Rust, {k}, ask/tell loop in Python: {loop / rust[k]:.3f}")
    if "pyswarms GlobalBestPSO" in med:
        for k in METHODS:
            for kk in (k, f"{k} (ask/tell loop)"):
                print(f"  ratio pyswarms / nepso {kk}: {med['pyswarms GlobalBestPSO'] / med[kk]:.2f}")


if __name__ == "__main__":
    main()
