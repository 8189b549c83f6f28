"""The soak (`make soak`), from Python: many biped evaluations
through `nepso.biped.evaluate_many`, in batches of fresh uniform random
candidates, each batch one call (whose persistent sandbox workers live as
long as the call).

It prints this process's resident memory after each printed point's
batch, and the workers' combined resident memory (every child holding a
worker's command socket), sampled every 20 ms during that batch (the
largest sample: between calls there are no workers), at 0, N/100, N/10
and N evaluations, and the count of non-finite fitness values. The
promise: from N/10 on, each of the two memories stays within 5 MB of its
value at N/10 (checked after every batch), and no fitness value is
non-finite. Exits with status 1 if the promise is broken.

    python examples/python/soak.py [--evals 100000] [--batch 1000] [--t-pre 10]
        [--threads 1] [--seed 1] [--estimate]

`--estimate` runs N/100 evaluations only and prints the projected time of N.
"""

import argparse
import math
import os
import pathlib
import sys
import threading
import time
from collections import Counter

FLAT_BYTES = 5 * 1024 * 1024


def rss_bytes(pid):
    try:
        for line in pathlib.Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def workers():
    """Live children of this process that hold a socket (the sandbox's
    workers; its one-off children hold pipes only)."""
    me = os.getpid()
    out = []
    for e in os.listdir("/proc"):
        if not e.isdigit():
            continue
        try:
            s = pathlib.Path(f"/proc/{e}/stat").read_text()
        except OSError:
            continue
        rest = s[s.rfind(")") + 1 :].split()
        if int(rest[1]) != me or rest[0] == "Z":
            continue
        try:
            fds = os.listdir(f"/proc/{e}/fd")
        except OSError:
            continue
        for fd in fds:
            try:
                if os.readlink(f"/proc/{e}/fd/{fd}").startswith("socket:"):
                    out.append(int(e))
                    break
            except OSError:
                pass
    return out


class Sampler:
    """The largest combined worker RSS (and count) seen during a call."""

    def __init__(self):
        self.stop = threading.Event()
        self.peak = (0, 0)

    def run(self):
        while not self.stop.wait(0.02):
            w = workers()
            self.peak = max(self.peak, (sum(rss_bytes(p) for p in w), len(w)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--evals", type=int, default=100_000)
    ap.add_argument("--batch", type=int, default=1000)
    ap.add_argument("--t-pre", type=float, default=10.0)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--estimate", action="store_true")
    a = ap.parse_args()
    # rayon reads it when its pool starts, at the first call.
    os.environ["RAYON_NUM_THREADS"] = str(a.threads)
    import numpy as np

    from nepso import biped

    config = {"isolate": True, "sim": {"t_pre": a.t_pre}}
    names = biped.parameter_names(config)
    bounds = np.array(biped.parameter_bounds(config))
    rng = np.random.default_rng(a.seed)
    points = [0, a.evals // 100, a.evals // 10, a.evals]
    stop = points[1] if a.estimate else a.evals
    mb = 1024.0 * 1024.0

    print(
        f"soak (Python): {a.evals} evaluations of uniform random candidates, default robot, "
        f"T_pre {a.t_pre} s, batches of {a.batch}, {a.threads} thread(s), "
        "nepso.biped.evaluate_many"
    )
    print(
        f"{'evaluations':>12} {'time s':>10} {'parent MB':>12} {'workers':>8} "
        f"{'workers MB':>14} {'non-finite':>11} {'failed':>9}"
    )

    def row(n, secs, peak, nonfinite, failed):
        print(
            f"{n:>12} {secs:>10.1f} {rss_bytes(os.getpid()) / mb:>12.2f} {peak[1]:>8} "
            f"{peak[0] / mb:>14.2f} {nonfinite:>11} {failed:>9}",
            flush=True,
        )

    t0 = time.monotonic()
    done = nonfinite = failed = 0
    tags = Counter()
    row(0, 0.0, (0, 0), 0, 0)
    at_tenth = None
    worst_parent = worst_workers = 0
    while done < stop:
        nxt = next((p for p in points if p > done), stop)
        n = min(a.batch, nxt - done)
        xs = rng.uniform(bounds[:, 0], bounds[:, 1], size=(n, len(names)))
        params = [dict(zip(names, map(float, x))) for x in xs]
        sampler = Sampler()
        th = threading.Thread(target=sampler.run)
        th.start()
        results = biped.evaluate_many(params, config, on_crash="worst")
        sampler.stop.set()
        th.join()
        for r in results:
            if not math.isfinite(r["fitness"]):
                nonfinite += 1
            if r["branch"].startswith("failed"):
                failed += 1
            tags[r["branch"]] += 1
        done += n
        secs = time.monotonic() - t0
        if done in points:
            row(done, secs, sampler.peak, nonfinite, failed)
            if done == points[1] and done < a.evals:
                proj = secs * a.evals / done
                print(
                    f"{'':>12} projected time of {a.evals} evaluations: {proj:.0f} s "
                    f"({proj / 60:.1f} min)",
                    flush=True,
                )
            if done == points[2]:
                at_tenth = (rss_bytes(os.getpid()), sampler.peak[0])
        if at_tenth is not None:
            worst_parent = max(worst_parent, abs(rss_bytes(os.getpid()) - at_tenth[0]))
            worst_workers = max(worst_workers, abs(sampler.peak[0] - at_tenth[1]))
    print(f"tags: {dict(sorted(tags.items()))}")
    if a.estimate:
        return 0
    print(
        f"largest change from {points[2]} evaluations on (after every batch): parent "
        f"{worst_parent / mb:.2f} MB, workers {worst_workers / mb:.2f} MB (promise: <= "
        f"{FLAT_BYTES / mb:.0f} MB each); non-finite fitness values: {nonfinite} (promise: 0)"
    )
    kept = worst_parent <= FLAT_BYTES and worst_workers <= FLAT_BYTES and nonfinite == 0
    print(f"soak (Python): {'promise kept' if kept else 'PROMISE BROKEN'}")
    return 0 if kept else 1


if __name__ == "__main__":
    sys.exit(main())
