#!/bin/bash
# sweep.csv and analysis/ give the same steady statistics of a run, to the last digit.
#
# Usage: summary_agreement_test.sh OOBLECK_BINARY ANALYSIS_DIR
# Sweeps two tiny runs (n = 48, strain 0.1; seconds), then reads each run's /summary with
# analysis/oobleck_analysis.py under /usr/bin/python3 and checks that every statistic cell of
# sweep.csv (each summary quantity's mean and _err, samples, viscosity_drift_sigmas,
# max_overlap_peak, flags) is the text Python prints for it. Then the same after
# `oobleck summarize --skip-fraction 0.25` and `sweep --collect-only --skip-fraction 0.25`;
# that Python refuses a window the file does not hold; and that a file from before /summary
# reads in C++ (info), is skipped by Python with a warning naming `oobleck summarize`, and
# agrees again once summarized. Exits non-zero with a message on the first failure.
set -u
fail() { echo "summary_agreement_test: FAIL: $*" >&2; exit 1; }
[ $# -eq 2 ] || fail "usage: $0 OOBLECK_BINARY ANALYSIS_DIR"
oobleck=$1 analysis=$2 python=/usr/bin/python3  # Debian's, as the scripts' shebang
"$python" -c "import numpy, h5py" 2>/dev/null || fail "$python cannot import numpy and h5py"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/oobleck_summary_test.XXXXXX") || fail "cannot create a temporary folder"
trap 'rm -rf "$tmp"' EXIT
export MPLCONFIGDIR="$tmp/mplconfig"

cp "$(dirname "$0")/tiny_case.toml" "$tmp/tiny.toml" || fail "tests/analysis/tiny_case.toml missing"
cat > "$tmp/grid.toml" <<'TOML'
name = "summary_agreement"
base = "tiny.toml"
[grid]
"flow.shear_rate" = [0.5, 2.0]
TOML
root="$tmp/sweep"
"$oobleck" sweep "$tmp/grid.toml" --out "$root" --jobs 2 --quiet > "$tmp/sweep.log" 2>&1 ||
  { cat "$tmp/sweep.log" >&2; fail "oobleck sweep failed"; }

agree() {  # agree [SKIP BLOCKS]: every statistic cell of sweep.csv is Python's text for it
  PYTHONPATH="$analysis" "$python" - "$root" "$@" <<'PY'
import csv, pathlib, sys
import oobleck_analysis as oa
root = pathlib.Path(sys.argv[1])
window = (float(sys.argv[2]), int(sys.argv[3])) if len(sys.argv) > 3 else (None, None)
rows = list(csv.DictReader(open(root / "sweep.csv")))
assert len(rows) == 2, rows
cells = 0
for table in rows:
    run = oa.open_run(root / table["run"])
    row = oa.run_row(run, *window)
    python = {c: oa.number_text(row[c]) for c in row if c in run.summary or c[:-4] in run.summary}
    python["samples"] = oa.number_text(float(run.summary["viscosity"].samples))
    for c in ("viscosity_drift_sigmas", "max_overlap_peak"):
        python[c] = oa.number_text(row[c])
    python["flags"] = row["flags"]
    compared = [c for c in table if c in python]
    for c in compared:
        assert table[c] == python[c], f"{table['run']}: {c}: sweep.csv {table[c]!r}, analysis/ {python[c]!r}"
    summary_cells = [c for c in table if c.endswith("_err")]
    assert len(compared) >= 2 * len(summary_cells) + 4, (compared, summary_cells)
    cells += len(compared)
print(f"{cells} cells agree")
PY
}
agree > "$tmp/agree.log" 2>&1 || { cat "$tmp/agree.log" >&2; fail "sweep.csv and analysis/ disagree"; }

# Another window: summarize writes it, sweep collects over it, and the two agree again.
run1=$(ls -d "$root"/*/ | head -n 1)
"$oobleck" summarize --skip-fraction 0.25 "$root"/*/ > "$tmp/summarize.log" 2>&1 ||
  { cat "$tmp/summarize.log" >&2; fail "oobleck summarize failed"; }
"$oobleck" sweep "$tmp/grid.toml" --out "$root" --collect-only --skip-fraction 0.25 --quiet > "$tmp/sweep.log" 2>&1 ||
  { cat "$tmp/sweep.log" >&2; fail "oobleck sweep --collect-only failed"; }
agree 0.25 8 > "$tmp/agree.log" 2>&1 || { cat "$tmp/agree.log" >&2; fail "disagree over skip fraction 0.25"; }
PYTHONPATH="$analysis" "$python" - "$run1" <<'PY' || fail "Python did not refuse a window the file does not hold"
import sys
import oobleck_analysis as oa
run = oa.open_run(sys.argv[1])
try:
    run.steady("viscosity", 0.5, 8)
except oa.SummaryError as e:
    assert "oobleck summarize --skip-fraction 0.5 --blocks 8" in str(e), e
else:
    raise SystemExit("run.steady over 0.5 of a file summarised over 0.25 did not raise")
PY

# A file from before /summary: C++ reads it, Python skips it and says how to add it.
"$python" -c "import h5py, sys; del h5py.File(sys.argv[1] + '/run.h5', 'a')['summary']" "$run1" ||
  fail "cannot remove /summary"
"$oobleck" info "$run1/run.h5" > "$tmp/info.log" 2>&1 || { cat "$tmp/info.log" >&2; fail "info of a file without /summary"; }
PYTHONPATH="$analysis" "$python" - "$run1" > "$tmp/old.log" 2>&1 <<'PY' || { cat "$tmp/old.log" >&2; fail "old file"; }
import sys
import oobleck_analysis as oa
assert oa.collect_rows([sys.argv[1] + "/run.h5"]) == []
PY
grep -q "oobleck summarize" "$tmp/old.log" || { cat "$tmp/old.log" >&2; fail "no warning naming oobleck summarize"; }
"$oobleck" summarize --skip-fraction 0.25 "$run1" > "$tmp/summarize.log" 2>&1 ||
  { cat "$tmp/summarize.log" >&2; fail "oobleck summarize of an old file failed"; }
agree 0.25 8 > "$tmp/agree.log" 2>&1 || { cat "$tmp/agree.log" >&2; fail "disagree after summarizing an old file"; }
echo "summary_agreement_test: sweep.csv and analysis/ agree ($(cat "$tmp/agree.log"))"
