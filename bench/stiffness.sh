#!/usr/bin/env bash
# Benchmark: BDF through stiff contacts (issue 9), one run at a time.
#
# What it shows: per case and k_n (k_t = k_n/2) the wall seconds, CVODE steps, nonlinear
# (Newton) convergence failures, error-test failures, the largest overlap over the run (a1)
# (overlap_max; overlap_2nd: the mean of the per-row largest overlap over the second half of
# the window) and η_r (mean over the second half, and at the end), and the exit status.
# Cases:
#   dense64: a generated n = 64, φ = 0.58 packing (seed 2), Γ̇ = 1, μ = 1, BDF rtol 1e-3
#            (atol the default 1e-8), from strain 0, k_n = 1e6 1e7 1e8 1e9;
#   n256:    tests/regression/data/n256_thickened.dat (the LF_DEM n = 256, φ = 0.56 file
#            pre-sheared to strain 0.3 at k_n = 1e5), Γ̇ = 1, μ = 1, repulsion length 0.05,
#            BDF rtol 1e-3, atol 1e-6 (the golden dst256_bdf settings), k_n = 1e6 1e7.
# What limits the step at large k_n: docs/numerics.md, "Stiff contacts".
#
# Usage: bench/stiffness.sh [BUILD_DIR]
#   Environment: STRAIN (default 0.05), N256_STRAIN (default $STRAIN), CASES (default
#   "dense64 n256"), KN64 (default "1e6 1e7 1e8 1e9"), KN256 (default "1e6 1e7"),
#   MAX_WALL (seconds per run, default 1800: a longer run is stopped and reported as
#   such), OUT (default out/bench-stiffness), EXTRA (more --set overrides for every run).
#   Runs under `nice -n 10`; run it alone on a core for fair timings.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
oobleck=$build/oobleck
[ -x "$oobleck" ] || { echo "stiffness: $oobleck not found (build first, or give BUILD_DIR)" >&2; exit 2; }
strain=${STRAIN:-0.05}
n256_strain=${N256_STRAIN:-$strain}
out=${OUT:-out/bench-stiffness}
max_wall=${MAX_WALL:-1800}
mkdir -p "$out"

cat > "$out/dense64.toml" <<TOML
name = "dense64"
[system]
n = 64
phi = 0.58
seed = 2
[flow]
shear_rate = 1.0
[contact]
mu = 1.0
[integrator]
method = "bdf"
rtol = 1e-3
[run]
output_interval = 0.001
TOML
cat > "$out/n256.toml" <<TOML
name = "n256"
[system]
configuration = "$here/../tests/regression/data/n256_thickened.dat"
[flow]
shear_rate = 1.0
[contact]
mu = 1.0
[repulsion]
length = 0.05
[integrator]
method = "bdf"
rtol = 1e-3
atol = 1e-6
[run]
output_interval = 0.001
TOML

summary() {  # JSON summary and run.h5 time series of one run → one table row
  /usr/bin/python3 - "$@" <<'PY'
import json, sys
import h5py
case, kn, wall, rc, path, h5 = sys.argv[1:7]
try:
    d = json.load(open(path))
except (OSError, ValueError):
    print(f"{case:8} {kn:>6} {wall:>8} {'-':>7} {'-':>6} {'-':>6} {'-':>10} {'-':>10} {'-':>9} {'-':>9} {'-':>7}  exit {rc}, no summary")
    sys.exit(0)
s = d["stats"]
try:
    with h5py.File(h5, "r") as f:  # the largest overlap over every row, not only the last
        overlap = max(float(f["timeseries/max_overlap"][:].max()), d["max_overlap"])
except (OSError, KeyError):
    overlap = d["max_overlap"]
print(f"{case:8} {kn:>6} {wall:>8} {s['steps']:>7} {s['nonlinear_fails']:>6} {s['error_test_fails']:>6} "
      f"{overlap:>10.3g} {d['mean']['max_overlap']:>10.3g} {d['mean']['viscosity']:>9.4g} {d['viscosity']:>9.4g} {d['strain']:>7.4g}  "
      f"exit {rc}, {d['status']}")
PY
}

echo "case         kn   wall_s   steps    ncf   netf overlap_max overlap_2nd  eta_mean   eta_end  strain"
for case in ${CASES:-dense64 n256}; do
  if [ "$case" = dense64 ]; then kns=${KN64:-1e6 1e7 1e8 1e9}; s=$strain; else kns=${KN256:-1e6 1e7}; s=$n256_strain; fi
  for kn in $kns; do
    kt=$(/usr/bin/python3 -c "print(repr(float('$kn') / 2))")
    tag=${case}_kn$kn
    start=$(date +%s.%N)
    rc=0
    # shellcheck disable=SC2086
    timeout "$max_wall" nice -n 10 "$oobleck" run "$out/$case.toml" --set contact.kn="$kn" --set contact.kt="$kt" \
      --set run.strain="$s" ${EXTRA:-} --out "$out/$tag" --force --json --quiet > "$out/$tag.json" 2> "$out/$tag.err" || rc=$?
    wall=$(/usr/bin/python3 -c "import sys; print(f'{$(date +%s.%N) - $start:.1f}')")
    summary "$case" "$kn" "$wall" "$rc" "$out/$tag.json" "$out/$tag/run.h5"
  done
done
