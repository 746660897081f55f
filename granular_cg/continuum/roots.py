"""The root finders of the continuum solvers (vectorised bisection, secant iteration)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from granular_cg.errors import GranflowError


def bisect(below: Callable[[np.ndarray], np.ndarray], lo: np.ndarray, hi: np.ndarray, *,
           iterations: int = 60, progress=None) -> np.ndarray:
    """Vectorised bisection: ``below(x)`` is True where the root lies above x. Returns the
    midpoint of the final bracket, elementwise (``iterations`` halvings of [lo, hi])."""
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        up = np.asarray(below(mid), dtype=bool)
        lo, hi = np.where(up, mid, lo), np.where(up, hi, mid)
        if progress is not None:
            progress.update()
    return 0.5 * (lo + hi)


def secant(residual: Callable[[float], float], x0: float, *, tol: float = 1e-10,
           max_iter: int = 100, clip: tuple[float, float] = (-np.inf, np.inf),
           what: str = "the iteration") -> float:
    """Root of ``residual`` by secant steps from x0 (the first step is the fixed-point step
    x0 + r(x0)), kept within ``clip``; GranflowError naming ``what`` when it stalls."""
    lo, hi = clip
    x_prev, r_prev = x0, residual(x0)
    x = min(hi, max(lo, x0 + r_prev))
    for _ in range(max_iter):
        r = residual(x)
        if abs(r) < tol:
            return x
        if not np.isfinite(r) or r == r_prev:
            break
        x, x_prev, r_prev = x - r * (x - x_prev) / (r - r_prev), x, r
        x = min(hi, max(lo, x))
    raise GranflowError(f"{what} did not converge")
