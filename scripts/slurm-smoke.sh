#!/usr/bin/env bash
# A real Slurm run of docs/running.md ("Slurm job array"), on this machine.
#
# 1. Installs Debian's slurm-wlm and munge where missing (apt-get).
# 2. Starts munged, slurmctld and slurmd as a one-node cluster: the
#    configuration is scripts/slurm/slurm.conf.in, filled in with
#    `hostname -s`, the CPU count and a scratch folder. Nothing outside the
#    scratch folder is touched (own munge key and socket, own ports).
# 3. Submits scripts/slurm/search.sbatch on the quick CPG search (8 runs) as 3 shards
#    and scripts/slurm/merge.sbatch after the array (afterok), SIGKILLs the
#    processes of array task 1 once it has a checkpoint, then runs the
#    doc's three recovery commands: requeue the task (it resumes: the
#    sbatch file passes --resume), start it now, re-arm the merge's
#    dependency (the failure broke it).
# 4. Compares every merged CSV byte for byte with a single-machine
#    `nepso run --no-timing` of the same scenario.
# 5. Stops every daemon it started, by the pid in its pid file, on success
#    and on failure (trap). On failure the scratch folder and logs are kept.
#
# Usage: bash scripts/slurm-smoke.sh      (or: make test-slurm)
# Environment: NEPSO_BIN (the nepso binary to run; default: build the
# release one), NEPSO_SLURM_PORT (slurmctld port, default 16817; slurmd
# uses the next one), NEPSO_SLURM_TIMEOUT (seconds to wait for the jobs,
# 900).
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
t_start=$(date +%s)
say() { echo "slurm-smoke: $*" >&2; }

# --- 1. packages ------------------------------------------------------------
missing=()
for p in slurm-wlm munge; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
  say "installing ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
fi
if [ "$(id -u)" -ne 0 ]; then
  say "the one-node cluster runs its daemons as root: run this as root"
  exit 1
fi

# The `nepso` the sbatch files call: NEPSO_BIN (`make test` passes the one
# its tests built), else the release build.
if [ -n "${NEPSO_BIN:-}" ]; then
  bin_dir=$(cd "$(dirname "$NEPSO_BIN")" && pwd)
  [ -x "$bin_dir/nepso" ] || { say "NEPSO_BIN=$NEPSO_BIN is not an executable nepso"; exit 1; }
else
  cargo build --release --quiet --bin nepso
  bin_dir=$repo/target/release
fi
export PATH="$bin_dir:$PATH"

# --- 2. the cluster ---------------------------------------------------------
scratch=$(mktemp -d "${TMPDIR:-/tmp}/nepso-slurm.XXXXXX")
chmod 755 "$scratch"
mkdir -p "$scratch"/{state,spool,log,munge,shards}
jobs="" merge=""

stop_pid_file() { # stop the daemon whose pid is in $1, wait until it is gone
  local f=$1 pid i
  [ -s "$f" ] || return 0
  pid=$(cat "$f")
  kill -TERM "$pid" 2>/dev/null || return 0
  for i in $(seq 1 50); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.2
  done
  say "pid $pid ($f) did not stop on SIGTERM: SIGKILL"
  kill -KILL "$pid" 2>/dev/null || true
}

cleanup() {
  local rc=$?
  set +e
  if [ -n "$jobs$merge" ] && [ -s "$scratch/slurmctld.pid" ]; then
    # Jobs first, so no step outlives slurmd.
    scancel $jobs $merge 2>/dev/null
    for _ in $(seq 1 50); do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  stop_pid_file "$scratch/slurmd.pid"
  stop_pid_file "$scratch/slurmctld.pid"
  stop_pid_file "$scratch/munge/munged.pid"
  if [ "$rc" -eq 0 ]; then
    rm -rf "$scratch"
  else
    for f in "$scratch"/log/*; do
      [ -f "$f" ] && { echo "--- $f (last lines)" >&2; tail -n 15 "$f" >&2; }
    done
    say "FAILED (exit $rc); logs and outputs kept in $scratch"
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# munge: its own key, socket, pid, log and seed files in the scratch folder.
m=$scratch/munge
dd if=/dev/urandom of="$m/munge.key" bs=1024 count=1 status=none
chown -R munge:munge "$m"
chmod 400 "$m/munge.key"
chmod 711 "$m"
runuser -u munge -- munged --socket="$m/munge.socket" --key-file="$m/munge.key" \
  --pid-file="$m/munged.pid" --log-file="$m/munged.log" --seed-file="$m/munged.seed"
munge -n --socket="$m/munge.socket" | unmunge --socket="$m/munge.socket" >/dev/null
say "munged runs (pid $(cat "$m/munged.pid"))"

port=${NEPSO_SLURM_PORT:-16817}
export SLURM_CONF=$scratch/slurm.conf
sed -e "s|@HOST@|$(hostname -s)|g" -e "s|@CPUS@|$(nproc)|g" \
  -e "s|@SCRATCH@|$scratch|g" -e "s|@CTLD_PORT@|$port|g" \
  -e "s|@SLURMD_PORT@|$((port + 1))|g" scripts/slurm/slurm.conf.in >"$SLURM_CONF"
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for i in $(seq 1 100); do
  state=$(sinfo -h -o %T 2>/dev/null || true)
  [ "$state" = idle ] && break
  [ "$i" -eq 100 ] && { say "the node never became idle (sinfo: '$state')"; exit 1; }
  sleep 0.3
done
say "one-node cluster up: $(sinfo -h -o '%N %T %c CPUs')"

# --- 3. the documented job array, a SIGKILL, a requeue, the merge job -------
# The commands of docs/running.md ("Slurm job array"), with the quick search,
# 3 shards, 1 CPU per task and the logs in the scratch folder.
# The quick search with 8 runs instead of 2: a shard of the quick one takes
# 0.4 s, too short for the kill below to land mid-shard every time (a CI run
# lost that race); with 8 runs a shard holds 13 or 14 jobs, about 3 s.
scenario=$scratch/fig17-cpg-search-8-runs.toml
sed -e 's/^runs = 2$/runs = 8/' scenarios/quick/fig17-cpg-search.toml >"$scenario"
grep -q '^runs = 8$' "$scenario" || { say "could not set runs = 8 in $scenario"; exit 1; }
shards=$scratch/shards/fig17
jobs=$(sbatch --parsable --array=0-2 --cpus-per-task=1 \
  --output="$scratch/log/%x-%A_%a.out" --open-mode=append \
  scripts/slurm/search.sbatch "$scenario" "$shards")
merge=$(sbatch --parsable --dependency=afterok:"$jobs" --output="$scratch/log/%x-%j.out" \
  scripts/slurm/merge.sbatch "$scratch/merged" "$shards" --no-timing)
say "submitted array $jobs (3 shards) and merge job $merge"

deadline=$(($(date +%s) + ${NEPSO_SLURM_TIMEOUT:-900}))
job_field() { # job_field JOB FIELD: one field of `scontrol show job` (empty if none)
  { scontrol -o show job "$1" 2>/dev/null || true; } | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n 1
}
count_cbor() { # the .cbor files in folder $1 (0 while it does not exist)
  if [ -d "$1" ]; then find "$1" -name '*.cbor' | wc -l; else echo 0; fi
}
victim="${jobs}_1"
# Wait until task 1 runs and has written a checkpoint, then SIGKILL its
# processes (the srun step: nepso and its sandbox children).
while :; do
  [ "$(date +%s)" -lt "$deadline" ] || { say "timed out waiting for $victim to checkpoint"; exit 1; }
  st=$(job_field "$victim" JobState)
  n_ckpt=$(count_cbor "$shards-1/checkpoints")
  [ "$st" = RUNNING ] && [ "$n_ckpt" -gt 0 ] && break
  if [ -n "$st" ] && [ "$st" != RUNNING ] && [ "$st" != PENDING ]; then
    say "$victim is $st before it could be killed"
    exit 1
  fi
  sleep 0.2
done
n_rec=$(count_cbor "$shards-1/runs")
pids=$(scontrol listpids "$(job_field "$victim" JobId)" | awk '$3 == "0" { print $1 }')
[ -n "$pids" ] || { say "no processes of $victim's step 0"; exit 1; }
# A sandbox child may have ended since the listing: not an error here; the
# state check below says whether the kill landed.
kill -KILL $pids 2>/dev/null || true
say "SIGKILL to $victim (pids $(echo $pids)) with $n_ckpt checkpoint(s) and $n_rec finished job(s) on disk"
for _ in $(seq 1 100); do
  st=$(job_field "$victim" JobState)
  [ "$st" != RUNNING ] && [ "$st" != COMPLETING ] && break
  sleep 0.2
done
say "$victim is $st (exit $(job_field "$victim" ExitCode)) after the kill"
[ "$st" != COMPLETED ] || { say "$victim finished before the SIGKILL landed: nothing to recover"; exit 1; }
# docs/running.md: requeue it, start it now, re-arm the merge's dependency.
scontrol requeue "$victim"
scontrol update JobId="$victim" StartTime=now
scontrol update JobId="$merge" Dependency=afterok:"$(seq -s: -f "${jobs}_%g" 0 2)"

while :; do
  [ "$(date +%s)" -lt "$deadline" ] || { say "timed out waiting for merge job $merge"; exit 1; }
  st=$(job_field "$merge" JobState)
  case "$st" in
    COMPLETED) break ;;
    PENDING | RUNNING | COMPLETING | CONFIGURING) sleep 1 ;;
    *) say "merge job $merge is $st ($(job_field "$merge" Reason))"; exit 1 ;;
  esac
done
for t in 0 1 2; do
  say "task ${jobs}_$t: $(job_field "${jobs}_$t" JobState), restarts $(job_field "${jobs}_$t" Restarts)"
done
say "merge job $merge: COMPLETED"
[ "$(job_field "$victim" Restarts)" -ge 1 ] || { say "$victim was not requeued"; exit 1; }
t_slurm=$(date +%s)

# --- 4. the same search on one machine, byte for byte -----------------------
nepso run "$scenario" --out "$scratch/whole" --no-timing --quiet >/dev/null
mapfile -t csvs < <(cd "$scratch/whole" && find . -name '*.csv' -not -path './runs/*' \
  -not -path './checkpoints/*' | sort)
mapfile -t merged_csvs < <(cd "$scratch/merged" && find . -name '*.csv' -not -path './runs/*' \
  -not -path './checkpoints/*' | sort)
[ "${csvs[*]}" = "${merged_csvs[*]}" ] ||
  { say "different CSV files: whole: ${csvs[*]}; merged: ${merged_csvs[*]}"; exit 1; }
[ ${#csvs[@]} -ge 3 ] || { say "too few CSVs: ${csvs[*]}"; exit 1; }
for f in "${csvs[@]}"; do
  cmp "$scratch/whole/$f" "$scratch/merged/$f"
done
t_end=$(date +%s)
say "all ${#csvs[@]} CSVs byte-identical to the single-machine --no-timing run: ${csvs[*]}"
say "wall time: $((t_end - t_start)) s in all, $((t_slurm - t_start)) s until the merge job ended"
echo "slurm-smoke: 1 passed, 0 failed"
