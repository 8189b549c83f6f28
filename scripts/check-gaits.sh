#!/usr/bin/env bash
# Rebuild every gait trajectory that was committed and compare it, byte for
# byte, with the git history (`git show COMMIT:PATH | cmp - FILE`).
#
# The trajectories (`results/**/gaits/*-trajectory.csv`, about 1 MB each)
# left the repository because they are rebuilt in seconds:
#   * in a search folder RUN (RUN/best-params.csv, RUN/scenario.toml):
#     `nepso gaits RUN` (also redraws RUN/gaits/*-gait.svg/.png; the script
#     compares those with the committed pictures too);
#   * in results/gaits/: `nepso evaluate scenarios/gaits/NAME.toml
#     --trajectory results/gaits/NAME-trajectory.csv` (`--unchecked` for
#     table12, whose knee offset lies outside the printed range), the
#     commands of results/README.md.
# The rebuild runs in a scratch folder; the working tree is left alone
# unless --write is given, which copies the checked trajectories into it.
#
# Usage: bash scripts/check-gaits.sh [--write] [COMMIT]
#   COMMIT: a commit that holds the trajectories (default: the parent of the
#   commit that removed them from the repository).
# Environment: NEPSO_BIN (the nepso binary; default: build the release one).
set -euo pipefail
cd "$(dirname "$0")/.."
write=0
if [ "${1:-}" = --write ]; then write=1; shift; fi
commit=${1:-}
if [ -z "$commit" ]; then
    removed=$(git log -1 --format=%H --diff-filter=D -- ':(glob)results/**/*-trajectory.csv')
    [ -n "$removed" ] || { echo "check-gaits: no commit removed a trajectory; give COMMIT" >&2; exit 2; }
    commit=$removed^
fi
commit=$(git rev-parse --verify "$commit^{commit}")
if [ -z "${NEPSO_BIN:-}" ]; then
    cargo build --release --quiet
    NEPSO_BIN=$PWD/target/release/nepso
fi
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

mapfile -t files < <(git ls-tree -r --name-only "$commit" -- results | grep -- '-trajectory\.csv$')
[ ${#files[@]} -gt 0 ] || { echo "check-gaits: $commit holds no trajectory" >&2; exit 2; }
echo "check-gaits: ${#files[@]} trajectories of commit $commit"

now() { date +%s.%N; }
since() { awk -v a="$1" -v b="$(now)" 'BEGIN { printf "%.1f", b - a }'; }
t0=$(now)
same=0 differ=0 pics_same=0 pics_differ=0
check() { # FILE REBUILT
    if git show "$commit:$1" | cmp -s - "$2"; then
        same=$((same + 1))
        if [ $write = 1 ]; then cp "$2" "$1"; fi
    else
        differ=$((differ + 1)); echo "DIFFERS $1"
    fi
}
# Search folders: one `nepso gaits` per folder.
mapfile -t runs < <(printf '%s\n' "${files[@]}" | grep -v '^results/gaits/' | xargs -r -n1 dirname | xargs -r -n1 dirname | sort -u)
for run in "${runs[@]}"; do
    t=$(now)
    mkdir -p "$scratch/$run"
    cp "$run/scenario.toml" "$run/best-params.csv" "$scratch/$run/"
    "$NEPSO_BIN" gaits "$scratch/$run" >/dev/null
    for f in "${files[@]}"; do
        if [ "$(dirname "$(dirname "$f")")" = "$run" ]; then check "$f" "$scratch/$f"; fi
    done
    for p in "$scratch/$run"/gaits/*-gait.svg "$scratch/$run"/gaits/*-gait.png; do
        if cmp -s "$p" "${p#"$scratch"/}"; then pics_same=$((pics_same + 1)); else
            pics_differ=$((pics_differ + 1)); echo "picture differs: ${p#"$scratch"/}"; fi
    done
    printf '  %-55s %5s s\n' "$run" "$(since "$t")"
done
# results/gaits/: `nepso evaluate` of the parameter files.
for f in "${files[@]}"; do
    case $f in results/gaits/*) ;; *) continue ;; esac
    t=$(now)
    name=$(basename "$f" -trajectory.csv)
    extra=()
    if [ "$name" = table12 ]; then extra=(--unchecked); fi
    mkdir -p "$scratch/results/gaits"
    "$NEPSO_BIN" evaluate "scenarios/gaits/$name.toml" "${extra[@]}" --trajectory "$scratch/$f" >/dev/null
    check "$f" "$scratch/$f"
    printf '  %-55s %5s s\n' "$f" "$(since "$t")"
done
echo "check-gaits: $same of ${#files[@]} trajectories byte-identical to $commit ($differ differ);" \
    "pictures: $pics_same identical to the committed ones ($pics_differ differ); $(since "$t0") s"
[ $differ = 0 ] && [ $pics_differ = 0 ]
