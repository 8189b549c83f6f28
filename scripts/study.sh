#!/usr/bin/env bash
# The numerical interpretation study (Tables 6-9), with one command from the
# repository root (docs/study-numerical.md explains every step):
#
#   bash scripts/study.sh
#
# 1. selection: every reading of scenarios/study/numerical.toml (6145
#    readings x 4 functions x 5 methods, 20 paired runs, seed 1001);
# 2. confirmation: its best 20 readings and `base` (the literal reading) on a
#    fresh block (seed 2002, 100 paired runs), ranked there;
# 3. neighbourhood: the best confirmed reading with one field changed at a
#    time (scenarios/study/neighbourhood.toml, seed 3003, 100 runs);
# 4. the two profiles, scenarios/literal/ and scenarios/paper-fit/, on the
#    confirmation block (their summaries equal the confirmation's cells);
# 5. the default-interpretation Tables 6-9 (scenarios/table*.toml, as before).
# An interrupted sweep continues where it stopped when run again.
# results/study/selection/sweep.csv (~40 MB) is not committed; step 1 writes it.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
nepso=./target/release/nepso

"$nepso" sweep scenarios/study/numerical.toml --out results/study/selection --quiet
"$nepso" sweep scenarios/study/numerical.toml --confirm results/study/selection/readings.csv \
    --top 20 --seed 2002 --runs 100 --out results/study/confirmation --quiet
"$nepso" sweep scenarios/study/neighbourhood.toml --out results/study/neighbourhood --quiet

for prof in literal paper-fit; do
    for f in scenarios/"$prof"/*.toml; do
        out="results/$prof/$(basename "$f" .toml)"
        "$nepso" run "$f" --out "$out" --quiet --checkpoint-secs 5 --force > /dev/null
        rm -rf "$out/runs" "$out/checkpoints"
    done
done

for f in scenarios/table6-rosenbrock.toml scenarios/table7-sphere.toml \
         scenarios/table8-griewank.toml scenarios/table9-rastrigin.toml; do
    out="results/$(basename "$f" .toml)"
    "$nepso" run "$f" --out "$out" --quiet --checkpoint-secs 5 --force > /dev/null
    rm -rf "$out/runs" "$out/checkpoints"
done

"$nepso" report results/literal/* results/paper-fit/* --out results/study/profiles.md
"$nepso" report results/table6-rosenbrock results/table7-sphere results/table8-griewank \
    results/table9-rastrigin --out results/study/tables.md
echo "wrote results/study/{selection,confirmation,neighbourhood}/, results/literal/, results/paper-fit/, results/study/profiles.md"
