# Shared by the slurm tests (sourced): the tiny cases, waiting for a job, comparing sweep tables.
# Not a test itself. Needs a running scripts/slurm-local (the ctest fixture starts it) and SLURM_CONF.

fail() { echo "FAIL: $*" >&2; exit 1; }

# A fresh folder for one test under $1 (removed first).
fresh_dir() { rm -rf "$1"; mkdir -p "$1"; echo "$1"; }

# Small bidisperse case: n particles at phi, strain S (a few seconds at n = 32, ~30 s at n = 64, phi 0.5).
write_case() {  # file n phi strain
  cat >"$1" <<CASE
# A tiny suspension for the slurm tests: generated on the fly, checkpoints every 0.1 of strain.
name = "tiny"
[system]
n = $2
phi = $3
seed = 3
[flow]
shear_rate = 1.0
[contact]
kn = 1e4
mu = 1.0
[integrator]
method = "bdf"
rtol = 1e-4
atol = 1e-7
[run]
strain = $4
output_interval = 0.01
checkpoint_interval = 0.1
CASE
}

# The job id from `oobleck sweep --submit`'s "submitted: Slurm job N" line.
job_id_of() { sed -n 's/^submitted: Slurm job \([0-9]*\).*/\1/p' "$1"; }

# Waits until job $1 (every array element, requeued ones too) has left the queue; fails after $2 s.
wait_for_job() {
  local job=$1 limit=$2 t=0
  while [ -n "$(squeue -h -j "$job" -o %i 2>/dev/null)" ]; do
    [ $t -ge "$limit" ] && { squeue -j "$job" >&2; fail "job $job still queued after $limit s"; }
    sleep 2
    t=$((t + 2))
  done
}

# Compares two sweep.csv files: same runs and statuses, and every column both have equal as
# text, except wall-clock and provenance columns (times, hosts, command lines). At least
# $3 columns must be compared (so a table of empty rows cannot pass).
compare_tables() {
  /usr/bin/python3 - "$1" "$2" "$3" <<'PY'
import csv, re, sys
a, b, least = list(csv.DictReader(open(sys.argv[1]))), list(csv.DictReader(open(sys.argv[2]))), int(sys.argv[3])
skip = re.compile(r"seconds|wall|time|date|host|command|commit|cwd|folder|dir|path|pid|provenance|restart|segment")
if len(a) != len(b) or not a: sys.exit(f"FAIL: {len(a)} rows against {len(b)}")
cols = [c for c in a[0] if c in b[0] and not skip.search(c)]
if len(cols) < least: sys.exit(f"FAIL: only {len(cols)} columns to compare: {cols}")
bad = [(ra["run"], c, ra[c], rb[c]) for ra, rb in zip(a, b) for c in cols if ra[c] != rb[c]]
for x in bad[:20]: print("differs:", *x, file=sys.stderr)
if bad: sys.exit(f"FAIL: {len(bad)} cells differ")
if any(r["status"] != "finished" for r in a): sys.exit("FAIL: not every run finished: " + str([r["status"] for r in a]))
print(f"{len(a)} rows, {len(cols)} columns equal")
PY
}
