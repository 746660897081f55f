"""Segregation closures of a real steady chute run: run-chute -> coarse-grain -> fit-closure.

A bidisperse chute (s = 1.4, r = 1, theta = 26 deg, the thesis benchmark of Ch. 4-5) with a
soft collision time so that it segregates in laptop time. Prints the run length, D_com,
B_kinetic and B_contact of species 1 (small), the thesis values (Table 5.1, Sec. 4.3.2) and
their ratios, the drift of D_com over the averaging window (steadiness) and the wall time
of each stage.

    python benchmarks/bench_closures_real.py --out /tmp/bench_seg        # ~10-30 min
    python benchmarks/bench_closures_real.py --out /tmp/bench_seg --reuse  # refit only
    python benchmarks/bench_closures_real.py --friction --out /tmp/bench_fric  # ~10 min

``--map`` runs the chute at several (s, r) (``--pairs``) and fits the exponent a of the
no-segregation line s^a = r (thesis Fig. 4.4: a = 3) with ``fit-closure segregation-map``.

``--friction`` runs a monodisperse chute (s = r = 1) at several angles and heights, coarse-
grains each steady window and fits the friction law (Eq. 2.5-2.7): it prints the fitted
parameters with their uncertainties, and per run h, F and the depth-integrated friction
-sigma_xz/sigma_zz against tan(theta) (their ratio is 1 in steady flow).

Expected signs (thesis): D_com > 0 (large particles at the surface), B_kin^1 > 0, B_con^1
near 0.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

THESIS = {"D_com": 0.5, "B_kinetic_1": 0.40, "B_contact_1": -0.005}


def granflow(*args: str) -> float:
    """Run a granflow command; returns its wall time."""
    t0 = time.perf_counter()
    cmd = [sys.executable, "-m", "granular_cg", *args]
    print("$", " ".join(cmd[2:]), flush=True)
    subprocess.run(cmd, check=True)
    return time.perf_counter() - t0


def friction_benchmark(a: argparse.Namespace) -> None:
    """Runs at several angles and heights -> coarse-grain -> fit-closure friction."""
    import math

    out = Path(a.out)
    walls = {"run-chute": 0.0, "coarse-grain": 0.0}
    fields = []
    for theta in a.angles:
        for h in a.heights:
            run = out / f"theta{theta:g}_h{h:g}"
            if not (a.reuse and (run / "manifest.json").exists()):
                walls["run-chute"] += granflow(
                    "run-chute", "--out", str(run), "--theta", str(theta),
                    "--size-ratio", "1.0", "--density-ratio", "1.0",
                    "--length", str(a.length), "--width", str(a.width), "--height", str(h),
                    "--tc", str(a.tc), "--t-end", str(a.t_end), "--dump-every",
                    str(a.dump_every), "--np", str(a.np), "-q")
            nc = run / "steady.nc"
            walls["coarse-grain"] += granflow(
                "coarse-grain", str(run / "dump.*"), "--stattype", "Z", "--w", str(a.w),
                "--tmin", str(a.t_end / 2), "--tmax", str(a.t_end), "-o", str(nc), "-q")
            fields.append(str(nc))
    law_path = out / "friction.json"
    walls["fit-closure"] = granflow("fit-closure", "friction", *fields, "-o", str(law_path),
                                    "--plot", str(out / "friction.png"))
    law = json.loads(law_path.read_text())
    print(f"\n{len(fields)} runs, L x W = {a.length} x {a.width}, tc = {a.tc}, "
          f"t_end = {a.t_end}, steady window [{a.t_end / 2}, {a.t_end}]")
    for k in ("delta1", "delta2", "A", "beta", "gamma"):
        print(f"{k:7s} = {law[k]:9.4f} +- {law['uncertainty'].get(k) or float('nan'):.3g}")
    print(f"{'theta':>6s} {'run':>14s} {'h':>7s} {'F':>7s} {'mu_depth/tan':>13s} kind")
    for p in law["points"]:
        mu = p.get("mu_depth")
        ratio = mu / math.tan(math.radians(p["theta_deg"])) if mu is not None else float("nan")
        h = p.get("h", p.get("h_stop"))
        print(f"{p['theta_deg']:6.1f} {Path(p['source']).parent.name:>14s} {h:7.3f} "
              f"{p.get('F', 0.0):7.4f} {ratio:13.4f} {p['kind']}")
    total = sum(walls.values())
    for k, v in walls.items():
        print(f"wall {k:13s} {v:8.1f} s  ({v / total:.2%} of the pipeline)")


def map_benchmark(a: argparse.Namespace) -> None:
    """Runs at several (s, r) -> fit-closure segregation-map (D_com from the dumps)."""
    out = Path(a.out)
    walls = {"run-chute": 0.0}
    runs = []
    for pair in a.pairs:
        s, r = (float(v) for v in pair.split(","))
        run = out / f"s{s:g}_r{r:g}"
        if not (a.reuse and (run / "manifest.json").exists()):
            walls["run-chute"] += granflow(
                "run-chute", "--out", str(run), "--size-ratio", str(s), "--density-ratio",
                str(r), "--length", str(a.length), "--width", str(a.width), "--height",
                str(a.height), "--tc", str(a.tc), "--t-end", str(a.t_end), "--dump-every",
                str(a.dump_every), "--np", str(a.np), "-q")
        runs.append(str(run))
    tmin = a.tmin if a.tmin is not None else a.t_end / 2
    for method in ("tanh", "linear"):
        js = out / f"phase_{method}.json"
        walls[f"map ({method})"] = granflow(
            "fit-closure", "segregation-map", *runs, "-o", str(out / f"phase_{method}.nc"),
            "--json", str(js), "--plot", str(out / f"phase_{method}.png"), "--method", method,
            "--tmin", str(tmin))
        rep = json.loads(js.read_text())
        print(f"a ({method}) = {rep['a']:.3f} +- {rep['uncertainty']['a'] or float('nan'):.2g}"
              f"   thesis 3   ratio {rep['a'] / 3:.3g}")
    print(f"\n{len(runs)} runs, L x W x H = {a.length} x {a.width} x {a.height}, tc = {a.tc}, "
          f"t_end = {a.t_end}, window [{tmin}, {a.t_end}]")
    for p in rep["points"]:
        print(f"s = {p['s']:.3f}  r = {p['r']:.3f}  s^3/r = {p['s'] ** 3 / p['r']:.3f}  "
              f"D_com = {p['D_com']:+.4f}")
    total = sum(walls.values())
    for k, v in walls.items():
        print(f"wall {k:13s} {v:8.1f} s  ({v / total:.2%} of the pipeline)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="/tmp/bench_closures_real")
    ap.add_argument("--length", type=float, default=20.0)
    ap.add_argument("--width", type=float, default=10.0)
    ap.add_argument("--height", type=float, default=10.0)
    ap.add_argument("--tc", type=float, default=0.02, help="collision time (soft: faster)")
    ap.add_argument("--t-end", type=float, default=800.0)
    ap.add_argument("--tmin", type=float, default=None,
                    help="start of the steady window [default: t-end / 2]")
    ap.add_argument("--dump-every", type=float, default=2.0)
    ap.add_argument("--w", type=float, default=0.5, help="coarse-graining width")
    ap.add_argument("--np", type=int, default=1)
    ap.add_argument("--reuse", action="store_true", help="keep an existing run, refit only")
    ap.add_argument("--friction", action="store_true",
                    help="friction-law benchmark instead (several angles and heights)")
    ap.add_argument("--angles", type=float, nargs="+", default=[21.0, 23.0, 25.0, 27.0])
    ap.add_argument("--heights", type=float, nargs="+", default=[3.0, 6.0, 10.0])
    ap.add_argument("--map", action="store_true",
                    help="segregation-map benchmark instead (several s, r)")
    ap.add_argument("--pairs", nargs="+", default=["1.4,1", "1.4,2", "1.4,2.744", "1.4,3.5",
                                                   "1.2,1", "1.2,1.728", "1,1.4"],
                    help="S,R pairs of --map")
    a = ap.parse_args()
    if a.map:
        return map_benchmark(a)
    if a.friction:
        return friction_benchmark(a)
    out = Path(a.out)
    run = out / "run"
    tmin = a.tmin if a.tmin is not None else a.t_end / 2
    walls = {}
    if not (a.reuse and (run / "manifest.json").exists()):
        walls["run-chute"] = granflow(
            "run-chute", "--out", str(run), "--size-ratio", "1.4", "--density-ratio", "1.0",
            "--length", str(a.length), "--width", str(a.width), "--height", str(a.height),
            "--tc", str(a.tc), "--t-end", str(a.t_end), "--dump-every", str(a.dump_every),
            "--np", str(a.np), "-q")
    steady = out / "steady.nc"
    walls["coarse-grain"] = granflow(
        "coarse-grain", str(run / "dump.*"), "--stattype", "Z", "--w", str(a.w),
        "--tmin", str(tmin), "--tmax", str(a.t_end), "-o", str(steady), "-q")
    seg = out / "seg.json"
    walls["fit-closure"] = granflow(
        "fit-closure", "segregation", str(steady), "-o", str(seg), "--dumps",
        str(run / "dump.*"), "--tmin", str(tmin), "--com-output", str(out / "com.nc"),
        "--plot", str(out / "fractions.png"), "-q")
    data = json.loads(seg.read_text())
    man = json.loads((run / "manifest.json").read_text())
    n = sum(s["count"] for s in man["species"])
    steps = man["runs"][-1]["end_step"] if man.get("runs") else None
    got = {"D_com": data["D_com"], "B_kinetic_1": data["B_kinetic"]["1"],
           "B_contact_1": data["B_contact"]["1"]}
    print(f"\nrun: {n} flowing particles, L x W x H = {a.length} x {a.width} x {a.height}, "
          f"tc = {a.tc}, dt = {man['dt']}, t_end = {a.t_end} ({steps} steps), "
          f"steady window [{tmin}, {a.t_end}]")
    for k, v in got.items():
        print(f"{k:12s} = {v:+.4f}   thesis {THESIS[k]:+.3f}   ratio {v / THESIS[k]:+.3g}")
    print(f"B_total_1    = {data['B_total']['1']:+.4f}   "
          f"(+- {data['uncertainty']['B_total']['1']:.2g})")
    print(f"D_com drift over the window = {data['D_com_species']['2']['drift']:+.4f}, "
          f"std = {data['D_com_species']['2']['std']:.4f}, "
          f"D_com_fields = {data['D_com_fields']:+.4f}")
    print("signs as in the thesis:",
          got["D_com"] > 0 and got["B_kinetic_1"] > 0
          and abs(got["B_contact_1"]) < abs(got["B_kinetic_1"]))
    total = sum(walls.values())
    for k, v in walls.items():
        print(f"wall {k:13s} {v:8.1f} s  ({v / total:.2%} of the pipeline)")


if __name__ == "__main__":
    main()
