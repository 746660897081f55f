"""The experiments of the validation report (docs/validation.md), one function each.

Each function takes the :class:`~granular_cg.validation.campaign.Campaign` and returns its
entries of results.json (none when the runs it needs are not done yet). The thesis values
are the numbers the thesis prints (figure and table references in each note).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path
from typing import Any, NamedTuple

import numpy as np

from granular_cg.cg.scan import default_tol, runs_below, sensitivity_at, widest
from granular_cg.closures.leastsq import covariance, sigmas
from granular_cg.validation import measures as M
from granular_cg.validation.campaign import TRAJECTORY_PREFIX, Campaign, Run
from granular_cg.validation.profiles import table_runs
from granular_cg.validation.results import Entry

THESIS_TC = 0.005
#: Table 5.1 of the thesis: (s, r) -> (B^1_con, B^1_kin)
TABLE_5_1 = {(1.4, 1.0): (-0.005, 0.40), (1.0, 1.4): (-0.002, -0.24), (0.5, 0.6): (0.20, -0.32)}

Experiment = Callable[[Campaign], dict[str, Entry]]


def steady_window(run: Run) -> tuple[float, float]:
    sel = run.segregation()["selection"]
    return float(sel["tmin"]), float(sel["tmax"])


def base_top_of(run: Run) -> float:
    return M.base_top(run.open("steady").isel(time=0))


def block_length(run: Run) -> float:
    """The block length of the run's blocks file (the spacing of its frames)."""
    t = run.open("blocks")["time"].values
    tmin, tmax = steady_window(run)
    return float(t[1] - t[0]) if t.size > 1 else tmax - tmin


def dcom_measure(run: Run, species: int = 2) -> M.Measure:
    """D_com over the steady window from the particles, block-averaged (Sec. 4.3.2) with the
    blocks of the profiles (``species=1``: labels swapped)."""
    tmin, tmax = steady_window(run)
    d = M.d_com(run.open("com"), base_top_of(run), species)
    return M.Measure.of(M.block_means(d, tmin, tmax, block_length(run)))


def box_label(run: Run) -> str:
    return f"{run.box[0]:g} x {run.box[1]:g}"


def reference_runs(c: Campaign, box: tuple[float, ...] | None = None) -> list[Run]:
    return c.select(size_ratio=1.4, density_ratio=1.0, box=box or c.reference_box, tc=c.tc)


def tc_convergence(c: Campaign) -> dict[str, Entry]:
    """Bulk volume fraction and mu at mid-depth, surface velocity and D_com against tc."""
    runs = [r for r in c.select(size_ratio=1.4, density_ratio=1.0, box=c.reference_box)
            if r.seed == 1]
    if not runs:
        return {}
    out = {"tc_used": Entry("collision time of the campaign (sqrt(d/g))", THESIS_TC,
                            c.tc, None, "sqrt(d/g)", c.tc,
                            "every run of the campaign uses the thesis's tc unless it is a "
                            "run of the tc study (Sec. 3.3.1, App. D)")}
    tan = math.tan(math.radians(runs[0].theta_deg))
    for run in sorted(runs, key=lambda r: -r.tc):
        blocks = run.open("blocks")
        tag = f"tc{run.tc:g}"
        note = f"run {run.name}, {box_label(run)} box, steady window {steady_window(run)}, " \
               f"{blocks.sizes.get('time', 1)} blocks"
        for key, quantity, fn, units, ref in (
                ("volume_fraction", "bulk volume fraction at mid-depth",
                 M.volume_fraction_mid, "1", None),
                ("mu", "-sigma_xz/sigma_zz at mid-depth", M.friction_mid, "1",
                 f"tan(theta) = {tan:.4f}: in a steady uniform flow -sigma_xz/sigma_zz = "
                 f"tan(theta) at every depth (momentum balance)"),
                ("surface_velocity", "downslope velocity at the free surface",
                 M.surface_velocity, "sqrt(g d)", None)):
            m = M.per_block(blocks, fn)
            out[f"tc_convergence_{key}_{tag}"] = Entry(quantity, None, m.value, m.uncertainty,
                                                       units, run.tc, note, ref)
        m = dcom_measure(run)
        out[f"tc_convergence_dcom_{tag}"] = Entry(
            "D_com = (COM2 - COMB)/COMB, heights from the base top", None, m.value,
            m.uncertainty, "1", run.tc, note + f"; blocks of {block_length(run):g} of the COM "
            "series")
    return out


def snapshot_error(c: Campaign) -> dict[str, Entry]:
    """The N^-1/2 fall of a steady profile's error with the number of snapshots (Eq. 3.45)."""
    runs = [r for r in reference_runs(c) if r.has("snapshots")]
    if not runs:
        return {}
    run = runs[0]
    every = run.open("snapshots")
    stride = M.decorrelation_stride(every)
    snaps = every.isel(time=slice(0, None, stride))
    n_all = snaps.sizes["time"]
    counts = [n for n in (1, 2, 4, 8, 16, 32, 64) if n <= n_all // 4]
    n, err = M.snapshot_error_curve(snaps, counts)
    X = np.column_stack([np.log(n), np.ones_like(n)])
    coef, *_ = np.linalg.lstsq(X, np.log(err), rcond=None)
    sig = sigmas(covariance(X, np.log(err) - X @ coef))[0]
    return {"snapshot_error_slope": Entry(
        "slope of log E against log N (E: L2 error of the mean density profile of N "
        "snapshots against the mean of all)", -0.5, float(coef[0]), float(sig), "1",
        run.tc, f"run {run.name}: {n_all} decorrelated snapshots (every {stride}th of "
        f"{every.sizes['time']}: the lag where the profile's autocorrelation falls below "
        f"e^-2), w = 0.1, N = {counts}; thesis Fig. 3.5(f), Eq. 3.45", None)}


def balances(c: Campaign) -> dict[str, Entry]:
    """Lithostatic and shear balance of the bulk, and the partial momentum balances."""
    runs = reference_runs(c)
    if not runs:
        return {}
    run = runs[0]
    blocks, steady = run.open("blocks"), run.open("steady")
    note = (f"run {run.name}, steady average; bulk = from 1.5 above the base top to 1.5 "
            "below the surface; uncertainty from the blocks")
    ref = "0 in a steady uniform flow (momentum balance, docs/science.md sec. 2)"
    out = {}
    for key, quantity, fn in (
            ("lithostatic_error", "max relative error of sigma_zz against the weight above",
             M.lithostatic_error),
            ("shear_balance_error", "max relative error of sigma_xz against the downslope "
             "weight above", M.shear_balance_error)):
        m = M.on_steady(steady, blocks, fn)
        out[key] = Entry(quantity, None, m.value, m.uncertainty, "1", run.tc, note, ref)
    for lab in ("1", "2"):
        m = M.on_steady(steady, blocks, lambda b, lab=lab: M.partial_balance_residual(b, lab))
        out[f"partial_balance_residual_{lab}"] = Entry(
            f"normal momentum balance of species {lab}: max |-d sigma_zz/dz + rho g_z + "
            f"drag_z + traction_z| relative to the largest term", None, m.value,
            m.uncertainty, "1", run.tc, note, ref)
    return out


def segregation(c: Campaign) -> dict[str, Entry]:
    """D_com at (1.4, 1), the 10 x 5 box against the reference, and the approach time."""
    out = {}
    ref = reference_runs(c)
    small = reference_runs(c, c.small_box)
    if ref:
        m = M.Measure.combine([dcom_measure(r) for r in ref])
        out["dcom_s1.4_r1"] = Entry(
            "D_com at (s, r) = (1.4, 1), heights from the base top", 0.5, m.value,
            m.uncertainty, "1", c.tc,
            f"runs {[r.name for r in ref]} ({box_label(ref[0])}); thesis Sec. 4.3.2 "
            f"(D_com ~ 0.5)")
        out.update(half_time_entry(ref[0]))
    if small:
        m = M.Measure.combine([dcom_measure(r) for r in small])
        out["dcom_box10x5_s1.4_r1"] = Entry(
            f"D_com at (1.4, 1) in the small ({box_label(small[0])}) box", 0.5, m.value,
            m.uncertainty, "1", c.tc, f"runs {[r.name for r in small]}; seeds combined")
        (bcon, bkin) = TABLE_5_1[(1.4, 1.0)]
        for part, key, thesis in (("contact", "bcon", bcon), ("kinetic", "bkin", bkin)):
            m = b_measure(small, part)
            out[f"{key}_box10x5_s1.4_r1"] = Entry(
                f"B^1 of the {part} stress fraction at (1.4, 1) in the small "
                f"({box_label(small[0])}) box", thesis, m.value, m.uncertainty, "1", c.tc,
                f"runs {[r.name for r in small]}; blocks and seeds")
    return out


def b_measure(runs: list[Run], part: str) -> M.Measure:
    """B^1 of a stress part from every block of every run (seeds combined)."""
    return M.Measure.combine([run_b_measure(run, part) for run in runs])


def run_b_measure(run: Run, part: str) -> M.Measure:
    """B^1 of a stress part from every block of one run, fitted once per run (Table 5.1 and
    the closure direction ask for the same runs)."""
    key = ("b_measure", part)
    if key not in run.memo:
        zb = base_top_of(run)  # once per run, not once per block
        run.memo[key] = M.per_block(run.open("blocks"), lambda b: M.b_values(b, part, zb))
    return run.memo[key]


def half_time_entry(run: Run) -> dict[str, Entry]:
    tmin, tmax = steady_window(run)
    d = M.d_com(run.open("com"), base_top_of(run))
    final = dcom_measure(run)
    t = M.half_time(d, final.value)
    spread = [M.half_time(d, final.value + s * (final.uncertainty or 0.0)) for s in (-2, 2)]
    unc = 0.5 * abs(spread[1] - spread[0]) if all(map(math.isfinite, spread)) else None
    return {"dem_t_half_s1.4_r1": Entry(
        "time for D_com to reach half its steady value from the mixed start", None, t, unc,
        "sqrt(d/g)", run.tc, f"run {run.name}: running mean of 20 over the COM series; "
        "uncertainty from the steady value +- 2 standard errors", None)}


def closure_rate(c: Campaign) -> dict[str, Entry]:
    """The rate the shipped closure predicts (pressure scaling, a = 3, Eq. 4.6-4.9): from
    the mixed start of the reference run, the time for D_com to reach half its final value
    in the continuum solution whose only coefficient, k = (g_n/c) gamma-dot, is measured on
    the DEM's transient profiles (the percolation velocity while the middle is mixed), not
    fitted to D_com. The flow is a plug of depth H moving with the chute (the continuum
    solution's x is time), the inflow the DEM's initial mix."""
    from granular_cg.continuum.segregation_solve import (
        SegregationProblem,
        solve_segregation_steady,
    )

    runs = [r for r in reference_runs(c) if r.has("transient")]
    if not runs:
        return {}
    run = runs[0]
    steady = run.open("steady").isel(time=0)
    zb, zs = M.base_top(steady), M.surface(steady)
    k = M.percolation_coefficient(run.open("transient"), zb, zs)
    if k.n == 0:  # no frame with a mixed middle: nothing to measure the closure on
        return {}
    H = zs - zb

    def t_half(coef: float) -> float:
        p = SegregationProblem(size_ratio=run.size_ratio, density_ratio=run.density_ratio,
                               a=3.0, sr=coef / H, alpha=1.0, phi0=0.5, nx=2000, nz=400)
        p = replace(p, length=1.2 * p.analytic().x_triple)
        ds = solve_segregation_steady(p, method="analytic")
        d = M.dcom_of_solution(ds["phi"].values, ds["z"].values)
        x = ds["x"].values
        return float(np.interp(0.5 * d[-1], d, x))

    t = t_half(k.value)
    u = k.uncertainty or 0.0
    unc = 0.5 * abs(t_half(k.value - u) - t_half(k.value + u)) if u else None
    return {"closure_t_half_s1.4_r1": Entry(
        "time for D_com to reach half its final value from the mixed start, continuum "
        "solution of the shipped closure with its coefficient measured on the DEM", None, t,
        unc, "sqrt(d/g)", run.tc,
        f"run {run.name}: k = (g_n/c) gamma-dot = {k.value:.4f} +- {u:.4f} from {k.n} frames "
        f"of the transient profiles (median of (w^1 - w)/(f^1 - 1) over the middle half of the "
        f"flow, frames while its concentration stays within 0.01 of the start), flow depth "
        f"H = {H:.2f}, S_r = k (s^3 - r)/H per unit time; exact shock solution (Eq. 4.16-4.19) "
        f"with a plug flow; compare dem_t_half_s1.4_r1", None)}


def table_5_1(c: Campaign) -> dict[str, Entry]:
    """B^1 of the contact and the kinetic stress for the three mixtures of Table 5.1."""
    out = {}
    for (s, r), (bcon, bkin) in TABLE_5_1.items():
        runs = table_runs(c, s, r)
        if not runs:
            continue
        box = runs[0].box
        for part, key, thesis in (("contact", "bcon", bcon), ("kinetic", "bkin", bkin)):
            m = b_measure(runs, part)
            out[f"{key}_s{s:g}_r{r:g}"] = Entry(
                f"B^1 of the {part} stress fraction (Eq. 5.13-5.16, least squares)", thesis,
                m.value, m.uncertainty, "1", c.tc,
                f"runs {[run.name for run in runs]} ({box[0]:g} x {box[1]:g}); blocks and "
                f"seeds; thesis Table 5.1, species 1 = d1, rho1 (s = d2/d1, r = rho2/rho1)")
    return out


def percolation_sign(B1: float, r: float, phi: float = 0.5) -> float:
    """Sign of w^1 - w of the stress-fraction closure at a mixed state (docs/science.md
    sec. 5, Eq. 5.11/5.12 corrected): (1 - phi) [(r - 1)(1 - B^1 phi) + B^1 r]; negative:
    species 1 sinks."""
    return float(np.sign((1.0 - phi) * ((r - 1.0) * (1.0 - B1 * phi) + B1 * r)))


def map_points(c: Campaign) -> list[tuple[float, float, M.Measure, list[str]]]:
    """(s, r, D_com, runs) of every mixture of the small box at the campaign's tc, seeds
    combined, labelled so that s >= 1 (a mixture with s < 1 is the same mixture with the
    species swapped: s -> 1/s, r -> 1/r, D_com of species 1). Single-seed points carry the
    seed scatter measured at (1.4, 1) in quadrature (seeds scatter ~10x the block error)."""
    groups: dict[tuple[float, float], list[Run]] = {}
    for run in c.runs.values():
        if run.tc != c.tc or run.box != c.small_box or run.name.startswith(TRAJECTORY_PREFIX):
            continue  # other settings, or the diffusion model's fitting data
        s, r = run.size_ratio, run.density_ratio
        if s == 1.0 and r == 1.0:
            continue  # monodisperse (friction runs)
        groups.setdefault((round(s, 6), round(r, 6)), []).append(run)
    scatter = seed_scatter(groups.get((1.4, 1.0), []))
    out = []
    for (s, r), runs in sorted(groups.items()):
        swap = s < 1.0
        m = M.Measure.combine([dcom_measure(run, 1 if swap else 2) for run in runs])
        if len(runs) == 1 and scatter is not None:
            m = M.Measure(m.value, math.hypot(m.uncertainty or 0.0, scatter), m.n)
        out.append((1 / s if swap else s, 1 / r if swap else r, m, [x.name for x in runs]))
    return out


def seed_scatter(runs: list[Run]) -> float | None:
    """Standard deviation of D_com between seeds of one mixture (None: fewer than two)."""
    vals = [dcom_measure(run).value for run in runs]
    return float(np.std(vals, ddof=1)) if len(vals) > 1 else None


def fit_a_exponent(points: list[tuple[float, float, M.Measure, list[str]]]
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Fit D_com = A tanh(k (a ln s - ln r)) (weights 1/sigma): the no-segregation line is
    s^a = r (Fig. 4.4). Returns the parameters (A, k, a) and their standard errors."""
    from scipy.optimize import least_squares

    s = np.array([p[0] for p in points])
    r = np.array([p[1] for p in points])
    d = np.array([p[2].value for p in points])
    w = 1.0 / np.array([p[2].uncertainty or 0.02 for p in points])

    def resid(q: np.ndarray) -> np.ndarray:
        A, k, a = q
        return w * (A * np.tanh(k * (a * np.log(s) - np.log(r))) - d)

    best = min((least_squares(resid, [0.5, 1.0, a0]) for a0 in (1.5, 3.0, 5.0)),
               key=lambda f: f.cost)
    cov = covariance(best.jac, best.fun)
    return best.x, sigmas(cov)


def segregation_map(c: Campaign) -> dict[str, Entry]:
    """D_com over the (s, r) plane and the exponent a of its no-segregation line s^a = r."""
    points = map_points(c)
    out = {}
    for s, r, m, runs in points:
        out[f"map_dcom_s{s:.3g}_r{r:.3g}"] = Entry(
            f"D_com at (s, r) = ({s:.3g}, {r:.3g}) (species 2 larger by s, denser by r)", None,
            m.value, m.uncertainty, "1", c.tc, f"runs {runs} ({box_label_of(c)}); Fig. 4.4")
    signs = {np.sign(p[2].value) for p in points}
    if len(points) < 4 or len(signs) < 2:
        return out
    (A, k, a), (sA, sk, sa) = fit_a_exponent(points)
    out["a_exponent"] = Entry(
        "exponent a of the no-segregation line s^a = r of the segregation map", 3.0,
        float(a), float(sa), "1", c.tc,
        f"{len(points)} mixtures of the {box_label_of(c)} box, D_com = A tanh(k (a ln s - "
        f"ln r)) fitted by weighted least squares (A = {A:.3f} +- {sA:.3f}, k = {k:.3f} +- "
        f"{sk:.3f}); thesis Fig. 4.4 (a = 3: equal particle masses)")
    return out


#: Weinhart, Thornton, Luding & Bokhove (2012), "Closure relations for shallow granular
#: flows from particle simulations", Granular Matter 14:531-552 (arXiv:1108.5033): the law
#: fitted to their chute runs over a base of fixed particles of the flow's size placed at
#: random on a plane (lambda = 1; run-chute --base monolayer), contact friction 0.5,
#: e = 0.88, tc = 0.005 - the thesis's contact model, which Ch. 2 uses with this law
WEINHART_2012 = {"delta1": 17.561, "delta2": 32.257, "A": 3.836, "beta": 0.191,
                 "gamma": 0.045}
FRICTION_UNITS = {"delta1": "degree", "delta2": "degree", "A": "d", "beta": "1", "gamma": "1"}
class BaseLaws(NamedTuple):
    """What the campaign fits on one base (workflows/thesis ``rule friction``, ``rule
    rheology``) and how the validation report names it."""

    friction: str  #: entry prefix of its friction law
    law: str  #: its friction law's file in validation/data/friction
    rheology: str  #: entry prefix of its mu(I)
    rheology_file: str  #: its mu(I)'s file in validation/data/rheology
    label: str  #: the base's name in the entries
    checks: str  #: name prefix of the runs held out of its law (friction_check, no fit reads)


#: the campaign's bases, each with its own laws: one registry
BASES = {
    "rough": BaseLaws("friction", "law.json", "rheology", "rheology.json",
                      "the thesis's rough base", "check_"),
    "monolayer": BaseLaws("friction_monolayer", "law_monolayer.json", "rheology_monolayer",
                          "rheology_monolayer.json",
                          "the disordered monolayer (--base monolayer)",
                          "ml_check_"),
}


def friction_law(c: Campaign) -> dict[str, Entry]:
    """The friction law of Eq. 2.5-2.7 fitted to each base's monodisperse sweep (``rule
    friction`` of workflows/thesis), against Weinhart et al.'s published law."""
    out: dict[str, Entry] = {}
    for b in BASES.values():
        out.update(_one_friction_law(c, b.friction, c.data / "friction" / b.law, b.label))
    return out


def _one_friction_law(c: Campaign, prefix: str, law_path: Path, base: str
                      ) -> dict[str, Entry]:
    if not law_path.is_file():
        return {}
    import json

    law = json.loads(law_path.read_text())
    points = law.get("points", [])
    flowing = [p for p in points if p.get("kind") == "flowing"]
    hstop = [p for p in points if p.get("kind") == "h_stop"]
    from granular_cg.continuum.friction import FrictionLaw

    fitted = FrictionLaw.from_dict(law, source=str(law_path))
    bounds = "; ".join(
        f"at {b['theta_deg']:g} deg a layer of h = {b['h_stop_above']:.3g} arrested (h_stop "
        f"is above it), where the fitted law puts h_stop = "
        f"{float(fitted.h_stop(b['theta_deg'])):.3g}"
        f"{'' if fitted.h_stop(b['theta_deg']) >= b['h_stop_above'] else ' (inconsistent)'}"
        for b in law.get("h_stop_lower_bounds", []))
    scans = sum(str(p.get("source", "")).endswith(".json") for p in hstop)
    origin = (f"{scans} arrest scans, " if scans else "") + \
        f"arrested runs: {law.get('h_stop_estimate', 'arrested')}"
    out = {}
    for key, ref in WEINHART_2012.items():
        value, unc = law[key], (law.get("uncertainty") or {}).get(key)
        near = unc is not None and abs(value - ref) <= 2 * unc
        out[f"{prefix}_{key}"] = Entry(
            f"{key} of the friction law (Eq. 2.5-2.7) on {base}", None, float(value),
            None if unc is None else float(unc), FRICTION_UNITS[key], c.tc,
            f"{len(flowing)} steady flows and {len(hstop)} h_stop points ({origin}) of the "
            f"monodisperse sweep (validation/data/friction/{law_path.name}; "
            f"{law.get('method', '')}); "
            f"the published value {ref:g} lies {'within' if near else 'outside'} two "
            f"uncertainties{'; ' + bounds if bounds else ''}",
            f"{ref:g}: Weinhart et al. 2012, Granular Matter 14:531 "
            "(lambda = 1 base; arXiv:1108.5033)")
    out.update(_friction_correlation(law, c, prefix, law_path.name))
    return out


def _friction_correlation(law: dict, c: Campaign, prefix: str = "friction",
                          file: str = "law.json") -> dict[str, Entry]:
    """The largest correlation between two parameters of the fitted law (the issue with
    delta2 and A: only h_stop at high angles separates them)."""
    cov = law.get("covariance") or {}
    names, rows = cov.get("parameters"), cov.get("matrix")
    if not names or rows is None:
        return {}
    m = np.asarray(rows, dtype=float)
    s = np.sqrt(np.diag(m))
    r = m / np.outer(s, s)
    i, j = max(((a, b) for a in range(len(names)) for b in range(a + 1, len(names))),
               key=lambda ab: abs(r[ab]))
    out = {f"{prefix}_max_correlation": Entry(
        f"largest correlation of two parameters of the friction law ({names[i]}, {names[j]})",
        None, float(r[i, j]), None, "1", c.tc,
        f"from the fit's covariance s^2 (J^T J)^-1 (validation/data/friction/{file}); "
        "every parameter is determined when it stays within +-0.95", None)}
    if all(k in names for k in ("delta1", "delta2", "A")):
        out.update(_reparametrised_correlation(law, names, m, c, prefix))
    return out


#: the reference angle of the reparametrised law: the middle of the campaign's 21-31 deg
THETA_REF = 25.0


def _reparametrised_correlation(law: dict, names: list[str], cov: np.ndarray,
                                c: Campaign, prefix: str = "friction") -> dict[str, Entry]:
    """The largest correlation with A replaced by h_* = h_stop(THETA_REF) (Eq. 2.6): A
    scales h_stop at every angle and delta2 sets how it falls to zero beyond the data, so
    the two trade off; h_* is what the data pin, and (delta1, delta2, h_*, beta, gamma)
    is the same law. The covariance is carried over by the Jacobian of the map."""
    rad = math.pi / 180.0
    t, t1, t2 = (math.tan(math.radians(a)) for a in (THETA_REF, law["delta1"], law["delta2"]))
    A = law["A"]
    h = A * (t2 - t) / (t - t1)
    J = np.eye(len(names))
    row = names.index("A")
    J[row, names.index("A")] = h / A
    J[row, names.index("delta2")] = A * (1.0 + t2**2) * rad / (t - t1)
    J[row, names.index("delta1")] = A * (t2 - t) * (1.0 + t1**2) * rad / (t - t1) ** 2
    new = J @ cov @ J.T
    s = np.sqrt(np.diag(new))
    r = new / np.outer(s, s)
    label = [f"h_stop({THETA_REF:g})" if n == "A" else n for n in names]
    i, j = max(((a, b) for a in range(len(names)) for b in range(a + 1, len(names))),
               key=lambda ab: abs(r[ab]))
    return {f"{prefix}_max_correlation_reparametrised": Entry(
        f"largest correlation of two parameters of the law with A replaced by h_stop at "
        f"{THETA_REF:g} deg ({label[i]}, {label[j]})", None, float(r[i, j]), None, "1", c.tc,
        f"(delta1, delta2, h_stop({THETA_REF:g}), beta, gamma), the same law (Eq. 2.6: A = "
        f"h_stop({THETA_REF:g}) (tan theta - tan delta1)/(tan delta2 - tan theta) at theta = "
        f"{THETA_REF:g}); h_stop({THETA_REF:g}) = {h:.3f} +- {s[row]:.3f} d; covariance "
        "carried over by the map's Jacobian; every parameter is determined when it stays "
        "within +-0.95", None)}


#: Jop, Forterre & Pouliquen (2006), Nature 441:727: mu(I) of glass beads (d = 0.5 mm) on a
#: rough incline, for context only (another material and contact model than the campaign's)
JOP_2006 = {"mu_s": math.tan(math.radians(20.9)), "mu_2": math.tan(math.radians(32.76)),
            "I0": 0.279}


def rheology(c: Campaign) -> dict[str, Entry]:
    """mu(I) and phi(I) fitted to each base's steady monodisperse flows, the mean velocity
    of each flow predicted from a fit without it (validation/data/rheology/*.json,
    ``granflow fit-closure rheology``), and the bases' parameters against each other: a
    local rheology belongs to the grains, not to the base."""
    import json

    out: dict[str, Entry] = {}
    reports = {}
    for base, b in BASES.items():
        path = c.data / "rheology" / b.rheology_file
        if path.is_file():
            reports[base] = json.loads(path.read_text())
            out.update(_one_rheology(c, b.rheology, path, reports[base], b.label))
    if len(reports) == 2:
        out.update(_rheology_bases(c, reports["rough"]["rheology"],
                                   reports["monolayer"]["rheology"]))
    return out


#: inertial numbers at which the bases' mu(I) are compared (dense flows here: 0.005-0.3)
I_COMPARED = (0.01, 0.03, 0.1)


def _rheology_bases(c: Campaign, rough: dict, mono: dict) -> dict[str, Entry]:
    """mu(I) of the monolayer base's flows minus the rough base's at a few inertial numbers,
    each with the two fits' errors (their covariances from the stored uncertainties and
    correlations): the parameters themselves trade off (mu_s, mu_2 and I0 correlate beyond
    0.9), mu at a given I does not."""
    out = {}
    for I in I_COMPARED:
        (a, sa), (b, sb) = _mu_at(mono, I), _mu_at(rough, I)
        gap, unc = a - b, math.hypot(sa, sb)
        out[f"rheology_monolayer_minus_rough_mu_at_I{I:g}"] = Entry(
            f"mu(I = {I:g}) of the monolayer base's flows minus the rough base's", None, gap,
            unc, "1", c.tc,
            f"{a:.4f} +- {sa:.4f} against {b:.4f} +- {sb:.4f} (validation/data/rheology/"
            f"rheology_monolayer.json: {mono['n_flows']} flows, rheology.json: "
            f"{rough['n_flows']}); {'within' if abs(gap) <= 2 * unc else 'outside'} two "
            "uncertainties: a local rheology is the grains', so the bases should not move it",
            None)
    return out


def _mu_at(r: dict, I: float) -> tuple[float, float]:
    """mu(I) of a stored fit and its standard error (Jop et al.'s form; the covariance of
    mu_s, mu_2, I0 from the stored uncertainties and correlations)."""
    names = ("mu_s", "mu_2", "I0")
    p = np.array([float(r[k]) for k in names])

    def mu(q: np.ndarray) -> float:
        return float(q[0] + (q[1] - q[0]) / (q[2] / I + 1.0))

    s = np.array([float((r.get("uncertainty") or {}).get(k, math.nan)) for k in names])
    corr = np.eye(3)
    for i in range(3):
        for j in range(i + 1, 3):
            corr[i, j] = corr[j, i] = float(
                (r.get("correlation") or {}).get(f"{names[i]},{names[j]}", 0.0))
    grad = np.array([(mu(p + dp) - mu(p - dp)) / (2 * dp[k])
                     for k, dp in enumerate(np.diag(1e-6 * np.maximum(np.abs(p), 1e-3)))])
    var = float(grad @ (np.outer(s, s) * corr) @ grad)
    return mu(p), math.sqrt(var) if var >= 0 else math.nan


def _one_rheology(c: Campaign, prefix: str, path: Path, rep: dict, base: str
                  ) -> dict[str, Entry]:
    r, unc = rep["rheology"], rep["rheology"]["uncertainty"]
    corr = r["correlation"].get("mu_2,I0")
    where = (f"{r['n_points']} points of {r['n_flows']} steady flows "
             f"({path.relative_to(c.data.parent.parent)}; {r['rule']})")
    out = {f"{prefix}_{k}": Entry(
        f"{k} of mu(I) = mu_s + (mu_2 - mu_s)/(I0/I + 1) on {base}", None, float(r[k]),
        unc.get(k), "1", c.tc,
        f"{where}; correlation of mu_2 and I0 {corr:.3f}" if corr is not None else where,
        f"{ref:.3g}: Jop, Forterre & Pouliquen 2006 (glass beads; context, not a target)")
        for k, ref in JOP_2006.items()}
    held = rep.get("held_out") or []
    rms = rep.get("held_out_rms_error")
    if rms is not None:
        worst = max(held, key=lambda h: abs(h["error"]))
        out[f"{prefix}_holdout_error"] = Entry(
            "rms relative error of the mean velocity predicted for flows held out of the "
            "mu(I) fit (Bagnold solution of mu(I) = tan theta)", None, 100 * float(rms), None,
            "%", c.tc,
            f"leave-one-out over {len(held)} flows; the aim of 5 % is not met: the largest "
            f"error {100 * worst['error']:+.0f} % ({Path(worst['source']).stem}); thin flows "
            "near arrest shear less than local mu(I) predicts (no h_stop in mu(I))", None)
    return out


def box_label_of(c: Campaign) -> str:
    return f"{c.small_box[0]:g} x {c.small_box[1]:g}"


#: Fig. 3.4 (Sec. 3.3.2): the plateaus of the bulk volume fraction in w, per size ratio:
#: (sub-particle, particle scale) as (w_lo, w_hi)
W_PLATEAUS = {2.0: ((0.01, 0.2), (0.75, 1.5)), 3.5: ((0.03, 0.2), (2.3, 3.5))}
#: the criterion: the field changes by less than this per e-fold of the scanned width
PLATEAU_TOL = 0.02
#: Fig. 3.6 (Sec. 3.3.4): the w_t plateau of an unsteady s = 2 mixture at w = 0.4
WT_PLATEAU = (30.0, 85.0)
#: the instant of Fig. 3.6(b)-(d)
WT_TIME = 250.0


def wscan_files(c: Campaign) -> dict[str, list[tuple[float, Path]]]:
    """Run name -> [(height, file)] of the committed width scans (wscan/<run>_z<h>.nc)."""
    out: dict[str, list[tuple[float, Path]]] = {}
    for path in sorted((c.data / "wscan").glob("*_z*.nc")):
        name, _, height = path.stem.rpartition("_z")
        if name in c.runs:
            out.setdefault(name, []).append((float(height), path))
    return out


def grid_step(grid: np.ndarray, value: float) -> float:
    """The spacing of a scan's grid at ``value``: the resolution of a plateau's end."""
    k = int(np.argmin(np.abs(grid - value)))
    return float(np.max(np.abs(np.diff(grid[max(k - 1, 0):k + 2]))))


def w_plateaus(c: Campaign) -> dict[str, Entry]:
    """Fig. 3.4: the sub-particle and particle-scale plateaus of the bulk volume fraction
    in w at a bulk height (the near-base height in the note), per size ratio."""
    out: dict[str, Entry] = {}
    for name, files in wscan_files(c).items():
        run = c.runs[name]
        thesis = W_PLATEAUS.get(run.size_ratio)
        if thesis is None:
            continue
        found = {h: M.w_plateaus(M.load(p), h, PLATEAU_TOL) for h, p in files}
        bulk_h = max(found)
        grid = np.sort(M.load(dict(files)[bulk_h])["w"].values)
        first, last = M.split_plateaus(found[bulk_h])
        others = "; ".join(f"z = {h:g}: {M.describe_plateaus(v)}" for h, v in found.items()
                           if h != bulk_h)
        note = (f"run {name}, steady window {steady_window(run)}; bulk volume fraction at "
                f"z = {bulk_h:g} plateau: |d ln phi / d ln w| < "
                f"{PLATEAU_TOL:g} over at least two successive pairs of the scan "
                f"(w = {grid.min():g} .. {grid.max():g}, {grid.size} widths); found "
                f"{M.describe_plateaus(found[bulk_h])}; {others}; thesis Fig. 3.4")
        tag = f"s{run.size_ratio:g}"
        for k, (plateau, (lo, hi)) in enumerate(((first, thesis[0]), (last, thesis[1])), 1):
            for end, value, ref in (("lo", plateau[0], lo), ("hi", plateau[1], hi)):
                u = grid_step(grid, value) if math.isfinite(value) else None
                out[f"w_plateau{k}_{end}_{tag}"] = Entry(
                    f"{'sub-particle' if k == 1 else 'particle-scale'} plateau of the bulk "
                    f"volume fraction in w: {'lower' if end == 'lo' else 'upper'} end", ref,
                    value, u, "d", run.tc, note)
    return out


def wt_scan(c: Campaign) -> tuple[Run, Path] | None:
    """The run and file of the committed w_t scan (wtscan/<run>.nc), if any."""
    files = [p for p in sorted((c.data / "wtscan").glob("*.nc")) if p.stem in c.runs]
    return (c.runs[files[0].stem], files[0]) if files else None


def wt_reading(ds: Any) -> tuple[str, float, np.ndarray]:
    """Where Fig. 3.6(d) reads the w_t scan: the large species, at the frame nearest the
    thesis's t = 250, at the heights 3 to 8 above the base top (the thesis's z = 7 among
    them)."""
    t = float(ds["time"].values[np.argmin(np.abs(ds["time"].values - WT_TIME))])
    base = M.base_top(ds.isel(wt=0).sel(time=t))
    return M.large_species(ds), t, base + np.arange(3.0, 8.01, 0.5)


def wt_plateau(c: Campaign) -> dict[str, Entry]:
    """Fig. 3.6: the plateau in the time half-width w_t of the large species' density during
    segregation from the mixed start (Eq. 3.46): the runs of at least two successive w_t
    pairs over which it changes by less than 2 % per e-fold (median over the bulk heights)."""
    found_scan = wt_scan(c)
    if found_scan is None:
        return {}
    run, path = found_scan
    ds = M.load(path)
    large, t, heights = wt_reading(ds)
    grid = np.sort(ds["wt"].values)
    s = M.wt_sensitivity(ds, large, t, heights)
    found = runs_below(s, grid, PLATEAU_TOL, 2)
    rule = f"below {PLATEAU_TOL:g}"
    if not found:  # scan.plateau's default criterion: within twice the smallest change
        tol = default_tol(s)
        found = runs_below(s, grid, tol, 2)
        rule = (f"below {tol:.3g}, twice the smallest change (scan.plateau's default; none "
                f"below {PLATEAU_TOL:g})")
    lo, hi = widest(found) if found else (math.nan, math.nan)
    at7 = runs_below(np.asarray(sensitivity_at(ds, "density", large, dim="wt", z=7.0,
                                                 time=t)), grid, PLATEAU_TOL, 2)
    l2 = M.wt_profile_change(ds, large)
    note = (f"run {run.name}: dumps every {run.parameters.get('dump_every', 1):g}, w = "
            f"{ds.attrs.get('w', 0.4)}; density of species {large} at t = {t:g}, median over "
            f"z = {heights[0]:.2f} .. {heights[-1]:.2f} of |d ln rho / d ln w_t| between the "
            f"scanned w_t ({', '.join(f'{v:g}' for v in grid)}); plateau: at least two "
            f"successive pairs {rule}: the medians are "
            f"{', '.join(f'{v:.3f}' for v in s)}; found {M.describe_plateaus(found)}. "
            f"At the single point z = 7: {M.describe_plateaus(at7)}; the relative L2 change "
            f"of the profiles over all frames rises from {l2[0]:.3f} to {l2[-1]:.3f} per e-fold "
            "with w_t (no plateau below 2 %: the profiles' own evolution over the frames is "
            "smoothed). The fluctuations the thesis sees below w_t = 30 (dumps every 2 tc) are "
            "weak here, with dumps every 0.5; thesis Fig. 3.6(d) (s = 2, w = 0.4, z = 7, "
            "t = 250)")
    return {f"wt_plateau_{end}": Entry(
        f"w_t plateau of the large species' density at t = {t:g}: "
        f"{'lower' if end == 'lo' else 'upper'} end", ref, value,
        grid_step(grid, value) if math.isfinite(value) else None, "sqrt(d/g)", run.tc, note)
        for end, value, ref in (("lo", lo, WT_PLATEAU[0]), ("hi", hi, WT_PLATEAU[1]))}


def wwt_region(c: Campaign) -> dict[str, Entry]:
    """Fig. 3.7: the region of (w, w_t) where the large species' density at z = 7 is
    invariant, from the joint scan of the unsteady run (validation/wwt_region.py)."""
    from granular_cg.validation.wwt_region import entries

    return entries(c)


def segregation_model(c: Campaign) -> dict[str, Entry]:
    """The segregation model with diffusion and the direction checks that replace
    closure_direction_ok (validation/segregation_model.py)."""
    from granular_cg.validation.segregation_model import segregation_model as run

    return run(c)


def friction_regimes(c: Campaign) -> dict[str, Entry]:
    """Fig. 2.6's demarcation curves with the fitted law and Weinhart et al.'s
    (validation/friction_regimes.py)."""
    from granular_cg.validation.friction_regimes import entries

    return entries(c)


def side_walls(c: Campaign) -> dict[str, Entry]:
    """The side-walled chutes of Sec. 6.3.2 (validation/side_walls.py)."""
    from granular_cg.validation.side_walls import entries

    return entries(c)


def friction_checks(c: Campaign) -> dict[str, Entry]:
    """The friction law on data it was not fitted to (validation/friction_checks.py)."""
    from granular_cg.validation.friction_checks import entries

    return entries(c)


def friction_bases(c: Campaign) -> dict[str, Entry]:
    """The flows on two bases and in two boxes (validation/friction_bases.py)."""
    from granular_cg.validation.friction_bases import entries

    return entries(c)


def friction_sequential(c: Campaign) -> dict[str, Entry]:
    """Each base's law fitted in two steps, h_stop then F (validation/friction_sequential.py)."""
    from granular_cg.validation.friction_sequential import entries

    return entries(c)


def friction_onset(c: Campaign) -> dict[str, Entry]:
    """What the unsteady flows say of delta2 (validation/friction_onset.py)."""
    from granular_cg.validation.friction_onset import entries

    return entries(c)


def friction_protocol(c: Campaign) -> dict[str, Entry]:
    """h_stop by Weinhart et al.'s protocol beside the scans (validation/friction_protocol.py)."""
    from granular_cg.validation.friction_protocol import entries

    return entries(c)


def friction_long(c: Campaign) -> dict[str, Entry]:
    """The steep thin flows run longer, hot-started and 20 x 10 (validation/friction_long.py)."""
    from granular_cg.validation.friction_long import entries

    return entries(c)


def vibrated_beds(c: Campaign) -> dict[str, Entry]:
    """The vibrated beds of Ch. 6, Figs. 6.3-6.6 (validation/vibrated.py)."""
    from granular_cg.validation.vibrated import entries

    return entries(c)


EXPERIMENTS: tuple[Experiment, ...] = (tc_convergence, snapshot_error, balances, segregation,
                                       table_5_1, segregation_map, friction_law, rheology,
                                       w_plateaus, wt_plateau, wwt_region, closure_rate,
                                       segregation_model, friction_regimes, vibrated_beds,
                                       side_walls, friction_checks, friction_bases,
                                       friction_long, friction_sequential,
                                       friction_onset, friction_protocol)


def run_all(c: Campaign) -> dict[str, Entry]:
    out: dict[str, Entry] = {}
    for experiment in EXPERIMENTS:
        out.update(experiment(c))
    return out
