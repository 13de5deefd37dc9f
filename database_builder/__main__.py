"""Command line: python -m database_builder HULL_FILE -o DATABASE_FILE [options]."""
from __future__ import annotations

import argparse
import sys

from .database import (DEFAULT_GAP_DAMPING, GRADED_KNEE, OMEGA_AXES, build_database, default_grid,
                       write_database)
from .hull import HullFileError, load_hull


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m database_builder",
                                description="Build the sectional hydrodynamic database of a hull.")
    p.add_argument("hull_file", help="hull description (TOML, see docs/hull_format.md)")
    p.add_argument("-o", "--output", required=True, help="database file to write (.nc)")
    p.add_argument("--draughts", type=int, default=12, help="number of draught levels (12)")
    p.add_argument("--wave-frequency-range", type=float, nargs=2, default=(1.5, 7.5),
                   metavar=("MIN", "MAX"), help="wave frequencies ω0 to cover [rad/s] (1.5 7.5)")
    p.add_argument("--frequencies", type=int, default=None,
                   help="number of encounter frequencies (40 uniform, 44 graded)")
    p.add_argument("--omega-axis", choices=OMEGA_AXES, default="uniform",
                   help="spacing of the encounter frequencies: uniform, or graded (uniform "
                        f"below {GRADED_KNEE:g} x the top wave frequency, growing like omega "
                        "above: what build.py ships) (uniform)")
    p.add_argument("--wavenumbers", type=int, default=24, help="number of wave numbers (24)")
    p.add_argument("--max-froude", type=float, default=0.7, help="largest Froude number (0.7)")
    p.add_argument("--panels", type=int, default=20,
                   help="panels per side of a demi-hull section, keel to waterline (20)")
    p.add_argument("--gap-damping", type=float, default=None, metavar="EPS",
                   help="damping-lid epsilon on the free surface between the demi-hulls: "
                        "dphi/dz - K(1 + i EPS) phi = 0 there (dimensionless, typically 0-0.2; "
                        "0 = the paper's undamped 2D sections; default: the hull file's "
                        f"gap_damping, else {DEFAULT_GAP_DAMPING:g}, calibrated against "
                        "capytaine 3D, docs/validation/gap_damping.md)")
    p.add_argument("--workers", type=int, default=None, help="processes (default: 2 or cores)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    a = p.parse_args(argv)
    try:
        hull = load_hull(a.hull_file)
        grid = default_grid(hull, n_draughts=a.draughts, wave_frequency_range=a.wave_frequency_range,
                            n_omega=a.frequencies, n_wavenumber=a.wavenumbers,
                            max_froude_number=a.max_froude, n_panels=a.panels,
                            gap_damping=a.gap_damping, omega_axis_kind=a.omega_axis)
    except (HullFileError, ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    db = build_database(hull, grid, workers=a.workers, progress=not a.quiet)
    write_database(db, a.output)
    print(f"wrote {a.output}: {len(db['x'])} stations x {grid.draught.size} draughts x "
          f"{grid.omega.size} frequencies x {grid.wavenumber.size} wave numbers "
          f"(gap_damping {grid.gap_damping:g}) "
          f"in {db['build_seconds']:.1f} s")
    print(f"mass distribution: {db['attrs']['mass_distribution']}; "
          f"{db['attrs']['mass_distribution_station_correction']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
