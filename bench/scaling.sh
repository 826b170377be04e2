#!/usr/bin/env bash
# Benchmark: cost per unit strain against n at φ = 0.56 (issue 14), and the peak memory.
#
# What it shows: per n, a generated packing (`oobleck init`, φ = 0.56, seed 1, size ratio 1.4)
# sheared by BDF (rtol 1e-3, the default step-through) at Γ̇ = 1 with bench/dst512.toml's model
# (μ = 1, k_n = 1e5, k_t = 5e4, λ_D = 0.05) from strain 0 to STRAIN: the packing time, steps
# per unit strain, ms per step, wall per unit strain and per particle, and the share of the wall
# in each part of the cost breakdown (stats.cost: assembly, factorization and solve of the
# force balance, setup, factorization and solve of the Newton systems; nested, not a
# partition: the Newton solves' GMRES iterations call the resistance solves), then the peak resident memory of the run (ru_maxrss
# of the process) and the power-law exponent of each column against n (least squares on
# log-log). A fresh packing is not thickened (few contacts at small strain): this measures
# the code's scaling on one protocol for every n, not the thickened state's cost.
#
# Usage: bench/scaling.sh [BUILD_DIR]
#   Environment: NS (default "256 512 1024 2048 4096"), STRAIN (default 0.01), OUT (default
#   out/bench-scaling), EXTRA (more --set overrides). Runs one at a time (run it alone: the
#   timings are of one process on a quiet core). Memory at n = 16384:
#   NS=16384 STRAIN=0.001 bench/scaling.sh. Measured: bench/README.md ("scaling.sh").
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../build}
oobleck=$build/oobleck
[ -x "$oobleck" ] || { echo "scaling: $oobleck not found (build first, or give BUILD_DIR)" >&2; exit 2; }
out=${OUT:-out/bench-scaling}
strain=${STRAIN:-0.01}
mkdir -p "$out"

/usr/bin/python3 - "$oobleck" "$out" "${NS:-256 512 1024 2048 4096}" "$strain" "${EXTRA:-}" "$here" <<'PY'
import json, shlex, subprocess, sys, time
import numpy as np
oobleck, out, ns, strain, extra = sys.argv[1], sys.argv[2], [int(n) for n in sys.argv[3].split()], float(sys.argv[4]), shlex.split(sys.argv[5])
here = sys.argv[6]
parts = ["assembly_seconds", "factorization_seconds", "solve_seconds", "newton_setup_seconds",
         "newton_factorization_seconds", "newton_solve_seconds"]
rows = []
for n in ns:
    cfg = f"{out}/n{n}.h5"
    t0 = time.monotonic()
    subprocess.run([oobleck, "init", "--n", str(n), "--phi", "0.56", "--seed", "1", "--out", cfg], check=True,
                   stdout=subprocess.DEVNULL)
    pack = time.monotonic() - t0
    case = f"{out}/n{n}.toml"
    # bench/dst512.toml's model and integrator on this packing; atol CVODE's default, as measured.
    open(case, "w").write(f"""name = "scaling_n{n}"
base = "{here}/dst512.toml"
[system]
configuration = "{cfg}"
[integrator]
atol = 1e-8
[run]
strain = {strain}
output_interval = {strain / 10}
snapshot_interval = 1e6
checkpoint_interval = 1e6
""")
    # The run under a small shell that reports its own peak RSS (ru_maxrss of its one child).
    probe = ("import resource, subprocess, sys; r = subprocess.run(sys.argv[1:]).returncode; "
             "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, r, file=sys.stderr)")
    p = subprocess.run(["/usr/bin/python3", "-c", probe, oobleck, "run", case, "--out", f"{out}/n{n}", "--force",
                        "--json", "--quiet", *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    rss_kib, rc = (int(x) for x in p.stderr.strip().splitlines()[-1].split())
    if rc != 0:
        print(f"n = {n}: exit {rc}: {p.stderr.strip()[-400:]}"); continue
    d = json.loads(p.stdout)
    s, cost = d["stats"], d["stats"]["cost"]
    w = s["wall_seconds"]
    shares = [cost[k] / w for k in parts]
    rows.append(dict(n=n, pack=pack, steps=s["steps"] / strain, ms=1e3 * w / s["steps"], wall=w / strain,
                     per=w / strain / n * 1e3, shares=shares, rss=rss_kib / 1024))
print(f"strain 0 to {strain:g}, BDF rtol 1e-3, Γ̇ = 1, φ = 0.56")
print("| n | packing s | steps / strain | ms / step | wall s / strain | ms / strain / particle | "
      "assembly | R factorization | R solves | Newton setup | Newton factorization | Newton solves | peak RSS MiB |")
print("|---|" + "---|" * 12)
for r in rows:
    print(f"| {r['n']} | {r['pack']:.1f} | {r['steps']:.3g} | {r['ms']:.3g} | {r['wall']:.3g} | {r['per']:.3g} | "
          + " | ".join(f"{100 * x:.0f} %" for x in r["shares"]) + f" | {r['rss']:.0f} |")
if len(rows) > 1:
    x = np.log([r["n"] for r in rows])
    slope = lambda key: np.polyfit(x, np.log([r[key] for r in rows]), 1)[0]
    print(f"\nexponents against n: steps/strain {slope('steps'):.2f}, ms/step {slope('ms'):.2f}, "
          f"wall/strain {slope('wall'):.2f}, peak RSS {slope('rss'):.2f} (O(N) is 1 for wall and RSS)")
PY
