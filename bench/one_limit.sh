#!/usr/bin/env bash
# Benchmark: one model, one limit (issue 24, item 4). Does every integrator converge to one answer?
#
# What it shows: per state, a matrix of every method and event mode at 3-4 tolerances from the same
# start, all against ONE common reference: the tightest finished run of the first method in
# REFERENCE that has one (default: bdf exact events at the smallest rtol, then LF_DEM's scheme at
# the smallest disp_max); the table names it. One line per run: method, event mode / scheme,
# tolerance, whether it finished, wall seconds and steps (`oobleck info --json`: stats), the
# relative error of the window mean of η_r (rows after the first, the shared start) and the
# largest relative error of a row (rows after the first two), against the reference. A run
# stopped at MAX_WALL is "stopped" with the strain it reached, never a number against the
# reference. Then the pairwise block: the tightest finished run of each method / mode against the
# reference, and the largest disagreement between any two of them, with issue 24's "Done when"
# bounds (thickened: mean <= 1e-4, rows <= 5e-4; onset: rows <= 1e-3). Read the matrix down a
# method: its errors should fall with its tolerance, with no floor, towards the same limit.
# States (STATES, default all four):
#   thickened256_1e5, _1e6, _1e7: tests/regression/data/n256_thickened.dat (LF_DEM's n = 256,
#     φ = 0.56 file sheared to strain 0.3), k_n = 1e5 / 1e6 / 1e7, k_t = k_n/2, μ = 1, t_n = 1e-3,
#     λ_D = 0.05, Γ̇ = 1, tangential lubrication, LF_DEM's sharp range cut-off (cutoff_width = 0);
#     a window of WINDOW strain (0.002), rows every 2e-4 (WINDOW/10 when that is smaller).
#   onset: cases/crosscheck/dst_onset.toml (Γ̇ = 0.02, LF_DEM's model) over strain 0 to ONSET_STRAIN
#     (0.3), rows every 5e-3 (ONSET_STRAIN/10 when smaller).
# Methods (METHODS, default all; "bdf" means its three event modes): bdf-step-through,
# bdf-contacts, bdf-exact and bdf-dae at RTOLS (atol = 1e-3 rtol, as equal_accuracy.sh),
# backward-euler at dt BE_DTS, pc-oobleck and pc-lfdem (predictor-corrector, integrator.scheme)
# and euler at DISP_MAXES.
#
# Usage: bench/one_limit.sh [BUILD_DIR]
#   Environment: OUT (default out/bench-one-limit), JOBS (2: one process per core), STATES,
#   METHODS, RTOLS ("1e-3 1e-4 1e-5 1e-6"), BE_DTS ("1e-4 3e-5 1e-5"), DISP_MAXES
#   ("1e-3 1e-4 1e-5"), REFERENCE ("bdf-exact pc-lfdem"), MAX_WALL (seconds per run, 1800),
#   WINDOW, ONSET_STRAIN. Finished runs are reused, and so are runs stopped at a MAX_WALL at
#   least the current one (DIR.status); delete OUT to measure again. The full matrix is many
#   core-hours; a smoke test: WINDOW=0.0002 ONSET_STRAIN=0.002 RTOLS="1e-3 1e-4" DISP_MAXES=1e-3
#   BE_DTS=1e-4 JOBS=1 OUT=/tmp/one_limit_try bench/one_limit.sh build
#   The tables again, from the runs in OUT: bench/one_limit_table.py OUT BUILD_DIR/oobleck STATE...
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
oobleck=$(cd "$(dirname "$build/oobleck")" 2>/dev/null && pwd)/oobleck
[ -x "$oobleck" ] || { echo "one_limit: $build/oobleck not found (build first, or give BUILD_DIR)" >&2; exit 2; }
out=$(mkdir -p "${OUT:-out/bench-one-limit}" && cd "${OUT:-out/bench-one-limit}" && pwd)
jobs=${JOBS:-2}
states=${STATES:-"thickened256_1e5 thickened256_1e6 thickened256_1e7 onset"}
methods=${METHODS:-"bdf-step-through bdf-contacts bdf-exact bdf-dae backward-euler pc-oobleck pc-lfdem euler"}
methods=$(echo " $methods " | sed 's/ bdf / bdf-step-through bdf-contacts bdf-exact /g')
rtols=${RTOLS:-"1e-3 1e-4 1e-5 1e-6"}
be_dts=${BE_DTS:-"1e-4 3e-5 1e-5"}
disp_maxes=${DISP_MAXES:-"1e-3 1e-4 1e-5"}
reference=${REFERENCE:-"bdf-exact pc-lfdem"}
max_wall=${MAX_WALL:-1800}
window=${WINDOW:-0.002}
onset_strain=${ONSET_STRAIN:-0.3}
py=/usr/bin/python3

state_case() {  # state: writes its case file if needed, prints the case and its overrides
  case $1 in
    thickened256_*)
      local kn=${1#thickened256_}
      cat > "$out/$1.toml" <<TOML
name = "$1"
[system]
configuration = "$here/../tests/regression/data/n256_thickened.dat"
[flow]
shear_rate = 1
[hydrodynamics]
lubrication = "tangential"
cutoff_width = 0
[contact]
kn = $kn
kt = $($py -c "print(repr(float('$kn') / 2))")
mu = 1.0
relaxation_time = 1e-3
[repulsion]
length = 0.05
[integrator]
method = "bdf"
[run]
strain = $window
output_interval = $($py -c "print(min(2e-4, $window / 10))")
checkpoint_interval = 1e6
TOML
      echo "$out/$1.toml" ;;
    onset)
      echo "$here/../cases/crosscheck/dst_onset.toml --set run.strain=$onset_strain" \
        "--set run.output_interval=$($py -c "print(min(5e-3, $onset_strain / 10))") --set run.checkpoint_interval=1e6" ;;
    *) echo "one_limit: unknown state $1 (thickened256_<kn> or onset)" >&2; return 2 ;;
  esac
}

matrix() {  # method: one line per run, "name method mode tolerance-key tolerance overrides..."
  local m=$1 x
  case $m in
    bdf-step-through | bdf-contacts | bdf-exact | bdf-dae)
      local meth=bdf mode=${m#bdf-} ev=""
      [ "$m" = bdf-dae ] && { meth=bdf-dae; mode=–; }
      [ "$meth" = bdf ] && ev="--set integrator.events=$mode"
      for x in $rtols; do
        echo "$m-$x $meth $mode rtol $x --set integrator.method=$meth $ev --set integrator.rtol=$x" \
          "--set integrator.atol=$($py -c "print($x * 1e-3)")"
      done ;;
    backward-euler)
      for x in $be_dts; do echo "$m-$x $m – dt $x --set integrator.method=$m --set integrator.dt=$x"; done ;;
    pc-oobleck | pc-lfdem)
      for x in $disp_maxes; do
        echo "$m-$x predictor-corrector ${m#pc-} disp_max $x --set integrator.method=predictor-corrector" \
          "--set integrator.scheme=${m#pc-} --set integrator.disp_max=$x"
      done ;;
    euler)
      for x in $disp_maxes; do echo "$m-$x $m – disp_max $x --set integrator.method=$m --set integrator.disp_max=$x"; done ;;
    *) echo "one_limit: unknown method $m" >&2; return 2 ;;
  esac
}

finished() { [ -f "$1/run.h5" ] && "$oobleck" info "$1/run.h5" 2>/dev/null | grep -q "(finished)"; }
run_one() {  # dir case-and-overrides...: one run under MAX_WALL; a stopped or failed run is marked in DIR.status
  local dir=$1 rc=0 what cap
  shift
  finished "$dir" && { rm -f "$dir.status"; return 0; }
  if [ -f "$dir.status" ]; then
    read -r what cap < "$dir.status"
    [ "$what" = stopped ] && awk "BEGIN { exit !($cap >= $max_wall) }" && return 0
  fi
  timeout --kill-after=120 "$max_wall" "$oobleck" run "$@" --out "$dir" --force --quiet 2> "$dir.err" || rc=$?
  if [ "$rc" = 0 ]; then rm -f "$dir.status"
  elif [ "$rc" = 124 ] || [ "$rc" = 137 ]; then echo "stopped $max_wall" > "$dir.status"
  else echo "failed $rc" > "$dir.status"; echo "one_limit: $dir exit $rc (see $dir.err)" >&2; fi
}
export -f run_one finished
export out oobleck max_wall

declare -A case_of  # state: its case file and overrides (each case file written once, before any run)
for state in $states; do
  case_of[$state]=$(state_case "$state")
  mkdir -p "$out/$state"
  for m in $methods; do matrix "$m"; done > "$out/$state/matrix.txt"
  cut -d' ' -f1-5 "$out/$state/matrix.txt" > "$out/$state/runs.txt"
done
{  # the reference candidates (each REFERENCE method's smallest tolerance) first, then the rest
  for state in $states; do
    for r in $reference; do grep "^$r-" "$out/$state/matrix.txt" | sort -g -k5 | head -1 || true; done | sed "s|^|$state |"
  done
  for state in $states; do sed "s|^|$state |" "$out/$state/matrix.txt"; done
} | awk '!seen[$0]++' | while read -r state name _ _ _ _ overrides; do
  echo "run_one $out/$state/$name ${case_of[$state]} $overrides"
done | xargs -d '\n' -P "$jobs" -I{} bash -c '{}'

REFERENCE=$reference "$py" "$here/one_limit_table.py" "$out" "$oobleck" $states
