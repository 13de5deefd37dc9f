"""Parametric studies of the catamaran motion model: parallel, resumable sweeps
(:mod:`catamaran_study.sweep`), steady-state extraction (:mod:`catamaran_study.steady_state`) and
the Wigley-catamaran validation report (``python -m catamaran_study.report``)."""

__all__ = ["sweep", "steady_state", "report"]
