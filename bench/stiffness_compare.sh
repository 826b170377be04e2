#!/usr/bin/env bash
# Benchmark: BDF against the accurate predictor-corrector as the contacts stiffen (issue 9).
#
# What it shows: per thickened state and k_n (k_t = k_n/2), from the same start, BDF (the
# default step-through) and oobleck's predictor-corrector (its default scheme, stability cap on),
# each at equal accuracy: the largest rtol of RTOLS and the largest disp_max of DISP_MAXES (each
# tried largest first) whose η_r error is <= TOLERANCE against the method's own tight reference
# (BDF at REFERENCE_RTOL, the predictor-corrector at REFERENCE_DISP_MAX). Each against its own
# limit, because the two limits differ by a model difference (the predictor-corrector projects
# a sliding stretch onto the Coulomb cone at every step, BDF relaxes it onto the cone over t_n;
# docs/numerics.md), printed as "limits differ". The η_r error is the relative error of the
# window mean of η_r (rows after the first), in brackets the largest relative deviation of a
# row. Wall seconds and steps are per unit strain. A run stopped at MAX_WALL gives a lower bound
# on its cost (">=", error not measured) and ends its search (a smaller step is never cheaper).
# Then the power-law exponents of wall and steps per unit strain against k_n (least squares on
# log-log, measured points only) and the cost ratio predictor-corrector / BDF at each k_n.
# States (STATES, default "n96 n256"):
#   n96:  cases/quickstart.toml (n = 96, φ = 0.56, seed 1, μ = 1, Γ̇ = 1, BDF rtol 1e-3, atol 1e-6)
#         sheared to strain 0.3 at its k_n = 5e4 (made once into OUT/n96_preshear), then its
#         model over a window of N96_WINDOW (0.01);
#   n256: tests/regression/data/n256_thickened.dat (the LF_DEM n = 256, φ = 0.56 file sheared to
#         strain 0.3 at k_n = 1e5) with bench/dst512.toml's model (μ = 1, λ_D = 0.05, BDF rtol
#         1e-3, atol 1e-6), window N256_WINDOW (0.002).
# The contacts keep the pre-shear's overlaps at the start; raising k_n there is the protocol of
# issue 9 (a stiffness-sensitivity run from one state).
#
# Usage: bench/stiffness_compare.sh [BUILD_DIR]
#   Environment: OUT (default out/bench-stiffness-compare), JOBS (2: one process per core; the
#   runs of one state and k_n go one after another), KNS (default "1e4 1e5 1e6 1e7 1e8 1e9"),
#   RTOLS ("1e-3 1e-4"), DISP_MAXES ("1e-3 3e-4 1e-4 3e-5"), TOLERANCE (1e-3), REFERENCE_RTOL
#   (1e-5), REFERENCE_DISP_MAX (1e-5), MAX_WALL
#   (seconds per run, 600), STATES, N96_WINDOW, N256_WINDOW. Finished runs are reused: delete
#   OUT to measure again. Measured: bench/README.md ("stiffness_compare.sh").
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
oobleck=$build/oobleck
[ -x "$oobleck" ] || { echo "stiffness_compare: $oobleck not found (build first, or give BUILD_DIR)" >&2; exit 2; }
out=$(mkdir -p "${OUT:-out/bench-stiffness-compare}" && cd "${OUT:-out/bench-stiffness-compare}" && pwd)
jobs=${JOBS:-2}
kns=${KNS:-"1e4 1e5 1e6 1e7 1e8 1e9"}
rtols=${RTOLS:-"1e-3 1e-4"}
disp_maxes=${DISP_MAXES:-"1e-3 3e-4 1e-4 3e-5"}
reference_disp_max=${REFERENCE_DISP_MAX:-1e-5}
tolerance=${TOLERANCE:-1e-3}
reference_rtol=${REFERENCE_RTOL:-1e-5}
max_wall=${MAX_WALL:-600}
states=${STATES:-"n96 n256"}

state_case() {  # state: its window's case file, the state's own case (model, integrator) as base
  if [ "$1" = n96 ]; then base=$here/../cases/quickstart.toml; cfg=$out/n96_preshear/run.h5; w=${N96_WINDOW:-0.01}
  else base=$here/dst512.toml; cfg=$here/../tests/regression/data/n256_thickened.dat; w=${N256_WINDOW:-0.002}; fi
  cat > "$out/$1.toml" <<TOML
name = "$1"
base = "$base"
[system]
configuration = "$cfg"
[run]
strain = $w
output_interval = $(/usr/bin/python3 -c "print($w / 10)")
checkpoint_interval = 1e6
TOML
}

finished() { [ -f "$1/run.h5" ] && "$oobleck" info "$1/run.h5" 2>/dev/null | grep -q "(finished)"; }
stopped() { [ -f "$1.wall" ] && [ "$(cat "$1.wall")" = stopped ]; }
run_one() {  # dir overrides...: one run under MAX_WALL (a stopped run is kept, marked)
  local dir=$1
  shift
  finished "$dir" && return 0
  stopped "$dir" && return 0
  local rc=0
  timeout "$max_wall" "$oobleck" run "$@" --out "$dir" --force --quiet 2> "$dir.err" || rc=$?
  if [ "$rc" = 124 ]; then echo stopped > "$dir.wall"; elif [ "$rc" != 0 ]; then echo "stiffness_compare: $dir exit $rc" >&2; fi
}
eta_error() {  # run reference: the window-mean error of η_r against the reference (bench/window_error.py)
  /usr/bin/python3 "$here/window_error.py" "$1/run.h5" "$2/run.h5"
}
passes() {  # run reference: exit 0 if both finished and the run is within TOLERANCE of it
  finished "$1" && finished "$2" &&
    /usr/bin/python3 -c "import sys; sys.exit(0 if float('$(eta_error "$1" "$2")') <= $tolerance else 1)"
}
state_kn() {  # state kn: each method's search, its reference when needed, one run after another
  local state=$1 kn=$2 d=$out/$1/kn$2
  mkdir -p "$d"
  local k=(--set contact.kn="$kn" --set contact.kt="$(/usr/bin/python3 -c "print(repr(float('$kn') / 2))")")
  local pc=(--set integrator.method='"predictor-corrector"')
  for r in $rtols; do
    run_one "$d/bdf-$r" "$out/$state.toml" "${k[@]}" --set integrator.rtol="$r" \
      --set integrator.atol="$(/usr/bin/python3 -c "print(min($r * 1e-3, 1e-6))")"
    stopped "$d/bdf-$r" && break
    run_one "$d/bdf-ref" "$out/$state.toml" "${k[@]}" --set integrator.rtol="$reference_rtol" \
      --set integrator.atol="$(/usr/bin/python3 -c "print($reference_rtol * 1e-3)")"
    finished "$d/bdf-ref" || break
    passes "$d/bdf-$r" "$d/bdf-ref" && break
  done
  for dm in $disp_maxes; do  # a stopped run bounds the cost: the reference is not needed
    run_one "$d/pc-$dm" "$out/$state.toml" "${k[@]}" "${pc[@]}" --set integrator.disp_max="$dm"
    stopped "$d/pc-$dm" && break
    run_one "$d/pc-ref" "$out/$state.toml" "${k[@]}" "${pc[@]}" --set integrator.disp_max="$reference_disp_max"
    finished "$d/pc-ref" || break
    passes "$d/pc-$dm" "$d/pc-ref" && break
  done
}
export -f run_one finished stopped eta_error passes state_kn
export here out oobleck max_wall rtols disp_maxes tolerance reference_rtol reference_disp_max

for state in $states; do
  if [ "$state" = n96 ] && ! finished "$out/n96_preshear"; then
    "$oobleck" run "$here/../cases/quickstart.toml" --set run.strain=0.3 --out "$out/n96_preshear" --force --quiet
  fi
  state_case "$state"
done
for state in $states; do for kn in $kns; do echo "state_kn $state $kn"; done; done | xargs -P "$jobs" -I{} bash -c '{}'

/usr/bin/python3 - "$out" "$states" "$kns" "$rtols" "$disp_maxes" "$tolerance" "$max_wall" "$here" <<'PY'
import math, os, sys, h5py, numpy as np
sys.path.insert(0, sys.argv[8])
from window_error import window_errors
out, states, kns, rtols, disps, tol = sys.argv[1], *[a.split() for a in sys.argv[2:6]], float(sys.argv[6])
max_wall = float(sys.argv[7])  # a stopped run whose checkpoint has no wall time: it ran this long
def load(path):  # the run's rows, strain done, wall, steps; finished? stopped at MAX_WALL?
    try:
        f = h5py.File(f"{path}/run.h5", "r")
    except OSError:
        return None
    t = f["timeseries"]
    s = np.array(t["strain"])
    r = dict(eta=np.array(t["viscosity"]), strain=float(s[-1] - s[0]) if len(s) > 1 else 0.0,
             wall=float(t["wall_seconds"][-1]), steps=int(t["steps"][-1]),
             done=f.attrs["status"] in ("finished", b"finished"), stopped=os.path.exists(f"{path}.wall"))
    if r["stopped"] and "checkpoint" in f:  # stopped at MAX_WALL: its checkpoint is at the last step it took
        c = f["checkpoint"]
        r.update(strain=float(c.attrs["strain"]) - float(f.attrs["start_strain"]),
                 wall=float(c["stats"].attrs["wall_seconds"]) or max_wall, steps=int(c["stats"].attrs["steps"]))
    return r
def errors(r, ref):
    return window_errors(r["eta"], ref["eta"]) if r["done"] and ref["done"] else (math.nan, math.nan)
def choose(d, prefix, steps, ref):  # the largest step within tolerance: (step, run, note) or None
    for x in steps:
        r = load(f"{d}/{prefix}-{x}")
        if r is None: continue
        if r["stopped"]: return x, r, ">="
        if not r["done"]: continue
        if ref is None or not ref["done"]: return x, r, "unchecked "
        if errors(r, ref)[0] <= tol: return x, r, ""
    first = load(f"{d}/{prefix}-{steps[0]}")
    return (steps[0], first, "out ") if first and first["done"] else None  # none within: the largest, marked
def cell(choice, ref):
    if choice is None: return "none within tolerance | | | |", None
    x, r, note = choice
    flag = ""
    per, spu = r["wall"] / max(r["strain"], 1e-300), r["steps"] / max(r["strain"], 1e-300)
    if note == ">=": err = f"stopped at strain {r['strain']:.2g}"
    elif note == "out ": err = "%.1e [%.1e], out of tolerance" % errors(r, ref); note = ""; flag = "†"
    elif ref and ref["done"]: err = "%.1e [%.1e]" % errors(r, ref)
    else: err = "reference stopped"
    return f"{x} | {note}{per:.3g} | {note}{spu:.3g} | {err} |", (per, spu, note, flag)
def fit(x, y):
    return float(np.polyfit(np.log(x), np.log(y), 1)[0]) if len(x) > 1 else math.nan
for state in states:
    print(f"\n## {state}: per unit strain, each method at its largest step within {tol:g} of its own tight "
          "reference (η_r error: window mean [largest row])")
    print("| k_n | η_r (BDF ref) | limits differ | BDF ref wall/strain | BDF rtol | BDF wall/strain | BDF steps/strain | BDF error "
          "| PC disp_max | PC wall/strain | PC steps/strain | PC error | PC / BDF |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    fits = {"bdf": ([], [], [], []), "pc": ([], [], [], [])}
    for kn in kns:
        d = f"{out}/{state}/kn{kn}"
        bref, pref = load(f"{d}/bdf-ref"), load(f"{d}/pc-ref")
        if not bref or not bref["done"]:
            print(f"| {kn} | BDF reference did not finish | | | | | | | | | | | |"); continue
        diff = "%.1e" % errors(pref, bref)[0] if pref and pref["done"] else "–"
        bcell, b = cell(choose(d, "bdf", rtols, bref), bref)
        pcell, p = cell(choose(d, "pc", disps, pref), pref)
        ratio = f"{p[2]}{p[0] / b[0]:.3g}{b[3]}{p[3]}" if b and p and not b[2] else "–"
        for key, v in (("bdf", b), ("pc", p)):
            if v and not v[2]:
                fits[key][0].append(float(kn)); fits[key][1].append(v[0]); fits[key][2].append(v[1]); fits[key][3].append(v[3])
        print(f"| {kn} | {bref['eta'][1:].mean():.4g} | {diff} | {bref['wall'] / bref['strain']:.3g} | {bcell} {pcell} {ratio} |")
    for key, name in (("bdf", "BDF"), ("pc", "predictor-corrector")):
        x, w, st, marks = fits[key]
        print(f"{name}: wall/strain ∝ k_n^{fit(x, w):.2f}, steps/strain ∝ k_n^{fit(x, st):.2f} "
              f"(measured points k_n = {', '.join(f'{v:g}{m}' for v, m in zip(x, marks)) or 'none'})")
    print("†: no step of the list was within tolerance of the method's own reference; its largest step is shown")
PY
