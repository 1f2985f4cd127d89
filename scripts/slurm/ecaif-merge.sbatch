#!/usr/bin/env bash
# The merge after an ecaif job array (docs/cluster.md): joins $ECAIF_RUN/shard-* into
# $ECAIF_RUN/merged with
#   $ECAIF_BIN merge $ECAIF_RUN/merged $ECAIF_RUN/shard-1 ... $ECAIF_RUN/shard-N
# Submit it after the array, e.g. (scripts/slurm/submit does this):
#   ECAIF_BIN=/abs/path/ecaif ECAIF_RUN=/cluster/runs/sweep1 ECAIF_SHARDS=N \
#     sbatch --dependency=afterok:<array job id> scripts/slurm/ecaif-merge.sbatch
# Inputs (environment):
#   ECAIF_RUN     the run folder holding shard-1 ... shard-N (required)
#   ECAIF_BIN     the ecaif binary, an absolute path valid on the nodes (default: ecaif on PATH)
#   ECAIF_SHARDS  N: merge exactly shard-1 ... shard-N, so that a missing shard is an error
#                 (default: every shard-* folder, in numeric order)
#   ECAIF_EXPECT  optional bands file (e.g. bench/expected.yaml): then also
#                 `ecaif check merged --expect FILE`, whose failure fails the job
# The merged folder is written beside the shards as .merged-<job id> and renamed to
# $ECAIF_RUN/merged when complete, replacing an older merge; the shards are kept.
#SBATCH --job-name=ecaif-merge
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=ecaif-merge-%j.out
set -euo pipefail

die() { echo "ecaif-merge: $*" >&2; exit 2; }

[ -n "${ECAIF_RUN:-}" ] || die "ECAIF_RUN (the run folder) is not set"
bin="${ECAIF_BIN:-ecaif}"
command -v "$bin" >/dev/null || die "ecaif binary '$bin' not found (set ECAIF_BIN)"

shards=()
if [ -n "${ECAIF_SHARDS:-}" ]; then
  [[ "$ECAIF_SHARDS" =~ ^[1-9][0-9]*$ ]] || die "ECAIF_SHARDS='$ECAIF_SHARDS' is not a positive integer"
  for ((k = 1; k <= ECAIF_SHARDS; k++)); do shards+=("$ECAIF_RUN/shard-$k"); done
else
  while IFS= read -r dir; do shards+=("$dir"); done < <(
    find "$ECAIF_RUN" -mindepth 1 -maxdepth 1 -type d -name 'shard-*' | sort -V)
fi
[ ${#shards[@]} -gt 0 ] || die "no shard-* folders in $ECAIF_RUN"

tmp="$ECAIF_RUN/.merged-${SLURM_JOB_ID:-$$}"
final="$ECAIF_RUN/merged"
rm -rf "$tmp"
echo "ecaif-merge: $bin merge $final ${shards[*]}"
"$bin" merge "$tmp" "${shards[@]}"
rm -rf "$final"
mv "$tmp" "$final"
echo "ecaif-merge: wrote $final"
if [ -f "$final/summary.csv" ]; then cat "$final/summary.csv"; fi

if [ -n "${ECAIF_EXPECT:-}" ]; then
  "$bin" check "$final" --expect "$ECAIF_EXPECT"
fi
