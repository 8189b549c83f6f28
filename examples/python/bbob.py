"""NEPSO and its PSO relatives on COCO's bbob suite (the field's benchmark),
with pycma's CMA-ES and nevergrad's PSO where installed, post-processed by
cocopp into ECDF figures and a summary.

    # the full experiment: 24 functions, dimensions 2 3 5 10 20, instances
    # 1-15, budget 200 D evaluations per run -> results/bbob/
    python examples/python/bbob.py
    # quick mode (functions 1 8 15 21, dimensions 2 5, instances 1-2)
    python examples/python/bbob.py --quick --out target/bbob-quick

Needs: pip install coco-experiment cocopp six matplotlib (and, optionally,
cma nevergrad). Every method gets the same budget, B = --budget D
evaluations; a run stops early once COCO's final target (f_opt + 1e-8) is
hit. Our methods run with the paper's settings (Table 5: swarm 30, c1 = c2
= 1.7, K = 10, M = 300) for floor(B / 30) generations; CMA-ES (pycma,
sigma0 = 2, x0 uniform in [-4, 4]^D) restarts with a new x0 until the
budget is used; nevergrad's PSO uses its defaults. The box is bbob's
[-5, 5]^D.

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
PAPER = dict(swarm=30)
OURS = {
    "NEPSO": ("nepso", dict(k=10, m=300)),
    "CanonicalPSO": ("canonical", dict(c1=1.7, c2=1.7)),
    "PSOVariant3": ("variant3", dict()),
}


def run_ours(alg, params):
    def solve(problem, budget, seed):
        d = problem.dimension
        gens = max(1, budget // PAPER["swarm"])
        opt = nepso.Optimizer(
            alg,
            list(zip(problem.lower_bounds, problem.upper_bounds)),
            swarm=PAPER["swarm"],
            generations=gens,
            seed=seed,
            **params,
        )
        while not opt.done and not problem.final_target_hit:
            x = opt.ask()
            opt.tell([problem(row) for row in x])
        return d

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
        return d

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
        return d

    return solve


def experiment(name, solve, dims, instances, functions, mult, exdata):
    import cocoex

    opts = f"dimensions: {','.join(map(str, dims))} instance_indices: {instances}"
    if functions:
        opts += f" function_indices: {functions}"
    suite = cocoex.Suite("bbob", "", opts)
    # cocoex writes under ./exdata/<result_folder>: run from the work dir.
    here = os.getcwd()
    os.chdir(exdata.parent)
    folder = exdata / name
    if folder.exists():
        shutil.rmtree(folder)
    observer = cocoex.Observer("bbob", f"result_folder: {name} algorithm_name: {name}")
    t0 = time.time()
    for i, problem in enumerate(suite):
        problem.observe_with(observer)
        solve(problem, mult * problem.dimension, nepso.run_seed(2026, name, i))
        problem.free()
    print(f"  {name}: {time.time() - t0:.0f} s", flush=True)
    got = pathlib.Path(observer.result_folder).resolve()
    os.chdir(here)
    return got


TARGETS = 10.0 ** np.arange(2, -8.01, -0.2)  # cocopp's 51 bbob targets
CHECKPOINTS = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000]


def prune(folder, keep):
    """Keep only the dimensions `keep` in a method's COCO logs (a run that was
    stopped for time: its last dimension is incomplete)."""
    import re

    for info in folder.glob("*.info"):
        blocks, cur = [], []
        for line in info.read_text().splitlines(keepends=True):
            if line.startswith("suite") and cur:
                blocks.append(cur)
                cur = []
            cur.append(line)
        if cur:
            blocks.append(cur)
        kept = [b for b in blocks if int(re.search(r"DIM = (\d+)", b[0]).group(1)) in keep]
        info.write_text("".join("".join(b) for b in kept))
    for data in folder.glob("data_f*/*_DIM*.*"):
        if int(re.search(r"_DIM(\d+)\.", data.name).group(1)) not in keep:
            data.unlink()


def append_logs(src, dst):
    """Add the COCO logs of another run of the same method (other
    dimensions) to `dst`: its .info blocks and its data files."""
    for info in src.glob("*.info"):
        old = (dst / info.name).read_text() if (dst / info.name).exists() else ""
        new = info.read_text()
        # cocoex leaves the last line without a newline: add them, or the
        # next block's header would run into the previous data line.
        sep = "" if old == "" or old.endswith("\n") else "\n"
        (dst / info.name).write_text(old + sep + new + ("" if new.endswith("\n") else "\n"))
    for data in src.glob("data_f*/*"):
        (dst / data.parent.name).mkdir(exist_ok=True)
        shutil.copy(data, dst / data.parent.name / data.name)


def summarise(folders, dims, mult, out):
    import cocopp

    rows = []
    for name, folder in folders.items():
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
            for c, s in solved.items():
                rows.append((name, d, c, s / total if total else float("nan")))
    with open(out / "summary.csv", "w") as f:
        f.write("method,dimension,evaluations_per_dimension,fraction_solved\n")
        for r in rows:
            f.write(f"{r[0]},{r[1]},{r[2]},{r[3]:.4f}\n")
    last = max(c for c in CHECKPOINTS if c <= mult)
    lines = [
        f"Fraction of (function, instance, target) triples solved within {last} D evaluations "
        "(51 targets f_opt + 10^[2..-8]; no simulated restarts)",
        "",
        "| method | " + " | ".join(f"{d}-D" for d in dims) + " |",
        "|---|" + "---|" * len(dims),
    ]
    for name in folders:
        vals = {r[1]: r[3] for r in rows if r[0] == name and r[2] == last}
        cells = [f"{vals[d]:.3f}" if d in vals else "not run" for d in dims]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


def figures(folders, out, work):
    import cocopp

    pp = work / "ppdata"
    if pp.exists():
        shutil.rmtree(pp)
    cocopp.genericsettings.isConv = False
    cocopp.main(["-o", str(pp)] + [str(f) for f in folders.values()])
    figs = out / "figures"
    figs.mkdir(parents=True, exist_ok=True)
    kept = []
    # The ECDF over all functions, one figure per dimension.
    for p in glob.glob(str(pp / "**" / "pprldmany_*D_noiselessall.svg"), recursive=True):
        shutil.copy(p, figs / os.path.basename(p))
        kept.append(os.path.basename(p))
    print(f"  figures: {sorted(kept)}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="functions 1 8 15 21, dims 2 5, instances 1-2")
    ap.add_argument("--budget", type=int, default=200, help="evaluations per dimension (>= 200)")
    ap.add_argument("--dims", default=None, help="comma-separated dimensions")
    ap.add_argument("--methods", default=None, help="comma-separated subset of the methods")
    ap.add_argument("--out", default="results/bbob")
    ap.add_argument("--work", default="target/bbob", help="COCO logs and cocopp output (not committed)")
    ap.add_argument("--no-run", action="store_true", help="only post-process the logs in --work")
    ap.add_argument("--no-post", action="store_true", help="only run (post-process later with --no-run)")
    ap.add_argument("--dims-of", action="append", default=[], metavar="NAME=D,D",
                    help="with --no-run: keep only these dimensions of a method's logs (a run stopped for time)")
    ap.add_argument("--append-logs", action="append", default=[], metavar="NAME=DIR",
                    help="with --no-run: add the logs of another run of NAME (other dimensions)")
    args = ap.parse_args()
    dims = [int(d) for d in args.dims.split(",")] if args.dims else ([2, 5] if args.quick else DIMS)
    instances = "1-2" if args.quick else "1-15"
    functions = "1,8,15,21" if args.quick else ""
    out, work = pathlib.Path(args.out).resolve(), pathlib.Path(args.work).resolve()
    out.mkdir(parents=True, exist_ok=True)
    work.mkdir(parents=True, exist_ok=True)

    methods = {n: run_ours(a, p) for n, (a, p) in OURS.items()}
    for n, make in [("CMA-ES-pycma", run_cma), ("PSO-nevergrad", run_nevergrad)]:
        s = make()
        if s:
            methods[n] = s
        else:
            print(f"  ({n} not installed: left out)")
    if args.methods:
        keep = args.methods.split(",")
        methods = {k: v for k, v in methods.items() if k in keep}
    print(f"bbob: dims {dims}, instances {instances}, functions {functions or '1-24'}, "
          f"budget {args.budget} D, methods {list(methods)}", flush=True)
    t0 = time.time()
    folders = {}
    for name, solve in methods.items():
        if args.no_run:
            if (work / "exdata" / name).exists():
                folders[name] = work / "exdata" / name
            continue
        folders[name] = experiment(name, solve, dims, instances, functions, args.budget, work / "exdata")
    print(f"experiments: {time.time() - t0:.0f} s", flush=True)
    if args.no_post:
        return 0
    for spec in args.dims_of:
        name, ds = spec.split("=")
        prune(folders[name], {int(d) for d in ds.split(",")})
        print(f"  {name}: kept dimensions {ds} of its logs")
    for spec in args.append_logs:
        name, src = spec.split("=")
        append_logs(pathlib.Path(src), folders[name])
        print(f"  {name}: added the logs of {src}")
    summarise(folders, dims, args.budget, out)
    figures(folders, out, work)
    print(f"total: {time.time() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
