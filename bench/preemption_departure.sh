#!/usr/bin/env bash
# Benchmark: how far does a run resumed from a SIGTERM checkpoint depart from the uninterrupted
# run, over a long run (issue 27, item 6)? And is that departure larger than the run's own error?
#
# What it does: one case (default: LF_DEM's n = 64 PRL system, φ = 0.56, μ = 1, k_n = 5e4,
# Γ̇ = 1, thickened within 0.2 strain; bdf at RTOL) runs to STRAIN three ways:
#   whole  uninterrupted, no checkpoint after the start;
#   tight  the same at RTOL/10 (the whole run's own error is |whole - tight|);
#   cut-F  the same as whole, sent SIGTERM at the fraction F of the whole run's wall time
#          (FRACTIONS), which lands at whatever step the machine reached, then `oobleck restart`.
# It prints, per cut, the strain of its checkpoint and the largest relative departure of η_r from
# the whole run in windows of strain after the checkpoint (AFTER: 0-0.05, 0.05-0.1, ...), and
# beside it the largest |whole - tight| / whole over the same rows. Then the scale of η_r's own
# fluctuations (the standard deviation of the rows over the thickened part, over their mean).
# Read it: a resumed run is a valid run of the model with its integrator restarted at the
# checkpoint; its departure grows as any perturbation of size ~RTOL does in a chaotic flow. The
# claim docs/reliability.md states is that this departure stays within the run's own error
# (cut vs whole <= a few times tight vs whole) until both reach the fluctuations' size.
#
# Usage: bench/preemption_departure.sh [BUILD_DIR]
#   Environment: OUT (default out/bench-preemption), STRAIN (1.0), RTOL (1e-3), N (64),
#   FRACTIONS ("0.2 0.4 0.6"), JOBS (2), SET (more --set words for every run, e.g.
#   "--set integrator.events=exact"), KEEP=1 (reuse OUT's whole and tight runs and their wall time;
#   the cuts of FRACTIONS are made afresh, others are kept and not shown). The wall fraction lands the signal at a different step on a
#   busy machine; the table prints where each one landed.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
oobleck=$(cd "$(dirname "$build/oobleck")" 2>/dev/null && pwd)/oobleck
[ -x "$oobleck" ] || { echo "preemption_departure: $build/oobleck not found (build first, or give BUILD_DIR)" >&2; exit 2; }
out=${OUT:-out/bench-preemption}
[ "${KEEP:-0}" = 1 ] || rm -rf "$out"
mkdir -p "$out" && out=$(cd "$out" && pwd)
strain=${STRAIN:-1.0}
rtol=${RTOL:-1e-3}
fractions=${FRACTIONS:-"0.2 0.4 0.6"}
jobs=${JOBS:-2}
py=/usr/bin/python3
tight=$($py -c "print($rtol / 10)")
cat > "$out/case.toml" <<TOML
name = "preemption_departure"
base = "$here/../cases/prl2013/base.toml"
[system]
n = ${N:-64}
[contact]
kn = 5e4
[integrator]
rtol = $rtol
atol = $($py -c "print($rtol * 1e-3)")
[run]
strain = $strain
output_interval = 0.01
snapshot_interval = 1e6
checkpoint_interval = 1e6
TOML
# shellcheck disable=SC2086
run() { "$oobleck" run "$out/case.toml" --out "$out/$1" --quiet ${SET:-} "${@:2}"; }

if [ "${KEEP:-0}" = 1 ] && [ -f "$out/wall" ]; then
  wall=$(cat "$out/wall")
else
  start=$(date +%s.%N)
  run whole &
  whole=$!
  run tight --set integrator.rtol="$tight" --set integrator.atol="$($py -c "print($tight * 1e-3)")" &
  wait "$whole"
  wall=$($py -c "import time; print(time.time() - $start)")
  wait
  echo "$wall" > "$out/wall"
fi
echo "whole run: $wall s wall (with the tight run beside it)"

cut_one() {  # fraction: SIGTERM at that fraction of the whole run's wall time, then restart
  local f=$1 rc=0
  rm -rf "$out/cut-$f"
  # shellcheck disable=SC2086
  "$oobleck" run "$out/case.toml" --out "$out/cut-$f" --quiet ${SET:-} &  # not through run(): $! must be oobleck
  local pid=$!
  sleep "$($py -c "print($f * $wall)")"
  kill -TERM "$pid" 2>/dev/null || true
  wait "$pid" || rc=$?
  [ "$rc" = 130 ] || { echo "cut-$f: exit $rc, not 130 (the run ended before the signal?)" >&2; return 0; }
  "$oobleck" restart "$out/cut-$f/run.h5" --quiet
}
for f in $fractions; do
  cut_one "$f" &
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n; done
done
wait
"$py" "$here/preemption_departure.py" "$out" $fractions
