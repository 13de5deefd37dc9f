"""Helpers to run an FMU in the hosts we test: fmpy slaves, the plain C host and libcosimpy (OSP).

Build/test-time only.  See docs/fmu_hosts.md for the command lines.
"""
from __future__ import annotations

import os
import subprocess
import sysconfig
import zipfile
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Optional, Sequence

HERE = Path(__file__).resolve().parent
C_HOST_SOURCE = HERE / "c_host" / "fmi2_host.c"


# ------------------------------------------------------------------------------ fmpy slaves
def set_values(slave, vr: Mapping[str, int], values: Mapping[str, object]) -> None:
    """Set ``values`` {name: value} on an fmpy FMU2Slave through ``vr`` {name: value reference},
    each with the setter of its Python type (str, bool, int, else Real)."""
    for name, v in values.items():
        if isinstance(v, str):
            slave.setString([vr[name]], [v])
        elif isinstance(v, bool):
            slave.setBoolean([vr[name]], [v])
        elif isinstance(v, int):
            slave.setInteger([vr[name]], [v])
        else:
            slave.setReal([vr[name]], [v])


# ------------------------------------------------------------------------------ C host
def compile_c_host(output: Path, cc: str = "gcc") -> Path:
    """gcc -std=c99 -I <fmpy>/c-code fmi2_host.c -o output -ldl -lm"""
    from fmu_tools.shim import fmi_headers_dir  # noqa: PLC0415
    cmd = [cc, "-std=gnu99", "-O1", "-g", "-Wall", "-I", str(fmi_headers_dir()),
           str(C_HOST_SOURCE), "-o", str(output), "-ldl", "-lm"]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return Path(output)


def extract_fmu(fmu, directory: Path) -> Path:
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    with zipfile.ZipFile(fmu) as zf:
        zf.extractall(directory)
    return directory


def write_variables_file(fmu, path: Path) -> tuple:
    """Variables list for the C host; returns (modelIdentifier, guid)."""
    from fmpy import read_model_description  # noqa: PLC0415
    md = read_model_description(str(fmu))
    with open(path, "w") as f:
        for v in md.modelVariables:
            start = v.start if v.start not in (None, "") else "-"
            f.write(f"{v.valueReference} {v.type[0]} {v.causality} {v.variability} {start} "
                    f"{v.name}\n")
    return md.coSimulation.modelIdentifier, md.guid


def libpython() -> str:
    """The shared library to preload in a non-Python host (LD_PRELOAD)."""
    from fmu_tools.shim import libpython_path  # noqa: PLC0415
    return libpython_path() or str(Path(sysconfig.get_config_var("LIBDIR"))
                                   / sysconfig.get_config_var("LDLIBRARY"))


def non_python_host_env(preload: bool = True, base: Optional[Mapping] = None) -> dict:
    """Environment for a non-Python host running a pythonfmu FMU (the documented recipe)."""
    from fmu_tools.shim import runtime_pythonpath  # noqa: PLC0415
    env = dict(os.environ if base is None else base)
    for key in list(env):
        if key.startswith("PYTEST_") or key == "COV_CORE_SOURCE":
            env.pop(key)
    if preload:
        env["LD_PRELOAD"] = libpython()
        env.setdefault("PYTHONPATH", runtime_pythonpath())
    return env


@dataclass
class HostRun:
    returncode: int
    stdout: str
    stderr: str


def run_c_host(host: Path, fmu_dir: Path, model: str, guid: str, variables: Path,
               stop: float = 1.0, step: float = 0.01, options: Sequence[str] = (),
               env: Optional[Mapping] = None, timeout: float = 120) -> HostRun:
    cmd = [str(host), str(fmu_dir), model, guid, str(variables), repr(stop), repr(step),
           *options]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=timeout)
    return HostRun(p.returncode, p.stdout, p.stderr)


# ------------------------------------------------------------------------------ libcosimpy
def run_libcosim(slaves: Mapping[str, str], connections: Sequence[tuple], observe: Sequence[tuple],
                 step: float, stop: float, initial_values: Mapping[tuple, float] = None) -> dict:
    """Run a coupled system with libcosimpy (Open Simulation Platform, fixed-step master).

    slaves: {instance_name: fmu_path}; connections: [(out_inst, out_var, in_inst, in_var)];
    observe: [(inst, var)]; initial_values: {(inst, var): value}.
    Returns {"time": [...s], (inst, var): [...]} sampled at every step (t = 0 included).
    """
    from libcosimpy.CosimExecution import CosimExecution  # noqa: PLC0415
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level  # noqa: PLC0415
    from libcosimpy.CosimSlave import CosimLocalSlave  # noqa: PLC0415

    log_output_level(CosimLogLevel.ERROR)
    nanos = int(round(step * 1e9))
    execution = CosimExecution.from_step_size(nanos)
    index = {}
    keep = []
    for name, path in slaves.items():
        local = CosimLocalSlave(fmu_path=str(path), instance_name=name)
        keep.append(local)
        index[name] = execution.add_local_slave(local)
        if index[name] < 0:
            raise RuntimeError(f"libcosim could not load {path}")
    refs = {name: {v.name.decode(): v.reference for v in execution.slave_variables(i)}
            for name, i in index.items()}
    for out_inst, out_var, in_inst, in_var in connections:
        rc = execution.connect_real_variables(index[out_inst], refs[out_inst][out_var],
                                              index[in_inst], refs[in_inst][in_var])
        if rc != 0:
            raise RuntimeError(f"connect {out_inst}.{out_var} -> {in_inst}.{in_var} failed")
    for (inst, var), value in (initial_values or {}).items():
        if not execution.real_initial_value(index[inst], refs[inst][var], float(value)):
            raise RuntimeError(f"initial value {inst}.{var} rejected")
    result = simulate_observed(execution, index, refs, observe, step, stop)
    del execution, keep
    return result


def simulate_observed(execution, index: Mapping[str, int], refs: Mapping[str, Mapping],
                      observe: Sequence[tuple], step: float, stop: float) -> dict:
    """Run a libcosim execution to ``stop`` observing the real variables ``observe`` [(inst,
    var)]; index: {inst: slave index}, refs: {inst: {var: reference}}.  Returns
    {"time": [...s], (inst, var): [...]} at every step."""
    from libcosimpy.CosimEnums import CosimVariableType  # noqa: PLC0415
    from libcosimpy.CosimObserver import CosimObserver  # noqa: PLC0415
    observer = CosimObserver.create_time_series()
    execution.add_observer(observer)
    for inst, var in observe:
        observer.start_time_series(index[inst], refs[inst][var], CosimVariableType.REAL)
    n_steps = int(round(stop / step))
    if not execution.simulate_until(n_steps * int(round(step * 1e9))):
        raise RuntimeError(f"libcosim simulation failed: {execution.status()}")
    result = {}
    for inst, var in observe:
        t, _, values = observer.time_series_real_samples(index[inst], refs[inst][var],
                                                         from_step=0, sample_count=n_steps + 1)
        result["time"] = [x * 1e-9 for x in t]
        result[(inst, var)] = list(values)
    return result
