"""NEPSO and its PSO relatives on COCO's bbob suite (the field's benchmark),
with pycma's CMA-ES and nevergrad's PSO where installed, post-processed by
cocopp into ECDF figures and a summary.

    # the full experiment in one go (make bbob): 24 functions, dimensions
    # 2 3 5 10 20, instances 1-15; every method at 200 D evaluations per
    # run, then our methods and CMA-ES at 1000 D -> results/bbob/
    python examples/python/bbob.py --jobs 2
    # the same, continuing a stopped run (finished (method, budget) jobs
    # are kept; an unfinished one starts again from its first problem)
    python examples/python/bbob.py --jobs 2 --resume
    # what that costs here: time instance 1 of every function, times 15
    python examples/python/bbob.py --estimate
    # quick mode (functions 1 8 15 21, dimensions 2 5, instances 1-2, 200 D)
    python examples/python/bbob.py --quick --out target/bbob-quick

Needs: pip install coco-experiment cocopp six matplotlib (and, optionally,
cma nevergrad). Every method gets the same budget, B = --budget D
evaluations; a run stops early once COCO's final target (f_opt + 1e-8) is
hit. Our methods (NEPSO, canonical PSO, PSO variant 3) run under both
profiles, paper-fit (the package's default) and literal, with the paper's
Table 5 settings (swarm 30, c1 = c2 = 1.7, K = 10, M = 300: the
defaults), until the next ask would exceed B. CMA-ES (pycma, sigma0 = 2,
x0 uniform in [-4, 4]^D) restarts with a new x0 until the budget is used;
nevergrad's PSO uses its defaults. The box is bbob's [-5, 5]^D.

One seed scheme: the run on function f, dimension D, instance i of the
method labelled NAME is seeded nepso.run_seed(2026, NAME, 10000 f + 100 D
+ i), whatever else runs, in which order or in how many processes.

The summary (summary.csv, summary.md) is the empirical cumulative
distribution that cocopp draws, without its simulated restarts: the
fraction of (function, instance, target) triples solved within a number of
evaluations, with cocopp's 51 targets f_opt + 10^{2..-8}, read from the
COCO logs with cocopp.
"""

import argparse
import glob
import os
import pathlib
import shutil
import sys
import time

import numpy as np

import nepso

DIMS = [2, 3, 5, 10, 20]
SWARM = 30  # Table 5, the package's default
SEED = 2026
# (label, algorithm, profile): our methods under both profiles.
OURS = [
    (f"{label}-{profile}", alg, profile)
    for label, alg in [("NEPSO", "nepso"), ("CanonicalPSO", "canonical"), ("PSOVariant3", "variant3")]
    for profile in ["paper-fit", "literal"]
]
# The second budget: our methods and CMA-ES (nevergrad's PSO costs most
# and is left at the first budget).
SECOND = [name for name, _, _ in OURS] + ["CMA-ES-pycma"]


def run_ours(alg, profile):
    def solve(problem, budget, seed):
        # Enough generations that the budget, not the generation count,
        # ends the run: under paper-fit the random swarm is an extra
        # generation 0 and an ask is one particle (asynchronous updates).
        opt = nepso.Optimizer(
            alg,
            list(zip(problem.lower_bounds, problem.upper_bounds)),
            generations=budget // SWARM + 1,
            seed=seed,
            profile=profile,
        )
        while not opt.done and not problem.final_target_hit:
            x = opt.ask()
            if problem.evaluations + len(x) > budget:
                break
            opt.tell([problem(row) for row in x])

    return solve


def run_cma():
    try:
        import cma
    except ImportError:
        return None

    def solve(problem, budget, seed):
        rng = np.random.default_rng(seed)
        d = problem.dimension
        while problem.evaluations < budget and not problem.final_target_hit:
            x0 = rng.uniform(-4, 4, d)
            es = cma.CMAEvolutionStrategy(
                x0,
                2.0,
                {
                    "bounds": [-5, 5],
                    "maxfevals": budget - problem.evaluations,
                    "verbose": -9,
                    "seed": int(rng.integers(1, 2**31)),
                },
            )
            while not es.stop() and not problem.final_target_hit:
                xs = es.ask()
                es.tell(xs, [problem(x) for x in xs])
                if problem.evaluations >= budget:
                    break

    return solve


def run_nevergrad():
    try:
        import nevergrad as ng
    except ImportError:
        return None

    def solve(problem, budget, seed):
        d = problem.dimension
        param = ng.p.Array(shape=(d,)).set_bounds(-5.0, 5.0)
        param.random_state = np.random.RandomState(seed % 2**32)
        opt = ng.optimizers.PSO(parametrization=param, budget=budget)
        for _ in range(budget):
            if problem.final_target_hit:
                break
            c = opt.ask()
            opt.tell(c, problem(c.value))

    return solve


def make_methods():
    methods = {name: run_ours(alg, profile) for name, alg, profile in OURS}
    for n, make in [("CMA-ES-pycma", run_cma), ("PSO-nevergrad", run_nevergrad)]:
        s = make()
        if s:
            methods[n] = s
        else:
            print(f"  ({n} not installed: left out)")
    return methods


def profile_of(name):
    return next((p for n, _, p in OURS if n == name), "")


def seed_of(name, problem):
    return nepso.run_seed(SEED, name, 10000 * problem.id_function + 100 * problem.dimension + problem.id_instance)


def experiment(name, dims, instances, functions, mult, exdata):
    """One method on the suite at budget mult * D; returns its COCO log
    folder and the wall time per dimension. A finished job leaves
    done.json in its folder (what --resume keeps)."""
    import json

    import cocoex

    folder = exdata / name
    done = folder / "done.json"
    if RESUME and done.exists():
        seconds = {int(d): t for d, t in json.loads(done.read_text()).items()}
        print(f"  {name} at {mult} D: kept from an earlier run", flush=True)
        return folder.resolve(), seconds
    solve = make_methods()[name]
    opts = f"dimensions: {','.join(map(str, dims))} instance_indices: {instances}"
    if functions:
        opts += f" function_indices: {functions}"
    suite = cocoex.Suite("bbob", "", opts)
    # cocoex writes under ./exdata/<result_folder>: run from the work dir.
    exdata.mkdir(parents=True, exist_ok=True)
    here = os.getcwd()
    os.chdir(exdata.parent)
    if folder.exists():
        shutil.rmtree(folder)
    observer = cocoex.Observer("bbob", f"result_folder: {name} algorithm_name: {name}")
    seconds = {}
    for problem in suite:
        t0 = time.time()
        problem.observe_with(observer)
        solve(problem, mult * problem.dimension, seed_of(name, problem))
        seconds[problem.dimension] = seconds.get(problem.dimension, 0.0) + time.time() - t0
        problem.free()
    got = pathlib.Path(observer.result_folder).resolve()
    os.chdir(here)
    (got / "done.json").write_text(json.dumps(seconds))
    print(f"  {name} at {mult} D: {sum(seconds.values()):.0f} s "
          f"({', '.join(f'{d}-D {t:.0f} s' for d, t in sorted(seconds.items()))})", flush=True)
    return got, seconds


RESUME = False


def _init(resume):
    global RESUME
    RESUME = resume


def _experiment(job):
    return job, experiment(*job)


def run_all(jobs, workers, resume=False):
    """Every (name, dims, instances, functions, mult, exdata) job, in
    `workers` processes, started in the order given (the seeds do not
    depend on the order)."""
    _init(resume)
    if workers <= 1:
        return dict(map(_experiment, jobs))
    import multiprocessing

    ctx = multiprocessing.get_context("spawn")
    with ctx.Pool(workers, initializer=_init, initargs=(resume,)) as pool:
        return dict(pool.imap_unordered(_experiment, jobs))


TARGETS = 10.0 ** np.arange(2, -8.01, -0.2)  # cocopp's 51 bbob targets
CHECKPOINTS = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000]


def fractions(folder, mult):
    """(dimension, checkpoint, fraction solved) of one method's logs."""
    import cocopp

    rows = []
    dsl = cocopp.load(str(folder))
    for d in sorted({ds.dim for ds in dsl}):
        solved = {c: 0 for c in CHECKPOINTS if c <= mult}
        total = 0
        for ds in dsl:
            if ds.dim != d:
                continue
            evals = np.array(ds.detEvals(TARGETS), dtype=float)  # targets x runs
            total += evals.size
            for c in solved:
                solved[c] += int(np.sum(evals <= c * d))
        rows += [(d, c, s / total if total else float("nan")) for c, s in solved.items()]
    return rows


def summarise(folders, dims, out):
    """folders: {(name, mult): log folder}. Writes summary.csv and summary.md."""
    rows = []
    for (name, mult), folder in folders.items():
        rows += [(name, profile_of(name), mult, d, c, f) for d, c, f in fractions(folder, mult)]
    with open(out / "summary.csv", "w") as f:
        f.write("method,profile,budget_per_dimension,dimension,evaluations_per_dimension,fraction_solved\n")
        for r in rows:
            f.write(f"{r[0]},{r[1]},{r[2]},{r[3]},{r[4]},{r[5]:.4f}\n")
    lines = []
    for mult in sorted({m for _, m in folders}):
        last = max(c for c in CHECKPOINTS if c <= mult)
        lines += [
            f"Budget {mult} D: fraction of (function, instance, target) triples solved within {last} D "
            "evaluations (51 targets f_opt + 10^[2..-8]; no simulated restarts)",
            "",
            "| method | profile | " + " | ".join(f"{d}-D" for d in dims) + " |",
            "|---|---|" + "---|" * len(dims),
        ]
        for (name, m) in folders:
            if m != mult:
                continue
            vals = {r[3]: r[5] for r in rows if r[0] == name and r[2] == mult and r[4] == last}
            cells = [f"{vals[d]:.3f}" if d in vals else "not run" for d in dims]
            lines.append(f"| {name} | {profile_of(name) or '-'} | " + " | ".join(cells) + " |")
        lines.append("")
    (out / "summary.md").write_text("\n".join(lines))
    print("\n".join(lines))


def figures(folders, out, work):
    """cocopp's ECDF over all functions, one figure per dimension and
    budget: figures/<mult>D-budget/pprldmany_0XD_noiselessall.svg."""
    import cocopp

    cocopp.genericsettings.isConv = False
    figs = out / "figures"
    if figs.exists():
        shutil.rmtree(figs)
    for mult in sorted({m for _, m in folders}):
        pp = work / f"ppdata-{mult}"
        if pp.exists():
            shutil.rmtree(pp)
        cocopp.main(["-o", str(pp)] + [str(f) for (n, m), f in folders.items() if m == mult])
        dest = figs / f"{mult}D-budget"
        dest.mkdir(parents=True, exist_ok=True)
        kept = []
        for p in glob.glob(str(pp / "**" / "pprldmany_*D_noiselessall.svg"), recursive=True):
            shutil.copy(p, dest / os.path.basename(p))
            kept.append(os.path.basename(p))
        print(f"  figures at {mult} D: {sorted(kept)}")


def estimate(methods, dims, budgets, work, workers):
    """Time instance 1 of every function for each (method, budget) and
    multiply by 15 (the instances of the full run)."""
    jobs = [(n, tuple(dims), "1", "", b, work / f"estimate-{b}" / "exdata") for b, ns in budgets for n in ns
            if n in methods]
    t0 = time.time()
    got = run_all(jobs, workers)
    total = 0.0
    print("estimate of the full run (instance 1 of every function, times 15):")
    for job, (_, seconds) in got.items():
        t = 15 * sum(seconds.values())
        total += t
        print(f"  {job[0]:<24} {job[4]:>5} D  {t / 60:7.1f} min  "
              f"({', '.join(f'{d}-D {15 * s / 60:.1f}' for d, s in sorted(seconds.items()))})")
    print(f"  total {total / 60:.0f} min of one core; with {workers} processes about "
          f"{total / 60 / max(1, workers):.0f} min if they each get a core "
          f"(this estimate took {time.time() - t0:.0f} s)", flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="functions 1 8 15 21, dims 2 5, instances 1-2, 200 D only")
    ap.add_argument("--budget", type=int, default=200, help="the first budget, evaluations per dimension")
    ap.add_argument("--second-budget", type=int, default=1000,
                    help="the second budget (our methods and CMA-ES); 0: none")
    ap.add_argument("--dims", default=None, help="comma-separated dimensions")
    ap.add_argument("--methods", default=None, help="comma-separated subset of the methods")
    ap.add_argument("--jobs", type=int, default=1, help="processes (one (method, budget) each at a time)")
    ap.add_argument("--out", default="results/bbob")
    ap.add_argument("--work", default="target/bbob", help="COCO logs and cocopp output (not committed)")
    ap.add_argument("--estimate", action="store_true", help="only estimate the time of the run")
    ap.add_argument("--resume", action="store_true",
                    help="keep the (method, budget) jobs an earlier run finished in --work")
    ap.add_argument("--no-run", action="store_true", help="only post-process the logs in --work")
    args = ap.parse_args()
    dims = [int(d) for d in args.dims.split(",")] if args.dims else ([2, 5] if args.quick else DIMS)
    instances = "1-2" if args.quick else "1-15"
    functions = "1,8,15,21" if args.quick else ""
    second = 0 if args.quick else args.second_budget
    out, work = pathlib.Path(args.out).resolve(), pathlib.Path(args.work).resolve()
    work.mkdir(parents=True, exist_ok=True)

    names = list(make_methods())
    if args.methods:
        names = [n for n in names if n in args.methods.split(",")]
    budgets = [(args.budget, names)] + ([(second, [n for n in names if n in SECOND])] if second else [])
    print(f"bbob: dims {dims}, instances {instances}, functions {functions or '1-24'}, "
          + "; ".join(f"budget {b} D: {ns}" for b, ns in budgets), flush=True)
    if args.estimate:
        estimate(names, dims, budgets, work, args.jobs)
        return 0
    t0 = time.time()
    started = time.strftime("%Y-%m-%d %H:%M:%S")
    load0 = os.getloadavg()[0]
    jobs = [(n, tuple(dims), instances, functions, b, work / f"{b}D" / "exdata") for b, ns in budgets for n in ns]
    if args.no_run:
        folders = {(n, b): work / f"{b}D" / "exdata" / n for n, _, _, _, b, _ in jobs}
        seconds = {}
    else:
        if not args.resume:
            for b, _ in budgets:
                shutil.rmtree(work / f"{b}D", ignore_errors=True)
        # The first budget first (so that a run stopped for time has it
        # whole), and within a budget the slowest first, so that the
        # processes end together.
        cost = {"PSO-nevergrad": 0, "CMA-ES-pycma": 1}
        jobs.sort(key=lambda j: (j[4], cost.get(j[0], 2)))
        got = run_all(jobs, args.jobs, args.resume)
        folders = {(j[0], j[4]): got[j][0] for j in jobs}
        seconds = {(j[0], j[4]): got[j][1] for j in jobs}
        wall = time.time() - t0
        print(f"experiments: {wall:.0f} s wall", flush=True)
        out.mkdir(parents=True, exist_ok=True)
        with open(out / "timing.csv", "w") as f:
            f.write("method,profile,budget_per_dimension,dimension,seconds\n")
            for (name, b), per in seconds.items():
                for d, t in sorted(per.items()):
                    f.write(f"{name},{profile_of(name)},{b},{d},{t:.1f}\n")
        (out / "run.txt").write_text(
            f"command: python examples/python/bbob.py {' '.join(sys.argv[1:])}\n"
            f"started: {started}\nwall time of the experiments: {wall:.0f} s ({wall / 60:.1f} min)\n"
            f"processes: {args.jobs}\nload average (1 min) at the start: {load0:.2f}, "
            f"at the end: {os.getloadavg()[0]:.2f}\n"
            f"resumed: {'yes (times of kept jobs are from the earlier run)' if args.resume else 'no'}\n"
        )
    # In the order of the method list, first budget first.
    folders = {k: folders[k] for b, ns in budgets for k in [(n, b) for n in ns]}
    out.mkdir(parents=True, exist_ok=True)
    summarise(folders, dims, out)
    figures(folders, out, work)
    print(f"total: {time.time() - t0:.0f} s wall")
    return 0


if __name__ == "__main__":
    sys.exit(main())
