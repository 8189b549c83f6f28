"""pycma's CMA-ES on the paper-fit robot, the 30 seeds of block D: the
pycma context row of the adoption study (docs/study-cpg.md, "Adoption on
block D", bullet "pycma"). Not in the paper and in no test of it.

    # the whole row: 30 runs of 192 generations (hours of CPU; resumable)
    nice -n 19 .venv-bbob/bin/python examples/python/pycma_biped.py
    #   -> results/cpg-study/adoption-pycma/
    # continue after Ctrl-C or a kill: the same command again
    # a slice (half-open, as `nepso run --runs`); slices may share --out
    nice -n 19 .venv-bbob/bin/python examples/python/pycma_biped.py --runs 0..15
    # a smoke run
    python examples/python/pycma_biped.py --runs 0..1 --generations 2 --out /tmp/pycma-smoke

Needs `cma` (pip install cma; `make extra` puts it in .venv-bbob, `make
python` in .venv-test) and the nepso package with the biped.

pycma is driven from Python as a user would, through
nepso.biped.evaluate_many, with its defaults: for 26 dimensions popsize
4 + floor(3 ln 26) = 13, its boundary transformation (bounds [0, 1]). The
search space is the box of nepso.biped.parameter_bounds mapped to
[0, 1]^26: a point u is evaluated at x = lo + u (hi - lo), component by
component, the same floating-point operations in the same order as the
project's own CMA-ES (src/optim/cmaes/mod.rs, `ask_into`), so sigma0 =
0.25 is a quarter of every range (and u = 1 gives hi exactly on this
box). Only pycma's output is changed
(verbose = -9: no display, no outcmaes/ files). pycma's termination
criteria are not obeyed: every run has --generations generations (192 of
13 = 2 496 evaluations, the most whole generations within Table 10's
2 500, as the scenario's CMA-ES row); the first generation at which
`es.stop()` reported a condition, and which, is kept in the run's record
(runs/run-XX.json, `pycma_stop`).

The robot is the scenario's: its [biped] table is passed as `config` to
nepso.biped, so it is the robot of `nepso run` on the same file by
construction. Run r (r = 0 .. [experiment].runs - 1) has the seed
s = nepso.run_seed([experiment].seed, "pycma", r); pycma's seed is
s % (2**32 - 1) + 1 (never 0, which pycma reads as "time"), and x0 is
numpy.random.default_rng(s).uniform(0, 1, 26). Fitness is maximised
(pycma minimises -fitness). The final value of a run is the best of all
its evaluations (the first, on ties); its branch tag (eq27, eq28,
failed:...), torso_x and S_max are those of that evaluation. A candidate
whose sandboxed evaluation crashed gets the documented worst fitness
(failure_fitness, tag failed:crashed and the like: evaluate_many's
on_crash="worst"), as in a `nepso run` search, instead of ending the run.

Outputs in --out, every file written atomically (temp file, fsync,
rename), floats as Python's repr (they read back to the same bits):

* runs.csv: run,seed,pycma_seed,evaluations,final,tag,torso_x,s_max
  (torso_x and s_max empty when the episode had no measurements);
* curves.csv: run,generation,evaluations,best_fitness (best so far after
  each generation 1..G);
* run-bests.csv: run and the 26 parameter names, each run's best (not the
  per-method best-params.csv of a `nepso run` folder);
* environment.txt: the versions of python, numpy, cma and nepso;
* runs/run-XX.json: a finished run's record (the CSVs are regenerated
  from all of them at every end, sorted by run);
* checkpoints/run-XX.pkl: an unfinished run after its last generation
  (the pycma object, numpy's global random state, which pycma draws from,
  the curve and the best so far). A rerun skips finished runs and resumes
  checkpointed ones; the CSVs are byte-identical to those of an
  uninterrupted run. Ctrl-C stops after the current generation (a kill
  loses at most that generation).
"""

import argparse
import io
import json
import math
import os
import pathlib
import pickle
import platform
import shlex
import signal
import sys
import time
import warnings

import numpy as np

import nepso
from nepso import biped

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "cpg-study" / "adoption-context.toml"
OUT = "results/cpg-study/adoption-pycma"
METHOD = "pycma"  # the method label of nepso.run_seed
GENERATIONS = 192  # 192 x 13 = 2 496 <= 2 500 (Table 10's budget)
SIGMA0 = 0.25  # a quarter of [0, 1], i.e. of every parameter's range
FORMAT = 1  # of the records and checkpoints
# The tags of evaluations whose sandbox child, not the episode, failed
# (python/src/biped.rs, CRASH_TAGS).
CRASH_TAGS = {"failed:crashed", "failed:panicked", "failed:protocol", "failed:spawn"}

STOP = {"requested": False}


def on_interrupt(signum, frame):
    if STOP["requested"]:
        print("\nsecond interrupt: exiting now (the checkpoints are consistent)", file=sys.stderr, flush=True)
        os._exit(130)
    STOP["requested"] = True
    print("\ninterrupt: stopping after the current generation ...", file=sys.stderr, flush=True)


def import_cma():
    # pycma warns at import when matplotlib is missing (only its plots need it).
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="Could not import matplotlib")
        import cma
    return cma


# pycma samples through bound methods of numpy's global RandomState
# (np.random.randn). A plain pickle copies that RandomState into the
# object, so a resumed search would draw from a private copy while an
# uninterrupted one draws from the global. These two keep the reference
# to the global instead; its state is saved and restored beside it.
_GLOBAL_RNG = "numpy.random.mtrand._rand"


class _Pickler(pickle.Pickler):
    def persistent_id(self, obj):
        return _GLOBAL_RNG if obj is np.random.mtrand._rand else None


class _Unpickler(pickle.Unpickler):
    def persistent_load(self, pid):
        if pid != _GLOBAL_RNG:
            raise pickle.UnpicklingError(f"unknown persistent id {pid!r}")
        return np.random.mtrand._rand


def dumps_es(es):
    buf = io.BytesIO()
    _Pickler(buf, protocol=4).dump(es)
    return buf.getvalue()


def loads_es(data):
    return _Unpickler(io.BytesIO(data)).load()


def write_atomic(path, data):
    if isinstance(data, str):
        data = data.encode()
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def parse_runs(text, total):
    a, sep, b = text.partition("..")
    try:
        start, end = int(a), int(b)
    except ValueError:
        start = end = None
    if not sep or start is None:
        raise argparse.ArgumentTypeError(f"`{text}`: expected A..B, e.g. 0..10 (runs 0 to 9)")
    if not 0 <= start < end <= total:
        raise argparse.ArgumentTypeError(f"`{text}`: need 0 <= A < B <= {total} (the scenario's runs; half-open)")
    return range(start, end)


def seeds(scenario_seed, run):
    s = nepso.run_seed(scenario_seed, METHOD, run)
    return s, s % (2**32 - 1) + 1


def fmt(v):
    """A CSV cell: repr of a float (round trip), empty for None."""
    return "" if v is None else repr(float(v))


def hms(seconds):
    if seconds < 120:
        return f"{seconds:.0f} s"
    if seconds < 7200:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


class Study:
    def __init__(self, scenario, out, generations, quiet, stop_after=None):
        with open(scenario, "rb") as f:
            sc = tomllib.load(f)
        self.config = sc.get("biped", {})
        self.seed = int(sc["experiment"]["seed"])
        self.total_runs = int(sc["experiment"]["runs"])
        self.names = biped.parameter_names(self.config)
        lo, hi = np.array(biped.parameter_bounds(self.config), dtype=float).T
        self.lo, self.hi = lo, hi
        self.out = pathlib.Path(out)
        self.generations = generations
        self.quiet = quiet
        self.stop_after = stop_after  # the tests' stand-in for a Ctrl-C
        self.generations_run = 0
        self.cma = import_cma()
        # What a record or a checkpoint must agree with to be used.
        self.identity = {
            "format": FORMAT,
            "scenario_seed": self.seed,
            "config": self.config,
            "generations": generations,
            "sigma0": SIGMA0,
        }

    def say(self, text):
        if not self.quiet:
            print(text, flush=True)

    def record_path(self, r):
        return self.out / "runs" / f"run-{r:02d}.json"

    def checkpoint_path(self, r):
        return self.out / "checkpoints" / f"run-{r:02d}.pkl"

    def check_identity(self, got, where):
        for key, want in self.identity.items():
            if got.get(key) != want:
                sys.exit(
                    f"{where}: {key} is {got.get(key)!r}, this run has {want!r}; "
                    "use another --out (or the same --scenario and --generations)"
                )

    def params(self, u):
        """The parameter dict of a point of [0, 1]^26, mapped as the Rust
        CMA-ES maps its candidates (lo + u * (hi - lo))."""
        x = self.lo + u * (self.hi - self.lo)
        # Never above hi, even by rounding: a no-op on the paper's box
        # (u = 1 gives hi exactly for each of its 26 ranges), and nepso.biped
        # still checks the box.
        x = np.minimum(x, self.hi)
        return x, dict(zip(self.names, (float(v) for v in x)))

    def start(self, r):
        """(es, generation, curve, best, pycma_stop, seconds) of run r: from its
        checkpoint, or new."""
        seed, pseed = seeds(self.seed, r)
        ck = self.checkpoint_path(r)
        if ck.exists():
            with open(ck, "rb") as f:
                state = pickle.load(f)
            self.check_identity(state, str(ck))
            es = loads_es(state["es"])
            np.random.set_state(state["np_random"])
            return es, state["generation"], state["curve"], state["best"], state["pycma_stop"], state["seconds"]
        x0 = np.random.default_rng(seed).uniform(0.0, 1.0, len(self.names))
        es = self.cma.CMAEvolutionStrategy(x0, SIGMA0, {"bounds": [0, 1], "seed": pseed, "verbose": -9})
        return es, 0, [], None, None, 0.0

    def run(self, r):
        """Run r to its end, or to the end of a generation after an interrupt.
        Returns (finished, generations done in this call, its progress line)."""
        seed, pseed = seeds(self.seed, r)
        es, g, curve, best, pycma_stop, seconds = self.start(r)
        g0 = g
        while g < self.generations:
            t0 = time.perf_counter()
            U = es.ask()
            points = [self.params(np.asarray(u, dtype=float)) for u in U]
            for u in U:
                if not (np.all(u >= 0.0) and np.all(u <= 1.0)):
                    raise RuntimeError(f"run {r}: pycma asked for a point outside [0, 1]^n: {u}")
            outs = biped.evaluate_many([p for _, p in points], self.config, on_crash="worst")
            if STOP["requested"] and any(o["branch"] in CRASH_TAGS for o in outs):
                # Ctrl-C from a terminal also reaches the sandbox's children:
                # a crash in this generation may be the interrupt's, not the
                # candidate's. Drop the generation; the checkpoint is the last.
                self.say(f"run {r}: generation {g + 1} dropped (a crash during the interrupt)")
                return False, g - g0, None
            values = []
            for i, o in enumerate(outs):
                f = float(o["fitness"])
                values.append(-f if math.isfinite(f) else math.inf)
                if math.isfinite(f) and (best is None or f > best["final"]):
                    x, p = points[i]
                    best = {
                        "final": f,
                        "tag": o["branch"],
                        "torso_x": o["torso_x"],
                        "s_max": o["s_max"],
                        "generation": g + 1,
                        "evaluation": g * len(U) + i + 1,
                        "u": [float(v) for v in U[i]],
                        "params": p,
                    }
            es.tell(U, values)
            g += 1
            stop = es.stop()
            if stop and pycma_stop is None:
                pycma_stop = {"generation": g, "conditions": sorted(str(k) for k in stop)}
            curve.append([g, es.countevals, None if best is None else best["final"]])
            seconds += time.perf_counter() - t0
            self.generations_run += 1
            if self.stop_after is not None and self.generations_run >= self.stop_after:
                STOP["requested"] = True
            if g < self.generations:
                state = dict(
                    self.identity,
                    run=r,
                    seed=seed,
                    pycma_seed=pseed,
                    generation=g,
                    es=dumps_es(es),
                    np_random=np.random.get_state(),
                    curve=curve,
                    best=best,
                    pycma_stop=pycma_stop,
                    seconds=seconds,
                )
                write_atomic(self.checkpoint_path(r), pickle.dumps(state, protocol=4))
                if STOP["requested"]:
                    return False, g - g0, None
        if best is None:
            raise RuntimeError(f"run {r}: no evaluation had a finite fitness")
        record = dict(
            self.identity,
            run=r,
            seed=seed,
            pycma_seed=pseed,
            popsize=int(es.popsize),
            evaluations=int(es.countevals),
            best=best,
            curve=curve,
            pycma_stop=pycma_stop,
            seconds=seconds,
            versions=versions(),
        )
        write_atomic(self.record_path(r), json.dumps(record, indent=1) + "\n")
        self.checkpoint_path(r).unlink(missing_ok=True)
        line = (f"run {r:2d}: final {best['final']:.4f} ({best['tag']}), {record['evaluations']} evaluations, "
                f"{hms(seconds)}" + (f" (resumed at generation {g0})" if g0 else ""))
        return True, g - g0, line

    def load_record(self, path):
        with open(path) as f:
            rec = json.load(f)
        self.check_identity(rec, str(path))
        return rec

    def write_outputs(self):
        """The CSVs from every record in runs/ (sorted by run)."""
        recs = sorted((self.load_record(p) for p in (self.out / "runs").glob("run-*.json")), key=lambda d: d["run"])
        rows = ["run,seed,pycma_seed,evaluations,final,tag,torso_x,s_max"]
        curves = ["run,generation,evaluations,best_fitness"]
        params = ["run," + ",".join(self.names)]
        for rec in recs:
            b = rec["best"]
            rows.append(
                f"{rec['run']},{rec['seed']},{rec['pycma_seed']},{rec['evaluations']},{fmt(b['final'])},"
                f"{b['tag']},{fmt(b['torso_x'])},{fmt(b['s_max'])}"
            )
            curves += [f"{rec['run']},{g},{e},{fmt(v)}" for g, e, v in rec["curve"]]
            params.append(f"{rec['run']}," + ",".join(fmt(b["params"][n]) for n in self.names))
        for name, lines in [("runs.csv", rows), ("curves.csv", curves), ("run-bests.csv", params)]:
            write_atomic(self.out / name, "\n".join(lines) + "\n")
        env = "".join(f"{k} {v}\n" for k, v in versions().items())
        write_atomic(self.out / "environment.txt", env)
        return len(recs)


def versions():
    import cma

    return {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "cma": cma.__version__,
        "nepso": nepso.__version__,
    }


def main():
    ap = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        epilog=__doc__.split("\n\n", 1)[1],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--scenario", default=str(SCENARIO),
                    help="the scenario whose [biped] table and [experiment] seed and runs are used "
                         "(default: scenarios/cpg-study/adoption-context.toml)")
    ap.add_argument("--out", default=OUT, help=f"the output folder (default: {OUT})")
    ap.add_argument("--runs", default=None, metavar="A..B",
                    help="only runs A..B (half-open, as nepso run --runs; default: all of the scenario's)")
    ap.add_argument("--generations", type=int, default=GENERATIONS,
                    help=f"generations per run (default {GENERATIONS}: 2 496 evaluations)")
    ap.add_argument("--quiet", action="store_true", help="no progress lines")
    # For the tests: stop as after a Ctrl-C once this many generations ran.
    ap.add_argument("--stop-after", type=int, default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.generations < 1:
        ap.error("--generations: need at least 1")
    study = Study(args.scenario, args.out, args.generations, args.quiet, args.stop_after)
    try:
        runs = parse_runs(args.runs, study.total_runs) if args.runs else range(study.total_runs)
    except argparse.ArgumentTypeError as e:
        ap.error(f"--runs: {e}")
    (study.out / "runs").mkdir(parents=True, exist_ok=True)
    (study.out / "checkpoints").mkdir(parents=True, exist_ok=True)
    signal.signal(signal.SIGINT, on_interrupt)

    todo = []
    for r in runs:
        # Temp files a kill left behind (no other process writes these runs).
        for tmp in [*(study.out / "runs").glob(f".run-{r:02d}.json.*.tmp"),
                    *(study.out / "checkpoints").glob(f".run-{r:02d}.pkl.*.tmp")]:
            tmp.unlink(missing_ok=True)
        if study.record_path(r).exists():
            study.load_record(study.record_path(r))  # refuse a foreign record now, not at the end
            study.checkpoint_path(r).unlink(missing_ok=True)  # a kill between the two writes
        else:
            todo.append(r)
    study.say(
        f"pycma on {args.scenario}: runs {runs.start}..{runs.stop} ({len(runs) - len(todo)} finished before), "
        f"{args.generations} generations each, seed {study.seed}, -> {study.out}"
    )
    left = {r: args.generations for r in todo}
    for r in todo:
        ck = study.checkpoint_path(r)
        if ck.exists():
            with open(ck, "rb") as f:
                left[r] -= pickle.load(f)["generation"]
    spent, done_generations = 0.0, 0
    for i, r in enumerate(todo):
        t0 = time.perf_counter()
        finished, g, line = study.run(r)
        spent += time.perf_counter() - t0
        done_generations += g
        left[r] -= g
        if not finished:
            break
        rest = sum(left.values())
        if rest and done_generations:
            line += f"; {len(todo) - i - 1} runs left, about {hms(rest * spent / done_generations)}"
        study.say(line)
        if STOP["requested"]:
            break
    n = study.write_outputs()
    if STOP["requested"] and any(left.values()):
        print(
            f"interrupted: {n} of {study.total_runs} runs finished in {study.out} (the CSVs have them), "
            f"the current one checkpointed; run the same command again to continue: "
            f"python {shlex.join(sys.argv)}",
            file=sys.stderr,
        )
        return 130
    study.say(f"{n} runs in {study.out}/runs.csv, curves.csv, run-bests.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
