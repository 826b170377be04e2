"""Compares the time series of a resumed run with an uninterrupted run of the same case.

Usage: compare_series.py RESUMED.h5 REFERENCE.h5 CHECKPOINT_STRAIN CHECKPOINT_INTERVAL
A resume from a strain checkpoint (CHECKPOINT_STRAIN a multiple of CHECKPOINT_INTERVAL) must
repeat the uninterrupted rows bit for bit (docs/reliability.md, restart identity). A checkpoint
taken at the moment of a signal lies between two strain checkpoints: the integrator's steps after
it differ from the uninterrupted run's, so only the rows up to it are identical, and the rest must
agree within the run's statistics: steady mean of eta_r within 3 combined standard errors.
Wall-clock columns (wall_seconds) are not compared. Exits 1 with the first differences."""
import math
import sys

sys.path.insert(0, sys.argv[5] if len(sys.argv) > 5 else "analysis")
import numpy as np
import oobleck_analysis as oa

resumed, reference = oa.open_run(sys.argv[1]), oa.open_run(sys.argv[2])
checkpoint, interval = float(sys.argv[3]), float(sys.argv[4])
a, b = resumed.series, reference.series
if resumed.status != "finished" or reference.status != "finished":
    sys.exit(f"FAIL: statuses {resumed.status}, {reference.status}")
columns = [c for c in b if c != "wall_seconds"]
if len(a["strain"]) != len(b["strain"]) or len(a["strain"]) < 10:
    sys.exit(f"FAIL: {len(a['strain'])} rows against {len(b['strain'])}")


def differing(rows):
    out = []
    for c in columns:
        x, y = a[c][rows], b[c][rows]
        same = (x == y) | (np.isnan(x) & np.isnan(y))
        if not same.all():
            k = int(np.argmin(same))
            out.append(f"{c} at strain {b['strain'][rows][k]:.6g}: {x[k]!r} against {y[k]!r}")
    return out


at_strain_checkpoint = abs(checkpoint / interval - round(checkpoint / interval)) < 1e-9
if at_strain_checkpoint:
    bad = differing(np.ones(len(b["strain"]), dtype=bool))
    if bad:
        sys.exit("FAIL: resumed from the strain checkpoint %g, not bit-identical:\n  " % checkpoint + "\n  ".join(bad[:10]))
    print(f"resumed from the strain checkpoint {checkpoint:g}: {len(columns)} series, {len(b['strain'])} rows identical")
else:
    bad = differing(b["strain"] <= checkpoint + 1e-12)
    if bad:
        sys.exit("FAIL: rows before the checkpoint differ:\n  " + "\n  ".join(bad[:10]))
    ma, ea = resumed.steady("viscosity")
    mb, eb = reference.steady("viscosity")
    if not abs(ma - mb) <= 3 * math.hypot(ea, eb):
        sys.exit(f"FAIL: steady eta_r {ma} ± {ea} against {mb} ± {eb} (more than 3 combined errors)")
    print(f"resumed from a checkpoint at the signal (strain {checkpoint:g}): rows up to it identical, "
          f"steady eta_r {ma:.6g} ± {ea:.2g} against {mb:.6g} ± {eb:.2g}")
