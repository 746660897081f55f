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


def regula_falsi(residual: Callable[[np.ndarray], np.ndarray], lo: np.ndarray,
                 hi: np.ndarray, *, iterations: int = 40, rtol: float = 1e-12,
                 ftol: float = 1e-12) -> np.ndarray:
    """Vectorised Illinois (modified regula falsi) root of ``residual`` on brackets
    [lo, hi] whose ends have residuals of opposite sign (nan where they do not); stops when
    every bracket is narrower than ``rtol`` times its end or its residual is below
    ``ftol``, or after ``iterations`` steps."""
    a, b = np.array(lo, dtype=float), np.array(hi, dtype=float)
    fa, fb = np.asarray(residual(a), dtype=float), np.asarray(residual(b), dtype=float)
    valid = np.sign(fa) * np.sign(fb) <= 0
    side = np.zeros(a.shape)  # +1: b was kept in the last step, -1: a was kept
    c = 0.5 * (a + b)
    for _ in range(iterations):
        with np.errstate(divide="ignore", invalid="ignore"):
            c = np.where(fb != fa, b - fb * (b - a) / (fb - fa), 0.5 * (a + b))
        c = np.where(np.isfinite(c) & (c > np.minimum(a, b)) & (c < np.maximum(a, b)), c,
                     0.5 * (a + b))
        fc = np.asarray(residual(c), dtype=float)
        left = np.sign(fc) == np.sign(fa)  # the root lies in [c, b]
        fb = np.where(left & (side == 1), 0.5 * fb, fb)  # b kept twice: halve it
        fa = np.where(~left & (side == -1), 0.5 * fa, fa)
        a, fa = np.where(left, c, a), np.where(left, fc, fa)
        b, fb = np.where(left, b, c), np.where(left, fb, fc)
        side = np.where(left, 1.0, -1.0)
        narrow = np.abs(b - a) <= rtol * np.maximum(np.abs(a), np.abs(b))
        if np.all(narrow | (np.abs(fc) <= ftol) | ~valid):
            break
    return np.where(valid, c, np.nan)
