"""Continuum solvers (thesis Ch. 2, 4, 5), one job per module.

Segregation (``granflow solve segregation``):

- :mod:`~granular_cg.continuum.segregation_flux`: closures G(phi) (Eq. 4.9, 4.21, 5.12),
  velocity profiles u(z) and psi(z) (Eq. 4.13, 4.19), the exact Godunov flux;
- :mod:`~granular_cg.continuum.segregation_analytic`: characteristics, the three shocks and the
  triple point for homogeneous inflow (Eq. 4.12-4.19);
- :mod:`~granular_cg.continuum.segregation_numerics`: steady march in psi and the unsteady
  (x, z, t) finite-volume solver;
- :mod:`~granular_cg.continuum.segregation_species`: n species with the pressure scaling of
  Eq. 4.3 (``--species``);
- :mod:`~granular_cg.continuum.segregation_solve`: parameters -> Dataset.

Shallow-layer flow through a contraction (``granflow solve shallow``, ``solve regimes``):

- :mod:`~granular_cg.continuum.friction`: the friction law mu(h, F) and its JSON (Eq. 2.5-2.7);
- :mod:`~granular_cg.continuum.channel`: W(x) with the regularised exit (App. A.1.5);
- :mod:`~granular_cg.continuum.shallow_steady`: the Froude ODE (Eq. 2.11) by RK4, inviscid
  closed forms (Eq. 2.13, 2.14), the critical nozzle, steady shocks (Eq. 2.17-2.19, 2.28);
- :mod:`~granular_cg.continuum.shallow_bore`: the moving bore of region (iii) (Eq. 2.20, 2.27),
  inviscid and frictional;
- :mod:`~granular_cg.continuum.shallow_unsteady`: Eq. 2.2 by well-balanced HLL finite volumes;
- :mod:`~granular_cg.continuum.regimes`: the demarcation curves of Fig. 2.6;
- :mod:`~granular_cg.continuum.shallow_solve`: parameters -> Dataset.

Shared: :mod:`~granular_cg.continuum.fv` (limiters, MUSCL), :mod:`~granular_cg.continuum.output`
(attributes, atomic NetCDF), :mod:`~granular_cg.continuum.plots` (PNG figures).
"""
