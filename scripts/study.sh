#!/usr/bin/env bash
# The interpretation study of the numerical experiments (Tables 6-9), redone
# with one command from the repository root:
#
#   scripts/study.sh            # build, run everything, regenerate the report
#
# 1. runs the four main scenarios (scenarios/table6-9*.toml) into
#    results/table6-rosenbrock/ ... results/table9-rastrigin/;
# 2. runs every scenarios/study/*.toml into results/study/<name>/;
# 3. writes results/study/report.md with `nepso report` (pasted into
#    docs/study-numerical.md).
# Per-job records (runs/) and checkpoints/ are deleted afterwards, and for
# the study folders also curves.csv and convergence.png (regenerable, and
# together ~100 MB); the summaries, scenario copies and SVG figures stay.
# The scenario files themselves are written by scripts/make-study-scenarios.py.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
nepso=./target/release/nepso

for f in scenarios/table6-rosenbrock.toml scenarios/table7-sphere.toml \
         scenarios/table8-griewank.toml scenarios/table9-rastrigin.toml; do
    out="results/$(basename "$f" .toml)"
    "$nepso" run "$f" --out "$out" --quiet --checkpoint-secs 5 --force
    rm -rf "$out/runs" "$out/checkpoints"
done

"$nepso" check scenarios/study/*.toml > /dev/null
for f in scenarios/study/*.toml; do
    out="results/study/$(basename "$f" .toml)"
    "$nepso" run "$f" --out "$out" --quiet --checkpoint-secs 5 --force > /dev/null
    rm -rf "$out/runs" "$out/checkpoints" "$out/curves.csv" "$out/convergence.png"
done

# Main scenarios first, then the study folders grouped by function (the
# report groups its cross-tables by test function anyway).
dirs=(results/table6-rosenbrock results/table7-sphere results/table8-griewank results/table9-rastrigin)
for fun in rosenbrock sphere griewank griewank4000 rastrigin; do
    dirs+=(results/study/"$fun"-*)
done
dirs+=(results/study/griewank4000)
"$nepso" report "${dirs[@]}" --out results/study/report.md
# Tables 6-9 alone (the default interpretation beside the paper).
"$nepso" report "${dirs[@]:0:4}" --out results/study/tables.md
echo "wrote results/study/report.md, results/study/tables.md"
