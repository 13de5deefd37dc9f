"""Sweeps, steady-state extraction and the validation report."""
