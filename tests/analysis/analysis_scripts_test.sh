#!/bin/bash
# The analysis scripts make their figures from fresh run files.
#
# Usage: analysis_scripts_test.sh OOBLECK_BINARY ANALYSIS_DIR
# Runs three tiny cases (n = 48; two shear rates at phi = 0.5, one rate at phi = 0.45; a few
# seconds in all), runs every script of ANALYSIS_DIR on them, and checks that each expected
# PNG and PDF exists, is non-empty and starts with the right signature, that the collected
# CSV has one row per run, and that the stored steady mean of the viscosity Python reads is the
# mean that `oobleck info --json` reports; then what the figures show (labels, scales, colours,
# hollow flagged points, titles: drawn by the scripts' functions and inspected), and that the
# exports read back (.pvd; .vtp by VTK and the XYZ by ASE where python3-vtk9 / python3-ase are
# installed). Exits non-zero with a message on the first failure.
set -u

fail() { echo "analysis_scripts_test: FAIL: $*" >&2; exit 1; }

[ $# -eq 2 ] || fail "usage: $0 OOBLECK_BINARY ANALYSIS_DIR"
oobleck=$1
analysis=$2
python=/usr/bin/python3
[ -x "$oobleck" ] || fail "oobleck binary '$oobleck' not found or not executable"
[ -d "$analysis" ] || fail "analysis folder '$analysis' not found"
[ -x "$python" ] || fail "$python not found (the scripts need Debian's python3 with numpy, h5py, matplotlib)"
"$python" -c "import numpy, h5py, matplotlib" 2>/dev/null ||
  fail "$python cannot import numpy, h5py and matplotlib (apt-get install python3-numpy python3-h5py python3-matplotlib)"

tmp=$(mktemp -d "${TMPDIR:-/tmp}/oobleck_analysis_test.XXXXXX") || fail "cannot create a temporary folder"
trap 'rm -rf "$tmp"' EXIT
export MPLCONFIGDIR="$tmp/mplconfig"  # matplotlib's cache, away from $HOME

cp "$(dirname "$0")/tiny_case.toml" "$tmp/tiny.toml" || fail "tests/analysis/tiny_case.toml missing"

run_case() {  # run_case NAME KEY=VALUE...
  local name=$1
  shift
  local sets=()
  for kv in "$@"; do sets+=(--set "$kv"); done
  "$oobleck" run "$tmp/tiny.toml" --out "$tmp/runs/$name" --quiet --force "${sets[@]}" \
    > "$tmp/$name.log" 2>&1 || { cat "$tmp/$name.log" >&2; fail "oobleck run failed for $name"; }
  [ -s "$tmp/runs/$name/run.h5" ] || fail "oobleck run wrote no run.h5 for $name"
}
run_case phi0.50_rate0.5 flow.shear_rate=0.5
run_case phi0.50_rate2 flow.shear_rate=2
run_case phi0.45_rate1 flow.shear_rate=1 system.phi=0.45
one="$tmp/runs/phi0.50_rate0.5/run.h5"
two=("$tmp/runs/phi0.50_rate0.5/run.h5" "$tmp/runs/phi0.50_rate2/run.h5")

script() {  # script NAME ARGS...: run ANALYSIS_DIR/NAME
  local name=$1
  shift
  local path="$analysis/$name"
  [ -f "$path" ] || fail "$path is missing"
  [ -x "$path" ] || fail "$path is not executable (chmod +x)"
  head -n 1 "$path" | grep -qx '#!/usr/bin/python3' || fail "$path does not start with #!/usr/bin/python3"
  "$path" "$@" > "$tmp/script.log" 2>&1 || { cat "$tmp/script.log" >&2; fail "$name $* exited with $?"; }
}

figure() {  # figure STEM: STEM.png and STEM.pdf exist, are non-empty and look right
  local stem=$1
  [ -s "$stem.png" ] || fail "$stem.png missing or empty"
  [ -s "$stem.pdf" ] || fail "$stem.pdf missing or empty"
  [ "$(head -c 4 "$stem.png" | tail -c 3)" = "PNG" ] || fail "$stem.png is not a PNG file"
  [ "$(head -c 4 "$stem.pdf")" = "%PDF" ] || fail "$stem.pdf is not a PDF file"
}

fig="$tmp/figures"
# Flow curves, from a folder (recursive search) and from files.
script flow_curve.py "$tmp/runs" --out "$fig/flow_curve"
figure "$fig/flow_curve"
[ -s "$fig/flow_curve.csv" ] || fail "flow_curve.csv missing"
rows=$(($(wc -l < "$fig/flow_curve.csv") - 1))
[ "$rows" -eq 3 ] || fail "flow_curve.csv has $rows rows, expected 3 (one per run)"
script flow_curve.py "${two[@]}" --out "$fig/flow_curve_two" --csv "$fig/other.csv"
figure "$fig/flow_curve_two"
[ -s "$fig/other.csv" ] || fail "flow_curve.py --csv did not write the CSV where asked"
# --stiffness physical joins runs of one k_n · reference rate: a stress-controlled run at σ̃ = 0.3
# with k_n = 166667 per σ̃ and a rate-controlled one at Γ̇ = 0.5 with 1e5 per Γ̇ are one system.
script flow_curve.py "$tmp/runs" --stiffness physical --out "$fig/flow_curve_physical"
figure "$fig/flow_curve_physical"
PYTHONPATH="$analysis" "$python" - <<'PY' || fail "flow_curve.physical_stiffness is not k_n times the reference rate"
import math, flow_curve
stress = {"control": "stress", "kn": 166667.0, "target_stress": 0.3, "target_rate": math.nan}
rate = {"control": "rate", "kn": 1e5, "target_rate": 0.5, "target_stress": math.nan}
assert flow_curve.physical_stiffness(stress) == 5e4 == flow_curve.physical_stiffness(rate)
assert math.isnan(flow_curve.physical_stiffness({"control": "rate", "kn": 1e5, "target_rate": math.nan}))
PY

# The PRL's rate unit is ours (docs/model.md, Units): no rescaled "PRL axis" option is left.
"$analysis/flow_curve.py" "$one" --prl-axis --out "$fig/no_prl_axis" > "$tmp/script.log" 2>&1 &&
  fail "flow_curve.py accepted --prl-axis (removed: the PRL's unit is oobleck's)"

# Phase diagram: three non-collinear points (contours), two (scatter only), one, stress axis.
script phase_diagram.py "$tmp/runs" --out "$fig/phase_diagram"
figure "$fig/phase_diagram"
script phase_diagram.py "${two[@]}" --out "$fig/phase_diagram_two"
figure "$fig/phase_diagram_two"
script phase_diagram.py "$one" --axis stress --out "$fig/phase_diagram_one"
figure "$fig/phase_diagram_one"

# Stress eigenvalues: vs strain (one run) and vs rate (several).
script stress_eigenvalues.py "$one" --out "$fig/eigenvalues_strain"
figure "$fig/eigenvalues_strain"
script stress_eigenvalues.py "$tmp/runs" --out "$fig/eigenvalues_rate"
figure "$fig/eigenvalues_rate"

# Contact network (3-D) and largest cluster, one run and several.
script contact_network.py "$one" --out "$fig/network_one"
figure "$fig/network_one_network"
figure "$fig/network_one_cluster"
script contact_network.py "$tmp/runs" --snapshot 1 --out "$fig/network_many"
figure "$fig/network_many_network"
figure "$fig/network_many_cluster"

# Time series of one run, and of several (one figure each).
script timeseries.py "$one" --out "$fig/timeseries"
figure "$fig/timeseries"
script timeseries.py "${two[@]}" --linear --out "$fig/ts"
[ "$(ls "$fig"/ts_*.png 2>/dev/null | wc -l)" -eq 2 ] || fail "timeseries.py wrote $(ls "$fig"/ts_*.png 2>/dev/null | wc -l) PNGs for two runs"
for f in "$fig"/ts_*.png; do figure "${f%.png}"; done

# The module's steady mean is the one oobleck itself reports (it reads /summary; sweep.csv's
# agreement: summary_agreement_test.sh).
"$oobleck" info "$one" --json > "$tmp/info.json" || fail "oobleck info failed"
PYTHONPATH="$analysis" "$python" - "$one" "$tmp/info.json" <<'PY' || fail "steady mean check failed"
import json, sys
import numpy as np
import oobleck_analysis as oa
run = oa.open_run(sys.argv[1])
info = json.load(open(sys.argv[2]))
mean, err = run.steady("viscosity")
ref = info["mean"]["viscosity"]
assert mean == ref, f"stored steady mean {mean} != oobleck info mean {ref}"
assert np.isfinite(err) and err >= 0, f"bad standard error {err}"
assert run.summary_window == (0.5, 8), run.summary_window
x, label = oa.rate_axis([0.1])
assert x[0] == 0.1 and "Gamma" in label  # the PRL's unit is ours: no rescaled axis
assert abs(run.phi - info["phi"]) < 1e-12 and run.n == info["n"]
PY

# The figures say what they show: labels, scales, colours, hollow flagged points, titles.
PYTHONPATH="$analysis" MPLBACKEND=Agg "$python" - "$tmp/runs" "$tmp/info.json" <<'PY' || fail "figure content check failed"
import json, math, sys
import numpy as np
import matplotlib.colors as mcolors
import oobleck_analysis as oa
import flow_curve, phase_diagram, timeseries, stress_eigenvalues, contact_network
files = oa.find_runs([sys.argv[1]])
runs = [oa.open_run(f) for f in files]
info = json.load(open(sys.argv[2]))
one = oa.open_run(files[1])  # phi0.50_rate0.5, the run info.json describes
assert one.path.endswith("phi0.50_rate0.5/run.h5"), one.path

# Drift and overlap flags: the numbers `oobleck info` reports.
row = oa.run_row(one)
checks = info["checks"]
for key in ("viscosity_drift_sigmas", "max_overlap_peak"):
    ref = checks[key]
    if ref is None:
        assert math.isnan(row[key]), (key, row[key])
    else:
        assert row[key] == ref, (key, row[key], ref)  # the same stored number
assert row["flags"] == checks["flags"], (row["flags"], checks["flags"])

def hollow_lines(ax):
    return [l for l in ax.get_lines() if len(l.get_xdata()) and l.get_markerfacecolor() == "none"]

def legend_texts(ax):
    leg = ax.get_legend()
    return [t.get_text() for t in leg.get_texts()] if leg else []

# Flow curves: η_r label, flagged runs hollow and named in the legend, n and window in the title.
rows = oa.collect_rows(files)
for r in rows:
    r["flags"] = ""
fig = flow_curve.plot_flow_curves(rows)
ax_rate, ax_stress = fig.axes[:2]
assert "eta_r" in ax_rate.get_ylabel() and "eta0" not in ax_rate.get_ylabel(), ax_rate.get_ylabel()
assert not hollow_lines(ax_rate) and not any("flagged" in t for t in legend_texts(ax_stress))
assert "n = 48" in fig._suptitle.get_text() and "last 50 %" in fig._suptitle.get_text(), fig._suptitle.get_text()
rows[0]["flags"] = "drift"
fig = flow_curve.plot_flow_curves(rows)
ax_rate, ax_stress = fig.axes[:2]
assert len(hollow_lines(ax_rate)) == 1 and len(hollow_lines(ax_rate)[0].get_xdata()) == 1, hollow_lines(ax_rate)
assert any("hollow: flagged" in t for t in legend_texts(ax_stress)), legend_texts(ax_stress)

# Phase diagram: the flagged run is a hollow ring, the legend says so.
fig, ax = oa.plt.subplots()
norm = mcolors.LogNorm(1, 1000)
phase_diagram.plot_panel(ax, rows, [], "rate", norm)
fig.canvas.draw()  # (colour-mapped face colours exist only once drawn)
hollow = [c for c in ax.collections if c.get_gid() == "flagged" and len(c.get_facecolors()) == 0]
assert len(hollow) == 1 and len(hollow[0].get_offsets()) == 1, [c.get_facecolors() for c in ax.collections]
assert any("hollow: flagged" in t for t in legend_texts(ax)), legend_texts(ax)

# Time series: the η_r label; a log axis while every part is positive, symlog once one is not.
run = oa.open_run(files[1])
for col in run.viscosity_components():
    run.series[col] = np.abs(run.series[col]) + 1e-3
top = timeseries.plot_run(run).axes[0]
assert top.get_yscale() == "log" and "eta_r" in top.get_ylabel() and "eta0" not in top.get_ylabel()
assert "n = 48" in top.get_title() and "last 50 %" in top.get_title(), top.get_title()
run.series["viscosity_dashpot"][3] = -2.0
top = timeseries.plot_run(run).axes[0]
assert top.get_yscale() == "symlog", top.get_yscale()
assert any(np.any(np.asarray(l.get_ydata(), dtype=float) < 0) for l in top.get_lines()), "the negative value is not drawn"

# Stress eigenvalues: the range comes from all rows; start-up outliers do not set it.
run = oa.open_run(files[1])
values = np.concatenate([run.series[c] for c in oa.STRESS_EIGENVALUES])
lo, hi = stress_eigenvalues.plot_vs_strain(run).axes[0].get_ylim()
assert lo <= np.percentile(values, 5) and hi >= np.percentile(values, 95), (lo, hi)
run.series["stress_eigenvalue_3"][0] = 1e3
fig = stress_eigenvalues.plot_vs_strain(run)
lo, hi = fig.axes[0].get_ylim()
assert hi < 1e3 and "beyond it" in fig.axes[0].get_title() and len(fig.axes[0].child_axes) == 1, \
    (hi, fig.axes[0].get_title())
assert "n = 48" in fig.axes[0].get_title()

# Cluster panel: one colour per run, each in the legend.
cluster_rows = [oa.run_row(r) for r in runs]
fig = contact_network.plot_clusters(runs, cluster_rows)
ax = fig.axes[0]
colours = {mcolors.to_hex(l.get_color()) for l in ax.get_lines()}
assert len(ax.get_lines()) == len(runs) == 3 and len(colours) == 3, colours
assert len(legend_texts(ax)) == 3, legend_texts(ax)

# Network: discs scaled by radius (area ∝ a²), the cell sheared by strain·Lz.
run = runs[0]
snap = run.snapshots[-1]
snap.radii = snap.radii.copy()
snap.radii[0] = 2 * snap.radii[1]
fig = contact_network.plot_network(run, -1)
ax = fig.axes[0]
discs = [c for c in ax.collections if hasattr(c, "get_sizes") and len(c.get_sizes()) == snap.n]
assert len(discs) == 1, [len(c.get_sizes()) for c in ax.collections]
sizes = discs[0].get_sizes()
assert abs(sizes[0] / sizes[1] - 4.0) < 1e-9, sizes[:2]
assert np.allclose(sizes / snap.radii ** 2, sizes[0] / snap.radii[0] ** 2)
edges = contact_network.cell_edges(snap.box, snap.strain)
tilt = (snap.strain * snap.box[2]) % snap.box[0]
assert len(edges) == 12 and any(np.allclose(e[1], [tilt, 0, snap.box[2]]) for e in edges), edges
wrapped = oa.wrap_into_sheared_cell(snap.positions, snap.box, snap.strain)
u = wrapped[:, 0] - tilt * wrapped[:, 2] / snap.box[2]
assert np.all(u >= -1e-12) and np.all(u < snap.box[0] + 1e-12), u
PY

# The exports read back: the .pvd lists every snapshot with its strain; with VTK's Python
# module installed (python3-vtk9) its XML reader loads each .vtp; with ASE (python3-ase) the
# extended XYZ reads, species as chemical symbols, every particle inside the sheared cell.
"$oobleck" export "$one" --format all --out "$tmp/export" > "$tmp/export.log" 2>&1 ||
  { cat "$tmp/export.log" >&2; fail "oobleck export --format all failed"; }
"$python" - "$one" "$tmp/export" "$oobleck" <<'PY' || fail "export read-back check failed"
import os, sys
import xml.etree.ElementTree as ET
import h5py
import numpy as np
run, folder = sys.argv[1], sys.argv[2]
with h5py.File(run, "r") as f:
    snaps = [f["snapshots"][str(k)] for k in range(len(f["snapshots"]))]
    strains = [float(s.attrs["strain"]) for s in snaps]
    radii = [np.asarray(s["radii"][...]) for s in snaps]
    velocities = [np.asarray(s["velocities"][...]) for s in snaps]
for part in ("particles", "contacts", "cell"):
    sets = ET.parse(os.path.join(folder, part + ".pvd")).getroot().find("Collection").findall("DataSet")
    assert [float(d.get("timestep")) for d in sets] == strains, (part, [d.get("timestep") for d in sets], strains)
    for k, d in enumerate(sets):
        assert d.get("file") == f"snapshot_{k}_{part}.vtp" and os.path.isfile(os.path.join(folder, d.get("file")))
try:
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
except ImportError:
    vtk = None
    print("analysis_scripts_test: python3-vtk9 not installed: the .vtp files are not loaded by VTK", file=sys.stderr)
if vtk is not None:
    for k, strain in enumerate(strains):
        reader = vtk.vtkXMLPolyDataReader()
        reader.SetFileName(os.path.join(folder, f"snapshot_{k}_particles.vtp"))
        reader.Update()
        data = reader.GetOutput()
        assert data.GetNumberOfPoints() == len(radii[k]) and data.GetNumberOfVerts() == len(radii[k])
        assert np.array_equal(vtk_to_numpy(data.GetPointData().GetArray("radius")), radii[k])
        assert np.array_equal(vtk_to_numpy(data.GetPointData().GetArray("velocity")), velocities[k])
        assert vtk_to_numpy(data.GetPointData().GetArray("stress")).shape == (len(radii[k]), 9)
        assert vtk_to_numpy(data.GetFieldData().GetArray("strain"))[0] == strain
        cell = vtk.vtkXMLPolyDataReader()
        cell.SetFileName(os.path.join(folder, f"snapshot_{k}_cell.vtp"))
        cell.Update()
        assert cell.GetOutput().GetNumberOfPoints() == 8 and cell.GetOutput().GetNumberOfLines() == 12
    os.system(f"'{sys.argv[3]}' export '{run}' --format vtk --snapshot 0 --out '{folder}/legacy' > /dev/null")
    legacy = vtk.vtkPolyDataReader()
    legacy.SetFileName(os.path.join(folder, "legacy", "snapshot_0_particles.vtk"))
    legacy.ReadAllFieldsOn()
    legacy.Update()
    data = legacy.GetOutput()
    assert data.GetNumberOfPoints() == len(radii[0]), data.GetNumberOfPoints()
    assert np.array_equal(vtk_to_numpy(data.GetPointData().GetArray("velocity")), velocities[0])
    assert vtk_to_numpy(data.GetFieldData().GetArray("cell_vectors")).size == 9
try:
    from ase.io import read
except ImportError:
    read = None
    print("analysis_scripts_test: python3-ase not installed: the extended XYZ is not read by ASE", file=sys.stderr)
if read is not None:
    frames = read(os.path.join(folder, "trajectory.xyz"), index=":")
    assert len(frames) == len(strains)
    for atoms, r, strain in zip(frames, radii, strains):
        assert set(atoms.get_chemical_symbols()) <= {"Si", "La"} and len(atoms) == len(r)
        assert np.array_equal(atoms.arrays["radius"], r) and atoms.info["Time"] == strain
        scaled = np.linalg.solve(atoms.cell.array.T, atoms.positions.T).T
        assert scaled.min() >= -1e-12 and scaled.max() < 1 + 1e-12, (scaled.min(), scaled.max())
PY

# Names and units come from the file: the quantity table oobleck writes into /timeseries.
# Every column name the scripts use must be one the file declares (a misspelt name raises),
# and a file without the declarations (an older oobleck) still works.
PYTHONPATH="$analysis" "$python" - "$one" "$analysis" <<'PY' || fail "quantity names check failed"
import ast, pathlib, sys
import oobleck_analysis as oa
run = oa.open_run(sys.argv[1])
assert run.series.declared, "the run file does not declare its quantities (/timeseries columns)"
names = set(run.series.keys())
try:
    "viscosty" in run.series
    raise AssertionError("a misspelt column name did not raise")
except KeyError:
    pass
for name in names:
    assert run.units[name] and run.descriptions[name], f"{name}: units or description missing"
parts = run.viscosity_components()
assert len(parts) == 6 and all(p.startswith("viscosity_") for p in parts), parts
row = oa.run_row(run)
for c in run.averaged_columns():
    assert c in row and c + "_err" in row, c
assert "step_size" not in run.averaged_columns() and "percolation_x" in run.averaged_columns()

# Every string the scripts use as a column name: series[...], units/descriptions[...],
# "..." in X.series, column/steady/axis_label("..."), and the module-level name lists.
used = set(oa.STRESS_EIGENVALUES + oa.CONTACT_STRESS_EIGENVALUES)
series_attrs = {"series", "units", "descriptions", "reports", "summary_keys"}
for path in sorted(pathlib.Path(sys.argv[2]).glob("*.py")):
    tree = ast.parse(path.read_text(), str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Subscript) and isinstance(node.value, ast.Attribute) \
                and node.value.attr in series_attrs and isinstance(node.slice, ast.Constant):
            used.add(node.slice.value)
        elif isinstance(node, ast.Compare) and isinstance(node.left, ast.Constant) \
                and any(isinstance(c, ast.Attribute) and c.attr == "series" for c in node.comparators):
            used.add(node.left.value)
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
                and node.func.attr in {"column", "steady", "axis_label", "get"} \
                and isinstance(node.func.value, ast.Attribute) and node.func.value.attr in series_attrs | {"run"} \
                and node.args and isinstance(node.args[0], ast.Constant):
            used.add(node.args[0].value)
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
                and node.func.attr in {"column", "steady", "axis_label"} \
                and node.args and isinstance(node.args[0], ast.Constant):
            used.add(node.args[0].value)
import timeseries
used |= {col for col, _, _ in timeseries.CONTACT_LINES}
unknown = sorted(n for n in used if isinstance(n, str) and n not in names)
assert not unknown, f"analysis scripts use column names the run file does not declare: {unknown}"
assert len(used) > 10, f"the scan found only {sorted(used)}"
PY
# A run file without the quantity declarations (as older versions wrote them).
old="$tmp/old/run.h5"
mkdir -p "$tmp/old"
cp "$one" "$old"
"$python" - "$old" <<'PY' || fail "could not strip the quantity attributes"
import sys, h5py
with h5py.File(sys.argv[1], "r+") as f:
    ts = f["timeseries"]
    del ts.attrs["columns"]
    for d in ts.values():
        for a in ("description", "report", "summary_key"):
            if a in d.attrs:
                del d.attrs[a]
PY
script flow_curve.py "$old" --out "$fig/flow_curve_old"
figure "$fig/flow_curve_old"
script timeseries.py "$old" --out "$fig/timeseries_old"
figure "$fig/timeseries_old"

echo "analysis_scripts_test: OK (all figures written)"
