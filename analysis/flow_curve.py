#!/usr/bin/python3
"""Flow curves: relative viscosity vs shear rate and vs stress (PRL Fig. 1a and 1b), and Γ̇ vs σ̃.

What it shows
    Left panel, η_r against Γ̇ = 6πη0 a1² γ̇ / F_R* (Fig. 1a); right panel, η_r against
    σ̃ = η_r Γ̇ (Fig. 1b). Each point is one run: the mean of the `viscosity` time series over
    the steady part (the last half of the strain by default), with the standard error from
    block averages as error bar. Runs are joined into lines by (φ, k_n, μ): the colour names
    the (φ, k_n) group, the line style the friction (μ = 1 solid, 0.1 dashed, 0 dotted,
    anything else dash-dot), as in the PRL. η_r includes the solvent 1 and the Einstein 5φ/2.
    Third panel, the S-curve: Γ̇ against σ̃, rate-controlled runs as lines with circles,
    stress-controlled runs (cases/prl2013/s_curve*.toml) as squares on top, with error bars
    in Γ̇; a stress-controlled run that ended `jammed` is a cross at its last Γ̇.
    Hollow markers are runs flagged as `oobleck info` and sweep.csv flag them: η_r drifts
    between the halves of the averaged window by more than 3 standard errors, or the largest
    overlap in the window exceeds 5 % of the mean radius, or exact events left a sliding re-check
    unsettled (stats unsettled_slips); their means are not steady (or not converged) values.

How to run
    /usr/bin/python3 analysis/flow_curve.py out/ --out figures/flow_curve
    /usr/bin/python3 analysis/flow_curve.py out/phi0.56_*/run.h5 --out fig1ab
    Paths are run.h5 files or folders searched recursively for run.h5. Writes STEM.png,
    STEM.pdf and STEM.csv (one row per run, every steady mean with its error; --csv to move it).

How to read it
    A flat line is Newtonian; a slope between 0 and 1 on the left panel is continuous shear
    thickening (CST); a jump of η_r over a small range of Γ̇ (local slope d ln η_r / d ln Γ̇ ≥ 1,
    i.e. σ̃ growing at least like Γ̇²) is discontinuous shear thickening (DST). On the right
    panel DST appears as a near-vertical rise at a common onset stress. Γ̇ and σ̃ are in the
    PRL's (and LF_DEM's) unit: compare with the PRL's figure directly (docs/model.md, Units).
    On the third panel an S-shaped curve (Γ̇ falling while σ̃ rises) is the unstable DST branch
    that only stress control can hold; crosses near Γ̇ → 0 are shear-jammed states.
"""

import math
import sys

import numpy as np

import oobleck_analysis as oa
from oobleck_analysis import plt


def draw_points(ax, x, y, flagged, colour):
    """Filled markers for steady runs, hollow ones for runs flagged (drift, overlap or unsettled)."""
    for mask, face in ((~flagged, colour), (flagged, "none")):
        if mask.any():
            ax.plot(x[mask], y[mask], linestyle="none", marker="o", markersize=5, color=colour,
                    markerfacecolor=face, markeredgewidth=1.2, zorder=3)


def physical_stiffness(row):
    """k_n in F_R*/a1: case files give it in units of the reference rate (Γ̇ under rate
    control, σ̃ under stress control; docs/model.md, Units)."""
    reference = row.get("target_stress") if row.get("control") == "stress" else row.get("target_rate")
    # Three digits: the case files round K/σ̃ (166667 · 0.3 is K = 5e4 too).
    return float(f"{row['kn'] * reference:.3g}") if oa._finite(reference) else math.nan


def plot_flow_curves(rows, skip_fraction=0.5, blocks=8, stiffness="per-rate"):
    fig, (ax_rate, ax_stress, ax_curve) = plt.subplots(1, 3, figsize=(16, 4.5))
    # Lines join runs of one k_n as the case files give it (per rate: the PRL's hard-sphere
    # convention), or with --stiffness physical of one k_n in F_R*/a1 (one system across rates
    # and stresses: cases/prl2013/s_curve_reduced*.toml).
    if stiffness == "physical":
        rows = [dict(r, kn=physical_stiffness(r)) for r in rows]
    kn_label = "$K$" if stiffness == "physical" else "$k_n$"
    # Runs of different sizes n are kept apart (the PRL compares n = 512 and 2048 too).
    keys = ("phi", "kn", "n") if len({r["n"] for r in rows}) > 1 else ("phi", "kn")
    groups = oa.group_rows(rows, keys)
    colours = oa.distinct_colours(len(groups))
    any_flagged = False
    for gi, (key, members) in enumerate(groups):
        phi, kn = key[0], key[1]
        size = f", n={key[2]}" if len(key) > 2 else ""
        colour = colours[gi]
        for (mu,), line in oa.group_rows(members, ("mu",)):
            line = [r for r in line if oa._finite(r["viscosity"]) and oa._finite(r["shear_rate"])]
            if not line:
                continue
            style = oa.mu_linestyle(mu)
            eta = np.array([r["viscosity"] for r in line])
            eta_err = np.nan_to_num(np.array([r["viscosity_err"] for r in line]))
            rate, rate_lab = oa.rate_axis([r["shear_rate"] for r in line])
            rate_err = np.nan_to_num(oa.rate_axis([r["shear_rate_err"] for r in line])[0])
            stress, stress_lab = oa.stress_axis([r["stress"] for r in line])
            stress_err = np.nan_to_num(oa.stress_axis([r["stress_err"] for r in line])[0])
            label = f"φ={phi:.3g}, {kn_label}={kn:.3g}{size}, μ={mu:g}"
            flagged = np.array([oa.is_flagged(r) for r in line])
            any_flagged = any_flagged or flagged.any()
            for ax, x, xerr in ((ax_rate, rate, rate_err), (ax_stress, stress, stress_err)):
                order = np.argsort(x)
                ax.errorbar(x[order], eta[order], yerr=eta_err[order], xerr=xerr[order],
                            color=colour, linestyle=style, marker="none", capsize=2, label=label)
                draw_points(ax, x, eta, flagged, colour)
            ax_rate.set_xlabel(rate_lab)
            ax_stress.set_xlabel(stress_lab)
            plot_s_curve(ax_curve, line, stress, stress_err, rate, rate_err, colour, style)
            ax_curve.set_xlabel(stress_lab)
            ax_curve.set_ylabel(rate_lab)
    for ax, title in ((ax_rate, "(a) η_r vs rate (PRL Fig. 1a)"),
                      (ax_stress, "(b) η_r vs stress (PRL Fig. 1b)"),
                      (ax_curve, "(c) rate vs stress: stress control (squares, x: jammed)")):
        ax.set_xscale("log")
        ax.set_yscale("log")
        if ax is not ax_curve:
            ax.set_ylabel(oa.ETA_R_LABEL + " (incl. 1 + 5φ/2)")
        ax.set_title(title, fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
    if not rows:
        for ax in (ax_rate, ax_stress, ax_curve):
            ax.text(0.5, 0.5, "no runs", transform=ax.transAxes, ha="center")
    else:
        handles, _ = ax_stress.get_legend_handles_labels()
        if any_flagged:
            handles.append(oa.flagged_legend_handle())
        ax_stress.legend(handles=handles, fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0),
                         title=f"colour: (φ, {kn_label}); line: μ", title_fontsize=7)
    sizes = sorted({r["n"] for r in rows if r["n"]})
    fig.suptitle(f"Flow curves, {len(rows)} run(s), n = {', '.join(str(n) for n in sizes)}; "
                 f"{oa.averaging_window_text(skip_fraction, blocks)} (error bars)", fontsize=9)
    fig.tight_layout()
    return fig


def plot_s_curve(ax, line, stress, stress_err, rate, rate_err, colour, style):
    """Γ̇ vs σ̃ of one line: rate-controlled runs joined, stress-controlled ones as squares,
    jammed ones (rate → 0, often negative or below the log axis) as crosses at their last rate."""
    control = np.array([r.get("control", "rate") for r in line])
    jammed = np.array([r.get("status", "") == "jammed" for r in line])
    by_rate = control != "stress"
    if by_rate.any():
        order = np.argsort(stress[by_rate])
        ax.errorbar(stress[by_rate][order], rate[by_rate][order], yerr=rate_err[by_rate][order],
                    color=colour, linestyle=style, marker="o", markersize=3, capsize=2)
    flowing = ~by_rate & ~jammed & (rate > 0)
    if flowing.any():
        order = np.argsort(stress[flowing])
        ax.errorbar(stress[flowing][order], rate[flowing][order], yerr=rate_err[flowing][order],
                    color=colour, linestyle="none", marker="s", markersize=5, capsize=2)
    stopped = ~by_rate & jammed
    if stopped.any():
        floor = np.nanmin(rate[rate > 0]) / 3 if (rate > 0).any() else 1e-6
        ax.plot(stress[stopped], np.maximum(np.abs(rate[stopped]), floor), color=colour,
                linestyle="none", marker="x", markersize=7)


def main(argv=None):
    p = oa.script_parser(__doc__, "flow_curve",
                         "output stem: STEM.png, STEM.pdf, STEM.csv")
    p.add_argument("--csv", default=None, help="CSV path (default STEM.csv)")
    p.add_argument("--stiffness", choices=("per-rate", "physical"), default="per-rate",
                   help="join runs of one k_n as given (per rate, default) or of one k_n · reference "
                        "rate (F_R*/a1: one physical system across rates and stresses)")
    oa.add_common_arguments(p)
    a, files, stem = oa.parse_script_arguments(p, argv)
    rows = oa.collect_rows(files, a.skip_fraction, a.blocks)
    if not rows:
        print("flow_curve: no readable runs found in " + " ".join(a.paths), file=sys.stderr)
        return 2
    fig = plot_flow_curves(rows, *oa.rows_window(rows), a.stiffness)
    written = oa.save_figure(fig, stem)
    written.append(oa.write_csv(rows, a.csv or stem + ".csv"))
    print("\n".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
