"""Databases shared by the physics tests: the real Wigley catamaran database built by the
builder (cached by content hash in pytest's cache) and synthetic databases of analytic sections."""
import os

if os.environ.get("PYTEST_XDIST_WORKER"):
    # one BLAS / OpenMP thread per pytest-xdist worker (set before numpy loads): the workers
    # already fill the cores, and threads of two workers on the same cores only wait for each
    # other (capytaine's OpenMP loops, OpenBLAS)
    for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(_var, "1")

import pytest  # noqa: E402

import shared_builds  # noqa: E402
from fmu_src.database import load_database  # noqa: E402
from synthetic_database import wigley_database_path, write_synthetic_database  # noqa: E402

#: the test files whose tests pytest-xdist may give to either worker: their module fixtures are
#: cheap or built once per session (shared_builds) and each test makes what it reads.  The tests
#: of every other file run on one worker, in order, with their module fixtures built once.
SPLIT_FILES = {"test_native_fmu.py", "test_native_fmu3.py", "test_references.py"}


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    for item in items:
        if item.path.name not in SPLIT_FILES and item.get_closest_marker("xdist_group") is None:
            item.add_marker(pytest.mark.xdist_group(item.path.stem))


@pytest.fixture(scope="session", autouse=True)
def shared_build_directory(tmp_path_factory):
    """The session's directory of what is built once and shared by the test files and the
    pytest-xdist workers (tests/shared_builds.py: the small database, the FMUs)."""
    return shared_builds.configure(tmp_path_factory)


@pytest.fixture(scope="session")
def wigley_db(request):
    path = wigley_database_path(request.config.cache.mkdir("wigley_catamaran_database"))
    if path is None:
        pytest.skip("database_builder not available: no Wigley database")
    return load_database(path)


@pytest.fixture(scope="session")
def wigley_db_undamped(request):
    """The Wigley catamaran database of the paper's undamped 2D sections (gap_damping = 0: no
    damping lid on the gap) on the grid of wigley_db."""
    from synthetic_database import WIGLEY_GRID
    path = wigley_database_path(request.config.cache.mkdir("wigley_catamaran_database"),
                                grid_kwargs={**WIGLEY_GRID, "gap_damping": 0.0})
    if path is None:
        pytest.skip("database_builder not available: no Wigley database")
    return load_database(path)


@pytest.fixture(scope="session")
def paper_db(wigley_db_undamped):
    """The database the paper's trends are checked on: its undamped sections."""
    return wigley_db_undamped


@pytest.fixture(scope="session")
def shipped_db():
    """The database ``python build.py`` ships (its default grid, the tails of the whole sea
    included), built once and cached in .cache/databases/ as build.py does."""
    from build_script import load_build_script
    build = load_build_script()
    try:
        with shared_builds.file_lock(build.CACHE_DIR / ".tests_shipped_db.lock"):  # one builder
            path = build.build_or_reuse_database(build.DEFAULT_HULL,
                                                 build.grid_options(build.parse_args([])))
    except ImportError:                       # pragma: no cover - builder missing
        pytest.skip("database_builder not available")
    return load_database(path)


@pytest.fixture(scope="session")
def wigley_mono_db(request):
    """The Wigley monohull (examples/wigley_monohull.toml) on the same grid as wigley_db."""
    from pathlib import Path
    hull_file = Path(__file__).resolve().parents[1] / "examples" / "wigley_monohull.toml"
    path = wigley_database_path(request.config.cache.mkdir("wigley_monohull_database"),
                                hull_file=hull_file)
    if path is None:
        pytest.skip("database_builder not available: no Wigley monohull database")
    return load_database(path)


@pytest.fixture(scope="session")
def syn_db(tmp_path_factory):
    return load_database(write_synthetic_database(tmp_path_factory.mktemp("db") / "syn.nc"))


@pytest.fixture(scope="session")
def transom_db(tmp_path_factory):
    return load_database(write_synthetic_database(
        tmp_path_factory.mktemp("db") / "transom.nc", transom=True))


@pytest.fixture(scope="session")
def small_wigley_fmu(tmp_path_factory):
    """(database path, pythonfmu FMU): a small Wigley catamaran database (11 stations, 6
    draughts, 12 frequencies) and the FMU build.py's own function packages from it."""
    from build_script import load_build_script
    from synthetic_database import write_small_wigley_database
    work = tmp_path_factory.mktemp("small_wigley_fmu")
    path = write_small_wigley_database(work / "small.nc")
    return path, shared_builds.fmu(load_build_script().build_catamaran_fmu, work / "dist", path)
