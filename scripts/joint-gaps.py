#!/usr/bin/env python3
"""Link lengths over an episode, from a trajectory of `nepso evaluate`.

    nepso evaluate PARAMS.csv --config CFG.toml --trajectory t.csv --every 1
    python3 scripts/joint-gaps.py t.csv

The trajectory's joint anchors are seen from each joint's first body. The
distance hip -> knee and knee -> ankle is a rigid link's length while the
joints hold. It grows when a coarse step lets the joints come apart
(docs/study-cpg.md, "Coarse steps"). The script prints each link's length
at t = 0 and its largest value over the episode.
"""
import csv
import math
import sys


def point(row, name):
    return [float(row[f"{name}_{c}"]) for c in "xyz"]


def main(path):
    rows = list(csv.DictReader(open(path)))
    if not rows:
        sys.exit(f"{path}: no rows")
    for side in "lr":
        for a, b in (("hip", "knee"), ("knee", "ankle")):
            pa, pb = f"{side}_{a}", f"{side}_{b}"
            d = [math.dist(point(r, pa), point(r, pb)) for r in rows]
            print(f"{pa} -> {pb}: {d[0]:.4f} m at t = 0, at most {max(d):.4f} m")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
