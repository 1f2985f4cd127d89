#!/usr/bin/env bash
# tests/integration/slurm_test.sh [ECAIF_BINARY]
#
# Issue 7's Slurm test: starts a real single-node Slurm (Debian's slurm-wlm) with munge in a
# temporary folder, submits small ecaif batches through scripts/slurm/submit as a job array of
# N shards plus the dependent merge, waits, and compares the merged folder byte for byte
# (wall-clock columns aside, tests/integration/compare_runs.sh) with the same batch run in one
# process. Prints the wall time of both. Exit 0 when every batch is equal, 1 otherwise (with a
# diff excerpt), 77 (ctest: skipped) when not root or Slurm/munge/gawk are not installed
# (scripts/test-slurm installs them).
#
# The daemons (munged, slurmctld, slurmd) run as root in the foreground of background jobs, with
# every file (slurm.conf, munge key and socket, state, spool, pid files, logs) inside the
# temporary folder and the ports on 127.0.0.1 picked free; /etc/slurm and /etc/munge are neither
# read nor written. An EXIT trap cancels the jobs and stops every daemon and job process it
# started, also on failure or Ctrl-C.
#
# Environment:
#   ECAIF_BIN             the ecaif binary when no argument is given (default build/bin/ecaif)
#   SLURM_TEST_SHARDS     N (default 3)
#   SLURM_TEST_BATCHES    which batches, space separated (default "symbolic mujoco resume run"):
#                         symbolic: --backend symbolic --seeds 5; mujoco: MuJoCo --seeds 2;
#                         resume: MuJoCo --seeds 4 with shard 2's task cancelled mid-run (the
#                         merge must be cancelled), then the same submit again, which must run
#                         shard 2 alone with `ecaif bench --resume`, and merge; run:
#                         ECAIF_COMMAND=run, `ecaif run paper.yaml --case S1b S2c --agent both
#                         --backend symbolic --seeds 4`
#   SLURM_TEST_TIMEOUT    seconds to wait for one batch's jobs (default 900)
#   SLURM_TEST_KEEP=1     keep the temporary folder (its path is printed)
#   SLURM_TEST_STUB=1     use tests/integration/stub-ecaif instead of ecaif (batch "stub"): tests
#                         the Slurm daemons, the job array and the dependent merge alone
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
here="$root/tests/integration"
bin="${1:-${ECAIF_BIN:-$root/build/bin/ecaif}}"
batches="${SLURM_TEST_BATCHES:-symbolic mujoco resume run}"
if [ "${SLURM_TEST_STUB:-0}" = 1 ]; then
  bin="$here/stub-ecaif"
  batches="${SLURM_TEST_BATCHES:-stub}"
fi
shards="${SLURM_TEST_SHARDS:-3}"
timeout="${SLURM_TEST_TIMEOUT:-900}"

say() { echo "slurm_test: $*"; }
skip() { echo "slurm_test: SKIPPED: $*" >&2; exit 77; }

[ "$(id -u)" -eq 0 ] || skip "needs root (slurmd runs the jobs as root here)"
for tool in munged munge unmunge slurmctld slurmd sbatch squeue sinfo scontrol scancel gawk ss; do
  command -v "$tool" >/dev/null || skip "$tool not installed (scripts/test-slurm installs slurm-wlm, munge, gawk)"
done
[ -x "$bin" ] || { echo "slurm_test: no ecaif binary at $bin (argument or ECAIF_BIN)" >&2; exit 2; }
bin="$(realpath "$bin")"
if ! "$bin" bench --help 2>/dev/null | grep -q -- --shard; then
  echo "slurm_test: $bin has no 'bench --shard' (issue 7's CLI); build a newer ecaif" >&2
  exit 2
fi

tmp="$(mktemp -d /tmp/ecaif-slurm.XXXXXX)"
chmod 755 "$tmp" # munged wants every directory above its socket searchable by all
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool" "$tmp/log" "$tmp/runs"
chmod 755 "$tmp/munge"
export SLURM_CONF="$tmp/slurm.conf"
# every job process carries this tag in its environment, so that cleanup finds it
tag="ECAIF_SLURM_TEST_TAG=$tmp"
pids=()

cleanup() {
  local code=$? pid p waited
  trap - EXIT INT TERM
  if [ -f "$SLURM_CONF" ] && [ ${#pids[@]} -gt 0 ]; then
    # the jobs first, then the daemons, politely and then by force
    scancel --quiet --user=root 2>/dev/null || true
    for ((waited = 0; waited < 20; waited++)); do
      [ -z "$(squeue -h -o %A 2>/dev/null)" ] && break
      sleep 0.5
    done
    timeout 10 scontrol shutdown >/dev/null 2>&1 || true
  fi
  for pid in "${pids[@]}"; do
    for ((waited = 0; waited < 20; waited++)); do
      kill -0 "$pid" 2>/dev/null || break
      [ "$waited" -eq 4 ] && kill -TERM "$pid" 2>/dev/null
      sleep 0.5
    done
    kill -KILL "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  # what outlived them: job steps (slurmstepd holds sockets in our spool) and job processes
  for p in $(pgrep -x slurmstepd || true); do
    if [ -n "$(find "/proc/$p/fd" -lname "$tmp/*" 2>/dev/null | head -n 1)" ]; then kill -KILL "$p" 2>/dev/null || true; fi
  done
  for p in /proc/[0-9]*; do
    p="${p#/proc/}"
    if [ "$p" = "$$" ] || [ "$p" = "$BASHPID" ]; then continue; fi
    if { tr "\0" "\n" <"/proc/$p/environ"; } 2>/dev/null | grep -qxF "$tag"; then kill -KILL "$p" 2>/dev/null || true; fi
  done
  local left
  left="$(pgrep -af "slurmctld|slurmd|slurmstepd|munged" | grep -F -- "$tmp" || true)"
  if [ -n "$left" ]; then
    echo "slurm_test: processes left behind:" >&2
    echo "$left" >&2
    [ "$code" -ne 0 ] || code=1
  fi
  if [ "$code" -ne 0 ] && [ "$code" -ne 77 ] && [ -d "$tmp/log" ]; then
    for f in "$tmp"/log/*.log; do
      [ -f "$f" ] || continue
      echo "--- last lines of $f" >&2
      grep -v -e pmix -e "MPI: Cannot" "$f" | tail -n 15 >&2
    done
  fi
  if [ "${SLURM_TEST_KEEP:-0}" = 1 ]; then say "kept $tmp"; else rm -rf "$tmp"; fi
  exit "$code"
}
trap cleanup EXIT
trap 'exit 130' INT
trap 'exit 143' TERM

# two free TCP ports on loopback
used_ports="$(ss -Htan | gawk '{ n = split($4, a, ":"); print a[n] }' | sort -u)"
free_port() {
  local p
  while :; do
    p=$((20000 + RANDOM % 40000))
    grep -qx "$p" <<<"$used_ports" || { used_ports+=$'\n'"$p"; echo "$p"; return; }
  done
}
ctld_port="$(free_port)"
slurmd_port="$(free_port)"

# munge: a fresh key, the daemon's socket, pid, log and seed in the temporary folder
socket="$tmp/munge/munge.socket"
dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$tmp/munge/munge.key"
munged -F --socket="$socket" --key-file="$tmp/munge/munge.key" --pid-file="$tmp/munge/munged.pid" \
  --log-file="$tmp/log/munged.log" --seed-file="$tmp/munge/munged.seed" >"$tmp/log/munged.out" 2>&1 &
pids+=($!)
for ((i = 0; ; i++)); do
  if [ -S "$socket" ] && munge -n -S "$socket" 2>/dev/null | unmunge -S "$socket" >/dev/null 2>&1; then break; fi
  [ "$i" -lt 100 ] || { echo "slurm_test: munged did not come up" >&2; cat "$tmp/log/munged.out" >&2; exit 1; }
  sleep 0.1
done

# slurm.conf: this machine as one node, as slurmd -C sees it
node="$(slurmd -C | head -n 1 | gawk '{ for (i = 2; i <= NF; i++) if ($i !~ /^(UpTime)=/) printf " %s", $i }')"
cat >"$SLURM_CONF" <<EOF
ClusterName=ecaiftest
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/log/slurmctld.log
SlurmdLogFile=$tmp/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
MailProg=/bin/true
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1,bf_interval=1
ReturnToService=2
DependencyParameters=kill_invalid_depend
MinJobAge=3600
NodeName=localhost NodeAddr=127.0.0.1$node State=UNKNOWN
PartitionName=ecaif Nodes=localhost Default=YES MaxTime=INFINITE State=UP
EOF

slurmctld -D -f "$SLURM_CONF" >"$tmp/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N localhost >"$tmp/log/slurmd.out" 2>&1 &
pids+=($!)
for ((i = 0; ; i++)); do
  state="$(sinfo -h -N -o %T 2>/dev/null | head -n 1 || true)"
  [ "$state" = idle ] && break
  [ "$i" -lt 300 ] || { echo "slurm_test: the node did not become idle (state '$state')" >&2; exit 1; }
  sleep 0.2
done
say "Slurm $(sinfo -V | cut -d' ' -f2) up in $tmp: node localhost$node, ports $ctld_port/$slurmd_port"

now() { date +%s.%N; }
seconds() { gawk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
job_state() { scontrol show job "$1" -o 2>/dev/null | grep -o 'JobState=[A-Z_]*' | sort -u | cut -d= -f2 | tr '\n' ' '; }
# the status of a run or suite folder (`ecaif status`; empty when it has no record yet)
folder_status() { "$bin" status "$1" 2>/dev/null || true; }
# partial_episodes FOLDER: the episodes written so far to the episodes.csv.partial files of a
# run folder or of the scenario folders of a suite folder (0 when there is none)
partial_episodes() {
  local f total=0 lines
  for f in "$1"/episodes.csv.partial "$1"/*/episodes.csv.partial; do
    [ -f "$f" ] || continue
    lines="$(wc -l <"$f")"
    [ "$lines" -le 1 ] || total=$((total + lines - 1))
  done
  echo "$total"
}

# submit RUN ARGS...: scripts/slurm/submit $shards RUN ARGS from the repository root; sets
# $array and $merge to the job ids and $submitted to what it printed
submit() {
  local run="$1" line
  shift
  submitted="$(cd "$root" && env "$tag" ECAIF_BIN="$bin" ECAIF_CPUS=1 ECAIF_COMMAND="$command_name" "$root/scripts/slurm/submit" "$shards" "$run" "$@")" ||
    { echo "slurm_test: scripts/slurm/submit failed" >&2; return 1; }
  while IFS= read -r line; do echo "  $line"; done <<<"$submitted"
  array="$(gawk '$1 == "array" { print $2 }' <<<"$submitted")"
  merge="$(gawk '$1 == "merge" { print $2 }' <<<"$submitted")"
  [ -n "$merge" ] || { echo "slurm_test: no merge job id in the output of submit" >&2; return 1; }
}

# wait_for JOB WANT NAME: waits until JOB's state is WANT (COMPLETED, CANCELLED); returns 1,
# with the jobs' states and logs, when it ends otherwise or $timeout passes
wait_for() {
  local job="$1" want="$2" name="$3" state waited_from
  waited_from="$(now)"
  while :; do
    state="$(job_state "$job")"
    [ "$state" = "$want " ] && return 0
    case "$state" in
      *COMPLETED* | *FAILED* | *CANCELLED* | *TIMEOUT* | *NODE_FAIL* | *OUT_OF_MEMORY* | *BOOT_FAIL* | *DEADLINE* | *PREEMPTED*)
        echo "slurm_test: $name: job $job ended $state (expected $want); array $array: $(job_state "$array")" >&2
        tail -n 20 "$tmp"/runs/"$name"/logs/*.out >&2 || true
        return 1 ;;
    esac
    if [ "$(seconds "$waited_from" "$(now)" | cut -d. -f1)" -ge "$timeout" ]; then
      echo "slurm_test: $name: timed out after $timeout s (job $job: $state, array $array: $(job_state "$array"))" >&2
      return 1
    fi
    sleep 0.2
  done
}

# one_process_and_compare NAME SLURM_SECONDS ARGS...: the batch in one process, then compare
one_process_and_compare() {
  local name="$1" slurm_time="$2" start end code=0
  shift 2
  local run="$tmp/runs/$name" one="$tmp/runs/$name-one"
  say "$name: the same batch in one process: ecaif $command_name $* --threads $(nproc)"
  start="$(now)"
  (cd "$root" && "$bin" "$command_name" "$@" --threads "$(nproc)" --out "$one" >"$tmp/log/$name-one.out" 2>&1) || code=$?
  end="$(now)"
  if [ "$code" -gt 1 ]; then
    echo "slurm_test: $name: the one-process run failed (exit $code):" >&2
    tail -n 5 "$tmp/log/$name-one.out" >&2
    return 1
  fi
  say "$name: wall time: Slurm, $shards shards + merge: $slurm_time s (submit to merged); one process: $(seconds "$start" "$end") s"
  grep -h 'exit code' "$run"/logs/shard-*.out | sed 's/^ecaif-shard: /    /'
  if "$here/compare_runs.sh" "$one" "$run/merged"; then
    say "$name: PASS: merged shards == one process"
  else
    say "$name: FAIL: merged shards != one process"
    return 1
  fi
}

# run_batch NAME ARGS...: under Slurm as $shards shards, then in one process; compare
run_batch() {
  local name="$1" start
  shift
  say "$name: ecaif $command_name $* as $shards shards under Slurm"
  start="$(now)"
  submit "$tmp/runs/$name" "$@" || return 1
  wait_for "$merge" COMPLETED "$name" || return 1
  one_process_and_compare "$name" "$(seconds "$start" "$(now)")" "$@" || return 1
  [ "$name" = symbolic ] || return 0
  # the same submit once more: nothing left to run but the merge, which must give the same folder
  say "$name: the same submit again, every shard complete"
  submit "$tmp/runs/$name" "$@" || return 1
  grep -q "^array - shards none of $shards" <<<"$submitted" ||
    { echo "slurm_test: $name: a complete run was submitted again" >&2; return 1; }
  wait_for "$merge" COMPLETED "$name" || return 1
  "$here/compare_runs.sh" "$tmp/runs/$name-one" "$tmp/runs/$name/merged" || return 1
  # and other arguments into the same folder are refused
  if (cd "$root" && ECAIF_BIN="$bin" "$root/scripts/slurm/submit" "$shards" "$tmp/runs/$name" --backend symbolic --seeds 6) >/dev/null 2>"$tmp/log/refused.err"; then
    echo "slurm_test: $name: submit accepted other arguments for the same folder" >&2
    return 1
  fi
  say "$name: refused as expected: $(cat "$tmp/log/refused.err")"
}

# run_resume NAME ARGS...: shard 2's task is cancelled while it runs (as a preemption or a time
# limit would); the merge must then be cancelled (afterok), and the same submit command must run
# only shard 2 again, complete it with `ecaif bench --resume`, and merge
run_resume() {
  local name="$1" start first_array waited=0
  shift
  local run="$tmp/runs/$name"
  say "$name: ecaif bench $* as $shards shards under Slurm; shard 2 cancelled mid-run, then resubmitted"
  start="$(now)"
  submit "$run" "$@" || return 1
  first_array="$array"
  # under way: two episodes in a partial file, or (a suite) a scenario of the shard finished
  until [ "$(partial_episodes "$run/shard-2")" -ge 2 ] || compgen -G "$run/shard-2/*/episodes.csv" >/dev/null; do
    if [ "$(folder_status "$run/shard-2")" = complete ] || [ "$waited" -gt $((timeout * 10)) ]; then
      echo "slurm_test: $name: shard 2 finished (or never started) before it could be cancelled" >&2
      return 1
    fi
    sleep 0.1
    waited=$((waited + 1))
  done
  scancel "${first_array}_2"
  wait_for "$merge" CANCELLED "$name" || return 1
  [ "$(folder_status "$run/shard-2")" = running ] ||
    { echo "slurm_test: $name: shard 2 is '$(folder_status "$run/shard-2")' after scancel, expected running" >&2; return 1; }
  say "$name: shard 2 cancelled with $(partial_episodes "$run/shard-2") episodes on disk; merge $merge cancelled; resubmitting"
  submit "$run" "$@" || return 1
  grep -q "^array [0-9]* shards 2 of $shards\$" <<<"$submitted" ||
    { echo "slurm_test: $name: the resubmission did not submit shard 2 alone" >&2; return 1; }
  wait_for "$merge" COMPLETED "$name" || return 1
  grep -q -- '--resume' "$run"/logs/shard-2-"$array".out ||
    { echo "slurm_test: $name: the resubmitted shard 2 did not resume:" >&2; cat "$run"/logs/shard-2-"$array".out >&2; return 1; }
  say "$name: the resubmitted array $array ran shard 2 only, with --resume"
  one_process_and_compare "$name" "$(seconds "$start" "$(now)")" "$@"
}

failures=0
command_name=bench
for b in $batches; do
  command_name=bench
  case "$b" in
    symbolic) run_batch symbolic --backend symbolic --seeds 5 || failures=$((failures + 1)) ;;
    mujoco) run_batch mujoco --seeds 2 || failures=$((failures + 1)) ;;
    resume) run_resume resume --seeds 4 || failures=$((failures + 1)) ;;
    run)
      command_name=run
      run_batch run scenarios/data/paper.yaml --case S1b S2c --agent both --backend symbolic --seeds 4 ||
        failures=$((failures + 1)) ;;
    stub) run_batch stub --seeds 5 || failures=$((failures + 1)) ;;
    *) echo "slurm_test: unknown batch '$b' (symbolic, mujoco, resume, run, stub)" >&2; exit 2 ;;
  esac
done

[ "$failures" -eq 0 ] || { say "$failures batch(es) failed"; exit 1; }
say "all batches equal under Slurm (N = $shards)"
