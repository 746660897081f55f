"""Closure laws fitted to coarse-grained fields (``granflow fit-closure``).

- :mod:`~granular_cg.closures.fields`: open and check a fields NetCDF, steady profiles;
- :mod:`~granular_cg.closures.profiles`: depth-averaged h, u, F, K, alpha, basal friction,
  Bagnold exponent of a steady profile;
- :mod:`~granular_cg.closures.friction_fit`: the friction law of Eq. 2.5-2.7 from many runs;
- :mod:`~granular_cg.closures.segregation_fit`: stress fractions and B^nu (Eq. 5.13-5.16),
  centres of mass and D_com (Sec. 4.3.2);
- :mod:`~granular_cg.closures.segregation_report`: the segregation JSON;
- :mod:`~granular_cg.closures.segregation_map`: D_com over (s, r) and the exponent a;
- :mod:`~granular_cg.closures.plots`: figures.
"""
