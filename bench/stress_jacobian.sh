#!/usr/bin/env bash
# Benchmark: BDF under stress control with and without ∂γ̇/∂y in the Newton matrix (issue 10).
#
# What it shows: per case and `integrator.stress_jacobian` (exact: the rank-two Woodbury update
# of suspension_stress_newton.cpp, one extra force-balance evaluation per Newton solve and
# three per setup; frozen-rate: γ̇ held at each setup's value) the wall seconds, CVODE steps,
# Newton iterations, convergence failures, error-test failures, linear setups, the strain
# reached and the mean η_r over the second half of the rows.
# Cases (checkpoints off: each re-initializes BDF):
#   contacts48: n = 48, φ = 0.52, seed 11, σ̃ = 0.8, k_n = 2e4, μ = 1, strain 0.03
#               (tests/integrators/flow_control_test.cpp's stress case; contacts carry the stress);
#   repulsive48: n = 48, φ = 0.5, seed 3, σ̃ = 0.01, k_n = 1e3, μ = 1, time 2
#               (repulsion-dominated, tests/app/stress_control_time_test.cpp);
#   scurve256:  cases/prl2013/s_curve_base.toml's model at σ̃ = 10 with k_n = 1e5 and relaxation
#               time 1e-3 (per σ̃) from tests/regression/data/n256_thickened.dat (LF_DEM's n = 256,
#               φ = 0.56 file sheared to strain 0.3 at Γ̇ = 1), strain 0.01: a thickened stress point.
#
# Usage: bench/stress_jacobian.sh [BUILD_DIR]
#   Environment: CASES (default "contacts48 repulsive48 scurve256"), OUT (default
#   out/bench-stress-jacobian). Runs one at a time under `nice -n 10`; run it alone for timings.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
oobleck=$build/oobleck
[ -x "$oobleck" ] || { echo "stress_jacobian: $oobleck not found (build first, or give BUILD_DIR)" >&2; exit 2; }
out=${OUT:-out/bench-stress-jacobian}
mkdir -p "$out"

cat > "$out/contacts48.toml" <<TOML
name = "contacts48"
[system]
n = 48
phi = 0.52
seed = 11
[flow]
stress = 0.8
[contact]
kn = 2e4
mu = 1
[integrator]
method = "bdf"
rtol = 1e-3
[run]
strain = 0.03
output_interval = 0.05
checkpoint_interval = 1e6
TOML
cat > "$out/repulsive48.toml" <<TOML
name = "repulsive48"
[system]
n = 48
phi = 0.5
seed = 3
[flow]
stress = 0.01
[contact]
kn = 1e3
mu = 1
[integrator]
method = "bdf"
rtol = 1e-3
[run]
time = 2
strain = 100
output_interval = 0.1
checkpoint_interval = 1e6
TOML
cat > "$out/scurve256.toml" <<TOML
name = "scurve256"
base = "$here/../cases/prl2013/s_curve_base.toml"
[system]
configuration = "$here/../tests/regression/data/n256_thickened.dat"
[flow]
stress = 10
[contact]
kn = 1e5                 # the model bench/README.md's numbers were measured with (the S-curve
relaxation_time = 1e-3   # cases now set kn = 5e4/σ̃ and T·σ̃ per point)
[run]
strain = 0.01
time = 1e6
output_interval = 0.5
snapshot_interval = 1e6
checkpoint_interval = 1e6
TOML

row() {  # one run's --json summary → one table row
  /usr/bin/python3 - "$@" <<'PY'
import json, sys
case, jac, wall, rc, path = sys.argv[1:6]
try:
    d = json.load(open(path))
except (OSError, ValueError):
    print(f"{case:11} {jac:11} {wall:>7}  exit {rc}, no summary")
    sys.exit(0)
s = d["stats"]
print(f"{case:11} {jac:11} {wall:>7} {s['steps']:>6} {s['newton_iters']:>6} {s['nonlinear_fails']:>5} "
      f"{s['error_test_fails']:>5} {s['linear_setups']:>6} {d['strain']:>8.4g} {d['mean']['viscosity']:>9.4g}  "
      f"exit {rc}, {d['status']}")
PY
}

echo "case        jacobian     wall_s  steps newton   ncf  netf setups   strain  eta_mean"
for case in ${CASES:-contacts48 repulsive48 scurve256}; do
  for jac in exact frozen-rate; do
    start=$(date +%s.%N)
    rc=0
    nice -n 10 "$oobleck" run "$out/$case.toml" --set integrator.stress_jacobian="\"$jac\"" \
      --out "$out/${case}_$jac" --force --json --quiet > "$out/${case}_$jac.json" 2> "$out/${case}_$jac.err" || rc=$?
    wall=$(/usr/bin/python3 -c "print(f'{$(date +%s.%N) - $start:.1f}')")
    row "$case" "$jac" "$wall" "$rc" "$out/${case}_$jac.json"
  done
done
