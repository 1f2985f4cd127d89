#!/usr/bin/env bash
# One shard of an ecaif batch per Slurm array task (docs/cluster.md).
#
#   ECAIF_BIN=/abs/path/ecaif ECAIF_RUN=/cluster/runs/sweep1 \
#     sbatch --array=1-N scripts/slurm/ecaif-shard.sbatch [ecaif bench args...]
#
# Usually submitted by scripts/slurm/submit, which also queues the merge job. Each array task
# runs
#   $ECAIF_BIN bench [args...] --threads <cpus of the task> --shard K/N --out $ECAIF_RUN/shard-K
# Inputs (environment; sbatch exports the submitting shell's environment by default):
#   ECAIF_RUN     run folder on a file system every node sees (required); shard K writes
#                 $ECAIF_RUN/shard-K
#   ECAIF_BIN     the ecaif binary, an absolute path valid on the nodes (default: ecaif on PATH)
#   ECAIF_COMMAND bench (the default) or run: then the arguments start with the SCENARIO file,
#                 as for `ecaif run SCENARIO [options] --shard K/N --out DIR`
#   ECAIF_SHARDS  N, the total number of shards (default: SLURM_ARRAY_TASK_COUNT). Set it when
#                 the array holds only some of the shards (a resubmission with --array=2,5):
#                 the task count is then not N. scripts/slurm/submit always sets it.
#   ECAIF_FORCE=1 delete the shard's folder and run it afresh (default: a complete folder is
#                 skipped and an interrupted one is completed with `ecaif bench --resume`, so
#                 resubmitting the array only does the work that is missing)
#   ECAIF_STRICT=1 fail the task when episodes failed (ecaif exit code 1). By default such a
#                 shard still counts as done: its failed=1 rows are results, exactly what one
#                 process would have written, and the merge reports them.
# K is SLURM_ARRAY_TASK_ID (1-based). A shard folder is complete when `ecaif status` says so
# (its manifest.json, or a suite folder's suite.json, records "complete" last); "running" means
# the task was killed. Run
# the job from the directory that relative paths in the bench arguments (e.g. --scenario)
# refer to; sbatch keeps the submission directory.
#SBATCH --job-name=ecaif-shard
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=2
#SBATCH --output=ecaif-shard-%A_%a.out
set -euo pipefail

die() { echo "ecaif-shard: $*" >&2; exit 2; }

[ -n "${SLURM_ARRAY_TASK_ID:-}" ] || die "not an array task (submit with sbatch --array=1-N)"
[ -n "${ECAIF_RUN:-}" ] || die "ECAIF_RUN (the run folder) is not set"
bin="${ECAIF_BIN:-ecaif}"
command -v "$bin" >/dev/null || die "ecaif binary '$bin' not found (set ECAIF_BIN)"
"$bin" status --help >/dev/null 2>&1 || die "$bin has no 'status' subcommand; build a newer ecaif"

cmd="${ECAIF_COMMAND:-bench}"
case "$cmd" in bench | run) ;; *) die "ECAIF_COMMAND='$cmd': expected bench or run" ;; esac
k="$SLURM_ARRAY_TASK_ID"
n="${ECAIF_SHARDS:-${SLURM_ARRAY_TASK_COUNT:-}}"
[[ "$n" =~ ^[1-9][0-9]*$ ]] || die "shard count N='$n' is not a positive integer (set ECAIF_SHARDS)"
{ [ "$k" -ge 1 ] && [ "$k" -le "$n" ]; } || die "array task $k is outside 1..$n (use --array=1-N)"

out="$ECAIF_RUN/shard-$k"
# ecaif records "running" in the folder (manifest.json; a suite folder of `ecaif bench`:
# suite.json) before the first episode and "complete" last; `ecaif status` prints it (nothing
# when there is no folder yet)
status_of() { "$bin" status "$1" 2>/dev/null || true; }
status="$(status_of "$out")"
if [ "${ECAIF_FORCE:-0}" = 1 ] && [ -e "$out" ]; then
  echo "ecaif-shard: ECAIF_FORCE=1: removing $out (status '${status:-none}')"
  rm -rf "$out"
  status=""
fi
if [ "$status" = complete ]; then
  echo "ecaif-shard: $out is complete; skipped (ECAIF_FORCE=1 reruns it)"
  exit 0
fi
mkdir -p "$ECAIF_RUN"

# one worker per CPU Slurm gave the task, unless the arguments choose (same results either way)
threads=()
case " $* " in
  *" --threads "* | *" --threads="*) ;;
  *) threads=(--threads "${SLURM_CPUS_PER_TASK:-1}") ;;
esac

if [ -n "$status" ]; then
  # an earlier task was killed (preempted, timed out, node failure): keep its episodes
  command=("$bin" "$cmd" --resume "$out" --threads "${SLURM_CPUS_PER_TASK:-1}")
else
  command=("$bin" "$cmd" "$@" "${threads[@]}" --shard "$k/$n" --out "$out")
fi
echo "ecaif-shard: shard $k/$n on $(hostname) in job ${SLURM_ARRAY_JOB_ID:-?}_$k: ${command[*]}"
start=$(date +%s.%N)
code=0
"${command[@]}" || code=$?
end=$(date +%s.%N)
echo "ecaif-shard: shard $k/$n exit code $code after $(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.1f", b - a }') s"

if [ "$code" -eq 1 ] && [ "$(status_of "$out")" = complete ] && [ "${ECAIF_STRICT:-0}" != 1 ]; then
  echo "ecaif-shard: warning: some episodes failed (failed=1 rows in $out/episodes.csv); the shard counts as done" >&2
  exit 0
fi
exit "$code"
