"""Finite-volume building blocks: slope limiters and MUSCL face reconstruction.

Second-order reconstruction with a TVD limiter (van Leer 1979; LeVeque, *Finite Volume
Methods for Hyperbolic Problems*, 2002, Ch. 6): the limited slope of cell i is built from the
one-sided differences, and the face states are q_i -/+ slope_i/2.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from granular_cg.errors import GranflowError


def minmod(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """minmod(a, b): the smaller one-sided difference when both have the same sign, else 0."""
    return np.where(a * b > 0.0, np.where(np.abs(a) < np.abs(b), a, b), 0.0)


def monotonized_central(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The MC limiter: minmod((a + b)/2, 2a, 2b)."""
    c = 0.5 * (a + b)
    m = np.minimum(np.minimum(np.abs(c), 2.0 * np.abs(a)), 2.0 * np.abs(b))
    return np.where(a * b > 0.0, np.sign(c) * m, 0.0)


def van_leer(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The van Leer (harmonic) limiter 2ab/(a + b) for ab > 0."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(a * b > 0.0, 2.0 * a * b / (a + b), 0.0)


def first_order(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Zero slope: the first-order Godunov scheme."""
    return np.zeros(np.broadcast(a, b).shape)


LIMITERS: dict[str, Callable[[np.ndarray, np.ndarray], np.ndarray]] = {
    "minmod": minmod, "mc": monotonized_central, "vanleer": van_leer, "none": first_order,
}


def get_limiter(name: str) -> Callable[[np.ndarray, np.ndarray], np.ndarray]:
    try:
        return LIMITERS[name]
    except KeyError:
        raise GranflowError(f"unknown limiter {name!r}; expected one of {sorted(LIMITERS)}") \
            from None


def limited_slopes(q: np.ndarray, limiter: Callable, axis: int = 0) -> np.ndarray:
    """Limited slopes (per cell, in units of q per cell) along ``axis``; the two end cells
    get zero slope (first order next to a boundary)."""
    q = np.moveaxis(q, axis, 0)
    d = np.diff(q, axis=0)
    s = np.zeros_like(q)
    s[1:-1] = limiter(d[:-1], d[1:])
    return np.moveaxis(s, 0, axis)


def muscl_faces(q: np.ndarray, limiter: Callable, axis: int = 0
                ) -> tuple[np.ndarray, np.ndarray]:
    """States left and right of the interior faces along ``axis`` (n - 1 faces for n cells)."""
    s = limited_slopes(q, limiter, axis)
    q0, s0 = np.moveaxis(q, axis, 0), np.moveaxis(s, axis, 0)
    left = q0[:-1] + 0.5 * s0[:-1]
    right = q0[1:] - 0.5 * s0[1:]
    return np.moveaxis(left, 0, axis), np.moveaxis(right, 0, axis)
