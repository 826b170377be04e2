#!/usr/bin/env bash
# Benchmark: cost at equal accuracy, BDF against the LF_DEM-faithful fixed step, in the two
# regimes of issue 14.
#
# What it shows: per regime, BDF at several rtol (per event mode) and the predictor-corrector
# with LF_DEM's own scheme (integrator.scheme = "lfdem") at several disp_max, each against its own
# tight reference (BDF: exact events at REFERENCE_RTOL; the fixed step: disp_max
# REFERENCE_DISP_MAX): wall seconds, steps, ms per step and the η_r error (largest relative
# deviation of the rows after the first). Then, at each target error, the wall seconds of each
# method interpolated on its log-log error-cost curve, and BDF's cost over the fixed step's:
# "<=" means even the cheapest run was that accurate (an upper bound), "not reached" that no run
# was. Runs go JOBS at a time (default 2: one per core); timings are fair only side by side.
# Regimes (REGIMES, default "thickened onset"):
#   thickened: LF_DEM's n = 512, φ = 0.56 file sheared to strain 0.3 at Γ̇ = 1 (the golden tests'
#              tests/regression/data/n512_thickened.dat; Z ≈ 3.7, η_r ≈ 1400) with bench/dst512.toml's
#              model (μ = 1, k_n = 1e5, k_t = 5e4, λ_D = 0.05), a window of THICKENED_WINDOW
#              (default 0.01) strain, rows every 1e-3; targets 6e-4 and 6e-5.
#   onset:     cases/crosscheck/dst_onset.toml (the n = 256 file at Γ̇ = 0.02, LF_DEM's model
#              with its sharp range cut-off), strain 0 to ONSET_STRAIN (default 0.3), rows every
#              5e-3; targets 1e-2 and 1e-3.
# Measured: bench/README.md ("equal_accuracy.sh").
#
# Usage: bench/equal_accuracy.sh [BUILD_DIR]
#   Environment: OUT (default out/bench-equal-accuracy), JOBS (2), REGIMES, EVENTS (BDF event
#   modes, default "contacts exact"), RTOLS (default "1e-3 1e-4 1e-5"), DISP_MAXES (default
#   "3e-3 1e-3 3e-4 1e-4"), REFERENCE_RTOL (1e-7), REFERENCE_DISP_MAX (1e-5), THICKENED_WINDOW,
#   ONSET_STRAIN. Finished runs are reused: delete OUT to measure again.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
oobleck=$build/oobleck
[ -x "$oobleck" ] || { echo "equal_accuracy: $oobleck not found (build first, or give BUILD_DIR)" >&2; exit 2; }
out=${OUT:-out/bench-equal-accuracy}
jobs=${JOBS:-2}
regimes=${REGIMES:-"thickened onset"}
events=${EVENTS:-"contacts exact"}
rtols=${RTOLS:-"1e-3 1e-4 1e-5"}
disp_maxes=${DISP_MAXES:-"3e-3 1e-3 3e-4 1e-4"}
reference_rtol=${REFERENCE_RTOL:-1e-7}
reference_disp_max=${REFERENCE_DISP_MAX:-1e-5}
mkdir -p "$out"

finished() { [ -f "$1/run.h5" ] && "$oobleck" info "$1/run.h5" 2>/dev/null | grep -q "(finished)"; }

case_of() {  # regime: the case file (and overrides) its runs start from
  if [ "$1" = thickened ]; then
    cat > "$out/thickened.toml" <<TOML
name = "thickened"
[system]
configuration = "$here/../tests/regression/data/n512_thickened.dat"
[flow]
shear_rate = 1
[contact]
kn = 1e5
kt = 5e4
mu = 1.0
[repulsion]
length = 0.05
[integrator]
method = "bdf"
[run]
strain = ${THICKENED_WINDOW:-0.01}
output_interval = 0.001
checkpoint_interval = 1e6
TOML
    echo "$out/thickened.toml"
  else
    echo "$here/../cases/crosscheck/dst_onset.toml --set run.strain=${ONSET_STRAIN:-0.3} --set run.checkpoint_interval=1e6"
  fi
}

run_one() {  # regime name case-and-overrides...
  local dir="$out/$1/$2"
  shift 2
  finished "$dir" && return 0
  "$oobleck" run "$@" --out "$dir" --force --quiet 2>/dev/null || echo "equal_accuracy: $dir failed (exit $?)" >&2
}
export -f run_one finished
export out oobleck

for regime in $regimes; do
  c=$(case_of "$regime")
  mkdir -p "$out/$regime"
  {
    echo "run_one $regime bdf-exact-$reference_rtol $c --set integrator.events='\"exact\"' --set integrator.rtol=$reference_rtol --set integrator.atol=$(/usr/bin/python3 -c "print($reference_rtol * 1e-3)")"
    echo "run_one $regime lfdem-$reference_disp_max $c --set integrator.method='\"predictor-corrector\"' --set integrator.scheme='\"lfdem\"' --set integrator.disp_max=$reference_disp_max"
    for e in $events; do for r in $rtols; do
      echo "run_one $regime bdf-$e-$r $c --set integrator.events='\"$e\"' --set integrator.rtol=$r --set integrator.atol=$(/usr/bin/python3 -c "print($r * 1e-3)")"
    done; done
    for d in $disp_maxes; do
      echo "run_one $regime lfdem-$d $c --set integrator.method='\"predictor-corrector\"' --set integrator.scheme='\"lfdem\"' --set integrator.disp_max=$d"
    done
  } | awk '!seen[$0]++' | xargs -P "$jobs" -I{} bash -c '{}'
done

/usr/bin/python3 - "$out" "$regimes" "$events" "$rtols" "$disp_maxes" "$reference_rtol" "$reference_disp_max" <<'PY'
import math, sys, h5py, numpy as np
out, regimes, events, rtols, disps, ref_rtol, ref_disp = sys.argv[1], *[a.split() for a in sys.argv[2:6]], sys.argv[6], sys.argv[7]
targets = {"thickened": (6e-4, 6e-5), "onset": (1e-2, 1e-3)}
def series(path):
    t = h5py.File(f"{path}/run.h5", "r")["timeseries"]
    return np.array(t["viscosity"]), int(t["steps"][-1]), float(t["wall_seconds"][-1])
def error(eta, ref):
    n = min(len(eta), len(ref))
    return float(np.max(np.abs(eta[1:n] - ref[1:n]) / np.abs(ref[1:n])))
def cost_at(points, e):  # (error, wall) pairs: the wall at error e on the log-log curve, and a note
    pts = sorted(points)
    if not pts or e < pts[0][0]: return None, "not reached"
    if e >= pts[-1][0]: return min(w for err, w in pts), "<="
    for (e0, w0), (e1, w1) in zip(pts, pts[1:]):
        if e0 <= e <= e1:
            f = (math.log(e) - math.log(e0)) / (math.log(e1) - math.log(e0)) if e1 > e0 else 0.0
            return math.exp(math.log(w0) + f * (math.log(w1) - math.log(w0))), ""
for regime in regimes:
    d = f"{out}/{regime}"
    bref, _, bwall = series(f"{d}/bdf-exact-{ref_rtol}")
    lref, _, lwall = series(f"{d}/lfdem-{ref_disp}")
    print(f"\n## {regime}: references BDF exact events rtol {ref_rtol} ({bwall:.0f} s), LF_DEM scheme disp_max {ref_disp} ({lwall:.0f} s); they differ by {error(lref, bref):.2g}")
    print("| method | rtol / disp_max | wall s | steps | ms / step | η_r error |")
    print("|---|---|---|---|---|---|")
    curves = {}
    for e in events:
        for r in rtols:
            eta, steps, wall = series(f"{d}/bdf-{e}-{r}")
            err = error(eta, bref)
            curves.setdefault(f"bdf {e}", []).append((err, wall))
            print(f"| bdf {e} | {r} | {wall:.1f} | {steps} | {1e3 * wall / max(steps, 1):.0f} | {err:.2g} |")
    for r in disps:
        eta, steps, wall = series(f"{d}/lfdem-{r}")
        err = error(eta, lref)
        curves.setdefault("lfdem predictor-corrector", []).append((err, wall))
        print(f"| lfdem predictor-corrector | {r} | {wall:.1f} | {steps} | {1e3 * wall / max(steps, 1):.0f} | {err:.2g} |")
    pc = curves["lfdem predictor-corrector"]
    for target in targets[regime]:
        pw, pnote = cost_at(pc, target)
        line = [f"at η_r error {target:g}: fixed step {pnote}{pw:.1f} s" if pw else f"at η_r error {target:g}: fixed step {pnote}"]
        for name, pts in curves.items():
            if name.startswith("lfdem"): continue
            w, note = cost_at(pts, target)
            if w is None: line.append(f"{name} {note}")
            else: line.append(f"{name} {note}{w:.1f} s" + (f" = {note}{w / pw:.2f}x" if pw else ""))
        print("- " + "; ".join(line))
PY
