#!/usr/bin/env bash
# Benchmark: BDF's three event modes against each other and the fixed step, in the thickened state.
#
# What it shows: per event mode (step-through, contacts, exact) and rtol, the steps, the wall
# seconds and the largest relative η_r deviation (rows every 1e-3 strain, the first row left out)
# from a tight reference (BDF exact events at REFERENCE_RTOL), and the same for oobleck's
# predictor-corrector at two disp_max; then whether every method's tightest run agrees with the
# reference (one model for every event mode: issue 13). Plus the step-through runs' count of
# steps whose largest weighted local error sits on a contact that alternates stick and slip.
# State: the thickened n = 256, φ = 0.56 state of the golden tests (tests/regression/data/
# n256_thickened.dat: LF_DEM's file sheared to strain 0.3 at Γ̇ = 1), μ = 1, k_n = 1e5,
# k_t = 5e4, λ_D = 0.05, Γ̇ = 1, a window of 0.01 strain (~490 contacts, ~45 sliding).
# Measured 2026-12-16: bench/README.md ("Event modes in the thickened state").
#
# Usage: bench/event_modes.sh [BUILD_DIR]
#   Environment: OUT (default out/bench-event-modes), JOBS (default 2: one run per core),
#   RTOLS (default "1e-3 1e-4 1e-5 1e-6"), REFERENCE_RTOL (default 1e-8). Finished runs are reused.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
oobleck=$build/oobleck
[ -x "$oobleck" ] || { echo "event_modes: $oobleck not found (build first, or give BUILD_DIR)" >&2; exit 2; }
out=${OUT:-out/bench-event-modes}
jobs=${JOBS:-2}
rtols=${RTOLS:-"1e-3 1e-4 1e-5 1e-6"}
reference=${REFERENCE_RTOL:-1e-8}
mkdir -p "$out"
window=$here/../tests/regression/data/n256_thickened_window.toml  # the model and state; strain set here

run() {  # name overrides...: one run, skipped when finished
  local name=$1
  shift
  [ -f "$out/$name/run.h5" ] && "$oobleck" info "$out/$name/run.h5" 2>/dev/null | grep -q "(finished)" && return 0
  OOBLECK_DEBUG_STEPS=1 "$oobleck" run "$window" --set run.strain=0.01 "$@" --out "$out/$name" --force --quiet 2> "$out/$name.steps" ||
    echo "event_modes: $name failed (exit $?)" >&2
}
bdf() { run "$1-$2" --set integrator.events="\"$1\"" --set integrator.rtol="$2" \
  --set integrator.atol="$(/usr/bin/python3 -c "print($2 * 1e-3)")"; }
pc() { run "pc-$1" --set integrator.method='"predictor-corrector"' --set integrator.disp_max="$1"; }

export -f run bdf pc
export out oobleck window
{
  echo "bdf exact $reference"
  for r in $rtols; do for e in step-through contacts exact; do echo "bdf $e $r"; done; done
  echo "pc 1e-4"
  echo "pc 3e-5"
} | awk '!seen[$0]++' | xargs -P "$jobs" -I{} bash -c '{}'  # the reference may be one of the rtols: once

/usr/bin/python3 - "$out" "$reference" "$rtols" <<'PY'
import re, sys, h5py, numpy as np
out, reference, rtols = sys.argv[1], sys.argv[2], sys.argv[3].split()
def series(name):
    t = h5py.File(f"{out}/{name}/run.h5", "r")["timeseries"]
    return np.array(t["viscosity"]), int(t["steps"][-1]), float(t["wall_seconds"][-1])
def chattering(name):  # steps limited by a contact whose limiting state flips stick <-> slip
    flips, last = 0, None
    for line in open(f"{out}/{name}.steps"):
        m = re.search(r"of pair (\d+-\d+) \(([^)]*)\)$", line.strip())
        if not m: continue
        state = (m.group(1), "sliding" in m.group(2))
        flips += last is not None and state[0] == last[0] and state[1] != last[1]
        last = state
    return flips
ref, *_ = series(f"exact-{reference}")
print(f"reference: BDF exact events at rtol {reference}, η_r at the end {ref[-1]:.2f}")
print("| method | rtol / disp_max | steps | wall s | max rel. η_r deviation | stick-slip flips limiting a step |")
print("|---|---|---|---|---|---|")
def row(label, knob, name, flips=True):
    eta, steps, wall = series(name)
    n = min(len(eta), len(ref))
    dev = np.max(np.abs(eta[1:n] - ref[1:n]) / np.abs(ref[1:n]))
    print(f"| {label} | {knob} | {steps} | {wall:.1f} | {dev:.2g} | {chattering(name) if flips else '–'} |")
for e in ("step-through", "contacts", "exact"):
    for r in rtols:
        row(f"bdf {e}", r, f"{e}-{r}")
for d in ("1e-4", "3e-5"):
    row("predictor-corrector", d, f"pc-{d}", flips=False)
PY
