#!/usr/bin/env bash
# A 4-run sweep submitted as a Slurm job array (2 tasks at a time) writes the same sweep.csv as
# a local `sweep --jobs 2` of the same grid; a second --slurm finds nothing left to submit.
# Usage: slurm_array_sweep_test.sh OOBLECK WORK_DIR (a running scripts/slurm-local, SLURM_CONF set).
set -euo pipefail
oobleck=$1
source "$(dirname "$0")/slurm_test_lib.sh"
work=$(fresh_dir "$2")
cd "$work"
write_case tiny.toml 32 0.3 0.3
cat >grid.toml <<'GRID'
# Four runs of a few seconds each, as a Slurm job array.
base = "tiny.toml"
[grid]
"flow.shear_rate" = [0.5, 2]
"contact.mu" = [0, 1]
[slurm]
throttle = 2
time = "10"
mem = "500M"
signal_seconds = 60
GRID
"$oobleck" sweep grid.toml --out slurm-out --submit --quiet >submit.txt
cat submit.txt
job=$(job_id_of submit.txt)
[ -n "$job" ] || fail "no job id in the output of --submit"
grep -q -- "--array=0-3%2" slurm-out/slurm/grid.sbatch || fail "the script does not ask for --array=0-3%2"
"$oobleck" sweep grid.toml --out local-out --jobs 2 --quiet >/dev/null
wait_for_job "$job" 150
ls slurm-out/slurm/
[ -f slurm-out/sweep.csv ] || { cat slurm-out/slurm/*.out; fail "the last task wrote no sweep.csv"; }
grep -l "the last run of the sweep has ended" slurm-out/slurm/*.out >/dev/null || fail "no task says it wrote the table"
compare_tables slurm-out/sweep.csv local-out/sweep.csv 40
# Nothing is left: a re-submission submits nothing.
"$oobleck" sweep grid.toml --out slurm-out --slurm --quiet >again.txt
grep -q "0 to run" again.txt || { cat again.txt; fail "a second --slurm found runs left"; }
echo "PASS"
