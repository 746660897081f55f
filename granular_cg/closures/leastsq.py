"""Parameter covariance of a least-squares fit (shared by every closure fit)."""

from __future__ import annotations

import numpy as np


def covariance(jac: np.ndarray, residual: np.ndarray) -> np.ndarray:
    """s^2 (J^T J)^-1 with s^2 = |r|^2/(n - p): the covariance of the fitted parameters.

    NaN everywhere when there are no degrees of freedom or J^T J is singular.
    """
    jac = np.atleast_2d(np.asarray(jac, dtype=float))
    residual = np.asarray(residual, dtype=float)
    n, p = jac.shape
    if n <= p:
        return np.full((p, p), np.nan)
    s2 = float(residual @ residual) / (n - p)
    try:
        return np.linalg.inv(jac.T @ jac) * s2
    except np.linalg.LinAlgError:
        return np.full((p, p), np.nan)


def sigmas(cov: np.ndarray) -> np.ndarray:
    """Standard errors: square roots of the diagonal (NaN where negative)."""
    d = np.diag(cov)
    return np.where(d >= 0, np.sqrt(np.abs(d)), np.nan)
