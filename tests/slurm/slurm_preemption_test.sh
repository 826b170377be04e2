#!/usr/bin/env bash
# A run preempted in a Slurm array task (scancel --batch --signal=TERM, what the time limit's
# --signal=B:TERM@... sends) checkpoints, its task requeues itself, and the requeued task resumes
# it to the end: the same series as an uninterrupted run (compare_series.py says how exactly).
# Usage: slurm_preemption_test.sh OOBLECK WORK_DIR ANALYSIS_DIR (a running scripts/slurm-local, SLURM_CONF set).
set -euo pipefail
oobleck=$1
here=$(cd "$(dirname "$0")" && pwd)
analysis=$3
source "$here/slurm_test_lib.sh"
work=$(fresh_dir "$2")
cd "$work"
write_case mid.toml 64 0.5 0.6
cat >grid.toml <<'GRID'
# One run of ~20-30 s (n = 64 at phi = 0.5 to strain 0.6), to be preempted midway.
base = "mid.toml"
[grid]
"flow.shear_rate" = [1]
[slurm]
time = "10"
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
scancel --batch --signal=TERM "${job}_0"
wait_for_job "$job" 200
wait "$reference"
out=slurm-out/slurm/${job}_0.out
cat "$out"
grep -q "requeueing ${job}_0" "$out" || fail "the task did not requeue itself"
grep -q "resume" slurm-out/$run/log.txt || fail "the requeued task did not resume the run"
checkpoint=$(sed -n 's/.*checkpointed at strain \([0-9.eE+-]*\).*/\1/p' slurm-out/$run/log.txt | head -n 1)
[ -n "$checkpoint" ] || fail "no 'checkpointed at strain' in the run's log"
/usr/bin/python3 "$here/compare_series.py" slurm-out/$run/run.h5 ref-out/$run/run.h5 "$checkpoint" 0.1 "$analysis"
[ -f slurm-out/sweep.csv ] || fail "the resumed task, the last, wrote no sweep.csv"
echo "PASS"
