#!/usr/bin/python3
"""Overlay oobleck runs and LF_DEM data_*.dat series: η_r and contacts per particle vs strain.

What it shows
    Top panel: the relative viscosity η_r against strain for every oobleck run (solid lines)
    and every LF_DEM output file (dashed, markers), log axis. LF_DEM's `viscosity` omits the
    Einstein term 5φ/2 (its solvent 1 sits in its hydro part): 5φ/2 is added, φ from the
    file's `# VF` line, so both curves are oobleck's η_r = 1 + 5φ/2 + particle terms. Only
    totals are compared: the two codes group the parts differently (LF_DEM's hydro holds the
    solvent and the lubrication of touching pairs, which oobleck counts as dashpot; their
    repulsion parts differ by the stresslet of the repulsion-driven motion).
    Bottom panel: contacts per particle (LF_DEM's `contact number`, oobleck's
    contacts_per_particle) and the frictional ones (dotted).
    LF_DEM's columns are found by the names in its own header (`#4: viscosity`), never by
    position, so files from other LF_DEM versions or output settings read the same.

How to run
    /usr/bin/python3 analysis/lfdem_compare.py out/bdf_run \\
        --lfdem ../shared/data/lfdem/reference/N256_rate0.02_dispmax1e-4.dat --out cmp
    Any number of oobleck runs (run.h5 files or folders searched for run.h5, or none) and of
    --lfdem files. Writes STEM.png, STEM.pdf and STEM.csv: one row per (oobleck run, LF_DEM
    file) pair over their common strain range (--window A,B to narrow it) with the mean and
    largest relative difference of η_r (oobleck interpolated at LF_DEM's strains) and both
    codes' mean contact numbers; the same table is printed. With LF_DEM files only, the rows
    compare each file with the first.

How to read it
    Runs from the same configuration and parameters should follow each other until the
    chaotic divergence of the trajectories (for the n = 256 reference at Γ̇ = 0.02, strain
    ~0.1); past it compare plateaus (η_r level, contact number), not curves. A mean relative
    difference of a few % before the divergence is agreement; a jump of the contact number
    to ~2.5-3.5 per particle with η_r rising by a decade is the thickened state.
"""

import argparse
import math
import re
import sys

import numpy as np

import oobleck_analysis as oa
from oobleck_analysis import plt

# LF_DEM's own column names (its OutputData header lines "#k: name" or "#k-m: name").
STRAIN = "cumulated shear strain"
VISCOSITY = "viscosity"
CONTACTS = "contact number"
FRICTIONAL = "frictional contact number"

_COLUMN_LINE = re.compile(r"^#\s*(\d+)(?:\s*-\s*(\d+))?\s*:\s*(.*?)\s*$")
_UNITS_LINE = re.compile(r"^#\s*data in (\S+) units\.?\s*$")
_META_LINE = re.compile(r"^#\s*(\S+)\s+(.*?)\s*$")


class LfdemData:
    """One LF_DEM data_*.dat file, read completely.

    path; meta (header key -> text: np, VF, Lx, ..., flow_type, and "LF_DEM" -> "version ...");
    units (the "data in X units." line, e.g. "repulsion"); columns (name -> (first, last),
    0-based, inclusive; a name may span several columns); data (rows × columns array).
    """

    def __init__(self, path):
        self.path = str(path)
        self.meta, self.columns, self.units = {}, {}, ""
        rows = []
        with open(self.path, encoding="utf-8", errors="replace") as f:
            for number, line in enumerate(f, 1):
                line = line.strip()
                if not line:
                    continue
                if line.startswith("#"):
                    self._header_line(line)
                    continue
                try:
                    rows.append([float(x) for x in line.split()])
                except ValueError:
                    raise ValueError(f"{self.path}:{number}: not a row of numbers") from None
        if STRAIN not in self._lower_names():
            raise ValueError(f"{self.path}: no '#k: {STRAIN}' header line: not an LF_DEM data file")
        width = 1 + max(last for _, last in self.columns.values())
        short = [i for i, r in enumerate(rows) if len(r) < width]
        if short:
            raise ValueError(f"{self.path}: data row {short[0] + 1} has {len(rows[short[0]])} numbers, "
                             f"the header names {width} columns")
        self.data = np.array([r[:width] for r in rows], dtype=float).reshape(len(rows), width)

    def _header_line(self, line):
        m = _COLUMN_LINE.match(line)
        if m:
            first = int(m.group(1)) - 1
            last = int(m.group(2)) - 1 if m.group(2) else first
            self.columns[m.group(3)] = (first, last)
            return
        m = _UNITS_LINE.match(line)
        if m:
            self.units = m.group(1)
            return
        m = _META_LINE.match(line)
        if m:
            self.meta[m.group(1)] = m.group(2)

    def _lower_names(self):
        return {name.lower(): name for name in self.columns}

    def column(self, name):
        """The column called `name` in the header (case-insensitive); a name spanning several
        columns gives a 2-D array. KeyError naming the file and the names it has otherwise."""
        found = self._lower_names().get(name.lower())
        if found is None:
            raise KeyError(f"{self.path}: no column '{name}' in the LF_DEM header "
                           f"(it has: {', '.join(self.columns)})")
        first, last = self.columns[found]
        return self.data[:, first] if first == last else self.data[:, first:last + 1]

    def has(self, name):
        return name.lower() in self._lower_names()

    @property
    def phi(self):
        return float(self.meta.get("VF", "nan"))

    @property
    def n(self):
        return int(self.meta["np"]) if "np" in self.meta else None

    @property
    def strain(self):
        return self.column(STRAIN)

    def viscosity(self):
        """η_r in oobleck's convention: LF_DEM's viscosity + 5φ/2."""
        return self.column(VISCOSITY) + 2.5 * self.phi

    @property
    def name(self):
        stem = self.path.rsplit("/", 1)[-1]
        return stem[:-4] if stem.endswith(".dat") else stem


def read_lfdem(path):
    return LfdemData(path)


class Curve:
    """Strain, η_r, contacts, frictional contacts of one series (either code), and its label."""

    def __init__(self, label, strain, viscosity, contacts, frictional, source):
        self.label, self.source = label, source
        self.strain, self.viscosity = np.asarray(strain, float), np.asarray(viscosity, float)
        self.contacts, self.frictional = np.asarray(contacts, float), np.asarray(frictional, float)


def curve_of_run(run):
    return Curve(f"oobleck {run.name}", run.strain, run.series["viscosity"],
                 run.column("contacts_per_particle"), run.column("frictional_contacts_per_particle"), "oobleck")


def curve_of_lfdem(d):
    nan = np.full(len(d.strain), np.nan)
    return Curve(f"LF_DEM {d.name}", d.strain, d.viscosity(),
                 d.column(CONTACTS) if d.has(CONTACTS) else nan,
                 d.column(FRICTIONAL) if d.has(FRICTIONAL) else nan, "LF_DEM")


def compare(test, reference, window=None):
    """test against reference over their common strain range (∩ window): a row dict with the
    mean and max relative η_r difference (test interpolated at the reference's strains) and
    the mean contact numbers of both, or None if they share no strain."""
    lo = max(test.strain.min(), reference.strain.min())
    hi = min(test.strain.max(), reference.strain.max())
    if window is not None:
        lo, hi = max(lo, window[0]), min(hi, window[1])
    at = (reference.strain >= lo - 1e-12) & (reference.strain <= hi + 1e-12)
    if len(test.strain) < 1 or not np.any(at):
        return None
    order = np.argsort(test.strain)
    strain = reference.strain[at]
    eta = np.interp(strain, test.strain[order], test.viscosity[order])
    rel = np.abs(eta - reference.viscosity[at]) / np.abs(reference.viscosity[at])
    tz = np.interp(strain, test.strain[order], test.contacts[order])
    return {
        "test": test.label, "reference": reference.label, "from_strain": float(strain.min()),
        "to_strain": float(strain.max()), "points": int(at.sum()),
        "mean_rel_diff_viscosity": float(np.mean(rel)), "max_rel_diff_viscosity": float(np.max(rel)),
        "strain_of_max_diff": float(strain[int(np.argmax(rel))]),
        "test_mean_viscosity": float(np.mean(eta)), "reference_mean_viscosity": float(np.mean(reference.viscosity[at])),
        "test_mean_contacts": float(np.nanmean(tz)) if np.any(np.isfinite(tz)) else math.nan,
        "reference_mean_contacts": (float(np.nanmean(reference.contacts[at]))
                                    if np.any(np.isfinite(reference.contacts[at])) else math.nan),
    }


def plot_curves(ours, theirs):
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(7, 7), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, c in enumerate(ours + theirs):
        colour = colours[k % len(colours)]
        style = dict(ls="-", lw=1.5) if c.source == "oobleck" else dict(ls="--", lw=1.2, marker=".", ms=3)
        positive = c.viscosity > 0
        top.plot(c.strain[positive], c.viscosity[positive], color=colour, label=c.label, **style)
        bottom.plot(c.strain, c.contacts, color=colour, **style)
        if np.any(np.isfinite(c.frictional)):
            bottom.plot(c.strain, c.frictional, color=colour, ls=":", lw=1)
    top.set_yscale("log")
    top.set_ylabel(r"$\eta_r$ (with $5\phi/2$; LF_DEM's + $5\phi/2$)")
    top.legend(fontsize=7)
    top.set_title("oobleck (solid) and LF_DEM (dashed): totals only, the parts are grouped differently",
                  fontsize=8)
    bottom.set_xlabel("strain")
    bottom.set_ylabel("contacts per particle (dotted: frictional)")
    fig.tight_layout()
    return fig


def window_of(text):
    try:
        a, b = (float(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--window '{text}': expected A,B (two strains)") from None
    if not a < b:
        raise argparse.ArgumentTypeError(f"--window '{text}': expected A < B")
    return (a, b)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("paths", nargs="*", help="oobleck run.h5 files or folders searched for run.h5")
    p.add_argument("--lfdem", nargs="+", default=[], metavar="DATA.dat", help="LF_DEM data_*.dat files")
    p.add_argument("--window", type=window_of, help="compare over strains A,B only (default: the common range)")
    p.add_argument("--out", default="lfdem_compare", help="output stem (STEM.png, STEM.pdf, STEM.csv)")
    a = p.parse_args(argv)
    try:
        files = oa.find_runs(a.paths) if a.paths else []
    except FileNotFoundError as e:
        p.error(str(e))
    if not files and not a.lfdem:
        p.error("nothing to compare: give oobleck runs and/or --lfdem files")
    try:
        lfdem = [read_lfdem(f) for f in a.lfdem]
        theirs = [curve_of_lfdem(d) for d in lfdem]
    except (OSError, ValueError, KeyError) as e:
        print(f"lfdem_compare: {e}", file=sys.stderr)
        return 2
    ours = []
    for f in files:
        run = oa.open_run(f)
        ours.append(curve_of_run(run))
        for d in lfdem:
            if d.n is not None and run.n is not None and (d.n != run.n or abs(d.phi - run.phi) > 5e-3):
                print(f"warning: {run.name} (n = {run.n}, φ = {run.phi:.4g}) and {d.name} (n = {d.n}, "
                      f"φ = {d.phi:.4g}) are different systems", file=sys.stderr)
    pairs = [(o, t) for o in ours for t in theirs] if ours else [(t, theirs[0]) for t in theirs[1:]]
    rows = [r for r in (compare(x, y, a.window) for x, y in pairs) if r is not None]
    stem = a.out[:-4] if a.out.lower().endswith((".png", ".pdf")) else a.out
    written = oa.save_figure(plot_curves(ours, theirs), stem)
    written.append(str(oa.write_csv(rows, stem + ".csv")))
    for r in rows:
        print(f"{r['test']} vs {r['reference']}: strain {r['from_strain']:.3g}-{r['to_strain']:.3g}, "
              f"η_r mean rel. diff {100 * r['mean_rel_diff_viscosity']:.2f} %, max "
              f"{100 * r['max_rel_diff_viscosity']:.2f} % at {r['strain_of_max_diff']:.3g}; contacts "
              f"{r['test_mean_contacts']:.3g} vs {r['reference_mean_contacts']:.3g}")
    print("\n".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
