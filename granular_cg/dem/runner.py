"""Run an engine as a subprocess: stream its screen output, draw progress, report errors.

Engines print thermo tables (a header line starting with ``Step``, then rows of numbers);
granflow decks also print ``granflow: phase <name>`` markers. The progress bar follows the
``Time`` column during the ``flow`` phase. Lines starting with ``ERROR`` become the
message of an :class:`~granular_cg.errors.EngineError`.
"""

from __future__ import annotations

import collections
import contextlib
import os
import signal
import subprocess
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from granular_cg.errors import EngineError
from granular_cg.progress import progress_bar


@dataclass
class ThermoParser:
    """Incremental parser of thermo tables: yields (step, time) from each data row."""

    columns: list[str] = field(default_factory=list)
    phase: str = ""

    def feed(self, line: str) -> tuple[int, float] | None:
        tokens = line.split()
        if not tokens:
            return None
        if line.startswith("granflow: phase "):
            self.phase = tokens[2]
            return None
        if tokens[0] == "Step":
            self.columns = tokens
            return None
        if not self.columns or len(tokens) != len(self.columns):
            if tokens[0] in ("Loop", "ERROR"):
                self.columns = []
            return None
        try:
            values = [float(t) for t in tokens]
        except ValueError:
            return None
        step = int(values[0])
        t = values[self.columns.index("Time")] if "Time" in self.columns else float("nan")
        return step, t


@dataclass
class FlowEstimate:
    """The run's time left for the progress bar: none while the bed is being made (base,
    insertion, settling: how long they take is not known ahead, and the flow's time has
    not started), then from the flow phase's own rate of simulated time per second."""

    t_end: float
    first: tuple[float, float, int] | None = None  # (t, wall clock, step) of the flow's start

    def postfix(self, phase: str, row: tuple[int, float] | None, now: float) -> str:
        if phase != "flow" or row is None:
            return f", making the bed ({phase or 'start'}): no estimate yet"
        step, t = row
        if self.first is None:
            self.first = (t, now, step)
        t0, w0, s0 = self.first
        if now <= w0 or t <= t0:
            return ", flow: estimating"
        rate = (t - t0) / (now - w0)
        left = max(self.t_end - t, 0.0) / rate
        return f"<{_clock(left)} left, {(step - s0) / (now - w0):.0f} steps/s"


def _clock(seconds: float) -> str:
    """'1:02:03' or '02:03'."""
    s = int(round(seconds))
    h, rest = divmod(s, 3600)
    return f"{h}:{rest // 60:02d}:{rest % 60:02d}" if h else f"{rest // 60:02d}:{rest % 60:02d}"


def error_message(lines: Sequence[str]) -> str | None:
    """The engine's own ERROR lines, joined, or None."""
    errors = [ln.strip() for ln in lines if ln.lstrip().startswith("ERROR")]
    return "\n".join(dict.fromkeys(errors)) if errors else None


def _exit_status(code: int) -> str:
    """'exit code N', or the signal that killed the engine (e.g. SIGXFSZ: file size limit)."""
    if code >= 0:
        return f"exit code {code}"
    try:
        sig = signal.Signals(-code)
    except ValueError:
        return f"killed by signal {-code}"
    what = {signal.SIGXFSZ: "file size limit exceeded", signal.SIGKILL: "killed",
            signal.SIGTERM: "terminated", signal.SIGSEGV: "segmentation fault",
            signal.SIGXCPU: "CPU time limit exceeded"}.get(sig, signal.strsignal(sig) or "")
    return f"killed by {sig.name}: {what}; see the engine log in the run directory"


@contextlib.contextmanager
def _stopping_on_exit(proc: subprocess.Popen):
    """Stop the engine when granflow itself stops (Ctrl-C, SIGTERM from a scheduler)."""
    try:
        yield
    except BaseException:
        if proc.poll() is None:
            proc.terminate()
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
        raise


def run_engine(cmd: Sequence[str], *, cwd: Path, env: dict[str, str], t_end: float,
               t_start: float = 0.0, quiet: bool = False, label: str = "engine",
               on_line: Callable[[str], None] | None = None) -> dict[str, float]:
    """Run ``cmd`` in ``cwd``; progress on stderr; raise EngineError on failure.

    Returns wall time and steps/s of the flow phase (measured here, from the thermo rows).
    """
    parser = ThermoParser()
    tail: collections.deque[str] = collections.deque(maxlen=200)
    errors: list[str] = []
    first: tuple[int, float] | None = None
    last: tuple[int, float] | None = None
    start = time.perf_counter()
    bar = progress_bar(total=t_end, quiet=quiet, unit="t", desc=label,
                       bar_format="{desc}: {percentage:3.0f}%|{bar}| t={n:.4g}/{total:.4g} "
                                  "[{elapsed}{postfix}]")
    bar.update(t_start)
    estimate = FlowEstimate(t_end)
    try:
        proc = subprocess.Popen(list(cmd), cwd=cwd, env=env, stdout=subprocess.PIPE,
                                stderr=subprocess.STDOUT, text=True, bufsize=1,
                                encoding="utf-8", errors="replace")
    except OSError as exc:
        bar.close()
        raise EngineError(f"cannot start {cmd[0]}: {exc}") from exc
    assert proc.stdout is not None
    with bar, _stopping_on_exit(proc):
        for line in proc.stdout:
            tail.append(line.rstrip("\n"))
            if line.lstrip().startswith("ERROR"):
                errors.append(line.strip())
            if on_line is not None:
                on_line(line)
            phase = parser.phase
            row = parser.feed(line)
            if parser.phase != phase and parser.phase != "flow":
                bar.set_postfix_str(estimate.postfix(parser.phase, None, 0.0), refresh=True)
            if row is None or parser.phase != "flow":
                continue
            now = time.perf_counter()
            if first is None:
                first = (row[0], now)
            last = (row[0], now)
            bar.n = min(row[1], t_end)
            bar.set_postfix_str(estimate.postfix("flow", row, now), refresh=False)
            bar.refresh()
        code = proc.wait()
    wall = time.perf_counter() - start
    if code != 0 or errors:
        message = error_message(errors) or "\n".join(list(tail)[-15:])
        raise EngineError(f"{label} failed ({_exit_status(code)}):\n{message}", path=str(cwd))
    rate = float("nan")
    if first and last and last[1] > first[1]:
        rate = (last[0] - first[0]) / (last[1] - first[1])
    return {"wall_seconds": wall, "steps_per_second": rate}


def engine_env(extra_lib_dirs: Sequence[str] = (), omp: int = 1) -> dict[str, str]:
    """The current environment with ``extra_lib_dirs`` prepended to LD_LIBRARY_PATH."""
    env = dict(os.environ)
    paths = [str(p) for p in extra_lib_dirs]
    if env.get("LD_LIBRARY_PATH"):
        paths.append(env["LD_LIBRARY_PATH"])
    if paths:
        env["LD_LIBRARY_PATH"] = os.pathsep.join(paths)
    env["OMP_NUM_THREADS"] = str(omp)
    return env
