#!/usr/bin/python3
"""Time series of one run: η_r and its components, contacts and overlaps vs strain.

What it shows
    Top panel: the relative viscosity η_r (`viscosity`, thick black) and each additive part —
    solvent (1), Einstein one-body (5φ/2), hydrodynamic lubrication, contact springs,
    contact dashpots, repulsion — against strain; the dotted horizontal line is the steady
    mean of η_r (from the --skip-fraction point on, shaded) with its block-average error in
    the legend. Log axis by default; when a component reaches zero or below (a component
    before the first contact, a dashpot term of either sign) the axis is symmetric-log instead
    (linear within ±linthresh, given in the title), so every value is drawn; --linear for a
    linear axis.
    Bottom panel: contacts per particle (all, frictional, sliding; left axis) and the largest
    overlap as a fraction of the mean radius (right axis, red). This is the start-up curve
    behind every point of PRL Fig. 1 (the PRL's reference run: η_r from ~18 to ~10³ within
    0.4 strain, ~3.7 contacts per particle, overlaps of 2.5-4 %).

How to run
    /usr/bin/python3 analysis/timeseries.py out/phi056_rate10/run.h5 --out ts_phi056
    Several runs: one figure per run, STEM_<k>_<name>.png/pdf (k its index in sorted order).

How to read it
    The viscosity should reach a plateau with fluctuations: if it still drifts over the
    averaging window (shaded) the run is too short for a steady mean. The component that
    dominates the plateau tells the mechanism: lubrication (hydro) in the unthickened state,
    contact in the frictional (thickened) one. The sum of the components equals η_r. Overlaps
    above a few % mean k_n is too soft for the rate (the PRL's hard-sphere limit needs them
    small).
"""

import re
import sys

import numpy as np

import oobleck_analysis as oa
from oobleck_analysis import plt

# Colours of the viscosity components, in the file's order (labels come from the file).
COMPONENT_COLOURS = ["tab:gray", "tab:brown", "tab:blue", "tab:red", "tab:orange", "tab:green",
                     "tab:purple", "tab:pink", "tab:olive", "tab:cyan"]
# The contact counts of the bottom panel: (column, line style, colour); labels from the file.
CONTACT_LINES = (("contacts_per_particle", "-", "tab:blue"),
                 ("frictional_contacts_per_particle", "--", "tab:purple"),
                 ("sliding_contacts_per_particle", ":", "tab:cyan"))


def plot_run(run, skip_fraction=None, blocks=None, linear=False):
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(8, 7.5), sharex=True,
                                      gridspec_kw={"height_ratios": [3, 2]})
    strain = run.strain
    skip_fraction, blocks = run.require_window(skip_fraction, blocks)  # the window oobleck averaged over
    masked = []
    if len(strain) == 0:
        top.text(0.5, 0.5, "no time-series rows", transform=top.transAxes, ha="center")
    if "viscosity" in run.series:
        eta = run.series["viscosity"]
        mean, err = run.steady("viscosity")
        top.plot(strain, eta, color="k", lw=2, label=r"$\eta_r$ (total)")
        if np.isfinite(mean):
            top.axhline(mean, color="k", ls=":", lw=1,
                        label=rf"steady $\eta_r$ = {mean:.4g} ± {np.nan_to_num(err):.2g}")
            top.axvspan(run.summary_attrs["from_strain"], strain.max(), color="0.9", zorder=0)
    drawn = [run.series["viscosity"]] if "viscosity" in run.series else []
    for k, col in enumerate(run.viscosity_components()):
        label, colour = run.descriptions[col], COMPONENT_COLOURS[k % len(COMPONENT_COLOURS)]
        y = run.series[col]
        if np.any(np.isfinite(y) & (y <= 0)):
            masked.append(label)
        drawn.append(y)
        top.plot(strain, y, color=colour, lw=1, label=label)
    scale = "linear" if linear else ("symlog" if masked else "log")
    if scale == "symlog":  # components of either sign (dashpots, repulsion): log beyond ±linthresh
        linthresh = oa.symlog_threshold(np.concatenate(drawn))
        top.set_yscale("symlog", linthresh=linthresh)
        top.axhline(0, color="0.6", lw=0.6)
    elif scale == "log":
        top.set_yscale("log")
    top.set_ylabel(oa.ETA_R_LABEL + " and its parts")
    title = (f"{run.name}: {run.label(('phi', 'mu', 'kn', 'rate'))}, n = {run.n}, status {run.status}\n"
             f"shaded: averaged window ({oa.averaging_window_text(skip_fraction, blocks)})")
    if scale == "symlog":
        title += f"\nsymlog axis (linear within ±{linthresh:g}): " + ", ".join(masked) + " reach ≤ 0"
    top.set_title(title, fontsize=9)
    top.legend(fontsize=7, ncol=2, loc="best")
    top.grid(True, which="both", alpha=0.3)

    for col, style, colour in CONTACT_LINES:
        if col in run.series:
            bottom.plot(strain, run.series[col], color=colour, ls=style, lw=1.5,
                        label=run.descriptions[col])
    bottom.set_ylabel("contacts per particle")
    bottom.set_xlabel("strain γ")
    bottom.grid(True, alpha=0.3)
    handles, labels = bottom.get_legend_handles_labels()
    if "max_overlap" in run.series:
        right = bottom.twinx()
        right.plot(strain, 100 * run.series["max_overlap"], color="tab:red", lw=1,
                   label=run.descriptions["max_overlap"])
        right.set_ylabel(f"max overlap (% of {run.units.get('max_overlap', 'mean radius')})",
                         color="tab:red")
        right.tick_params(axis="y", colors="tab:red")
        right.set_ylim(bottom=0)
        h2, l2 = right.get_legend_handles_labels()
        handles, labels = handles + h2, labels + l2
    if handles:
        bottom.legend(handles, labels, fontsize=7, loc="upper left")
    fig.tight_layout()
    return fig


def main(argv=None):
    p = oa.script_parser(__doc__, "timeseries",
                         "output stem (STEM.png/pdf; with several runs STEM_<k>_<name>)")
    p.add_argument("--linear", action="store_true", help="linear viscosity axis")
    oa.add_common_arguments(p)
    a, files, stem = oa.parse_script_arguments(p, argv)
    if not files:
        print("timeseries: no run.h5 found", file=sys.stderr)
        return 2
    written = []
    for k, f in enumerate(files):
        try:
            run = oa.open_run(f)
            run.require_window(a.skip_fraction, a.blocks)
        except (OSError, ValueError, KeyError) as e:
            print(f"warning: skipping {f}: {e}", file=sys.stderr)
            continue
        out = stem if len(files) == 1 else f"{stem}_{k}_{re.sub(r'[^A-Za-z0-9_.-]+', '_', run.name)}"
        written += oa.save_figure(plot_run(run, a.skip_fraction, a.blocks, a.linear), out)
    if not written:
        return 2
    print("\n".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
