#!/usr/bin/python3
"""Eigenvalues of the total and the contact stress tensors over the trace (PRL Fig. 2b).

What it shows
    The time series stress_eigenvalue_{1,2,3} and contact_stress_eigenvalue_{1,2,3} written
    by oobleck: the three eigenvalues of the total particle-phase stress tensor σ and of its
    contact part σ^C, each divided by |trace| of its tensor (so they are dimensionless and,
    for a compressive stress, sum to -1), ordered from most negative (1) to least (3).
    - One run: the six curves against strain (solid: total, dashed: contact; colour: index).
    - Several runs: their steady means (last half of the strain by default) with block-average
      error bars against Γ̇ (log axis), one marker per (φ, μ, k_n) group — this is Fig. 2b,
      where the eigenvalues are plotted against the shear rate across the DST jump.
    --vs strain or --vs rate forces either form.

How to run
    /usr/bin/python3 analysis/stress_eigenvalues.py out/phi056_rate1/run.h5 --out eig_strain
    /usr/bin/python3 analysis/stress_eigenvalues.py out/phi056_*/ --out fig2b

How to read it
    Hydrodynamically dominated (unthickened) states have a nearly traceless total stress
    whose eigenvalues are of both signs and large after division by a small trace; once the
    frictional contact network carries the load, the total and the contact eigenvalues
    collapse on each other, with one strongly compressive eigenvalue (the force chains, along the compressional axis of
    the shear) and two small ones. The PRL shows
    this collapse above the DST onset. In the strain form, the collapse shows when the contact
    network builds up after start-up. Rows before the first contact have an undefined
    contact-stress ratio (written as 0 by oobleck), so a contact curve starting at 0 is that.
"""

import sys

import numpy as np

import oobleck_analysis as oa
from oobleck_analysis import plt

COLOURS = ["tab:blue", "tab:orange", "tab:green"]


def eigenvalue_range(ax, values):
    """Sets the y-range from all values: their central 90 % with room on either side (the
    start-up rows, where the trace is near 0, would otherwise set it alone), widened to the
    full range when that is less than twice as wide. Returns how many values lie outside."""
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return 0
    lo, hi = np.percentile(v, [5, 95])
    pad = max(0.25 * (hi - lo), 0.05)
    lo, hi = min(lo - pad, -0.05), max(hi + pad, 0.05)
    if v.max() - v.min() <= 2 * (hi - lo):
        lo, hi = min(lo, v.min() - pad), max(hi, v.max() + pad)
    ax.set_ylim(lo, hi)
    return int(np.count_nonzero((v < lo) | (v > hi)))


def plot_vs_strain(run):
    fig, ax = plt.subplots(figsize=(9, 4.5))
    strain = run.strain
    for k, (total, contact) in enumerate(zip(oa.STRESS_EIGENVALUES, oa.CONTACT_STRESS_EIGENVALUES)):
        if total in run.series:
            ax.plot(strain, run.series[total], "-", color=COLOURS[k], label=f"total λ{k + 1}")
        if contact in run.series:
            ax.plot(strain, run.series[contact], "--", color=COLOURS[k], label=f"contact λ{k + 1}")
    if not any(c in run.series for c in oa.STRESS_EIGENVALUES + oa.CONTACT_STRESS_EIGENVALUES):
        ax.text(0.5, 0.5, "no stress_eigenvalue columns in this run file",
                transform=ax.transAxes, ha="center")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_xlabel("strain γ")
    unit = run.units.get("stress_eigenvalue_1", "|trace|")
    ax.set_ylabel(f"eigenvalue / {unit}")
    values = np.concatenate([run.series[c] for c in oa.STRESS_EIGENVALUES + oa.CONTACT_STRESS_EIGENVALUES
                             if c in run.series] or [np.zeros(0)])
    clipped = eigenvalue_range(ax, values)
    if clipped:  # the whole range, start-up included, in a linear inset
        inset = ax.inset_axes([1.04, 0.0, 0.3, 0.45])  # beside the axes, under the legend
        for line in list(ax.get_lines()):
            if line.get_label().startswith(("total", "contact")):
                inset.plot(*line.get_data(), line.get_linestyle(), color=line.get_color(), lw=0.8)
        inset.set_title("all rows", fontsize=6)
        inset.tick_params(labelsize=6)
    title = f"Stress eigenvalues vs strain: {run.name} ({run.label()}), n = {run.n}"
    if clipped:
        title += f"\ny-range: the central 90 % of all {values.size} values; {clipped} start-up values beyond it (inset: all)"
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def plot_vs_rate(rows, skip_fraction=0.5, blocks=8):
    fig, ax = plt.subplots(figsize=(7.5, 4.8))
    markers = "osD^v<>ph*"
    groups = oa.group_rows(rows, ("phi", "mu", "kn"))
    for gi, ((phi, mu, kn), members) in enumerate(groups):
        members = [r for r in members if oa._finite(r["shear_rate"]) and r["shear_rate"] > 0]
        if not members:
            continue
        members.sort(key=lambda r: r["shear_rate"])
        x, xlabel = oa.rate_axis([r["shear_rate"] for r in members])
        marker = markers[gi % len(markers)]
        tag = f"φ={phi:.3g}, μ={mu:g}, $k_n$={kn:.3g}" if len(groups) > 1 else ""
        for k, (total, contact) in enumerate(zip(oa.STRESS_EIGENVALUES,
                                                 oa.CONTACT_STRESS_EIGENVALUES)):
            for col, style, kind in ((total, "-", "total"), (contact, "--", "contact")):
                y = np.array([r[col] for r in members])
                if not np.isfinite(y).any():
                    continue
                err = np.nan_to_num(np.array([r[col + "_err"] for r in members]))
                label = f"{kind} λ{k + 1}" if gi == 0 else None
                ax.errorbar(x, y, yerr=err, color=COLOURS[k], linestyle=style, marker=marker,
                            markersize=4, capsize=2, label=label,
                            markerfacecolor="none" if kind == "contact" else COLOURS[k])
        if tag:
            ax.plot([], [], marker=marker, color="k", linestyle="none", label=tag)
        ax.set_xlabel(xlabel)
    ax.set_xscale("log")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_ylabel("steady eigenvalue / |trace|")
    sizes = ", ".join(str(n) for n in sorted({r["n"] for r in rows if r["n"]}))
    ax.set_title(f"Stress eigenvalues vs rate (PRL Fig. 2b), n = {sizes}; solid: total, dashed/open: contact\n"
                 f"{oa.averaging_window_text(skip_fraction, blocks)}", fontsize=9)
    ax.legend(fontsize=7, ncol=2, loc="upper left", bbox_to_anchor=(1.02, 1.0))
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return fig


def main(argv=None):
    p = oa.script_parser(__doc__, "stress_eigenvalues",
                         "output stem (STEM.png, STEM.pdf)")
    p.add_argument("--vs", choices=("auto", "strain", "rate"), default="auto",
                   help="auto (default): strain for one run, rate for several")
    oa.add_common_arguments(p)
    a, files, stem = oa.parse_script_arguments(p, argv)
    if not files:
        print("stress_eigenvalues: no run.h5 found", file=sys.stderr)
        return 2
    vs = a.vs if a.vs != "auto" else ("strain" if len(files) == 1 else "rate")
    if vs == "strain":
        if len(files) > 1:
            print(f"stress_eigenvalues: --vs strain plots the first run only ({files[0]})",
                  file=sys.stderr)
        fig = plot_vs_strain(oa.open_run(files[0]))
    else:
        rows = oa.collect_rows(files, a.skip_fraction, a.blocks)
        if not rows:
            print("stress_eigenvalues: no readable runs", file=sys.stderr)
            return 2
        fig = plot_vs_rate(rows, *oa.rows_window(rows))
    print("\n".join(oa.save_figure(fig, stem)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
