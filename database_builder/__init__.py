"""Offline builder of the sectional hydrodynamic database (hull file → 2D BEM → NetCDF)."""
__version__ = "0.1.0"
