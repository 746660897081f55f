"""Time the default chute deck through ``granflow run-chute`` and through ``lmp`` directly.

Both runs use the same rendered deck in the same invocation, so the ratio is granflow's
overhead (deck rendering, manifest, output parsing for the progress bar) on this machine:

    python benchmarks/bench_run_chute.py                 # default deck, t-end 2, 1 and 2 ranks
    python benchmarks/bench_run_chute.py --t-end 5 --np 1 --np 2 --repeat 2 --engine lammps

Printed per rank count: wall seconds of both, their ratio, and the steps/s of the flow
phase from the engine's own ``Loop time`` line.
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from granular_cg.dem.chute import run_chute
from granular_cg.dem.engines import get_engine
from granular_cg.dem.params import ChuteParams

LOOP = re.compile(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")


def flow_rate(log: Path) -> tuple[float, int]:
    """Steps/s and atom count of the last ``Loop time`` line (the flow phase)."""
    found = LOOP.findall(log.read_text(errors="replace"))
    if not found:
        raise SystemExit(f"{log}: no 'Loop time' line; did the run finish?")
    seconds, _, steps, atoms = found[-1]
    return int(steps) / float(seconds), int(atoms)


def bench(p: ChuteParams, work: Path, repeat: int = 1) -> dict:
    """Alternate bare-engine and granflow runs ``repeat`` times; keep the fastest of each
    (other load on the machine only ever slows a run down)."""
    engine = get_engine(p.engine)
    best: dict[str, tuple[float, float, int]] = {}
    for k in range(repeat):
        order = ("direct", "granflow") if k % 2 == 0 else ("granflow", "direct")
        for how in order:
            out = work / f"{how}-np{p.np}-{k}"
            start = time.perf_counter()
            if how == "granflow":
                run_chute(p, out, quiet=True)
            else:
                out.mkdir()
                prepared = work / f"deck-np{p.np}-{k}"
                run_chute(p, prepared, dry_run=True)
                shutil.copy(prepared / "in.chute", out / "in.chute")
                cmd = engine.command("in.chute", np=p.np, omp=p.omp, log=engine.log_name)
                subprocess.run(cmd, cwd=out, env=engine.environment(p.omp), check=True,
                               stdout=subprocess.DEVNULL)
            wall = time.perf_counter() - start
            rate, atoms = flow_rate(out / engine.log_name)
            if how not in best or wall < best[how][0]:
                best[how] = (wall, rate, atoms)
    g, d = best["granflow"], best["direct"]
    return {"np": p.np, "atoms": g[2], "granflow_s": g[0], "direct_s": d[0],
            "ratio": g[0] / d[0], "steps_per_s_granflow": g[1], "steps_per_s_direct": d[1]}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--engine", default="lammps")
    ap.add_argument("--t-end", type=float, default=2.0)
    ap.add_argument("--np", type=int, action="append", dest="nps")
    ap.add_argument("--repeat", type=int, default=1, help="alternate and keep the fastest")
    ap.add_argument("--keep", type=Path, default=None, help="keep run directories here")
    args = ap.parse_args()
    work = args.keep or Path(tempfile.mkdtemp(prefix="bench_run_chute_"))
    work.mkdir(parents=True, exist_ok=True)
    print(f"# default deck ({args.engine}), t-end {args.t_end}, runs in {work}; "
          f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    print(f"{'np':>3} {'atoms':>6} {'granflow s':>11} {'direct s':>9} {'ratio':>6} "
          f"{'steps/s (granflow)':>19} {'steps/s (direct)':>17}")
    for n in args.nps or [1, 2]:
        p = ChuteParams(engine=args.engine, t_end=args.t_end, dump_every=min(1.0, args.t_end),
                        np=n)
        r = bench(p, work, args.repeat)
        print(f"{r['np']:>3} {r['atoms']:>6} {r['granflow_s']:>11.1f} {r['direct_s']:>9.1f} "
              f"{r['ratio']:>6.3f} {r['steps_per_s_granflow']:>19.0f} "
              f"{r['steps_per_s_direct']:>17.0f}", flush=True)
    if args.keep is None:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
