#!/bin/bash
# analysis/lfdem_compare.py reads LF_DEM's data files by their header's names and overlays them
# on oobleck runs.
#
# Usage: lfdem_compare_test.sh OOBLECK_BINARY ANALYSIS_DIR LFDEM_DATA_DIR
# 1. Made-up LF_DEM files (always): columns found by name in any order, a name spanning
#    several columns, 5φ/2 added from the VF line, a missing name or a short row refused,
#    and the script's CSV of two files whose η_r differ by exactly 10 %.
# 2. The shipped reference series (LFDEM_DATA_DIR/reference, read-only; the test exits 77 =
#    skipped after part 1 if absent): the README's numbers read back from the named columns,
#    and a 0.02-strain oobleck run from the same n = 256 file and parameters agrees with both
#    LF_DEM series to 0.5 % (measured 0.03 %: the same configuration, the same model).
set -u

fail() { echo "lfdem_compare_test: FAIL: $*" >&2; exit 1; }

[ $# -eq 3 ] || fail "usage: $0 OOBLECK_BINARY ANALYSIS_DIR LFDEM_DATA_DIR"
oobleck=$1
analysis=$2
data=$3
python=/usr/bin/python3
script="$analysis/lfdem_compare.py"
[ -x "$script" ] || fail "$script missing or not executable"
"$python" -c "import numpy, h5py, matplotlib" 2>/dev/null || fail "$python cannot import numpy, h5py and matplotlib"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/oobleck_lfdem_compare_test.XXXXXX") || fail "cannot create a temporary folder"
trap 'rm -rf "$tmp"' EXIT
export MPLCONFIGDIR="$tmp/mplconfig"

# --- 1. made-up files ---------------------------------------------------------------------
PYTHONPATH="$analysis" "$python" - "$tmp" <<'PY' || fail "made-up LF_DEM files"
import sys
import numpy as np
import lfdem_compare as lc

tmp = sys.argv[1]
def write(name, header, rows):
    with open(f"{tmp}/{name}", "w") as f:
        f.write(header)
        for r in rows:
            f.write(" ".join(repr(float(x)) for x in r) + " \n")
    return f"{tmp}/{name}"

# Columns in another order than LF_DEM 00fa7cc0 writes them, one spanning three columns.
header = ("# LF_DEM version test\n# np 10\n# VF 0.4\n# data in repulsion units.\n"
          "#1: contact number\n#2-4: shear strain\n#5: viscosity\n#6: cumulated shear strain\n#7: time\n")
strain = np.linspace(0, 0.5, 6)
eta = 10 + 20 * strain
rows = [[z, s, 0, 0, e, s, 2 * s] for z, s, e in zip(strain * 4, strain, eta)]
a = lc.read_lfdem(write("a.dat", header, rows))
assert a.n == 10 and a.phi == 0.4 and a.units == "repulsion" and a.meta["LF_DEM"] == "version test", a.meta
assert np.array_equal(a.strain, strain), a.strain
assert np.allclose(a.viscosity(), eta + 1.0), "5φ/2 = 1 not added to LF_DEM's viscosity"
assert a.column("shear strain").shape == (6, 3)
assert np.array_equal(a.column("Contact Number"), strain * 4)  # names are case-insensitive
try:
    a.column("frictional contact number")
    raise AssertionError("a missing column did not raise")
except KeyError as e:
    assert "a.dat" in str(e) and "frictional contact number" in str(e) and "viscosity" in str(e), e
# η_r of b is 1.1 times a's (both with 5φ/2): the comparison must say 10 % everywhere.
rows_b = [r[:4] + [1.1 * (r[4] + 1.0) - 1.0] + r[5:] for r in rows]
write("b.dat", header, rows_b)
for bad, text in (("short.dat", header + "1 2 3\n"), ("nostrain.dat", "#1: viscosity\n1\n")):
    with open(f"{tmp}/{bad}", "w") as f:
        f.write(text)
    try:
        lc.read_lfdem(f"{tmp}/{bad}")
        raise AssertionError(f"{bad} was read")
    except ValueError as e:
        assert bad in str(e), e
PY
"$script" --lfdem "$tmp/a.dat" "$tmp/b.dat" --out "$tmp/fig/made_up" > "$tmp/log" 2>&1 || { cat "$tmp/log" >&2; fail "lfdem_compare.py on made-up files"; }
for ext in png pdf csv; do [ -s "$tmp/fig/made_up.$ext" ] || fail "made_up.$ext missing"; done
"$python" - "$tmp/fig/made_up.csv" <<'PY' || fail "CSV of the made-up pair"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 1, rows
r = rows[0]
assert abs(float(r["mean_rel_diff_viscosity"]) - 0.1) < 1e-12 and abs(float(r["max_rel_diff_viscosity"]) - 0.1) < 1e-12, r
assert int(r["points"]) == 6 and float(r["to_strain"]) == 0.5, r
PY
"$script" --lfdem "$tmp/short.dat" --out "$tmp/fig/bad" > "$tmp/log" 2>&1
[ $? -eq 2 ] || fail "a malformed LF_DEM file did not exit 2"
grep -q "short.dat" "$tmp/log" || fail "the error does not name the file: $(cat "$tmp/log")"

# --- 2. the shipped reference series -------------------------------------------------------
ref="$data/reference"
coarse="$ref/N256_rate0.02_dispmax1e-3.dat"
fine="$ref/N256_rate0.02_dispmax1e-4.dat"
conf="$data/D3N256VF0.56Bidi1.4_0.5Cubic_7_.dat"
if [ ! -f "$coarse" ] || [ ! -f "$fine" ] || [ ! -f "$conf" ]; then
  echo "lfdem_compare_test: made-up files OK; $ref is absent: reference part skipped"
  exit 77
fi
PYTHONPATH="$analysis" "$python" - "$coarse" "$fine" <<'PY' || fail "reference series read back"
import sys
import numpy as np
import lfdem_compare as lc
coarse, fine = (lc.read_lfdem(p) for p in sys.argv[1:3])
for d in (coarse, fine):
    assert d.n == 256 and d.phi == 0.56 and d.units == "repulsion", (d.meta, d.units)
    assert len(d.strain) == 101 and np.allclose(d.strain, np.arange(101) * 0.01), d.strain[:3]
    assert np.all(d.column("shear rate") == 0.02)
    assert abs(d.column("viscosity")[0] - 19.1303) < 1e-9  # the same configuration at strain 0
# The README: 1e-3 stays unthickened (η 33-54, measured 32.2-54.4; 0.6-1.3 contacts over 0.4-1.0),
# 1e-4 thickens.
late = (coarse.strain >= 0.4 - 1e-9)
eta, z = coarse.column("viscosity")[late], coarse.column("contact number")[late]
assert 32 <= eta.min() and eta.max() <= 55 and 0.6 <= z.min() and z.max() <= 1.4, (eta.min(), eta.max(), z.min(), z.max())
mid = (fine.strain >= 0.55 - 1e-9) & (fine.strain <= 0.9 + 1e-9)
assert fine.column("viscosity")[mid].min() >= 230 and fine.column("contact number")[mid].min() >= 2.4  # measured 2.47
early = coarse.strain <= 0.1 + 1e-9
rel = np.abs(coarse.viscosity()[early] / fine.viscosity()[early] - 1)
assert rel.max() < 0.05, rel.max()  # README: the two agree to ~1-4 % up to strain 0.1
PY
cat > "$tmp/ref.toml" <<TOML
# LF_DEM's reference run (params_dispmax1e-3.txt in the reference folder) in oobleck's keys.
name = "lfdem_reference"
[system]
configuration = "$conf"
[flow]
shear_rate = 0.02
[hydrodynamics]
lubrication = "tangential"
regularization = 1e-3
max_gap = 0.5
cutoff_width = 0
[contact]
kn = 1e5
kt = 5e4
mu = 1
relaxation_time = 1e-3
[repulsion]
length = 0.05
[integrator]
method = "bdf"
rtol = 1e-3
[run]
strain = 0.02
output_interval = 0.01
TOML
"$oobleck" run "$tmp/ref.toml" --out "$tmp/run" --quiet --force > "$tmp/run.log" 2>&1 || { cat "$tmp/run.log" >&2; fail "oobleck run"; }
"$script" "$tmp/run" --lfdem "$coarse" "$fine" --out "$tmp/fig/reference" > "$tmp/log" 2>&1 || { cat "$tmp/log" >&2; fail "lfdem_compare.py on the reference"; }
for ext in png pdf csv; do [ -s "$tmp/fig/reference.$ext" ] || fail "reference.$ext missing"; done
"$python" - "$tmp/fig/reference.csv" <<'PY' || { cat "$tmp/log" >&2; fail "oobleck against LF_DEM over strain 0-0.02"; }
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) == 2, rows
for r in rows:
    assert int(r["points"]) == 3 and float(r["to_strain"]) == 0.02, r
    assert float(r["max_rel_diff_viscosity"]) < 5e-3, r
    assert 20 < float(r["reference_mean_viscosity"]) < 23, r  # LF_DEM's η + 5φ/2 = 1.4
PY
echo "lfdem_compare_test: OK ($(head -n 1 "$tmp/log"))"
