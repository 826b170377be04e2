#!/usr/bin/python3
"""Phase diagram: iso-viscosity contours and the DST boundary in the φ–Γ̇ plane (PRL Fig. 1c).

What it shows
    Every run is a point at (φ, Γ̇), coloured by its steady relative viscosity η_r (log colour
    scale). Where there are at least three non-collinear points, lines of constant η_r
    (iso-viscosity contours of log η_r, by Delaunay triangulation in the (φ, log Γ̇) plane)
    are drawn and labelled. Runs are then ordered along each flow curve (same φ, μ, k_n, n) and
    the local thickening exponent β = d ln η_r / d ln Γ̇ is computed between neighbours:
    β ≥ 1 (σ̃ grows at least like Γ̇²), or a negative slope d ln σ̃ / d ln Γ̇ < 0 (the unstable
    branch of an S-shaped curve, seen in stress-controlled runs), marks discontinuous shear
    thickening. Both ends of such an interval are ringed in red, the interval midpoint is a red
    diamond, and the lowest DST interval of each φ is joined across φ into the DST line
    (red dashed). One panel per friction coefficient μ. With --axis stress the vertical
    axis is σ̃ = η_r Γ̇ instead. Hollow rings (in the colour of η_r) are runs flagged as
    `oobleck info` and sweep.csv flag them (drift > 3σ or overlap > 5 % in the averaged window, or unsettled exact events).

How to run
    /usr/bin/python3 analysis/phase_diagram.py out/ --out figures/phase_diagram
    /usr/bin/python3 analysis/phase_diagram.py out/ --axis stress --mu 1
    Writes STEM.png, STEM.pdf, and STEM_exponents.csv (one row per neighbour interval: φ, μ,
    k_n, both rates and stresses, β, and whether it counts as DST).

How to read it
    Contours crowding together as φ grows, and bending towards lower Γ̇, show the viscosity
    rising steeply with φ. Below φ_c (0.56 < φ_c < 0.58 for μ = 1 in the PRL) the flow curves
    thicken continuously (0 < β < 1, no red marks); above, the DST line marks the rate where η_r
    jumps. The PRL finds the onset stress σ_on nearly the same at every φ, so on the σ̃ axis
    the DST line should be roughly horizontal. With few runs the exponent is a coarse finite
    difference: read the marks as "a jump lies between these two rates". With fewer than
    three non-collinear points only the scatter is drawn.
"""

import math
import sys

import numpy as np

import oobleck_analysis as oa
from oobleck_analysis import plt
from matplotlib.colors import LogNorm
import matplotlib.tri as mtri
import matplotlib.ticker as mticker


def thickening_intervals(rows):
    """Neighbour intervals along each flow curve with their exponent and DST flag.

    Flow curves: rows grouped by (phi, mu, kn, n); ordered by stress if every run of the
    curve is stress-controlled, else by shear rate. Returns a list of dicts.
    """
    out = []
    for key, curve in oa.group_rows(rows, ("phi", "mu", "kn", "n")):
        curve = [r for r in curve if _positive(r["shear_rate"]) and _positive(r["stress"])
                 and _positive(r["viscosity"])]
        by = "stress" if all(r["control"] == "stress" for r in curve) else "shear_rate"
        curve.sort(key=lambda r: r[by])
        for a, b in zip(curve, curve[1:]):
            d_rate = math.log(b["shear_rate"]) - math.log(a["shear_rate"])
            d_stress = math.log(b["stress"]) - math.log(a["stress"])
            d_eta = math.log(b["viscosity"]) - math.log(a["viscosity"])
            if abs(d_rate) < 1e-12 and abs(d_stress) < 1e-12:
                continue  # two runs at the same state point: no slope
            exponent = d_eta / d_rate if abs(d_rate) > 1e-12 else math.inf
            stress_slope = d_stress / d_rate if abs(d_rate) > 1e-12 else math.inf
            negative = (d_rate != 0 and stress_slope < 0) or (d_rate < 0 < d_stress)
            out.append({
                "phi": key[0], "mu": key[1], "kn": key[2], "n": key[3],
                "shear_rate_low": a["shear_rate"], "shear_rate_high": b["shear_rate"],
                "stress_low": a["stress"], "stress_high": b["stress"],
                "eta_low": a["viscosity"], "eta_high": b["viscosity"],
                "exponent": exponent, "stress_slope": stress_slope,
                "dst": bool(negative or exponent >= 1.0),
            })
    return out


def _positive(x):
    return oa._finite(x) and float(x) > 0


def _nice_levels(lo, hi):
    """η_r contour levels 1, 2, 5 x 10^k inside (lo, hi); falls back to a geometric range."""
    levels = [m * 10.0 ** k for k in range(int(math.floor(math.log10(lo))) - 1,
                                           int(math.ceil(math.log10(hi))) + 1)
              for m in (1, 2, 5)]
    levels = [v for v in levels if lo < v < hi]
    if len(levels) < 3:
        levels = list(np.geomspace(lo, hi, 6)[1:-1])
    return levels


def _triangulation(x, y):
    """A Triangulation of unique, non-collinear points, or None."""
    pts = np.unique(np.round(np.column_stack([x, y]), 12), axis=0)
    if len(pts) < 3:
        return None
    span = pts.max(axis=0) - pts.min(axis=0)
    if np.any(span <= 0):
        return None
    scaled = (pts - pts.mean(axis=0)) / span
    sv = np.linalg.svd(scaled, compute_uv=False)
    if sv[1] < 1e-6 * sv[0]:
        return None
    try:
        tri = mtri.Triangulation(x, y)
        if len(tri.triangles) == 0:
            return None
        return tri
    except (RuntimeError, ValueError):
        return None


def _log_axis(ax, log_values):
    """Label a linear axis holding log10 values as a log axis (ticks at 10^k, minor at 2..9)."""
    lo, hi = float(np.min(log_values)), float(np.max(log_values))
    pad = max(0.15, 0.08 * (hi - lo))
    ax.set_ylim(lo - pad, hi + pad)
    lo, hi = ax.get_ylim()
    major = np.arange(math.floor(lo), math.ceil(hi) + 1)
    minor = [k + math.log10(m) for k in major for m in range(2, 10)]
    ax.set_yticks([v for v in major if lo <= v <= hi])
    ax.set_yticks([v for v in minor if lo <= v <= hi], minor=True)
    ax.yaxis.set_major_formatter(mticker.FuncFormatter(lambda v, _: f"$10^{{{int(round(v))}}}$"))
    if len(ax.get_yticks()) < 3:  # a narrow range: label the minor ticks at 2 and 5 too

        def minor_label(v, _):
            mantissa = 10 ** (v - math.floor(v + 1e-9))
            return f"{10 ** v:.2g}" if min(abs(mantissa - 2), abs(mantissa - 5)) < 1e-6 else ""
        ax.yaxis.set_minor_formatter(mticker.FuncFormatter(minor_label))


def plot_panel(ax, rows, intervals, axis, norm):
    """One μ panel. The vertical axis holds log10(Γ̇) (or log10 σ̃), labelled as a log axis,
    so that contours are interpolated in log coordinates."""
    ykey = "shear_rate" if axis == "rate" else "stress"
    to_axis = oa.rate_axis if axis == "rate" else oa.stress_axis
    rows = [r for r in rows if _positive(r[ykey]) and _positive(r["viscosity"])
            and oa._finite(r["phi"])]
    ax.set_xlabel("φ")
    ax.set_ylabel(to_axis([1.0])[1])
    if len(rows) == 0:
        ax.text(0.5, 0.5, "no usable runs", transform=ax.transAxes, ha="center")
        return None
    phi = np.array([r["phi"] for r in rows], dtype=float)
    log_y = np.log10(to_axis([r[ykey] for r in rows])[0])
    eta = np.array([r["viscosity"] for r in rows], dtype=float)
    # Average repeated state points (several k_n or n) for the contours.
    points = {}
    for p_, ly, e in zip(phi, log_y, eta):
        points.setdefault((round(p_, 9), round(ly, 9)), []).append(math.log10(e))
    cp = np.array([k[0] for k in points])
    cy = np.array([k[1] for k in points])
    ce = np.array([np.mean(v) for v in points.values()])
    tri = _triangulation(cp, cy)
    note = "scatter only (fewer than 3 non-collinear points)"
    if tri is not None and ce.max() > ce.min():
        levels = np.log10(_nice_levels(10 ** ce.min(), 10 ** ce.max()))
        try:
            cs = ax.tricontour(tri, ce, levels=levels, colors="0.35", linewidths=0.8)
            ax.clabel(cs, fmt=lambda v: f"{10 ** v:.3g}", fontsize=7)
            note = "grey lines: iso-η_r contours (labels: η_r)"
        except (ValueError, RuntimeError):
            note = "contouring failed: scatter only"
    elif tri is not None:
        note = "η_r uniform: no contours"
    flagged = np.array([oa.is_flagged(r) for r in rows])
    sc = ax.scatter(phi[~flagged], log_y[~flagged], c=eta[~flagged], cmap="viridis", norm=norm, s=40,
                    edgecolors="k", linewidths=0.4, zorder=3)
    if flagged.any():  # hollow: the ring in the colour of η_r
        ax.scatter(phi[flagged], log_y[flagged], s=40, facecolors="none",
                   edgecolors=plt.get_cmap("viridis")(norm(eta[flagged])), linewidths=1.6, zorder=3,
                   gid="flagged")
    # DST marks.
    dst = [iv for iv in intervals if iv["dst"]]
    if dst:
        ph = np.array([iv["phi"] for iv in dst])
        lo = np.log10(to_axis([iv[ykey + "_low"] for iv in dst])[0])
        hi = np.log10(to_axis([iv[ykey + "_high"] for iv in dst])[0])
        ax.scatter(np.r_[ph, ph], np.r_[lo, hi], s=110, facecolors="none", edgecolors="red",
                   linewidths=1.2, zorder=4, label="ends of a DST interval")
        ax.scatter(ph, 0.5 * (lo + hi), marker="D", color="red", s=25, zorder=5,
                   label="DST: β ≥ 1 or dlnσ̃/dlnΓ̇ < 0")
        onset = {}
        for p_, l_ in zip(ph, np.minimum(lo, hi)):
            onset[p_] = min(onset.get(p_, math.inf), l_)
        xs = sorted(onset)
        if len(xs) >= 2:
            ax.plot(xs, [onset[v] for v in xs], "r--", lw=1.2, zorder=4, label="DST line (onset)")
    handles, _ = ax.get_legend_handles_labels()
    if flagged.any():
        handles.append(oa.flagged_legend_handle())
    if handles:
        ax.legend(handles=handles, fontsize=7, loc="best")
    ax.text(0.01, 0.01, note, transform=ax.transAxes, fontsize=7, color="0.3")
    _log_axis(ax, np.r_[log_y, cy])
    if len(np.unique(np.round(phi, 9))) == 1:
        ax.set_xlim(phi[0] - 0.01, phi[0] + 0.01)
    else:
        pad = 0.05 * (phi.max() - phi.min())
        ax.set_xlim(phi.min() - pad, phi.max() + pad)
    return sc


def main(argv=None):
    p = oa.script_parser(__doc__, "phase_diagram",
                         "output stem (STEM.png, STEM.pdf)")
    p.add_argument("--axis", choices=("rate", "stress"), default="rate",
                   help="vertical axis: Γ̇ (default) or σ̃")
    p.add_argument("--mu", type=float, action="append", default=None,
                   help="only runs with this friction coefficient (repeatable); "
                        "default: one panel per μ found")
    oa.add_common_arguments(p)
    a, files, stem = oa.parse_script_arguments(p, argv)
    rows = oa.collect_rows(files, a.skip_fraction, a.blocks)
    if a.mu is not None:
        rows = [r for r in rows if any(abs(r["mu"] - m) < 1e-9 for m in a.mu)]
    if not rows:
        print("phase_diagram: no readable runs found", file=sys.stderr)
        return 2
    intervals = thickening_intervals(rows)
    mus = [k[0] for k, _ in oa.group_rows(rows, ("mu",))]
    fig, axes = plt.subplots(1, len(mus), figsize=(5.5 * len(mus) + 1, 4.8), squeeze=False)
    etas = np.array([r["viscosity"] for r in rows if _positive(r["viscosity"])])
    lo, hi = (etas.min(), etas.max()) if etas.size else (1.0, 10.0)
    norm = LogNorm(vmin=lo, vmax=hi if hi > lo else lo * 1.01)
    scatter = None
    for ax, mu in zip(axes[0], mus):
        sel = [r for r in rows if abs(r["mu"] - mu) < 1e-9]
        ivs = [iv for iv in intervals if abs(iv["mu"] - mu) < 1e-9]
        sc = plot_panel(ax, sel, ivs, a.axis, norm)
        scatter = sc or scatter
        sizes = ", ".join(str(n) for n in sorted({r["n"] for r in sel if r["n"]}))
        ax.set_title(f"μ = {mu:g}, n = {sizes}  (PRL Fig. 1c)", fontsize=10)
        ax.grid(True, which="both", alpha=0.25)
    fig.suptitle(oa.averaging_window_text(*oa.rows_window(rows)), fontsize=8)
    fig.tight_layout()
    if scatter is not None:
        fig.colorbar(scatter, ax=list(axes[0]), label=r"steady $\eta_r$", pad=0.02)
    written = oa.save_figure(fig, stem)
    written.append(oa.write_csv(intervals, stem + "_exponents.csv"))
    print("\n".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
