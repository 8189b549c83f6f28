#!/usr/bin/env bash
# Run a command and note its wall time: `scripts/timed.sh NAME CMD ARGS...`
# prints "time: NAME N s" to stderr and appends "NAME N" to
# target/step-times.txt, so `make test` ends with the table of its steps.
set -euo pipefail
name=$1
shift
start=$(date +%s)
"$@"
end=$(date +%s)
mkdir -p target
echo "$name $((end - start))" >> target/step-times.txt
echo "time: $name $((end - start)) s" >&2
