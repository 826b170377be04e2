#!/usr/bin/python3
"""Shared helpers for the oobleck analysis scripts: read run files, average, plot, tabulate.

What it is: a small library used by flow_curve.py, phase_diagram.py, stress_eigenvalues.py,
contact_network.py and timeseries.py. It reads the HDF5 run file written by `oobleck run`
(layout in docs/interface.md), computes steady-state means with block-average error bars,
labels the rate and stress axes, collects many runs into table rows
and writes them as CSV, and saves figures as PNG and PDF.
What it is not: a simulator or a file writer for oobleck; it never modifies a run file.

Only numpy, h5py and matplotlib (Debian's python3-numpy, python3-h5py, python3-matplotlib)
are used; run with /usr/bin/python3. The matplotlib backend is forced to Agg
(non-interactive) on import.

    import oobleck_analysis as oa
    run = oa.open_run("out/phi056/run.h5")
    eta, err = oa.steady_mean(run.series["viscosity"], run.series["strain"])
    rows = oa.collect_rows(oa.find_runs(["out/"]))
    oa.write_csv(rows, "flow_curve.csv")
"""

import argparse
import csv
import math
import os
import pathlib
import sys

import numpy as np
import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)

__all__ = [
    "Run", "Series", "Snapshot", "open_run", "steady_mean", "rate_axis", "stress_axis", "rate_label",
    "stress_label", "save_figure", "find_runs", "collect_rows", "write_csv", "group_rows",
    "mu_linestyle", "tidy_log_ticks", "minimum_image", "add_common_arguments", "plt",
    "drift_sigmas", "averaging_window_text", "is_flagged", "flagged_legend_handle", "distinct_colours",
    "symlog_threshold", "sheared_cell", "wrap_into_sheared_cell", "ETA_R_LABEL",
]

# Names, units and descriptions of the time series come from the run file (oobleck writes its
# quantity table, include/oobleck/io/output_quantities.hpp, into /timeseries). Only the
# pairing of the eigenvalue columns is named here; Run.series checks these names too.
STRESS_EIGENVALUES = ["stress_eigenvalue_1", "stress_eigenvalue_2", "stress_eigenvalue_3"]
CONTACT_STRESS_EIGENVALUES = ["contact_stress_eigenvalue_1", "contact_stress_eigenvalue_2",
                              "contact_stress_eigenvalue_3"]
# The axis label of the relative viscosity (the file's unit "eta0" says: divided by η0).
ETA_R_LABEL = r"relative viscosity $\eta_r = \eta/\eta_0$"
# The flags of `oobleck info` and sweep.csv (sweep/sweep.hpp kDriftFlagSigmas, kOverlapFlagFraction):
# the averaged window drifts by more than 3 standard errors, or the largest overlap in it tops 5 %.
DRIFT_FLAG_SIGMAS = 3.0
OVERLAP_FLAG_FRACTION = 0.05
FLAGGED_LABEL = "hollow: flagged (drift > 3σ or overlap > 5 % in the window, or unsettled)"
# Report levels (the dataset attribute `report`) whose columns are averaged into table rows.
AVERAGED_REPORTS = ("observable", "summary")

def _native(value):
    """h5py attribute value -> plain Python value (str, int, float, bool, list)."""
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray):
        return [_native(v) for v in value.tolist()] if value.ndim else _native(value[()])
    if isinstance(value, np.generic):
        return value.item()
    return value


class Snapshot:
    """One /snapshots/<k> group: configuration and contact list at one strain.

    positions (n, 3), radii (n,), box (lx, ly, lz), strain, time; contacts: i, j (int arrays),
    normal_force (F_R*, compressive > 0), tangential_force (m, 3), stretch (m, 3), sliding (bool).
    """

    def __init__(self, group, index):
        self.index = index
        self.strain = float(group.attrs["strain"])
        self.time = float(group.attrs.get("time", math.nan))
        self.box = np.array([float(group.attrs[k]) for k in ("lx", "ly", "lz")])
        self.positions = np.asarray(group["positions"][...], dtype=float).reshape(-1, 3)
        self.radii = np.asarray(group["radii"][...], dtype=float)
        c = group["contacts"] if "contacts" in group else {}

        def read(name, shape, dtype):
            if name in c:
                return np.asarray(c[name][...], dtype=dtype).reshape(shape)
            return np.zeros((0,) + shape[1:], dtype=dtype)

        self.i = read("i", (-1,), int)
        self.j = read("j", (-1,), int)
        self.normal_force = read("normal_force", (-1,), float)
        self.tangential_force = read("tangential_force", (-1, 3), float)
        self.stretch = read("stretch", (-1, 3), float)
        self.sliding = read("sliding", (-1,), int).astype(bool)

    @property
    def n(self):
        return len(self.radii)

    def bond_vectors(self):
        """Centre-to-centre vectors r_j - r_i of every contact, minimum image with Lees-Edwards."""
        return minimum_image(self.positions[self.j] - self.positions[self.i], self.box, self.strain)


class Series(dict):
    """Time-series columns, name -> 1-D numpy array, in the file's order.

    When the file declares its quantities (a `columns` attribute on /timeseries, written by
    oobleck with its quantity table), asking for a name it does not declare — `name in
    series`, `series[name]`, `series.get(name)` — raises KeyError: a misspelt name fails
    instead of silently reading nothing. Files without the declaration behave as a dict.
    """

    def __init__(self, declared):
        super().__init__()
        self.declared = declared

    def _check(self, name):
        if self.declared and not dict.__contains__(self, name):
            raise KeyError(f"'{name}' is not a time series of this run file "
                           f"(it has: {', '.join(self.keys())})")

    def __contains__(self, name):
        self._check(name)
        return dict.__contains__(self, name)

    def __getitem__(self, name):
        self._check(name)
        return dict.__getitem__(self, name)

    def get(self, name, default=None):
        self._check(name)
        return dict.get(self, name, default)


class Run:
    """One run.h5 file, read completely into memory (it is closed after reading).

    path, attrs (root: format, version, status, start_strain, end_strain, diagnosis),
    parameters (every /parameters attribute, dotted case keys, plus case_toml),
    series (Series: name -> 1-D numpy array), and per column, from the dataset attributes:
    units, descriptions (short enough for legends), reports (series | observable | summary)
    and summary_keys (the --json key, e.g. viscosity_components.hydro); snapshots (list of
    Snapshot, in order), stats (/stats attributes), n and phi (from the initial configuration).
    """

    def __init__(self, path):
        self.path = str(path)
        with h5py.File(self.path, "r") as f:
            self.attrs = {k: _native(v) for k, v in f.attrs.items()}
            if self.attrs.get("format") != "oobleck-run-1":
                raise ValueError(f"{self.path}: not an oobleck run file "
                                 f"(format attribute 'oobleck-run-1' missing)")
            self.parameters = ({k: _native(v) for k, v in f["parameters"].attrs.items()}
                               if "parameters" in f else {})
            ts = f["timeseries"] if "timeseries" in f else None
            listed = _native(ts.attrs["columns"]).split(",") if ts is not None and "columns" in ts.attrs else []
            self.series = Series(declared=bool(listed))
            self.units, self.descriptions, self.reports, self.summary_keys = {}, {}, {}, {}
            if ts is not None:
                for name in [c for c in listed if c in ts] + [c for c in ts if c not in listed]:
                    d = ts[name]
                    self.series[name] = np.asarray(d[...], dtype=float).ravel()
                    self.units[name] = _native(d.attrs.get("units", ""))
                    self.descriptions[name] = _native(d.attrs.get("description", "")) or name
                    if "report" in d.attrs:
                        self.reports[name] = _native(d.attrs["report"])
                    if "summary_key" in d.attrs:
                        self.summary_keys[name] = _native(d.attrs["summary_key"])
            self.snapshots = []
            if "snapshots" in f:
                keys = sorted(f["snapshots"].keys(), key=lambda s: int(s) if s.isdigit() else 1 << 60)
                self.snapshots = [s for s in (self._snapshot(f, k) for k in keys if k.isdigit()) if s]
            self.stats = {k: _native(v) for k, v in f["stats"].attrs.items()} if "stats" in f else {}
            self.n, self.phi = None, None
            if "initial" in f:
                g = f["initial"]
                radii = np.asarray(g["radii"][...], dtype=float)
                volume = float(g.attrs["lx"]) * float(g.attrs["ly"]) * float(g.attrs["lz"])
                self.n = len(radii)
                self.phi = float(np.sum(4.0 / 3.0 * np.pi * radii ** 3) / volume)
        if self.n is None:
            self.n = self.parameters.get("system.n")
        if self.phi is None:
            self.phi = self.parameters.get("system.phi")

    # --- conveniences -----------------------------------------------------------------------
    def _snapshot(self, f, key):
        """Snapshot `key`, or None with a warning when its file (run_snapshots/<k>.h5 beside
        run.h5) is missing: a run file copied without its folder still gives its series."""
        try:
            return Snapshot(f["snapshots"][key], int(key))
        except KeyError:
            print(f"{self.path}: snapshot {key}: its file is missing (copy run.h5 with its "
                  f"run_snapshots/ folder)", file=sys.stderr)
            return None

    @property
    def name(self):
        name = self.parameters.get("name") or ""
        return name if name else os.path.basename(os.path.dirname(os.path.abspath(self.path)))

    @property
    def status(self):
        return self.attrs.get("status", "")

    @property
    def mu(self):
        return self.parameters.get("contact.mu", math.nan)

    @property
    def kn(self):
        return self.parameters.get("contact.kn", math.nan)

    @property
    def control(self):
        """'stress' for stress-controlled runs (flow.stress set), else 'rate'."""
        return "stress" if _finite(self.parameters.get("flow.stress")) else "rate"

    @property
    def strain(self):
        return dict.get(self.series, "strain", np.zeros(0))

    def averaged_columns(self):
        """The columns whose steady means go into a table row, in file order: those the file
        reports as observable or summary (a file without reports: all but strain and time)."""
        if self.reports:
            return [c for c in self.series if self.reports.get(c) in AVERAGED_REPORTS]
        return [c for c in self.series if c not in ("strain", "time")]

    def viscosity_components(self):
        """The additive parts of η_r (their --json keys are viscosity_components.*), in file
        order; for a file without summary keys, the viscosity_* columns."""
        if self.summary_keys:
            return [c for c in self.series
                    if self.summary_keys.get(c, "").startswith("viscosity_components.")]
        return [c for c in self.series if c.startswith("viscosity_")]

    def axis_label(self, name):
        """'description (units)' of a column, for axes and legends."""
        units = self.units.get(name, "")
        return f"{self.descriptions.get(name, name)} ({units})" if units else self.descriptions.get(name, name)

    def column(self, name):
        """A time-series column, or an array of NaN (same length as strain) if absent."""
        if name in self.series:
            return self.series[name]
        return np.full(len(self.strain), np.nan)

    def steady(self, name, skip_fraction=0.5, blocks=8):
        """steady_mean of one column over this run's strain."""
        return steady_mean(self.column(name), self.strain, skip_fraction, blocks)

    def label(self, keys=("phi", "mu", "rate")):
        parts = []
        for k in keys:
            if k == "phi" and self.phi is not None:
                parts.append(f"φ={self.phi:.3g}")
            elif k == "mu":
                parts.append(f"μ={_fmt(self.mu)}")
            elif k == "kn":
                parts.append(f"kn={_fmt(self.kn)}")
            elif k == "rate":
                if self.control == "stress":
                    parts.append(f"σ̃={_fmt(self.parameters.get('flow.stress'))}")
                else:
                    parts.append(f"Γ̇={_fmt(self.parameters.get('flow.shear_rate'))}")
        return ", ".join(parts)


def open_run(path):
    """Read one run file (a path to run.h5, or a folder containing run.h5) into a Run."""
    p = pathlib.Path(path)
    if p.is_dir():
        p = p / "run.h5"
    return Run(p)


# --- statistics -------------------------------------------------------------------------------

def steady_mean(values, strain, skip_fraction=0.5, blocks=8):
    """Mean over the steady part of a time series and its standard error from block averages.

    The first `skip_fraction` of the strain range (from the first to the last row) is dropped
    as transient; the rest (non-finite values removed) is cut into `blocks` contiguous blocks
    (fewer if there are fewer rows). Returns (mean, standard error), the error being
    std(block means, ddof=1)/sqrt(number of blocks). With one usable value the error is NaN;
    with none both are NaN.
    """
    v = _averaged_window(values, strain, skip_fraction)[0]
    if v.size == 0:
        return math.nan, math.nan
    if v.size == 1:
        return float(v[0]), math.nan
    nb = max(2, min(int(blocks), v.size))
    means = np.array([b.mean() for b in np.array_split(v, nb)])
    return float(v.mean()), float(means.std(ddof=1) / math.sqrt(nb))


def _averaged_window(values, strain, skip_fraction):
    """The rows steady_mean averages: (values, strains) with strain ≥ the window's start."""
    values = np.asarray(values, dtype=float).ravel()
    strain = np.asarray(strain, dtype=float).ravel()
    m = min(len(values), len(strain))
    values, strain = values[:m], strain[:m]
    ok = np.isfinite(strain)
    if not ok.any():
        return values[:0], strain[:0]
    lo, hi = strain[ok].min(), strain[ok].max()
    start = lo + skip_fraction * (hi - lo)
    keep = ok & (strain >= start - 1e-12 * max(1.0, abs(hi))) & np.isfinite(values)
    return values[keep], strain[keep]


def drift_sigmas(values, strain, skip_fraction=0.5, blocks=8):
    """Drift over the averaged window, as oobleck's drift_sigmas (info, sweep.csv): the means of
    its first and second halves (by rows) apart in their combined standard errors,
    |m2 - m1| / sqrt(e1² + e2²). NaN with fewer than 4 rows or a zero combined error."""
    v, s = _averaged_window(values, strain, skip_fraction)
    if v.size < 4:
        return math.nan
    half = v.size // 2
    m1, e1 = steady_mean(v[:half], s[:half], 0.0, blocks)
    m2, e2 = steady_mean(v[half:], s[half:], 0.0, blocks)
    combined = math.sqrt(e1 * e1 + e2 * e2)
    return abs(m2 - m1) / combined if combined > 0 else math.nan


def averaging_window_text(skip_fraction=0.5, blocks=8):
    """How the steady means were taken, for figure titles."""
    return f"means over the last {100 * (1 - skip_fraction):.0f} % of each run's strain, errors from {blocks} blocks"


def is_flagged(row):
    """True when a table row (run_row) carries a flag (drift, overlap or unsettled)."""
    return bool(row.get("flags"))


def flagged_legend_handle(colour="0.3"):
    """A legend entry saying what hollow markers mean."""
    from matplotlib.lines import Line2D
    return Line2D([], [], marker="o", linestyle="none", markerfacecolor="none", markeredgecolor=colour,
                  label=FLAGGED_LABEL)


def distinct_colours(count):
    """count colours that tell runs apart: tab10 up to 10, else evenly spaced on viridis."""
    if count <= 10:
        return [plt.get_cmap("tab10")(k) for k in range(count)]
    cmap = plt.get_cmap("viridis")
    return [cmap(k / (count - 1)) for k in range(count)]


def symlog_threshold(values):
    """The linear range of a symlog axis for these values: the smallest |value| that is not
    negligible (above 1e-3 of the largest), so that values of both signs stay readable."""
    v = np.abs(np.asarray(values, dtype=float).ravel())
    v = v[np.isfinite(v) & (v > 0)]
    if v.size == 0:
        return 1.0
    big = v.max()
    small = v[v >= 1e-3 * big]
    return float(10 ** math.floor(math.log10(small.min())))


def sheared_cell(box, strain):
    """The Lees-Edwards cell vectors a, b, c (rows) as `oobleck export` writes them:
    a = (Lx, 0, 0), b = (0, Ly, 0), c = (tilt, 0, Lz), tilt = strain·Lz reduced into [0, Lx)."""
    lx, ly, lz = (float(b) for b in box)
    tilt = (strain * lz) % lx if math.isfinite(strain) else 0.0
    return np.array([[lx, 0, 0], [0, ly, 0], [tilt, 0, lz]])


def wrap_into_sheared_cell(positions, box, strain):
    """Positions (z in [0, Lz)) shifted by multiples of Lx so that x - tilt·z/Lz is in [0, Lx):
    inside the sheared cell, the same lattice of periodic images."""
    p = np.array(positions, dtype=float, copy=True).reshape(-1, 3)
    cell = sheared_cell(box, strain)
    lx, slope = cell[0, 0], cell[2, 0] / cell[2, 2]
    p[:, 0] -= lx * np.floor((p[:, 0] - slope * p[:, 2]) / lx)
    return p


# --- the rate and stress axes (the PRL's and LF_DEM's unit: docs/model.md, Units) -------------

def rate_label():
    return r"$\dot\Gamma = 6\pi\eta_0 a_1^2\dot\gamma/F_R^*$"


def stress_label():
    return r"$\tilde\sigma = \eta_r\dot\Gamma$"


def rate_axis(shear_rate):
    """Our Γ̇ (LF_DEM's repulsive unit, the PRL's) -> the values to plot, and the axis label."""
    return np.asarray(shear_rate, dtype=float), rate_label()


def stress_axis(stress):
    """Our σ̃ = η_r Γ̇ -> the values to plot, and the axis label."""
    return np.asarray(stress, dtype=float), stress_label()


# --- figures ----------------------------------------------------------------------------------

def save_figure(fig, stem, dpi=150):
    """Save `fig` as STEM.png and STEM.pdf (a trailing .png/.pdf on stem is dropped).

    Creates the parent folder; closes the figure; returns the two paths.
    """
    stem = str(stem)
    for ext in (".png", ".pdf"):
        if stem.lower().endswith(ext):
            stem = stem[: -len(ext)]
    parent = os.path.dirname(stem)
    if parent:
        os.makedirs(parent, exist_ok=True)
    paths = [stem + ".png", stem + ".pdf"]
    for ax in fig.axes:
        tidy_log_ticks(ax)
    fig.savefig(paths[0], dpi=dpi, bbox_inches="tight")
    fig.savefig(paths[1], bbox_inches="tight")
    plt.close(fig)
    return paths


def tidy_log_ticks(ax):
    """On a log axis spanning less than ~1.5 decades, label ticks as plain numbers
    (20, 50 rather than 2x10^1, 5x10^1), minor ticks at mantissas 2, 3 and 5 only."""
    import matplotlib.ticker as mticker

    def plain(v, _):
        return f"{v:g}"

    def minor(v, _):
        if v <= 0:
            return ""
        mantissa = v / 10 ** math.floor(math.log10(v) + 1e-9)
        return f"{v:g}" if min(abs(mantissa - m) for m in (2, 3, 5)) < 1e-6 else ""

    for axis, lim in ((getattr(ax, "xaxis", None), "get_xlim"), (getattr(ax, "yaxis", None), "get_ylim")):
        if axis is None or axis.get_scale() != "log" or hasattr(ax, "get_zlim"):
            continue
        lo, hi = sorted(getattr(ax, lim)())
        if lo > 0 and math.log10(hi / lo) < 1.5:
            axis.set_major_formatter(mticker.FuncFormatter(plain))
            axis.set_minor_formatter(mticker.FuncFormatter(minor))


def mu_linestyle(mu):
    """The PRL's convention: μ = 1 solid, 0.1 dashed, 0 dotted (others dash-dot)."""
    for value, style in ((1.0, "-"), (0.1, "--"), (0.0, ":")):
        if _finite(mu) and abs(float(mu) - value) < 1e-9:
            return style
    return "-."


def minimum_image(d, box, strain):
    """Minimum-image separation vectors under Lees-Edwards boundaries.

    d: (m, 3) raw differences r_j - r_i; box: (lx, ly, lz); strain: accumulated shear strain.
    An image across +z is shifted by +strain*lz in x (flow x, gradient z, vorticity y).
    """
    d = np.array(d, dtype=float, copy=True).reshape(-1, 3)
    lx, ly, lz = (float(b) for b in box)
    kz = np.round(d[:, 2] / lz)
    d[:, 0] -= kz * strain * lz
    d[:, 2] -= kz * lz
    d[:, 0] -= lx * np.round(d[:, 0] / lx)
    d[:, 1] -= ly * np.round(d[:, 1] / ly)
    return d


# --- many runs --------------------------------------------------------------------------------

def find_runs(paths):
    """Expand a list of paths: files are kept, folders are searched recursively for run.h5.

    Returns a sorted list without duplicates. Raises FileNotFoundError for a path that does
    not exist.
    """
    found = []
    for p in paths:
        p = pathlib.Path(p)
        if p.is_dir():
            found.extend(sorted(str(q) for q in p.rglob("run.h5") if q.is_file()))
        elif p.is_file():
            found.append(str(p))
        else:
            raise FileNotFoundError(f"{p}: no such file or folder")
    seen, out = set(), []
    for f in found:
        key = os.path.realpath(f)
        if key not in seen:
            seen.add(key)
            out.append(f)
    return out


def run_row(run, skip_fraction=0.5, blocks=8):
    """One table row for a run: identity, parameters, and steady means ± errors of the
    columns the file reports as averaged (Run.averaged_columns).

    Keys: path, name, status, control, n, phi, mu, kn, kt, target_rate, target_stress,
    end_strain, rows, then for each averaged column c: c (mean) and c_err (standard error);
    viscosity, shear_rate, stress and largest_cluster are always there (NaN if absent).
    largest_cluster is also given divided by n as largest_cluster_fraction(_err). Then, as
    `oobleck info` and sweep.csv give them: viscosity_drift_sigmas (drift_sigmas of η_r),
    max_overlap_peak (the largest max_overlap in the window) and flags ("drift", "overlap",
    "unsettled" (stats unsettled_slips > 0), joined by ';', or "").
    """
    p = run.parameters
    row = {
        "path": run.path, "name": run.name, "status": run.status, "control": run.control,
        "n": run.n, "phi": run.phi, "mu": run.mu, "kn": run.kn, "kt": p.get("contact.kt", math.nan),
        "target_rate": p.get("flow.shear_rate", math.nan),
        "target_stress": p.get("flow.stress", math.nan),
        "end_strain": float(run.strain[-1]) if len(run.strain) else math.nan,
        "rows": len(run.strain),
    }
    for c in run.averaged_columns():
        row[c], row[c + "_err"] = run.steady(c, skip_fraction, blocks)
    for c in ("viscosity", "shear_rate", "stress", "largest_cluster"):  # used below and by the scripts
        if c not in run.series:  # (a name the file's table lacks raises KeyError here)
            row[c], row[c + "_err"] = math.nan, math.nan
    strain = run.strain
    eta = run.column("viscosity")
    row["viscosity_drift_sigmas"] = drift_sigmas(eta, strain, skip_fraction, blocks)
    overlap = _averaged_window(run.column("max_overlap"), strain, skip_fraction)[0]
    row["max_overlap_peak"] = float(overlap.max()) if overlap.size else math.nan
    flags = []
    if row["viscosity_drift_sigmas"] > DRIFT_FLAG_SIGMAS:
        flags.append("drift")
    if row["max_overlap_peak"] > OVERLAP_FLAG_FRACTION:
        flags.append("overlap")
    if run.stats.get("unsettled_slips", 0) > 0:  # exact events' re-check hit its pass cap
        flags.append("unsettled")
    row["flags"] = ";".join(flags)
    if run.n:
        row["largest_cluster_fraction"] = row["largest_cluster"] / run.n
        row["largest_cluster_fraction_err"] = row["largest_cluster_err"] / run.n
    # A rate-controlled run that predates the shear_rate column: fall back on the case value.
    if not _finite(row["shear_rate"]) and _finite(row["target_rate"]):
        row["shear_rate"], row["shear_rate_err"] = float(row["target_rate"]), 0.0
    if not _finite(row["stress"]) and _finite(row["viscosity"]) and _finite(row["shear_rate"]):
        row["stress"] = row["viscosity"] * row["shear_rate"]
        row["stress_err"] = row["viscosity_err"] * row["shear_rate"]
    return row


def collect_rows(paths, skip_fraction=0.5, blocks=8, warn=True):
    """Read many run files (paths from find_runs) into rows (see run_row).

    Unreadable files and runs without any time-series row are skipped with a warning on
    stderr. Rows are sorted by (phi, mu, kn, shear_rate).
    """
    import sys
    rows = []
    for path in paths:
        try:
            run = open_run(path)
        except (OSError, ValueError, KeyError) as e:
            if warn:
                print(f"warning: skipping {path}: {e}", file=sys.stderr)
            continue
        if len(run.strain) == 0:
            if warn:
                print(f"warning: skipping {path}: no time-series rows", file=sys.stderr)
            continue
        rows.append(run_row(run, skip_fraction, blocks))
    rows.sort(key=lambda r: tuple(_sort_key(r[k]) for k in ("phi", "mu", "kn", "shear_rate")))
    return rows


def group_rows(rows, keys, digits=6):
    """Group rows by the values of `keys` (floats rounded to `digits` significant digits).

    Returns a list of (key tuple, rows) sorted by key.
    """
    groups = {}
    for r in rows:
        key = tuple(_round(r.get(k), digits) for k in keys)
        groups.setdefault(key, []).append(r)
    return sorted(groups.items(), key=lambda kv: tuple(_sort_key(v) for v in kv[0]))


def write_csv(rows, path):
    """Write rows (list of dicts) as CSV, columns in first-seen order; returns the path."""
    path = str(path)
    parent = os.path.dirname(path)
    if parent:
        os.makedirs(parent, exist_ok=True)
    fields = []
    for r in rows:
        for k in r:
            if k not in fields:
                fields.append(k)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: _csv_value(r.get(k, "")) for k in fields})
    return path


def script_parser(doc, out_default, out_help):
    """The parser every figure script starts from: its doc's first paragraph as description,
    the run paths and --out STEM."""
    parser = argparse.ArgumentParser(description=doc.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("paths", nargs="+", help="run.h5 files or folders searched for run.h5")
    parser.add_argument("--out", default=out_default, help=out_help)
    return parser


def parse_script_arguments(parser, argv=None):
    """Parsed arguments, the run files their paths name (a missing path is a usage error,
    exit 2) and the output stem (--out without a .png/.pdf suffix)."""
    args = parser.parse_args(argv)
    try:
        files = find_runs(args.paths)
    except FileNotFoundError as e:
        parser.error(str(e))
    stem = args.out[:-4] if args.out.lower().endswith((".png", ".pdf")) else args.out
    return args, files, stem


def add_common_arguments(parser):
    """--skip-fraction, --blocks shared by the scripts."""
    parser.add_argument("--skip-fraction", type=float, default=0.5,
                        help="fraction of the strain range dropped as transient before "
                             "averaging (default 0.5)")
    parser.add_argument("--blocks", type=int, default=8,
                        help="number of blocks for the standard error of the mean (default 8)")
    return parser


# --- small helpers ----------------------------------------------------------------------------

def _finite(x):
    try:
        return x is not None and math.isfinite(float(x))
    except (TypeError, ValueError):
        return False


def _round(x, digits):
    if isinstance(x, float) and math.isfinite(x) and x != 0:
        return float(f"{x:.{digits}g}")
    return x


def _sort_key(x):
    if _finite(x):
        return (0, float(x), "")
    return (1, 0.0, str(x))


def _fmt(x):
    return f"{float(x):.3g}" if _finite(x) else str(x)


def _csv_value(v):
    if isinstance(v, float):
        return "" if math.isnan(v) else repr(v)
    return v
