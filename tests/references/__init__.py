"""Independent reference computations for the sectional-hydrodynamics tests.

Nothing in this package imports ``database_builder`` or ``fmu_src``: the references must stay
independent of the solver they are used to check.

Modules
-------
ursell
    Ursell's (1949) multipole solution for a heaving half-immersed circular cylinder
    (semicircle) in deep water: a33, b33, far-field wave amplitude ratio.  The wave-source
    potential is evaluated from its integral representation by adaptive quadrature
    (QUADPACK Cauchy principal value + Fourier-integral routines), *not* with the
    exponential-integral closed form used by the BEM.  The same building blocks give a
    multipole solution for two half-immersed circular cylinders (twin semicircles).
capytaine_twin
    3D panel-method (capytaine) computations of long half-immersed horizontal cylinders
    (one, or two side by side), reduced to 2D per-unit-length values by differencing two
    lengths, which cancels the end effects.
"""
