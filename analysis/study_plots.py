#!/usr/bin/python3
"""Figures of the oobleck studies (`oobleck study convergence|stiffness|crosscheck|stepsize`).

What it is: the plotting half of the study commands. The C++ command runs the simulations,
computes every number (errors, orders, verdicts) and writes DIR/study.csv and DIR/study.json;
it then calls

    /usr/bin/python3 analysis/study_plots.py KIND DIR

which draws DIR/study.png and DIR/study.pdf from those two files (nothing is recomputed here
except what a plot needs). It can be re-run by hand on a study folder, e.g. to restyle.
What it is not: a source of numbers; --json of the command never depends on Python.

How to read the figures:
  convergence  (a) η_r-series error (solid) and final-position error (dashed) against the
               fixed step dt, with guide slopes at the methods' formal orders: a straight
               line of slope p is order p. (b) the same against rtol for the adaptive
               methods (slope 1 is an error proportional to the tolerance). Which methods
               are adaptive, their orders and colours come from study.json's "integrators"
               (the table `oobleck methods --json` prints): no method is named here.
               Hollow rings: runs left out of the order fit (reference floor, dash-dotted;
               outside the asymptotic range; study.csv's excluded_because says why).
               (c), (d) work-precision: error against
               wall seconds and against RHS evaluations, one curve per method; lower left
               is better; dotted lines mark the target errors of the cost table.
  stiffness    (a) steady η_r (and its contact part) against k_n, log-log, with error bars:
               a flat line is a stiffness-independent branch, slope ~1 a branch set by the
               contact springs. (b) overlaps in % of the mean radius (mean over contacts,
               mean and peak of the largest). (c) contacts per particle and frictional
               fraction. (d) η_r against 1/k_n with the linear fit and its intercept, the
               hard-sphere limit, and whether the levels are asymptotic (study.json).
  crosscheck   (a) RMS distance between the two trajectories against strain (log scale) with
               the fitted exponential; (b) both η_r series; (c) each steady mean's
               difference in combined standard errors, the agreement threshold dashed.

  stepsize     drawn by study_stepsize_plot.py (η_r and Z against strain, with LF_DEM's series).

Only numpy and matplotlib (Debian's python3-numpy, python3-matplotlib); Agg backend.
"""

import argparse
import csv
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import oobleck_analysis as oa  # noqa: E402  (after the path is set)

plt = oa.plt



def integrator_rows(result):
    """The integrator table the study wrote (`oobleck methods --json`): name -> row, in table order."""
    return {row["name"]: row for row in result.get("integrators", [])}


def colour_of(method, rows):
    """One colour per table row (its position in the table); the reference run is black."""
    if method == "reference":
        return "k"
    names = list(rows)
    return f"C{names.index(method) % 10}" if method in names else None


def read_csv(path):
    """Rows of a CSV as dicts; numeric cells become floats (empty cells NaN)."""
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            row = {}
            for k, v in r.items():
                try:
                    row[k] = float(v) if v != "" else math.nan
                except ValueError:
                    row[k] = v
            rows.append(row)
    return rows


def positive(xs, ys):
    pts = [(x, y) for x, y in zip(xs, ys)
           if isinstance(x, float) and isinstance(y, float) and x > 0 and y > 0
           and math.isfinite(x) and math.isfinite(y)]
    return [p[0] for p in pts], [p[1] for p in pts]


def guide(ax, xs, ys, slope, label):
    """A dotted line of the given log-log slope through the geometric middle of the data."""
    xs, ys = positive(xs, ys)
    if len(xs) < 2:
        return
    x0 = math.exp(sum(map(math.log, xs)) / len(xs))
    y0 = math.exp(sum(map(math.log, ys)) / len(ys))
    lo, hi = min(xs), max(xs)
    ax.plot([lo, hi], [y0 * (lo / x0) ** slope, y0 * (hi / x0) ** slope], ":", color="0.5", lw=1)
    ax.annotate(label, (hi, y0 * (hi / x0) ** slope), fontsize=7, color="0.4")


def convergence(folder, rows, result):
    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5))
    (a, b), (c, d) = axes
    table = integrator_rows(result)
    orders = result.get("orders", {})
    methods = [m for m in dict.fromkeys(r["method"] for r in rows) if m not in ("reference", "reference-check")]
    targets = [t["target_error"] for m in result.get("cost_at_error", {}).values() for t in m]
    targets = sorted(set(targets))
    fixed_x, fixed_y, adapt_x, adapt_y = [], [], [], []
    for m in methods:
        pts = sorted((r for r in rows if r["method"] == m), key=lambda r: r["tolerance_or_dt"])
        x = [r["tolerance_or_dt"] for r in pts]
        e = [r["eta_error"] for r in pts]
        p = [r["position_error_rms"] for r in pts]
        order = orders.get(m)
        label = f"{m} (slope {order:.2f})" if isinstance(order, (int, float)) else m
        # The table's kind decides the panel; a study.json without the table falls back to the rows' kind.
        adaptive = table[m]["adaptive"] if m in table else not (pts and pts[0]["kind"] == "dt")
        ax = b if adaptive else a
        colour = colour_of(m, table)
        xe, ye = positive(x, e)
        ax.loglog(xe, ye, "o-", color=colour, label=label)
        xp, yp = positive(x, p)
        ax.loglog(xp, yp, "s--", color=colour, ms=3, lw=0.8, alpha=0.7)
        # Points the study left out of the order fit (study.csv says why): hollow rings.
        out = [k for k, r in enumerate(pts) if r.get("in_fit") == 0]
        xo, yo = positive([x[k] for k in out], [e[k] for k in out])
        if xo:
            ax.loglog(xo, yo, "o", mfc="none", mec=colour, ms=10, mew=1.2, label=f"{m}: left out of the fit")
        if ax is a:
            fixed_x += xe
            fixed_y += ye
        else:
            adapt_x += xe
            adapt_y += ye
        for ax2, key in ((c, "wall_seconds"), (d, "rhs_evals")):
            w = [r[key] for r in pts]
            pairs = sorted(zip(w, e))
            xw, yw = positive([q[0] for q in pairs], [q[1] for q in pairs])
            ax2.loglog(xw, yw, "o-", color=colour, label=m)
    for order in sorted({table[m]["order"] for m in methods if m in table and not table[m]["adaptive"]} or {1, 2}):
        guide(a, fixed_x, fixed_y, order, f"slope {order}")
    guide(b, adapt_x, adapt_y, 1, "slope 1")
    floor = result.get("reference", {}).get("eta_floor")
    for ax in (a, b):
        if isinstance(floor, (int, float)) and floor > 0 and ax.lines:
            ax.axhline(floor, ls="-.", color="0.5", lw=0.8, label="reference floor (η_r)")
    a.set_xlabel("fixed strain step dt")
    b.set_xlabel("relative tolerance rtol")
    for ax in (a, b):
        ax.set_ylabel("error (solid: η_r series, relative; dashed: positions, a1)")
        if not ax.lines:
            ax.text(0.5, 0.5, "no methods of this kind", ha="center", va="center", transform=ax.transAxes)
        else:
            ax.legend(fontsize=8)
    c.set_xlabel("wall seconds")
    d.set_xlabel("RHS evaluations")
    for ax in (c, d):
        ax.set_ylabel("η_r series error (relative)")
        for t in targets:
            ax.axhline(t, ls=":", color="0.6", lw=1)
        if ax.lines:
            ax.legend(fontsize=8)
    ref = result.get("reference", {})
    fig.suptitle(f"Convergence: {os.path.basename(result.get('case', ''))}, n = {result.get('n')}, "
                 f"strain window {result.get('strain_window')}; reference BDF rtol {ref.get('rtol', float('nan')):.3g}"
                 f" ({'confirmed' if result.get('reference_confirmed') else 'not confirmed'} by Richardson)",
                 fontsize=10)
    for ax, tag in zip(axes.flat, "abcd"):
        ax.set_title(f"({tag})", loc="left", fontsize=9)
    fig.tight_layout()
    return fig


def stiffness(folder, rows, result):
    fig, (a, b, c, d) = plt.subplots(1, 4, figsize=(18, 4.3))
    rows = [r for r in rows if r.get("status") == "finished"]
    kn = [r["kn"] for r in rows]

    def err(name):
        return [r.get(name + "_err", math.nan) if math.isfinite(r.get(name + "_err", math.nan)) else 0 for r in rows]

    a.errorbar(kn, [r["viscosity"] for r in rows], yerr=err("viscosity"), fmt="o-", capsize=3, label="η_r")
    a.errorbar(kn, [r["viscosity_contact"] for r in rows], yerr=err("viscosity_contact"), fmt="s--", capsize=3,
               ms=4, label="contact part")
    a.set_xscale("log")
    eta = [r["viscosity"] for r in rows if math.isfinite(r["viscosity"])]
    if eta and min(eta) > 0 and max(eta) / min(eta) > 3:
        a.set_yscale("log")
    slope = result.get("slope", {})
    if slope.get("value") is not None:
        a.set_title(f"d ln η_r / d ln k_n = {slope['value']:.2f} ± {(slope.get('error') or math.nan):.2f}", fontsize=9)
    a.set_xlabel("k_n (k_t scaled with it)")
    a.set_ylabel("steady η_r")
    a.legend(fontsize=8)
    b.plot(kn, [100 * r["contact_overlap_mean"] for r in rows], "o-", label="mean over contacts")
    b.errorbar(kn, [100 * r["max_overlap"] for r in rows], yerr=[100 * e for e in err("max_overlap")], fmt="s-",
               capsize=3, label="largest (mean)")
    b.plot(kn, [100 * r["max_overlap_peak"] for r in rows], "^:", label="largest (peak)")
    b.set_xscale("log")
    b.set_xlabel("k_n")
    b.set_ylabel("overlap, % of the mean radius")
    b.legend(fontsize=8)
    c.errorbar(kn, [r["contacts_per_particle"] for r in rows], yerr=err("contacts_per_particle"), fmt="o-",
               capsize=3, label="contacts per particle")
    c.set_xscale("log")
    c.set_xlabel("k_n")
    c.set_ylabel("contacts per particle Z")
    c2 = c.twinx()
    c2.errorbar(kn, [r["frictional_fraction"] for r in rows], yerr=err("frictional_fraction"), fmt="s--",
                color="C3", capsize=3, label="frictional fraction")
    c2.set_ylabel("frictional fraction", color="C3")
    c2.set_ylim(-0.05, 1.05)
    hard_sphere_panel(d, rows, err("viscosity"), result.get("hard_sphere", {}))
    fig.suptitle(f"Stiffness: {os.path.basename(result.get('case', ''))}: {result.get('verdict', '')}", fontsize=9)
    fig.tight_layout()
    return fig


def hard_sphere_panel(ax, rows, eta_err, hard_sphere):
    """(d) η_r against 1/k_n, the fitted line Q_0 + c/k_n and its intercept: the hard-sphere limit."""
    inv = [1 / r["kn"] for r in rows]
    ax.errorbar(inv, [r["viscosity"] for r in rows], yerr=eta_err, fmt="o", capsize=3, label="η_r")
    fit = hard_sphere.get("limits", {}).get("viscosity", {})
    value, slope = fit.get("value"), fit.get("slope_in_inverse_kn")
    if value is not None and slope is not None and inv:
        xs = [0, max(inv)]
        ax.plot(xs, [value + slope * x for x in xs], "-", color="C1", label="linear fit")
        ax.errorbar([0], [value], yerr=[fit.get("error") or 0], fmt="*", ms=10, color="C1", capsize=3,
                    label=f"1/k_n → 0: {value:.4g} ± {(fit.get('error') or math.nan):.2g}")
    ax.set_xlim(left=-0.02 * max(inv, default=1))
    ax.set_xlabel("1/k_n")
    ax.set_ylabel("steady η_r")
    ax.set_title(f"regime: {hard_sphere.get('asymptotic', 'undetermined')}", fontsize=9)
    ax.legend(fontsize=8)


def crosscheck(folder, rows, result):
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(14, 4.3))
    ref = result.get("reference", {}).get("method", "reference")
    against = result.get("against", {}).get("method", "against")
    s = [r["strain"] for r in rows if math.isfinite(r.get("position_divergence_rms", math.nan))]
    dv = [r["position_divergence_rms"] for r in rows if math.isfinite(r.get("position_divergence_rms", math.nan))]
    xs, ys = positive(s, dv)
    if xs:
        a.semilogy(xs, ys, "o", ms=3, label="RMS position difference")
    div = result.get("divergence", {})
    if div.get("growth_rate") is not None and xs:
        lo = div.get("fit_from_strain") or min(xs)
        hi = div.get("fit_to_strain") or max(xs)
        g, i0 = div["growth_rate"], div["intercept"]
        a.semilogy([lo, hi], [math.exp(i0 + g * lo), math.exp(i0 + g * hi)], "-", color="C3",
                   label=f"exp({g:.3g} γ) (growth phase)")
    a.set_xlabel("strain")
    a.set_ylabel("distance between trajectories (a1)")
    a.legend(fontsize=8)
    strain = [r["strain"] for r in rows]
    b.plot(strain, [r["eta_reference"] for r in rows], "-", label=ref)
    b.plot(strain, [r["eta_against"] for r in rows], "--", label=against)
    b.set_xlabel("strain")
    b.set_ylabel("η_r")
    b.legend(fontsize=8)
    stats = result.get("statistics", [])
    names = [q["quantity"].replace("_per_particle", "").replace("_", " ") for q in stats]
    sig = [q["sigmas"] if q["sigmas"] is not None else math.nan for q in stats]
    colours = ["C2" if q.get("agree") else "C3" for q in stats]
    c.bar(range(len(stats)), [x if math.isfinite(x) else 0 for x in sig], color=colours)
    c.axhline(result.get("agreement_sigmas", 2), ls="--", color="k", lw=1)
    c.set_xticks(range(len(stats)))
    c.set_xticklabels(names, rotation=30, ha="right", fontsize=8)
    c.set_ylabel("|difference| / combined standard error")
    fig.suptitle(f"Crosscheck {against} vs {ref}: {result.get('verdict', '')}", fontsize=9)
    fig.tight_layout()
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    parser.add_argument("kind", choices=["convergence", "stiffness", "crosscheck", "stepsize"])
    parser.add_argument("folder", help="the study's --out folder (with study.csv and study.json)")
    parser.add_argument("--out", help="figure stem (default FOLDER/study)")
    args = parser.parse_args(argv)
    rows = read_csv(os.path.join(args.folder, "study.csv"))
    with open(os.path.join(args.folder, "study.json")) as f:
        result = json.load(f)
    if args.kind == "stepsize":  # its figure lives in study_stepsize_plot.py (it reads LF_DEM files too)
        import study_stepsize_plot
        fig = study_stepsize_plot.stepsize(args.folder, rows, result)
    else:
        fig = {"convergence": convergence, "stiffness": stiffness, "crosscheck": crosscheck}[args.kind](
            args.folder, rows, result)
    paths = oa.save_figure(fig, args.out or os.path.join(args.folder, "study"))
    print("\n".join(paths))
    return 0


if __name__ == "__main__":
    sys.exit(main())
