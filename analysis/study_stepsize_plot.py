#!/usr/bin/python3
"""The stepsize study's figure (`oobleck study stepsize`): η_r and contacts per particle against strain.

What it shows
    (a) η_r against strain (log axis) for every method of the study: BDF at its rtol (solid),
    the fixed-step method at each disp_max, one colour family per integrator.scheme (LF_DEM's
    own step "lfdem" red dashed, oobleck's blue-violet dash-dot; darker = finer step), the converged
    reference thick black; LF_DEM's series given to the study with --lfdem (study.json's
    "lfdem_files") dotted with markers, η_r in oobleck's convention (LF_DEM's viscosity + 5φ/2,
    read by lfdem_compare.read_lfdem from LF_DEM's own header). A vertical tick marks each
    method's departure strain; the shaded band is the late window of the steady means.
    (b) contacts per particle, same lines.
    With LF_DEM files it also writes DIR/lfdem_comparison.csv (and prints it): per (method, LF_DEM
    file) the mean and largest relative η_r difference over their common strains and both mean
    contact numbers (lfdem_compare.compare, the same numbers as analysis/lfdem_compare.py).
How to run
    Called by the study as `study_plots.py stepsize DIR`; by hand:
    /usr/bin/python3 analysis/study_stepsize_plot.py DIR [--out STEM]
How to read it
    A method that follows the black curve through the rise of η_r (the DST onset) resolves it;
    one that stays low (or rises early) misplaces the onset. Numbers: DIR/summary.txt, methods.csv.
"""

import argparse
import json
import math
import os
import sys
import textwrap

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lfdem_compare as lc  # noqa: E402
import oobleck_analysis as oa  # noqa: E402

plt = oa.plt


def _series(rows, label):
    pts = [(r["strain"], r["eta"], r["contacts_per_particle"]) for r in rows if r.get("method") == label]
    return [p[0] for p in pts], [p[1] for p in pts], [p[2] for p in pts]


def lfdem_comparison(folder, rows, result, lfdem):
    """Every method against every LF_DEM series: DIR/lfdem_comparison.csv, one row per pair."""
    out = []
    for m in result.get("methods", []):
        g, eta, z = _series(rows, m["label"])
        if not g:
            continue
        curve = lc.Curve(m["label"], g, eta, z, [math.nan] * len(g), "oobleck")
        for d in lfdem:
            row = lc.compare(curve, lc.curve_of_lfdem(d))
            if row:
                out.append(row)
    if not out:
        return
    path = os.path.join(folder, "lfdem_comparison.csv")
    with open(path, "w") as f:
        f.write(",".join(out[0]) + "\n")
        for row in out:
            f.write(",".join(str(v) for v in row.values()) + "\n")
    for row in out:
        print(f"{row['test']} vs {row['reference']}: strain {row['from_strain']:g}-{row['to_strain']:g}, η_r mean "
              f"rel. diff {100 * row['mean_rel_diff_viscosity']:.2f} %, max {100 * row['max_rel_diff_viscosity']:.2f} %"
              f"; contacts {row['test_mean_contacts']:.3g} vs {row['reference_mean_contacts']:.3g}")


def stepsize(folder, rows, result):
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 4.5))
    methods = result.get("methods", [])
    fixed = [m for m in methods if m["method"] != "bdf" and not m.get("reference")]
    families = {"lfdem": (plt.cm.Reds, "--"), "oobleck": (plt.cm.Purples, "-.")}
    for i, m in enumerate(methods):
        g, eta, z = _series(rows, m["label"])
        if not g:
            continue
        if m.get("reference"):
            style = dict(color="k", lw=2.2, ls="-")
        elif m["method"] == "bdf":
            style = dict(color="C0", lw=1.4, ls="-")
        else:
            cmap, ls = families.get(m.get("scheme") or "oobleck", (plt.cm.Greens, ":"))
            same = [f for f in fixed if f.get("scheme") == m.get("scheme")]
            shade = 0.45 + 0.55 * (same.index(m) + 1) / max(1, len(same)) if m in same else 1.0
            style = dict(color=cmap(shade), lw=1.4, ls=ls)
        label = m["label"] + ("" if m.get("thickened") is None else (" (thickened)" if m["thickened"] else ""))
        a.semilogy(g, eta, label=label, **style)
        b.plot(g, z, label=m["label"], **style)
        dep = m.get("departure_strain")
        if dep is not None and math.isfinite(dep):
            a.axvline(dep, color=style["color"], ls=":", lw=0.9)
    lfdem = []
    for k, path in enumerate(result.get("lfdem_files", [])):
        try:
            d = lc.read_lfdem(path)
        except (OSError, ValueError) as e:
            print(f"study_stepsize_plot: {path}: {e}", file=sys.stderr)
            continue
        lfdem.append(d)
        window = result.get("strain_window", max(d.strain))
        keep = d.strain <= window + 1e-9
        # Green, orange, ...: not the reds and violets of the fixed-step runs.
        style = dict(color=("C2", "C1", "C8", "C9", "C7")[k % 5], ls=":", marker="o", ms=3, lw=1.2)
        a.semilogy(d.strain[keep], d.viscosity()[keep], label=f"LF_DEM {d.name}", **style)
        if d.has(lc.CONTACTS):
            b.plot(d.strain[keep], d.column(lc.CONTACTS)[keep], label=f"LF_DEM {d.name}", **style)
    lfdem_comparison(folder, rows, result, lfdem)
    late = result.get("late_window_from")
    for ax in (a, b):
        if late is not None:
            ax.axvspan(late, result.get("strain_window", late), color="0.9", zorder=0)
        ax.set_xlabel("strain")
    a.set_ylabel("η_r")
    b.set_ylabel("contacts per particle Z")
    a.legend(fontsize=7)
    b.legend(fontsize=7)
    fig.suptitle(textwrap.fill(f"Stepsize study: {result.get('verdict', '')}", 170), fontsize=8)
    fig.tight_layout()
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("folder", help="the study's --out folder (study.csv and study.json)")
    parser.add_argument("--out", help="figure stem (default FOLDER/study)")
    args = parser.parse_args(argv)
    import study_plots
    rows = study_plots.read_csv(os.path.join(args.folder, "study.csv"))
    with open(os.path.join(args.folder, "study.json")) as f:
        result = json.load(f)
    print("\n".join(oa.save_figure(stepsize(args.folder, rows, result), args.out or os.path.join(args.folder, "study"))))
    return 0


if __name__ == "__main__":
    sys.exit(main())
