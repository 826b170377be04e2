#!/usr/bin/env python3
"""The tables of bench/one_limit.sh (issue 24, item 4): per state, every run of its matrix against
one common reference, then the tightest finished run of each method / mode against it and the
largest disagreement between any two of those.

Usage: one_limit_table.py OUT OOBLECK STATE...   (environment REFERENCE, default "bdf-exact pc-lfdem")
OUT/STATE/runs.txt lists the matrix, one run a line: name method mode tolerance-key tolerance.
η_r errors are relative: the window mean over the rows after the first (the shared start), the
largest row over the rows after the first two. Wall seconds and steps: `oobleck info --json` (stats).
"""
import itertools
import json
import math
import os
import subprocess
import sys

import h5py
import numpy as np

DONE_WHEN = {"thickened": (1e-4, 5e-4), "onset": (math.inf, 1e-3)}  # issue 24: (mean, rows) bounds


def load(out, oobleck, state, line):
    name, method, mode, key, tol = line.split()
    d = f"{out}/{state}/{name}"
    r = dict(name=name, method=method, mode=mode, key=key, tol=tol, state="missing", note="not run")
    marker = f"{d}.status"
    mark = open(marker).read().split() if os.path.exists(marker) else []
    if not os.path.exists(f"{d}/run.h5"):
        if mark:
            r.update(state=mark[0], note=f"{'exit ' if mark[0] == 'failed' else 'MAX_WALL '}{mark[1]}, no run.h5 (see {d}.err)")
        return r
    try:
        info = json.loads(subprocess.run([oobleck, "info", f"{d}/run.h5", "--json"], capture_output=True,
                                         text=True, check=True).stdout)
        with h5py.File(f"{d}/run.h5", "r") as f:
            t = f["timeseries"]
            r.update(eta=np.array(t["viscosity"], dtype=float), strain=np.array(t["strain"], dtype=float))
    except (subprocess.CalledProcessError, json.JSONDecodeError, OSError, KeyError) as e:
        r.update(state="failed", note=f"unreadable run.h5: {e}")
        return r
    stats = info.get("stats", {})
    r.update(wall=float(stats.get("wall_seconds", math.nan)), steps=int(stats.get("steps", -1)))
    reached = max([s.get("end_strain", 0.0) for s in info.get("provenance", {}).get("segments", [])]
                  + [float(info.get("strain", 0.0))])
    if info.get("status") == "finished":
        r.update(state="finished", note="")
    elif mark and mark[0] == "stopped":
        r.update(state="stopped", note=f"at strain {reached:.3g} (MAX_WALL {mark[1]} s)")
    elif mark and mark[0] == "failed":
        r.update(state="failed", note=f"exit {mark[1]} at strain {reached:.3g} (see {d}.err)")
    else:
        r.update(state=str(info.get("status", "?")), note=f"at strain {reached:.3g}")
    return r


def errors(run, ref):
    """(window-mean error, largest-row error) of run against ref, or (None, why) if the rows differ."""
    a, b = run["eta"], ref["eta"]
    if len(a) != len(b) or len(a) < 3:
        return None, f"rows differ ({len(a)} against {len(b)})" if len(a) != len(b) else "fewer than 3 rows"
    if np.max(np.abs(run["strain"] - ref["strain"])) > 1e-9 * max(1.0, np.max(np.abs(ref["strain"]))):
        return None, "rows at other strains"
    mean = abs(a[1:].mean() - b[1:].mean()) / abs(b[1:].mean())
    return mean, float(np.max(np.abs(a[2:] - b[2:]) / np.abs(b[2:])))


def label(r):
    mode = {"bdf": r["mode"], "predictor-corrector": f"scheme {r['mode']}"}.get(r["method"], "–")
    return f"{r['method']:<20} {mode:<15} {r['key'] + ' ' + r['tol']:<15}"


def choose_reference(runs, names):
    """The finished run with the smallest tolerance of the first REFERENCE method whose tightest run
    finished; failing that, the tightest finished run of the first REFERENCE method with one."""
    by_method = {m: sorted([r for r in runs if r["name"].startswith(m + "-")
                            and r["name"][len(m) + 1:] == r["tol"]], key=lambda r: float(r["tol"]))
                 for m in names}
    for i, m in enumerate(names):
        if by_method[m] and by_method[m][0]["state"] == "finished":
            skipped = [by_method[n][0]["name"] for n in names[:i] if by_method[n]]
            return by_method[m][0], f" ({', '.join(skipped)} did not finish)" if skipped else ""
    for m in names:
        done = [r for r in by_method[m] if r["state"] == "finished"]
        if done:
            return done[0], f" (fallback: the tightest runs of {', '.join(names)} did not finish)"
    return None, ""


def family(r):
    return r["name"][: -len(r["tol"]) - 1]


def fmt(x):
    return "–" if x is None or (isinstance(x, float) and not math.isfinite(x)) else f"{x:.1e}"


def table(out, oobleck, state, names):
    with open(f"{out}/{state}/runs.txt") as f:
        runs = [load(out, oobleck, state, line) for line in f if line.strip()]
    ref, why = choose_reference(runs, names)
    kind = "onset" if state == "onset" else "thickened"
    print(f"\n## {state}")
    if ref is None:
        print(f"reference: none (no run of REFERENCE = {' '.join(names)} finished); errors not measured")
    else:
        print(f"reference: {ref['name']} = {label(ref).strip()}{why}; η_r window mean {ref['eta'][1:].mean():.6g}, "
              f"{len(ref['eta'])} rows to strain {ref['strain'][-1] - ref['strain'][0]:.3g}, {ref['wall']:.1f} s")
    print(f"{'method':<20} {'mode / scheme':<15} {'tolerance':<15} {'run':<9} {'wall s':>9} {'steps':>8}  "
          f"{'mean err':>9} {'max-row err':>11}")
    for r in runs:
        cost = f"{r['wall']:>9.1f} {r['steps']:>8}" if "wall" in r else f"{'':>9} {'':>8}"
        if r["state"] != "finished":
            tail = r["note"]
        elif ref is None:
            tail = "no reference"
        elif r is ref:
            tail = f"{'reference':>9}"
        else:
            e = errors(r, ref)
            tail = f"{fmt(e[0]):>9} {fmt(e[1]):>11}" if e[0] is not None else e[1]
        print(f"{label(r)} {r['state']:<9} {cost}  {tail}")
    if ref is None:
        return
    tightest = {}  # family: its finished run with the smallest tolerance
    for r in runs:
        if r["state"] == "finished" and (family(r) not in tightest or float(r["tol"]) < float(tightest[family(r)]["tol"])):
            tightest[family(r)] = r
    bound_mean, bound_row = DONE_WHEN[kind]
    bounds = (f"mean <= {bound_mean:g}, " if math.isfinite(bound_mean) else "") + f"rows after the first two <= {bound_row:g}"
    print(f"\npairwise ({state}): the tightest finished run of each method / mode against the reference "
          f"(issue 24 Done when: {bounds})")
    for fam, r in tightest.items():
        if r is ref:
            continue
        e = errors(r, ref)
        ok = "" if e[0] is None else ("  ok" if e[0] <= bound_mean and e[1] <= bound_row else "  OUT")
        print(f"  {fam + ' ' + r['tol']:<26} mean {fmt(e[0]):>8}  max row {fmt(e[1]):>8}{ok}"
              if e[0] is not None else f"  {fam + ' ' + r['tol']:<26} {e[1]}")
    worst_mean, worst_row = (0.0, ""), (0.0, "")
    for a, b in itertools.permutations(tightest.values(), 2):
        e = errors(a, b)
        if e[0] is None:
            continue
        pair = f"{a['name']} vs {b['name']}"
        worst_mean, worst_row = max(worst_mean, (e[0], pair)), max(worst_row, (e[1], pair))
    if len(tightest) > 1:
        meets = worst_mean[0] <= bound_mean and worst_row[0] <= bound_row
        print(f"  largest pairwise: mean {fmt(worst_mean[0])} ({worst_mean[1]}), max row {fmt(worst_row[0])} "
              f"({worst_row[1]}): {'meets' if meets else 'misses'} the bounds"
              + (f" ({len(tightest)} of {len({family(r) for r in runs})} methods / modes finished)"))


if __name__ == "__main__":
    out, oobleck, states = sys.argv[1], sys.argv[2], sys.argv[3:]
    names = os.environ.get("REFERENCE", "bdf-exact pc-lfdem").split()
    for state in states:
        table(out, oobleck, state, names)
