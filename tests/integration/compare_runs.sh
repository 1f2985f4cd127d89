#!/usr/bin/env bash
# compare_runs.sh EXPECTED_DIR ACTUAL_DIR
#
# Compares two ecaif run folders the way issue 7 defines "the same result": every CSV file
# (episodes, decisions, placements, summary, and any other *.csv) must exist in both and be
# equal byte for byte once the wall-clock columns are blanked, found by header name:
#   episodes.csv wall_time_s, decisions.csv latency_us, summary.csv median_decision_us
# (ECAIF_WALL_CLOCK_COLUMNS, space separated, overrides the list). scenario.yaml must be equal
# too (every scenario folder's, for a suite folder of `ecaif bench`), and every figures/ folder
# must hold the same file names. manifest.json is not compared (times,
# arguments, shard). Exits 0 when equal, 1 with a diff excerpt on stderr otherwise, 2 on bad use.
#
# The CSV files quote fields that contain commas ("Move(UR5e,P7)"), so fields are split with
# gawk's FPAT (a quoted field may contain commas and doubled quotes); needs gawk.
set -euo pipefail

if [ $# -ne 2 ] || [ ! -d "$1" ] || [ ! -d "$2" ]; then
  echo "usage: compare_runs.sh EXPECTED_DIR ACTUAL_DIR (two run folders)" >&2
  exit 2
fi
command -v gawk >/dev/null || { echo "compare_runs.sh: needs gawk (apt-get install gawk)" >&2; exit 2; }

expected="$1"
actual="$2"
columns="${ECAIF_WALL_CLOCK_COLUMNS:-wall_time_s latency_us median_decision_us}"
scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT

# blank FILE: the CSV with the wall-clock columns emptied (header kept), on stdout
blank() {
  gawk -v columns="$columns" -v FPAT='([^,]*)|("([^"]|"")*")' -v OFS=',' '
    BEGIN { n = split(columns, names, " "); for (i = 1; i <= n; i++) wanted[names[i]] = 1 }
    NR == 1 { for (i = 1; i <= NF; i++) if ($i in wanted) drop[i] = 1; print; next }
    { for (i in drop) if (i <= NF) $i = ""
      print }' "$1"
}

status=0
fail() { echo "compare_runs: $*" >&2; status=1; }

list_csv() { (cd "$1" && find . -name '*.csv' -type f | LC_ALL=C sort); }
if ! diff <(list_csv "$expected") <(list_csv "$actual") >"$scratch/list.diff"; then
  fail "the CSV files differ between $expected and $actual:"
  sed 's/^/  /' "$scratch/list.diff" | head -20 >&2
fi
[ -n "$(list_csv "$expected")" ] || fail "no CSV files in $expected"

compared=0
while IFS= read -r f; do
  [ -f "$actual/$f" ] || continue
  blank "$expected/$f" >"$scratch/expected.csv"
  blank "$actual/$f" >"$scratch/actual.csv"
  if cmp -s "$scratch/expected.csv" "$scratch/actual.csv"; then
    compared=$((compared + 1))
  else
    fail "${f#./} differs (wall-clock columns blanked; < $expected, > $actual):"
    diff "$scratch/expected.csv" "$scratch/actual.csv" | head -20 | sed 's/^/  /' >&2 || true
  fi
done < <(list_csv "$expected")

# scenario.yaml: the run folder's, or every scenario folder's of a suite folder
list_scenarios() { (cd "$1" && find . -name scenario.yaml -type f | LC_ALL=C sort); }
if ! diff <(list_scenarios "$expected") <(list_scenarios "$actual") >"$scratch/scenarios.diff"; then
  fail "the scenario.yaml files differ between $expected and $actual:"
  sed 's/^/  /' "$scratch/scenarios.diff" | head -20 >&2
fi
while IFS= read -r f; do
  [ -f "$actual/$f" ] || continue
  if ! cmp -s "$expected/$f" "$actual/$f"; then
    fail "${f#./} differs:"
    diff "$expected/$f" "$actual/$f" 2>&1 | head -20 | sed 's/^/  /' >&2 || true
  fi
done < <(list_scenarios "$expected")

# the figures/ folders (a suite folder has one per scenario folder too): the same file names
list_figures() { (cd "$1" && find . -path '*/figures/*' -type f | LC_ALL=C sort); }
if ! diff <(list_figures "$expected") <(list_figures "$actual") >"$scratch/figures.diff"; then
  fail "figures/ holds different files:"
  sed 's/^/  /' "$scratch/figures.diff" | head -20 >&2
fi

if [ "$status" -eq 0 ]; then
  # episodes: the rows of every episodes.csv (one per scenario folder of a suite)
  rows=0
  while IFS= read -r f; do
    rows=$((rows + $(gawk 'END { print NR }' "$expected/$f") - 1))
  done < <(cd "$expected" && find . -name episodes.csv -type f)
  echo "compare_runs: equal: $compared CSV files ($rows episodes), $(list_scenarios "$expected" | wc -l) scenario.yaml, $(list_figures "$expected" | wc -l) figures"
fi
exit "$status"
