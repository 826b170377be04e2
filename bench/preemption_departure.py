#!/usr/bin/env python3
"""The table of bench/preemption_departure.sh: per resumed run, the largest relative departure
of η_r from the uninterrupted run in strain windows after its checkpoint, beside the largest
|whole - tight| / whole over the same rows (the uninterrupted run's own error).

Usage: preemption_departure.py OUT FRACTION...
"""
import sys

import h5py
import numpy as np

AFTER = [0.0, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0]  # window edges, strain after the checkpoint


def series(path):
    with h5py.File(path, "r") as f:
        strain = np.array(f["timeseries/strain"])
        eta = np.array(f["timeseries/viscosity"])
        segments = int(f["provenance"].attrs["segment_count"]) if "provenance" in f else 1
    return strain, eta, segments


def checkpoint_strain(path):
    """The strain the resumed segment started from: its first segment's end."""
    with h5py.File(path, "r") as f:
        seg = f["provenance/segments/0"]
        return float(seg.attrs["end_strain"])


def main(out, fractions):
    ws, we, _ = series(f"{out}/whole/run.h5")
    ts, te, _ = series(f"{out}/tight/run.h5")
    if not np.array_equal(ws, ts):
        sys.exit("whole and tight rows are at different strains")
    own = np.abs(we - te) / np.abs(we)
    edges = [f"{a:g}-{b:g}" for a, b in zip(AFTER, AFTER[1:])]
    print("largest relative departure of eta_r after the checkpoint, per window of strain after it:")
    print("  resumed from whole  |  (whole from tight, the same rows)")
    print(f"{'run':>10} {'checkpoint':>10}  " + "  ".join(f"{e:>17}" for e in edges))
    for frac in fractions:
        path = f"{out}/cut-{frac}/run.h5"
        try:
            cs, ce, segments = series(path)
        except (OSError, KeyError):
            print(f"{'cut-' + frac:>10}  not made")
            continue
        if segments < 2 or len(ce) != len(we) or not np.array_equal(cs, ws):
            print(f"{'cut-' + frac:>10}  not comparable ({segments} segments, {len(ce)} rows of {len(we)})")
            continue
        at = checkpoint_strain(path)
        before = cs <= at + 1e-12
        identical = np.array_equal(ce[before], we[before])
        dep = np.abs(ce - we) / np.abs(we)
        cells = []
        for a, b in zip(AFTER, AFTER[1:]):
            rows = (cs > at + a + 1e-12) & (cs <= at + b + 1e-12)
            if not rows.any():
                cells.append(f"{'-':>17}")
                continue
            cells.append(f"{dep[rows].max():8.2e} ({own[rows].max():7.1e})")
        flag = "" if identical else "  ROWS BEFORE THE CHECKPOINT DIFFER"
        print(f"{'cut-' + frac:>10} {at:10.4f}  " + "  ".join(cells) + flag)
    late = ws >= 0.5 * ws[-1]
    print(f"fluctuations of eta_r over strain {ws[late][0]:g}-{ws[-1]:g}: std/mean = "
          f"{we[late].std() / we[late].mean():.3f} (mean {we[late].mean():.1f}); "
          f"mean of whole vs tight there: {abs(we[late].mean() - te[late].mean()) / te[late].mean():.2e}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2:])
