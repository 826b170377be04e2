#!/usr/bin/env bash
# Benchmark: BDF against the accurate predictor-corrector as the contacts stiffen (issue 9).
#
# What it shows: per thickened state and k_n (k_t = k_n/2), from the same start,
#   - BDF at rtol 1e-3 (the default step-through) and a tight BDF reference (REFERENCE_RTOL);
#   - oobleck's predictor-corrector (its default scheme, stability cap on) at the largest
#     disp_max of DISP_MAXES (tried largest first) whose η_r error is <= TOLERANCE;
# each with wall seconds per unit strain, steps per unit strain and its η_r error against the
# reference: the relative error of the window mean of η_r (rows after the first), and in
# brackets the largest relative deviation of a row. A predictor-corrector run stopped at
# MAX_WALL gives a lower bound on its cost (">="; its error is not measured) and ends the search:
# a smaller disp_max is never cheaper. Then the power-law exponents of wall and steps per unit
# strain against k_n (least squares on log-log; the predictor-corrector's over its measured
# points only) and the cost ratio predictor-corrector / BDF at each k_n.
# States (STATES, default "n96 n256"):
#   n96:  the quickstart system (n = 96, φ = 0.56, seed 1, μ = 1, Γ̇ = 1) sheared by BDF to strain
#         0.3 at its k_n = 5e4 (made once into OUT/n96_preshear), window N96_WINDOW (0.01);
#   n256: tests/regression/data/n256_thickened.dat (the LF_DEM n = 256, φ = 0.56 file sheared to
#         strain 0.3 at k_n = 1e5), repulsion length 0.05, atol 1e-6, window N256_WINDOW (0.002).
# The contacts keep the pre-shear's overlaps at the start; raising k_n there is the protocol of
# issue 9 (a stiffness-sensitivity run from one state).
#
# Usage: bench/stiffness_compare.sh [BUILD_DIR]
#   Environment: OUT (default out/bench-stiffness-compare), JOBS (2: one process per core; the
#   runs of one state and k_n go one after another), KNS (default "1e4 1e5 1e6 1e7 1e8 1e9"),
#   DISP_MAXES ("1e-3 3e-4 1e-4 3e-5"), TOLERANCE (1e-3), REFERENCE_RTOL (1e-5), MAX_WALL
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
disp_maxes=${DISP_MAXES:-"1e-3 3e-4 1e-4 3e-5"}
tolerance=${TOLERANCE:-1e-3}
reference_rtol=${REFERENCE_RTOL:-1e-5}
max_wall=${MAX_WALL:-600}
states=${STATES:-"n96 n256"}

cat > "$out/n96_preshear.toml" <<TOML
name = "n96_preshear"
[system]
n = 96
phi = 0.56
seed = 1
[flow]
shear_rate = 1.0
[contact]
kn = 5e4
mu = 1.0
[integrator]
method = "bdf"
rtol = 1e-3
atol = 1e-6
[run]
strain = 0.3
output_interval = 0.01
checkpoint_interval = 0.1
TOML
state_case() {  # state: its window's case file
  if [ "$1" = n96 ]; then cfg=$out/n96_preshear/run.h5; atol=1e-6; rep=""; w=${N96_WINDOW:-0.01}
  else cfg=$here/../tests/regression/data/n256_thickened.dat; atol=1e-6; rep=$'[repulsion]\nlength = 0.05'; w=${N256_WINDOW:-0.002}; fi
  cat > "$out/$1.toml" <<TOML
name = "$1"
[system]
configuration = "$cfg"
[flow]
shear_rate = 1.0
[contact]
mu = 1.0
$rep
[integrator]
method = "bdf"
rtol = 1e-3
atol = $atol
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
eta_error() {  # run reference: the window-mean error of η_r against the reference
  /usr/bin/python3 - "$1/run.h5" "$2/run.h5" <<'PY'
import sys, h5py, numpy as np
a, b = (np.array(h5py.File(p, "r")["timeseries/viscosity"]) for p in sys.argv[1:3])
n = min(len(a), len(b))
print(abs(a[1:n].mean() - b[1:n].mean()) / abs(b[1:n].mean()) if n > 1 and len(a) == len(b) else "nan")
PY
}
state_kn() {  # state kn: reference, BDF, then the predictor-corrector search, one after another
  local state=$1 kn=$2 d=$out/$1/kn$2
  mkdir -p "$d"
  local k=(--set contact.kn="$kn" --set contact.kt="$(/usr/bin/python3 -c "print(repr(float('$kn') / 2))")")
  run_one "$d/bdf-ref" "$out/$state.toml" "${k[@]}" --set integrator.rtol="$reference_rtol" \
    --set integrator.atol="$(/usr/bin/python3 -c "print($reference_rtol * 1e-3)")"
  run_one "$d/bdf" "$out/$state.toml" "${k[@]}"
  finished "$d/bdf-ref" || return 0
  for dm in $disp_maxes; do
    run_one "$d/pc-$dm" "$out/$state.toml" "${k[@]}" --set integrator.method='"predictor-corrector"' \
      --set integrator.disp_max="$dm"
    stopped "$d/pc-$dm" && break
    finished "$d/pc-$dm" || continue
    /usr/bin/python3 -c "import sys; sys.exit(0 if float('$(eta_error "$d/pc-$dm" "$d/bdf-ref")') <= $tolerance else 1)" && break
  done
}
export -f run_one finished stopped eta_error state_kn
export out oobleck max_wall disp_maxes tolerance reference_rtol

for state in $states; do
  if [ "$state" = n96 ] && ! finished "$out/n96_preshear"; then
    "$oobleck" run "$out/n96_preshear.toml" --out "$out/n96_preshear" --force --quiet
  fi
  state_case "$state"
done
for state in $states; do for kn in $kns; do echo "state_kn $state $kn"; done; done | xargs -P "$jobs" -I{} bash -c '{}'

/usr/bin/python3 - "$out" "$states" "$kns" "$disp_maxes" "$tolerance" <<'PY'
import math, os, sys, h5py, numpy as np
out, states, kns, disps, tol = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), sys.argv[4].split(), float(sys.argv[5])
def load(path):  # rows, strain done, wall, steps, finished?, stopped at MAX_WALL?
    try:
        f = h5py.File(f"{path}/run.h5", "r")
    except OSError:
        return None
    t = f["timeseries"]
    s = np.array(t["strain"])
    return dict(eta=np.array(t["viscosity"]), strain=float(s[-1] - s[0]) if len(s) > 1 else 0.0,
                wall=float(t["wall_seconds"][-1]), steps=int(t["steps"][-1]),
                done=f.attrs["status"] in ("finished", b"finished"), stopped=os.path.exists(f"{path}.wall"))
def errors(r, ref):
    n = min(len(r["eta"]), len(ref["eta"]))
    if not r["done"] or n < 2: return math.nan, math.nan
    a, b = r["eta"][1:n], ref["eta"][1:n]
    return abs(a.mean() - b.mean()) / abs(b.mean()), float(np.max(np.abs(a - b) / np.abs(b)))
def fit(x, y):
    if len(x) < 2: return math.nan
    return float(np.polyfit(np.log(x), np.log(y), 1)[0])
for state in states:
    print(f"\n## {state}: per unit strain; η_r error against BDF rtol reference (window mean [largest row])")
    print("| k_n | η_r ref | ref wall/strain | BDF wall/strain | BDF steps/strain | BDF error | PC disp_max | PC wall/strain | PC steps/strain | PC error | PC / BDF |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    bx, bw, bs, px, pw, ps = [], [], [], [], [], []
    for kn in kns:
        d = f"{out}/{state}/kn{kn}"
        ref, bdf = load(f"{d}/bdf-ref"), load(f"{d}/bdf")
        if not ref or not bdf or not ref["done"] or not bdf["done"]:
            print(f"| {kn} | reference or BDF did not finish |"); continue
        e, m = errors(bdf, ref)
        bpu, bspu = bdf["wall"] / bdf["strain"], bdf["steps"] / bdf["strain"]
        bx.append(float(kn)); bw.append(bpu); bs.append(bspu)
        chosen, note = None, "none passed"
        for dm in disps:
            r = load(f"{d}/pc-{dm}")
            if r is None: continue
            if r["stopped"]:
                chosen, note = (dm, r), ">="; break
            pe, _ = errors(r, ref)
            if pe <= tol: chosen, note = (dm, r), ""; break
        row = f"| {kn} | {ref['eta'][1:].mean():.4g} | {ref['wall'] / ref['strain']:.3g} | {bpu:.3g} | {bspu:.3g} | {e:.1e} [{m:.1e}] |"
        if chosen is None:
            print(row + f" {note} | | | | |"); continue
        dm, r = chosen
        ppu, pspu = r["wall"] / max(r["strain"], 1e-300), r["steps"] / max(r["strain"], 1e-300)
        pe, pm = errors(r, ref)
        err = "stopped at " + f"strain {r['strain']:.2g}" if note else f"{pe:.1e} [{pm:.1e}]"
        if not note: px.append(float(kn)); pw.append(ppu); ps.append(pspu)
        print(row + f" {dm} | {note}{ppu:.3g} | {note}{pspu:.3g} | {err} | {note}{ppu / bpu:.3g} |")
    print(f"\nexponents (d log / d log k_n): BDF wall {fit(bx, bw):.2f}, steps {fit(bx, bs):.2f}; "
          f"predictor-corrector (measured points {', '.join(f'{x:g}' for x in px) or 'none'}) wall {fit(px, pw):.2f}, steps {fit(px, ps):.2f}")
PY
