#!/usr/bin/env bash
# Benchmark: BDF and predictor-corrector on the n = 512 DST case, for the comparison with the
# fixed-step code of the field (60-72 ms per predictor-corrector step, 1000-1800 s per unit
# strain on this case and machine class).
#
# What it does: pre-shears bench/dst512.toml, the LF_DEM n = 512, φ = 0.56 configuration
# (../shared/data/lfdem/D3N512VF0.56Bidi1.4_0.5Cubic_1_.dat; μ = 1, k_n = 1e5, k_t = 5e4,
# λ_D = 0.05, Γ̇ = 1) with BDF rtol 1e-3 to PRESHEAR, then continues that checkpoint over
# WINDOW with BDF (rtol 1e-3) and with predictor-corrector (LF_DEM's rule, disp_max 1e-3),
# the two at once (one per core), and prints per method: steps, steps per unit strain,
# ms per step, wall seconds per unit strain, R factorizations, contacts per particle, η_r.
#
# Usage: bench/fixed_step_comparison_512.sh [BUILD_DIR]
#   Environment: OUT (default out/bench-512), PRESHEAR (default 0.25), WINDOW (default 0.02).
#   The pre-shear (~10 min on one core) is reused when OUT already holds it.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
oobleck=$build/oobleck
python=/usr/bin/python3
[ -x "$oobleck" ] || { echo "fixed_step_comparison_512: $oobleck not found (build first, or give BUILD_DIR)" >&2; exit 2; }
conf=$here/../../shared/data/lfdem/D3N512VF0.56Bidi1.4_0.5Cubic_1_.dat  # the case bench/dst512.toml reads
[ -f "$conf" ] || { echo "fixed_step_comparison_512: $conf not found (../shared/data is needed)" >&2; exit 2; }
out=${OUT:-out/bench-512}
preshear=${PRESHEAR:-0.25}
window=${WINDOW:-0.02}
mkdir -p "$out"
if [ ! -f "$out/preshear/run.h5" ]; then
  "$oobleck" run "$here/dst512.toml" --set run.strain="$preshear" --out "$out/preshear" --quiet --force
fi
end=$("$python" -c "print($preshear + $window)")
cp "$out/preshear/run.h5" "$out/bdf.h5"
cp "$out/preshear/run.h5" "$out/pc.h5"
"$oobleck" restart "$out/bdf.h5" --strain "$end" --quiet --json > "$out/bdf.json" &
bdf=$!
"$oobleck" restart "$out/pc.h5" --strain "$end" --quiet --json --set integrator.method=predictor-corrector \
  --set integrator.disp_max=1e-3 > "$out/pc.json"
wait $bdf
"$python" - "$out" "$window" <<'PY'
import json, sys
import h5py
out, window = sys.argv[1], float(sys.argv[2])
before = dict(h5py.File(f"{out}/preshear/run.h5", "r")["checkpoint/stats"].attrs)
print(f"n = 512, phi = 0.56, rate 1: window {window} after the pre-shear checkpoint")
print(f"{'method':36s} {'steps':>7s} {'steps/strain':>12s} {'ms/step':>8s} {'s/strain':>9s} {'R factors':>9s} {'Z':>5s} {'eta_r':>7s}")
for label, name in [("bdf rtol 1e-3", "bdf"), ("predictor-corrector disp_max 1e-3", "pc")]:
    j = json.load(open(f"{out}/{name}.json"))
    s = j["stats"]
    steps = s["steps"] - before["steps"]
    wall = s["wall_seconds"] - before["wall_seconds"]
    factors = s["cost"]["factorizations"] - before["factorizations"]
    print(f"{label:36s} {steps:7.0f} {steps / window:12.0f} {1000 * wall / steps:8.1f} {wall / window:9.0f} "
          f"{factors:9.0f} {j['contacts_per_particle']:5.2f} {j['viscosity']:7.1f}")
PY
