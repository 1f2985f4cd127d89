#!/usr/bin/env bash
# tests/integration/merge_shards_test.sh [ECAIF_BINARY]
#
# Issue 7 without a scheduler: for a symbolic batch (bench --backend symbolic --seeds 5), a tiny
# MuJoCo batch (bench --seeds 1) and an `ecaif run` (two cases, both agents, 4 seeds, symbolic),
# runs the batch in one process, then for N = 1, 2 and 3 (MuJoCo: N = 3) runs its N shards
# (`ecaif bench|run ... --shard K/N --out shard-K`) as concurrent background processes, merges
# them with `ecaif merge`, and compares the merged folder with the one-process folder byte for
# byte apart from the wall-clock columns (tests/integration/compare_runs.sh). Also checks that
# merge refuses (exit 2) a missing shard, a duplicate shard and shards of different batches,
# and that bench refuses --shard 0/3 and 4/3. Exit 0 when all hold, 1 otherwise.
#
# Environment: ECAIF_BIN (the binary when no argument is given; default build/bin/ecaif),
# MERGE_TEST_BATCHES (default "symbolic mujoco run"), MERGE_TEST_SHARDS (default "1 2 3"),
# MERGE_TEST_MUJOCO_SHARDS (the N for the MuJoCo batch, default "3"),
# MERGE_TEST_STUB=1 (use tests/integration/stub-ecaif: the script's own machinery only),
# MERGE_TEST_KEEP=1 (keep the temporary folder). Needs gawk (compare_runs.sh).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
here="$root/tests/integration"
bin="${1:-${ECAIF_BIN:-$root/build/bin/ecaif}}"
batches="${MERGE_TEST_BATCHES:-symbolic mujoco run}"
[ "${MERGE_TEST_STUB:-0}" != 1 ] || bin="$here/stub-ecaif"
shard_counts="${MERGE_TEST_SHARDS:-1 2 3}"
# MuJoCo episodes cost ~100x symbolic ones: N = 3 there keeps the default test to seconds
mujoco_shard_counts="${MERGE_TEST_MUJOCO_SHARDS:-3}"

say() { echo "merge_shards_test: $*"; }
command -v gawk >/dev/null || { echo "merge_shards_test: SKIPPED: needs gawk" >&2; exit 77; }
[ -x "$bin" ] || { echo "merge_shards_test: no ecaif binary at $bin" >&2; exit 2; }
bin="$(realpath "$bin")"
"$bin" bench --help 2>/dev/null | grep -q -- --shard ||
  { echo "merge_shards_test: $bin has no 'bench --shard' (issue 7's CLI)" >&2; exit 2; }

tmp="$(mktemp -d /tmp/ecaif-merge.XXXXXX)"
jobs_started=()
cleanup() {
  local code=$? pid
  trap - EXIT
  for pid in "${jobs_started[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  if [ "${MERGE_TEST_KEEP:-0}" = 1 ]; then say "kept $tmp"; else rm -rf "$tmp"; fi
  exit "$code"
}
trap cleanup EXIT
cd "$root" # the default scenario resolves from here

failures=0
fail() { echo "merge_shards_test: FAIL: $*" >&2; failures=$((failures + 1)); }
now() { date +%s.%N; }
seconds() { gawk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

# ecaif LOG ARGS...: ecaif ARGS with its output in LOG; exit 0 or 1 (failed episodes) is a run
ecaif() {
  local log="$1"
  shift
  local code=0
  "$bin" "$@" >"$log" 2>&1 || code=$?
  [ "$code" -le 1 ] || { echo "  ecaif $* exited $code:" >&2; tail -n 5 "$log" >&2; }
  return $((code > 1 ? code : 0))
}

# expect_refusal WHAT COMMAND...: the command must exit 2 with one line on stderr
expect_refusal() {
  local what="$1" code=0
  shift
  "$@" >"$tmp/refusal.out" 2>"$tmp/refusal.err" || code=$?
  if [ "$code" -ne 2 ]; then
    fail "$what: exit code $code, expected 2"
  elif [ "$(wc -l <"$tmp/refusal.err")" -ne 1 ]; then
    fail "$what: expected one line on stderr, got: $(head -c 300 "$tmp/refusal.err")"
  else
    say "refused as expected: $what: $(cat "$tmp/refusal.err")"
  fi
}

mkdir -p "$tmp/log"
for batch in $batches; do
  case "$batch" in
    symbolic) args=(bench --backend symbolic --seeds 5) ;;
    mujoco) args=(bench --seeds 1) ;;
    run) args=(run scenarios/data/paper.yaml --case S1b S2c --agent both --backend symbolic --seeds 4) ;;
    *) echo "merge_shards_test: unknown batch '$batch' (symbolic, mujoco, run)" >&2; exit 2 ;;
  esac
  [ "${MERGE_TEST_STUB:-0}" != 1 ] || args=(bench --seeds 5)
  start="$(now)"
  ecaif "$tmp/log/$batch-one.out" "${args[@]}" --out "$tmp/$batch/one" || { fail "$batch: the one-process run"; continue; }
  say "$batch: one process: ecaif ${args[*]} in $(seconds "$start" "$(now)") s"
  counts="$shard_counts"
  [ "$batch" != mujoco ] || counts="$mujoco_shard_counts"
  for n in $counts; do
    run="$tmp/$batch/n$n"
    start="$(now)"
    pids=()
    for ((k = 1; k <= n; k++)); do
      ecaif "$tmp/log/$batch-$n-$k.out" "${args[@]}" --threads 1 --shard "$k/$n" --out "$run/shard-$k" &
      pids+=($!)
      jobs_started+=($!)
    done
    ok=1
    for pid in "${pids[@]}"; do wait "$pid" || ok=0; done
    [ "$ok" = 1 ] || { fail "$batch N=$n: a shard failed"; continue; }
    shard_dirs=()
    for ((k = 1; k <= n; k++)); do shard_dirs+=("$run/shard-$k"); done
    if ! "$bin" merge "$run/merged" "${shard_dirs[@]}" >"$tmp/log/$batch-$n-merge.out" 2>&1; then
      fail "$batch N=$n: ecaif merge: $(tail -n 3 "$tmp/log/$batch-$n-merge.out")"
      continue
    fi
    elapsed="$(seconds "$start" "$(now)")"
    if "$here/compare_runs.sh" "$tmp/$batch/one" "$run/merged" >"$tmp/log/$batch-$n-compare.out" 2>&1; then
      say "$batch N=$n: merged == one process ($elapsed s for $n shard processes + merge)"
    else
      cat "$tmp/log/$batch-$n-compare.out" >&2
      fail "$batch N=$n: merged != one process"
    fi
  done
done

# what merge and bench must refuse, on the shards above
first="${batches%% *}"
if [ "${MERGE_TEST_STUB:-0}" != 1 ] && [ -d "$tmp/$first/n2/shard-2" ] && [ -d "$tmp/$first/n3/shard-3" ]; then
  expect_refusal "merge with a missing shard (1 of 2)" "$bin" merge "$tmp/r1" "$tmp/$first/n2/shard-1"
  expect_refusal "merge with a duplicate shard" "$bin" merge "$tmp/r2" "$tmp/$first/n2/shard-1" "$tmp/$first/n2/shard-1" "$tmp/$first/n2/shard-2"
  expect_refusal "merge of shards of different N" "$bin" merge "$tmp/r3" "$tmp/$first/n2/shard-1" "$tmp/$first/n3/shard-2" "$tmp/$first/n3/shard-3"
fi
if [ "${MERGE_TEST_STUB:-0}" != 1 ] && [ -d "$tmp/symbolic/n3" ] && [ -d "$tmp/mujoco/n3" ]; then
  expect_refusal "merge of shards of different batches" "$bin" merge "$tmp/r4" "$tmp/symbolic/n3/shard-1" "$tmp/mujoco/n3/shard-2" "$tmp/mujoco/n3/shard-3"
fi
if [ "${MERGE_TEST_STUB:-0}" != 1 ]; then
  expect_refusal "bench --shard 0/3" "$bin" bench --backend symbolic --seeds 1 --shard 0/3 --out "$tmp/bad0"
  expect_refusal "bench --shard 4/3" "$bin" bench --backend symbolic --seeds 1 --shard 4/3 --out "$tmp/bad4"
fi

[ "$failures" -eq 0 ] || { say "$failures failure(s)"; exit 1; }
say "all merged runs equal the one-process runs"
