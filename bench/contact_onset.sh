#!/usr/bin/env bash
# Benchmark: what the squeeze-resistance jump at contact onset costs BDF (issues 13, 14).
#
# What it shows: with `contact.dashpot_onset` = 0 (LF_DEM's model) the squeeze resistance jumps
# at h = 0 from lubrication 1/δ to the dashpot, so the approach speed jumps when a contact forms.
# Step-through places each onset up to a step late, and rtol does not control that lag; its
# contact roots (`integrator.events = "contacts"`) end a step at each contact start and end instead. With
# 0.01 the resistance hands over smoothly (C²) over 1 % overlap. Per dashpot_onset and
# per method (BDF step-through, contact roots or exact events, at several rtol) it prints the steps, the
# right-hand sides, the wall seconds and the largest relative η_r deviation from exact events
# at rtol 1e-8 with the same dashpot_onset (rows every 5e-4 strain).
# State: a generated n = 64, φ = 0.58 packing (seed 3, μ = 1, k_n = 1e4, Γ̇ = 1), sheared to
# strain 0.3 at BDF rtol 1e-3 (thickened, Z ≈ 4), then a window of 0.02 strain from there.
# Measured 2026-12-16 (quiet machine), deviation at dashpot_onset 0 / 0.01:
#   step-through rtol 1e-4 … 1e-7: 2.0e-4, 2.0e-4, 1.2e-4, 1.5e-4 / 4.0e-5, 1.8e-5, 8.7e-6, 4.6e-6;
#   contact roots rtol 1e-4 … 1e-7: 3.0e-5, 4.2e-6, 2.3e-6, 8.5e-7 / 3.3e-5, 1.6e-5, 1.1e-5, 8.3e-6;
#   exact events rtol 1e-4 … 1e-7: 1.3e-5, 2.0e-6, 4.8e-7, 2.4e-7 / 9.0e-6, 2.6e-6, 3.5e-5, 1.3e-6;
#   300-1550 steps each, 0.7-4.7 s (bench/README.md).
#
# Usage: bench/contact_onset.sh [BUILD_DIR]
#   Environment: OUT (default out/bench-contact-onset). Runs one at a time; run it alone for timings.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
oobleck=$build/oobleck
[ -x "$oobleck" ] || { echo "contact_onset: $oobleck not found (build first, or give BUILD_DIR)" >&2; exit 2; }
out=${OUT:-out/bench-contact-onset}
mkdir -p "$out"

cat > "$out/preshear.toml" <<TOML
name = "preshear"
[system]
n = 64
phi = 0.58
seed = 3
[flow]
shear_rate = 1.0
[contact]
kn = 1e4
mu = 1.0
[integrator]
method = "bdf"
rtol = 1e-3
atol = 1e-6
[run]
strain = 0.3
output_interval = 0.01
checkpoint_interval = 1e6
TOML
cat > "$out/window.toml" <<TOML
name = "window"
[system]
configuration = "preshear/run.h5"
[flow]
shear_rate = 1.0
[contact]
kn = 1e4
mu = 1.0
[integrator]
method = "bdf"
[run]
strain = 0.02
output_interval = 0.0005
checkpoint_interval = 1e6
TOML
[ -f "$out/preshear/run.h5" ] || "$oobleck" run "$out/preshear.toml" --out "$out/preshear" --force --quiet

run() {  # dashpot_onset events rtol
  local dir="$out/d$1-$2-$3"
  "$oobleck" run "$out/window.toml" --set contact.dashpot_onset="$1" --set integrator.events="\"$2\"" \
    --set integrator.rtol="$3" --set integrator.atol="$(/usr/bin/python3 -c "print($3 * 1e-3)")" \
    --out "$dir" --force --quiet 2>/dev/null
}
for d in 0 0.01; do
  run "$d" exact 1e-8
  for r in 1e-4 1e-5 1e-6 1e-7; do run "$d" step-through "$r"; run "$d" contacts "$r"; run "$d" exact "$r"; done
done

/usr/bin/python3 - "$out" <<'PY'
import sys, h5py, numpy as np
out = sys.argv[1]
def series(d):
    t = h5py.File(f"{out}/{d}/run.h5", "r")["timeseries"]
    return np.array(t["viscosity"]), int(t["steps"][-1]), int(t["rhs_evals"][-1]), float(t["wall_seconds"][-1])
print("| dashpot_onset | events | rtol | steps | rhs | wall s | max rel. η_r deviation |")
print("|---|---|---|---|---|---|---|")
for d in ("0", "0.01"):
    ref, *_ = series(f"d{d}-exact-1e-8")
    for events in ("step-through", "contacts", "exact"):
        for r in ("1e-4", "1e-5", "1e-6", "1e-7"):
            eta, steps, rhs, wall = series(f"d{d}-{events}-{r}")
            n = min(len(eta), len(ref))
            dev = np.max(np.abs(eta[:n] - ref[:n]) / np.abs(ref[:n]))
            print(f"| {d} | {events} | {r} | {steps} | {rhs} | {wall:.2f} | {dev:.2g} |")
PY
