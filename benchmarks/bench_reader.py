"""Benchmark: granflow's dump reader against MDAnalysis's LAMMPSDUMP reader, same files.

    python benchmarks/bench_reader.py [--particles 20000] [--snapshots 100]

Generates (or reuses) a synthetic run in benchmarks/out/ (benchmarks/synthetic.py), joins
its particle dumps into one trajectory file (what MDAnalysis reads best), then times, in
the same run:

- granflow, particles only, on the joined file and on the dump.<step> files;
- granflow, particles + contacts (contacts.<step>, validated against the particles);
- MDAnalysis ``DumpReader`` (format="LAMMPSDUMP"), positions + velocities, joined file;

each reader in alternating rounds (fastest round kept), and prints particle-snapshots per
second, MB/s of dump text, the speed ratio, and the peak traced memory (tracemalloc) of
streaming 10 versus all snapshots (flat when streaming).
"""

from __future__ import annotations

import argparse
import json
import shutil
import sys
import time
import tracemalloc
import warnings
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from synthetic import write_synthetic_run  # noqa: E402

from granular_cg.io.stream import natural_key, open_source  # noqa: E402


def dataset(out: Path, n_particles: int, n_snapshots: int) -> Path:
    """The synthetic run for these sizes, generated once and reused."""
    run = out / f"run_{n_particles}_{n_snapshots}"
    stamp = run / "manifest.json"
    if not stamp.is_file() or len(list(run.glob("dump.*"))) != n_snapshots:
        shutil.rmtree(run, ignore_errors=True)
        t0 = time.perf_counter()
        write_synthetic_run(run, n_particles, n_snapshots, contacts_per_particle=3, seed=1)
        print(f"generated {run} in {time.perf_counter() - t0:.1f} s")
    joined = run / "traj.lammpstrj"
    if not joined.is_file():
        with open(joined, "wb") as f:
            for p in sorted(run.glob("dump.*"), key=lambda p: natural_key(str(p))):
                f.write(p.read_bytes())
    return run


def time_granflow(paths: list[str], contacts: str | None,
                  manifest: str) -> tuple[float, float, int]:
    """(seconds to open and index, seconds to iterate, particle-snapshots)."""
    t0 = time.perf_counter()
    src = open_source(paths, contacts=contacts, manifest=manifest)
    t_open = time.perf_counter() - t0
    n = 0
    t0 = time.perf_counter()
    for snap in src:
        n += len(snap)
    return t_open, time.perf_counter() - t0, n


def time_mdanalysis(path: Path) -> tuple[float, float, int]:
    import MDAnalysis as mda

    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        u = mda.Universe(str(path), format="LAMMPSDUMP")
    t_open = time.perf_counter() - t0
    n = 0
    t0 = time.perf_counter()
    for ts in u.trajectory:
        x, v = ts.positions, ts.velocities
        n += len(x) + 0 * len(v)
    return t_open, time.perf_counter() - t0, n


def peak_memory(run: Path, count: int) -> float:
    """Peak traced memory (MB) streaming the first ``count`` snapshots with contacts."""
    src = open_source([str(run / "dump.*")], manifest=str(run / "manifest.json"))
    refs = src.refs[:count]
    tracemalloc.start()
    tracemalloc.reset_peak()
    for ref in refs:
        snap = src.read(ref)
        del snap
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    return peak / 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=20000)
    ap.add_argument("--snapshots", type=int, default=100)
    ap.add_argument("--out", type=Path, default=HERE / "out")
    ap.add_argument("--skip-mdanalysis", action="store_true")
    ap.add_argument("--rounds", type=int, default=2, help="alternating rounds (best kept)")
    args = ap.parse_args()
    run = dataset(args.out, args.particles, args.snapshots)
    man = str(run / "manifest.json")
    joined = run / "traj.lammpstrj"
    dump_bytes = joined.stat().st_size
    contact_bytes = sum(p.stat().st_size for p in run.glob("contacts.*"))
    # warm up: load the compiled parser from its cache
    open_source([str(run / "dump.0")], manifest=man).first()

    # alternate the readers over rounds and keep each one's fastest round, so that a
    # machine busy with other work penalises both sides alike
    runs = {
        "granflow_joined": (lambda: time_granflow([str(joined)], None, man), dump_bytes),
        "granflow_files": (lambda: time_granflow([str(run / "dump.*")], None, man), dump_bytes),
        "granflow_with_contacts": (lambda: time_granflow([str(run / "dump.*")], "auto", man),
                                   dump_bytes + contact_bytes),
    }
    if not args.skip_mdanalysis:
        runs["mdanalysis_joined"] = (lambda: time_mdanalysis(joined), dump_bytes)
    results: dict[str, tuple] = {}  # name -> (open s, iterate s, particle-snapshots, bytes)
    for _ in range(args.rounds):
        for name, (fn, nbytes) in runs.items():
            t_open, t, n = fn()
            if name not in results or t_open + t < sum(results[name][:2]):
                results[name] = (t_open, t, n, nbytes)

    print(f"\n{args.particles} particles x {args.snapshots} snapshots; dump text "
          f"{dump_bytes / 1e6:.0f} MB, contact text {contact_bytes / 1e6:.0f} MB")
    print(f"{'reader':24s} {'open s':>7s} {'iterate s':>9s} {'particle-snapshots/s':>21s} "
          f"{'MB/s':>6s}   (rates over open + iterate)")
    for name, (t_open, t, n, nbytes) in results.items():
        total = t_open + t
        print(f"{name:24s} {t_open:7.2f} {t:9.2f} {n / total:21,.0f} "
              f"{nbytes / total / 1e6:6.0f}")
    if "mdanalysis_joined" in results:
        g, m = results["granflow_joined"], results["mdanalysis_joined"]
        print(f"\nspeed ratio granflow / MDAnalysis, positions + velocities, same file: "
              f"{(m[0] + m[1]) / (g[0] + g[1]):.1f}x open + iterate, "
              f"{m[1] / g[1]:.1f}x iterate only")
    few = min(10, args.snapshots)
    m_few, m_all = peak_memory(run, few), peak_memory(run, args.snapshots)
    print(f"peak traced memory streaming with contacts: {few} snapshots {m_few:.1f} MB, "
          f"{args.snapshots} snapshots {m_all:.1f} MB (ratio {m_all / m_few:.2f})")
    summary = {k: {"open_s": o, "iterate_s": t, "particle_snapshots_per_s": n / (o + t),
                   "MB_per_s": b / (o + t) / 1e6} for k, (o, t, n, b) in results.items()}
    summary["peak_MB"] = {str(few): m_few, str(args.snapshots): m_all}
    (args.out / "bench_reader.json").write_text(json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()
