#!/usr/bin/env bash
# Benchmark: work-precision of every integrator on the DST case.
#
# What it shows: `oobleck study convergence` on the n = 256, φ = 0.56 LF_DEM configuration
# (../shared/data/lfdem/D3N256VF0.56Bidi1.4_0.5Cubic_7_.dat; μ = 1, k_n = 1e5, Γ̇ = 1) over
# a strain window of 0.02 from that configuration, every method against a BDF reference at
# rtol 1e-10. It prints the study's paragraph and the work-precision table: per method the
# observed order, the smallest η_r-series error reached, and the wall seconds (and RHS
# evaluations) per unit strain needed for a 1 % and a 0.1 % error of the η_r series,
# interpolated (log-log) along the method's error-cost curve. "<=" means even the cheapest
# run tried was that accurate (an upper bound); "not reached" that no run was.
# The figure and table land in OUT (study.png, study.csv, study.json, summary.txt).
#
# Usage: bench/convergence_dst.sh [BUILD_DIR] [extra `oobleck study convergence` options]
#   BUILD_DIR defaults to build/. Environment: STRAIN (default 0.02), OUT (default
#   out/bench-convergence-dst), JOBS (default 1: timings are fair only with one run per core),
#   RTOL (default 1e-2:1e-8), DT (default 1e-3:3.125e-5, halvings of the row spacing), REFERENCE_RTOL (default 1e-10),
#   INITIAL (a run.h5 to start from, e.g. a thickened state from integrators_bench's
#   pre-shear; default: the LF_DEM configuration itself).
#   Finished runs are reused: delete OUT (or pass --rerun) to measure again.
# Cost measured on this project's 2-core machine: see bench/README.md.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
[ $# -gt 0 ] && shift
oobleck=$build/oobleck
[ -x "$oobleck" ] || { echo "convergence_dst: $oobleck not found (build first, or give BUILD_DIR)" >&2; exit 2; }
conf=$here/../../shared/data/lfdem/D3N256VF0.56Bidi1.4_0.5Cubic_7_.dat
[ -f "$conf" ] || { echo "convergence_dst: $conf not found (../shared/data is needed)" >&2; exit 2; }
strain=${STRAIN:-0.02}
out=${OUT:-out/bench-convergence-dst}
mkdir -p "$out"
case_file=$out/dst256.toml
cat > "$case_file" <<TOML
# The DST benchmark case: LF_DEM's n = 256, phi = 0.56 configuration, mu = 1, k_n = 1e5, rate 1.
name = "dst256"
[system]
configuration = "$(cd "$(dirname "$conf")" && pwd)/$(basename "$conf")"
[flow]
shear_rate = 1.0
[contact]
kn = 1e5
mu = 1.0
[integrator]
method = "bdf"
rtol = 1e-5
atol = 1e-8
[run]
strain = $strain
TOML
# Fixed-step runs land on every row: 5 rows (every 0.004 of strain) let steps up to 4e-3 act.
initial=()
[ -n "${INITIAL:-}" ] && initial=(--initial "$INITIAL")
exec "$oobleck" study convergence "$case_file" --out "$out" --jobs "${JOBS:-1}" --strain "$strain" \
  --methods bdf,bdf-dae,predictor-corrector,euler,backward-euler "${initial[@]}" \
  --rtol "${RTOL:-1e-2:1e-8}" --dt "${DT:-1e-3:3.125e-5}" --reference-rtol "${REFERENCE_RTOL:-1e-10}" --rows 5 "$@"
