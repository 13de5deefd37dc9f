"""Where the time of one native memory RK4 step goes (issue 21), per part, with the regular-wave
steps as the baseline in the same run; optionally the same profile of an older kernel (a git
revision of native/) alternating with this one.

    python benchmarks/bench_native_step_profile.py DATABASE.bin [--old REV] [--rounds 3]
                                                   [--runs 9] [--steps 1000]
                                                   [--periods 10 1000]

DATABASE.bin: the FMU's resource (unzip -j dist/CatamaranMotionsNative.fmu
resources/catamaran_database.bin).  The driver is benchmarks/native_step_profile.c, built with
the FMU's flags (-std=c99 -O2); each figure is the median over the rounds of the driver's
medians (thread CPU time, us per communication step of 0.01 s).  The ratios are to the
regular-wave step with frequency radiation (one RK4 step, QNL) of the same build and round;
"calls" is per step, new/old.  --periods: the times (in peak periods Tp) the memory cases are
profiled from, one table each (the run steps there first).
"""
from __future__ import annotations

import argparse
import collections
import statistics
import subprocess
import sys
import tarfile
import io
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fmu_tools import native  # noqa: E402

SPLIT = ("radiation_memory.c", "sea_excitation.c")     # included by the driver


def build(native_dir: Path, out: Path) -> Path:
    src = [str(native_dir / f) for f in native.KERNEL_SOURCES
           if f not in SPLIT and (native_dir / f).exists()]     # an older tree: fewer files
    drv = native_dir.parent / "benchmarks" / "native_step_profile.c"
    subprocess.run(["gcc", "-std=c99", "-D_POSIX_C_SOURCE=199309L", "-O2", "-I",
                    str(native_dir), str(drv), *src, "-o", str(out), "-lm"], check=True)
    return out


def old_tree(rev: str, tmp: Path) -> Path:
    """native/ of revision rev beside this tree's driver (tmp/native, tmp/benchmarks)."""
    data = subprocess.run(["git", "-C", str(ROOT), "archive", rev, "native"],
                          capture_output=True, check=True).stdout
    with tarfile.open(fileobj=io.BytesIO(data)) as t:
        t.extractall(tmp, filter="data")
    (tmp / "benchmarks").mkdir()
    (tmp / "benchmarks" / "native_step_profile.c").write_bytes(
        (ROOT / "benchmarks" / "native_step_profile.c").read_bytes())
    return tmp / "native"


def run(exe: Path, db: str, runs: int, steps: int, periods: float) -> dict:
    out = subprocess.run(["nice", str(exe), db, str(runs), str(steps), repr(periods)],
                         capture_output=True, text=True, check=True).stdout
    res, sizes = {}, {}
    for line in out.splitlines():
        w = line.split()
        if w[1] == "sizes":
            sizes[w[0]] = " ".join(w[2:])
        else:
            res[(w[0], w[1])] = (int(w[2]), float(w[3]))
    return res, sizes


def report(a, exes, periods):
    """One table: every kernel's parts from t = periods Tp, the rounds alternating the order."""
    vals = {k: collections.defaultdict(list) for k in exes}
    calls, sizes = collections.defaultdict(dict), {}
    for r in range(a.rounds):
        order = list(exes) if r % 2 == 0 else list(reversed(exes))
        for k in order:
            res, sz = run(exes[k], a.database, a.runs, a.steps, periods)
            sizes.update({(k, c): v for c, v in sz.items()})
            base = res[("regular_frequency_qnl", "step")][1]
            for key, (c, v) in res.items():
                calls[key][k] = c
                vals[k][key].append(v)
                if key[1] == "step":
                    vals[k][(key[0], "ratio")].append(v / base)
    print(f"from t = {periods:g} Tp")
    for (k, case), sz in sizes.items():
        print(f"{k} {case}: {sz}")
    names = list(exes)
    head = "".join(f" {n + ' us':>10s}" for n in names)
    print(f"{'case':28s} {'part':20s} {'calls':>7s}{head}   ({a.rounds} rounds x {a.runs} "
          f"runs x {a.steps} steps, medians)")
    for key in vals["new"]:
        if key[1] == "ratio":
            continue
        row = "".join(f" {statistics.median(vals[n][key]):10.3f}" if key in vals[n]
                      else f" {'-':>10s}" for n in names)
        cl = "/".join(str(calls[key].get(n, "-")) for n in names)
        print(f"{key[0]:28s} {key[1]:20s} {cl:>7s}{row}")
        if key[1] == "step":
            r = "".join(f" {statistics.median(vals[n][(key[0], 'ratio')]):9.2f}x"
                        if (key[0], "ratio") in vals[n] else f" {'-':>10s}" for n in names)
            print(f"{key[0]:28s} {'step / regular QNL':20s} {'':7s}{r}")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("database")
    p.add_argument("--old", help="git revision of the kernel to compare (e.g. integ)")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--runs", type=int, default=9)
    p.add_argument("--steps", type=int, default=1000)
    p.add_argument("--periods", type=float, nargs="+", default=[10.0])
    a = p.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="bench_step_profile_") as tmp:
        tmp = Path(tmp)
        exes = {"new": build(ROOT / "native", tmp / "new")}
        if a.old:
            (tmp / "old").mkdir()
            exes["old"] = build(old_tree(a.old, tmp / "old"), tmp / "old.exe")
        for periods in a.periods:
            report(a, exes, periods)
    return 0


if __name__ == "__main__":
    sys.exit(main())
