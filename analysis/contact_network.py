#!/usr/bin/python3
"""Contact network in 3-D and the largest contact cluster (PRL Fig. 2a and 2c).

What it shows
    STEM_network.png/pdf (Fig. 2a): every contact of one snapshot of one run as a bond
    between the two particle centres, drawn through the minimum image under Lees-Edwards
    boundaries (an image across +z is shifted by +strain·Lz in x), so bonds that cross the
    cell wall are drawn as two stubs, one from each particle. Colour and line width grow with
    the normal force (F_R* units); particles are grey discs of their radius (in data units,
    orthographic view) inside the outlined Lees-Edwards cell, the sheared parallelepiped
    a = (Lx, 0, 0), b = (0, Ly, 0), c = (strain·Lz mod Lx, 0, Lz) that `oobleck export` writes.
    Axes: x flow, y vorticity, z gradient.
    STEM_cluster.png/pdf (Fig. 2c): the size of the largest contact cluster divided by n
    (time-series column largest_cluster), against strain for every run given, and — when
    two or more runs are given — its steady mean (with block-average error bars) against Γ̇
    in a second panel, one line per (φ, μ, k_n) group, μ as line style.

How to run
    /usr/bin/python3 analysis/contact_network.py out/phi056_rate1/run.h5 --out net
    /usr/bin/python3 analysis/contact_network.py out/phi056_*/ --snapshot -1 --network-run 0
    --snapshot K picks the snapshot (default -1, the last; negative counts from the end);
    --network-run I picks which of the runs (in sorted order) is drawn in 3-D (default 0).

How to read it
    Below the thickening onset the contacts form small, short-lived clusters (n_cc/n well
    below 1); in the thickened state the frictional network spans the box (the PRL finds it
    percolating in every direction) and n_cc/n approaches 1, the strongest bonds aligned with
    the compressional axis (x = -z in the flow-gradient plane). A run without any contact in
    the chosen snapshot gives an empty box, labelled as such.
"""

import sys

import numpy as np

import oobleck_analysis as oa
from oobleck_analysis import plt
from mpl_toolkits.mplot3d.art3d import Line3DCollection


def network_segments(snap):
    """Bond segments (m', 2, 3) and the normal force of each, for one snapshot, between the
    centres wrapped into the sheared cell (oa.wrap_into_sheared_cell).

    A bond whose minimum-image vector leaves the cell from particle i is drawn as two
    stubs: r_i -> r_i + d and r_j - d -> r_j, each sticking out of the cell.
    """
    if len(snap.i) == 0:
        return np.zeros((0, 2, 3)), np.zeros(0)
    d = snap.bond_vectors()
    p = oa.wrap_into_sheared_cell(snap.positions, snap.box, snap.strain)
    ri, rj = p[snap.i], p[snap.j]
    end_i = ri + d
    inside = np.linalg.norm(end_i - rj, axis=1) <= 1e-9 * float(max(snap.box))
    segs = [np.stack([ri, end_i], axis=1)]
    forces = [snap.normal_force]
    if (~inside).any():
        segs.append(np.stack([rj[~inside] - d[~inside], rj[~inside]], axis=1))
        forces.append(snap.normal_force[~inside])
    return np.concatenate(segs), np.concatenate(forces)


def cell_edges(box, strain):
    """The 12 edges (12, 2, 3) of the Lees-Edwards cell spanned by a, b, c at this strain."""
    a, b, c = oa.sheared_cell(box, strain)
    corners = [i * a + j * b + k * c for i in (0, 1) for j in (0, 1) for k in (0, 1)]
    edges = []
    for u in range(8):
        for bit in (1, 2, 4):
            if not u & bit:
                edges.append([corners[u], corners[u | bit]])
    return np.array(edges)


def points_per_data_unit(fig, ax):
    """Display size in points of one data unit in the plane of the screen (orthographic view,
    equal box aspect: the same at every depth), from the projection of a short segment
    perpendicular to the line of sight."""
    from mpl_toolkits.mplot3d import proj3d
    fig.canvas.draw()
    azim = np.radians(ax.azim)
    centre = np.array([np.mean(ax.get_xlim()), np.mean(ax.get_ylim()), np.mean(ax.get_zlim())])
    ends = np.array([centre, centre + np.array([-np.sin(azim), np.cos(azim), 0.0])])
    x, y, _ = proj3d.proj_transform(ends[:, 0], ends[:, 1], ends[:, 2], ax.get_proj())
    pixels = ax.transData.transform(np.column_stack([x, y]))
    return float(np.linalg.norm(pixels[1] - pixels[0])) * 72.0 / fig.dpi


def plot_network(run, snapshot_index=-1):
    fig = plt.figure(figsize=(7.5, 6.5))
    ax = fig.add_subplot(projection="3d")
    if not run.snapshots:
        ax.set_title(f"{run.name}: no snapshots in the run file", fontsize=9)
        return fig
    k = snapshot_index if snapshot_index >= 0 else len(run.snapshots) + snapshot_index
    k = min(max(k, 0), len(run.snapshots) - 1)
    snap = run.snapshots[k]
    lx, ly, lz = snap.box
    tilt = oa.sheared_cell(snap.box, snap.strain)[2, 0]
    ax.set_proj_type("ortho")  # one scale at every depth: marker sizes in data units hold
    ax.set_xlim(0, lx + tilt)
    ax.set_ylim(0, ly)
    ax.set_zlim(0, lz)
    try:
        ax.set_box_aspect((lx + tilt, ly, lz))
    except AttributeError:  # older matplotlib
        pass
    ax.view_init(elev=12, azim=-80)
    ax.add_collection3d(Line3DCollection(cell_edges(snap.box, snap.strain), colors="0.35", linewidths=0.8))
    segs, fn = network_segments(snap)
    if len(segs):
        fmax = max(float(fn.max()), 1e-300)
        norm = plt.Normalize(vmin=0.0, vmax=fmax)
        cmap = plt.get_cmap("inferno_r")
        lines = Line3DCollection(segs, colors=cmap(norm(fn)), linewidths=0.4 + 3.0 * fn / fmax)
        ax.add_collection3d(lines)
        mappable = plt.cm.ScalarMappable(norm=norm, cmap=cmap)
        mappable.set_array(fn)
        unit = "F_R*"
        fig.colorbar(mappable, ax=ax, shrink=0.6, pad=0.1, label=f"normal force ({unit})")
        extra = f"{len(snap.i)} contacts, {int(snap.sliding.sum())} sliding"
    else:
        extra = "no contacts in this snapshot"
        ax.text2D(0.5, 0.5, extra, transform=ax.transAxes, ha="center")
    ax.set_xlabel("x (flow)")
    ax.set_ylabel("y (vorticity)")
    ax.set_zlabel("z (gradient)")
    # Last, once the colour bar has taken its room: marker area in points² is the particle's
    # diameter in data units at the figure's final scale.
    centres = oa.wrap_into_sheared_cell(snap.positions, snap.box, snap.strain)
    size = (2.0 * snap.radii * points_per_data_unit(fig, ax)) ** 2
    ax.scatter(*centres.T, s=size, color="0.6", alpha=0.25, edgecolors="none", depthshade=False)
    ax.set_title(f"Contact network (PRL Fig. 2a): {run.name} ({run.label()})\n"
                 f"snapshot {snap.index} at strain {snap.strain:.4g}, n = {snap.n}, {extra}\n"
                 "Lees-Edwards cell; grey discs: particles at their radius", fontsize=9)
    return fig


def plot_clusters(runs, rows, skip_fraction=0.5, blocks=8):
    """n_cc/n vs strain for every run (one colour per run, line style: μ), and, with two or
    more runs, the steady mean vs Γ̇ in a second panel, one colour per (φ, μ, k_n) group,
    flagged runs (drift, overlap, unsettled) as hollow markers."""
    many = len(rows) >= 2
    fig, axes = plt.subplots(1, 2 if many else 1, figsize=(12 if many else 6.5, 4.5),
                             squeeze=False)
    groups = oa.group_rows(rows, ("phi", "mu", "kn"))
    cmap = plt.get_cmap("tab10")
    ax = axes[0][0]
    drawn = [run for run in runs if "largest_cluster" in run.series and run.n]
    # One colour per run (line style: μ), so runs of one state point at other rates stay apart.
    for run, colour in zip(drawn, oa.distinct_colours(len(drawn))):
        ax.plot(run.strain, run.series["largest_cluster"] / run.n, lw=1, color=colour,
                linestyle=oa.mu_linestyle(run.mu), label=f"{run.name} ({run.label()}, n = {run.n})")
    ax.set_xlabel("strain γ")
    ax.set_ylabel(r"largest contact cluster $n_{cc}/n$")
    ax.set_ylim(-0.03, 1.03)
    ax.set_title("Largest contact cluster vs strain (one colour per run)", fontsize=10)
    ax.grid(True, alpha=0.3)
    if drawn:
        ax.legend(fontsize=6, loc="best")
    if many:
        ax = axes[0][1]
        any_flagged = False
        for gi, ((phi, mu, kn), members) in enumerate(groups):
            members = [r for r in members if oa._finite(r.get("largest_cluster_fraction"))
                       and oa._finite(r["shear_rate"]) and r["shear_rate"] > 0]
            if not members:
                continue
            members.sort(key=lambda r: r["shear_rate"])
            x, xlabel = oa.rate_axis([r["shear_rate"] for r in members])
            y = np.array([r["largest_cluster_fraction"] for r in members])
            err = np.nan_to_num(np.array([r["largest_cluster_fraction_err"] for r in members]))
            flagged = np.array([oa.is_flagged(r) for r in members])
            any_flagged = any_flagged or flagged.any()
            ax.errorbar(x, y, yerr=err, marker="none", capsize=2, color=cmap(gi % 10),
                        linestyle=oa.mu_linestyle(mu),
                        label=f"φ={phi:.3g}, μ={mu:g}, $k_n$={kn:.3g}")
            for mask, face in ((~flagged, cmap(gi % 10)), (flagged, "none")):
                if mask.any():
                    ax.plot(x[mask], y[mask], linestyle="none", marker="o", markersize=5,
                            color=cmap(gi % 10), markerfacecolor=face, markeredgewidth=1.2)
            ax.set_xlabel(xlabel)
        ax.set_xscale("log")
        ax.set_ylim(-0.03, 1.03)
        ax.set_ylabel(r"steady $n_{cc}/n$")
        sizes = ", ".join(str(n) for n in sorted({r["n"] for r in rows if r["n"]}))
        ax.set_title(f"Largest contact cluster vs rate (PRL Fig. 2c), n = {sizes}\n"
                     f"{oa.averaging_window_text(skip_fraction, blocks)}", fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
        handles, _ = ax.get_legend_handles_labels()
        if any_flagged:
            handles.append(oa.flagged_legend_handle())
        ax.legend(handles=handles, fontsize=7)
    fig.tight_layout()
    return fig


def main(argv=None):
    p = oa.script_parser(__doc__, "contact_network",
                         "output stem: STEM_network.{png,pdf} and STEM_cluster.{png,pdf}")
    p.add_argument("--snapshot", type=int, default=-1,
                   help="snapshot index for the 3-D network (default -1: the last)")
    p.add_argument("--network-run", type=int, default=0,
                   help="which run (index in sorted order) to draw in 3-D (default 0)")
    oa.add_common_arguments(p)
    a, files, stem = oa.parse_script_arguments(p, argv)
    runs = []
    for f in files:
        try:
            run = oa.open_run(f)
            run.require_window(a.skip_fraction, a.blocks)  # the stored summary's window, or refused
            runs.append(run)
        except (OSError, ValueError, KeyError) as e:
            print(f"warning: skipping {f}: {e}", file=sys.stderr)
    if not runs:
        print("contact_network: no readable runs", file=sys.stderr)
        return 2
    pick = min(max(a.network_run, 0), len(runs) - 1)
    written = oa.save_figure(plot_network(runs[pick], a.snapshot), stem + "_network")
    rows = [oa.run_row(r, a.skip_fraction, a.blocks) for r in runs if len(r.strain)]
    written += oa.save_figure(plot_clusters(runs, rows, *oa.rows_window(rows)), stem + "_cluster")
    print("\n".join(written))
    return 0


if __name__ == "__main__":
    sys.exit(main())
