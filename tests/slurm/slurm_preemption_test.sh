#!/usr/bin/env bash
# A run preempted in a Slurm array task checkpoints, its task requeues itself, and the requeued
# task resumes it to the end: the same series as an uninterrupted run (compare_series.py says
# how exactly). Two ways in:
#   scancel     `scancel --batch --signal=TERM` midway (what a preemption or the time limit sends);
#   time-limit  a 1-minute limit with --signal=B:TERM@40: Slurm's own signal, then the limit is
#               raised so that the resumed run can finish.
# Usage: slurm_preemption_test.sh OOBLECK WORK_DIR ANALYSIS_DIR scancel|time-limit
# (a running scripts/slurm-local, SLURM_CONF set).
set -euo pipefail
oobleck=$1
here=$(cd "$(dirname "$0")" && pwd)
analysis=$3
mode=$4
source "$here/slurm_test_lib.sh"
work=$(fresh_dir "$2")
cd "$work"
if [ "$mode" = scancel ]; then
  strain=0.6 limit='time = "10"'   # ~10 s of CPU here: signalled midway by the test
else
  strain=3 limit='time = "1"
signal_seconds = 40'              # 30-200 s here; Slurm signals 0-20 s after the start (up to 60 s early)
fi
write_case mid.toml 64 0.5 $strain
cat >grid.toml <<GRID
# One run of n = 64 at phi = 0.5, to be interrupted midway.
base = "mid.toml"
[grid]
"flow.shear_rate" = [1]
[slurm]
$limit
GRID
run=shear_rate1
"$oobleck" sweep grid.toml --out slurm-out --submit --quiet >submit.txt
job=$(job_id_of submit.txt)
[ -n "$job" ] || fail "no job id in the output of --submit"
# The uninterrupted reference, on the other core meanwhile.
"$oobleck" sweep grid.toml --out ref-out --jobs 1 --quiet >/dev/null &
reference=$!
# Midway: past the strain checkpoint at 0.1 (run.h5 is rewritten whole at each output, never torn).
t=0
until [ -f slurm-out/$run/run.h5 ] &&
  "$oobleck" info --json slurm-out/$run/run.h5 2>/dev/null | /usr/bin/python3 -c \
    'import json,sys; sys.exit(0 if json.load(sys.stdin)["strain"] >= 0.15 else 1)'; do
  [ $t -ge 240 ] && fail "the run did not reach strain 0.15 in 240 s"
  sleep 0.5
  t=$((t + 1))
done
if [ "$mode" = scancel ]; then
  scancel --batch --signal=TERM "${job}_0"
else
  t=0  # until the time limit's signal has made the task requeue itself; then time enough to finish
  until grep -q "requeueing" slurm-out/slurm/${job}_0.out 2>/dev/null; do
    [ $t -ge 240 ] && fail "no signal before the time limit in 120 s"
    sleep 0.5
    t=$((t + 1))
  done
  scontrol update JobId="${job}_0" TimeLimit=10
fi
wait_for_job "$job" 240
wait "$reference"
out=slurm-out/slurm/${job}_0.out
cat "$out"
grep -q "requeueing ${job}_0" "$out" || fail "the task did not requeue itself"
checkpoint=$(sed -n 's/.*checkpointed at strain \([0-9.eE+-]*\).*/\1/p' slurm-out/$run/log.txt | head -n 1)
# Slurm may send the time limit's signal up to a minute early: before the run's first checkpoint
# (seen: 0.1 s into the run). The requeued task then has nothing to resume and starts the run
# again from the beginning, which must repeat the same rows too.
if [ -z "$checkpoint" ] && grep -q "no checkpoint written" slurm-out/$run/log.txt; then
  [ "$(grep -c "$run: start" "$out")" -ge 2 ] || fail "the requeued task did not start the run again"
  checkpoint=0
else
  grep -q "resume" slurm-out/$run/log.txt || fail "the requeued task did not resume the run"
fi
[ -n "$checkpoint" ] || fail "no 'checkpointed at strain' in the run's log"
/usr/bin/python3 "$here/compare_series.py" slurm-out/$run/run.h5 ref-out/$run/run.h5 "$checkpoint" 0.1 "$analysis"
[ -f slurm-out/sweep.csv ] || fail "the resumed task, the last, wrote no sweep.csv"
echo "PASS"
