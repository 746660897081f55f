"""Coarse-graining throughput against workers and against snapshot size.

Two measurements on synthetic runs (:func:`synthetic.write_synthetic_run`: bidisperse
particles over a frozen base, ~3 contacts per particle, the formats run-chute writes):

1. workers: one run (default 20k particles x 32 snapshots) coarse-grained by the real
   command, ``granflow coarse-grain``, serially, with ``--jobs 2`` (process pool), and with
   ``--dask`` on a ``distributed.LocalCluster`` of 1 and 2 worker processes. Prints the
   command's own wall time (its ``--json`` ``seconds``), particle-snapshots/s and the
   speed-up against the serial run of the same invocation.
2. size: runs of 1k .. 100k particles, coarse-grained serially through the library
   (``coarse_grain``, after a warm-up that compiles the kernels); prints the time per
   snapshot, particle-snapshots/s, (time per snapshot)/N relative to the smallest run, and
   the slope of log(time per snapshot) against log N (1 = linear cost growth).

    python benchmarks/bench_scaling.py                      # ~5-10 min on 2 cores
    python benchmarks/bench_scaling.py --sizes 1000 10000 --workers-particles 5000  # quick
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synthetic import write_synthetic_run  # noqa: E402

CG_OPTIONS = ["--stattype", "Z", "--n", "100", "--w", "0.5", "--wt", "2", "-q", "--json"]


def synthetic_run(root: Path, n_particles: int, n_snapshots: int) -> Path:
    """The run of that size under ``root`` (written once, reused by later runs)."""
    d = root / f"run_{n_particles}_{n_snapshots}"
    if not (d / "manifest.json").exists():
        t0 = time.perf_counter()
        write_synthetic_run(d, n_particles, n_snapshots, every_steps=1000, dt=1e-3)
        print(f"  wrote {d} in {time.perf_counter() - t0:.1f} s", flush=True)
    return d


def cli_seconds(run: Path, out: Path, *extra: str) -> float:
    """Wall time that ``granflow coarse-grain`` reports for itself (imports excluded)."""
    cmd = [sys.executable, "-m", "granular_cg", "coarse-grain", str(run / "dump.*"),
           *CG_OPTIONS, "-o", str(out), *extra]
    res = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if res.returncode != 0:
        raise SystemExit(f"{' '.join(cmd)} failed:\n{res.stderr}")
    return float(json.loads(res.stdout)["seconds"])


def bench_workers(root: Path, n_particles: int, n_snapshots: int, repeat: int) -> None:
    from distributed import LocalCluster

    run = synthetic_run(root, n_particles, n_snapshots)
    out = root / "workers.nc"
    print(f"\nworkers: {n_particles} particles x {n_snapshots} snapshots, "
          f"best of {repeat}", flush=True)
    cli_seconds(run, out)  # warm the file cache and the compiled kernels
    rows = [("serial (--jobs 1)", best(repeat, lambda: cli_seconds(run, out))),
            ("--jobs 2", best(repeat, lambda: cli_seconds(run, out, "--jobs", "2")))]
    for workers in (1, 2):
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster:
            address = cluster.scheduler_address
            cli_seconds(run, out, "--dask", address)  # workers import and compile once
            rows.append((f"--dask, {workers} worker{'s' if workers > 1 else ''}",
                         best(repeat, lambda a=address: cli_seconds(run, out, "--dask", a))))
    base = rows[0][1]
    print(f"{'configuration':24s} {'seconds':>8s} {'particle-snap/s':>16s} {'speed-up':>9s}")
    for name, sec in rows:
        rate = n_particles * n_snapshots / sec
        print(f"{name:24s} {sec:8.2f} {rate:16.3e} {base / sec:9.2f}")


def best(repeat: int, func) -> float:
    return min(func() for _ in range(repeat))


def library_seconds(run: Path) -> tuple[float, int]:
    """Serial coarse-graining of every snapshot of ``run`` through the library."""
    from granular_cg.cg.engine import CoarseGrain, coarse_grain
    from granular_cg.cg.kernels import Kernel
    from granular_cg.cg.timeavg import TimeSpec
    from granular_cg.io.stream import open_source

    source = open_source([str(run / "dump.*")])
    cg = CoarseGrain(Kernel.make("lucy", w=0.5), "Z", n=100,
                     time=TimeSpec.from_options(None, None, 2.0, None, "heaviside"))
    t0 = time.perf_counter()
    coarse_grain(source, cg)
    return time.perf_counter() - t0, len(source)


def bench_sizes(root: Path, sizes: list[int], n_snapshots: int, repeat: int) -> None:
    print(f"\nsize: serial, {n_snapshots} snapshots per run, best of {repeat}", flush=True)
    library_seconds(synthetic_run(root, sizes[0], n_snapshots))  # compile the kernels
    rows = []
    for n in sizes:
        run = synthetic_run(root, n, n_snapshots)
        sec = min(library_seconds(run)[0] for _ in range(repeat))
        rows.append((n, sec / n_snapshots))
    print(f"{'particles':>10s} {'s/snapshot':>11s} {'particle-snap/s':>16s} "
          f"{'(t/N) / (t/N)_0':>16s}")
    per0 = rows[0][1] / rows[0][0]
    for n, per in rows:
        print(f"{n:10d} {per:11.4f} {n / per:16.3e} {per / n / per0:16.3f}")
    logn = np.log([n for n, _ in rows])
    logt = np.log([t for _, t in rows])
    slope = np.polyfit(logn, logt, 1)[0] if len(rows) > 1 else math.nan
    print(f"slope d log(t per snapshot) / d log N = {slope:.3f} (1 = linear cost growth)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--root", default="/tmp/granflow_bench_scaling",
                    help="where the synthetic runs are written (and reused)")
    ap.add_argument("--sizes", type=int, nargs="+",
                    default=[1000, 3000, 10000, 30000, 100000])
    ap.add_argument("--size-snapshots", type=int, default=8)
    ap.add_argument("--workers-particles", type=int, default=20000)
    ap.add_argument("--workers-snapshots", type=int, default=32)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--skip-workers", action="store_true")
    ap.add_argument("--skip-sizes", action="store_true")
    a = ap.parse_args()
    root = Path(a.root)
    root.mkdir(parents=True, exist_ok=True)
    print(f"{os.cpu_count()} cores, load average {load()} (other processes compete for the "
          "cores: parallel speed-ups need idle cores)")
    if not a.skip_workers:
        bench_workers(root, a.workers_particles, a.workers_snapshots, a.repeat)
    if not a.skip_sizes:
        bench_sizes(root, sorted(a.sizes), a.size_snapshots, a.repeat)
    print(f"\nload average at the end {load()}")


def load() -> str:
    return " ".join(f"{v:.2f}" for v in os.getloadavg())


if __name__ == "__main__":
    main()
