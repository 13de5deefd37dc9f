"""Build of the native FMU ``CatamaranMotionsNative`` (C99 kernel in ``native/``, no Python on the
target).  Build time only (numpy, lxml, fmpy's FMI headers, gcc / mingw-w64 gcc).

    from fmu_tools.native import build_native_fmu
    fmu = build_native_fmu("database.nc", "dist/")

Steps: (1) the database as ``resources/catamaran_database.bin`` (the binary layout of
docs/native_fmu.md, written by :func:`write_database_resource` from the arrays the Python reader
returns), (2) ``variables.h`` generated from the one VARIABLES table of
``fmu_src/catamaran_slave.py`` (:func:`variables_header`), (3) the shared libraries
``binaries/linux64/CatamaranMotionsNative.so`` (gcc) and ``binaries/win64/...dll``
(x86_64-w64-mingw32-gcc, when installed), (4) the modelDescription from the same table
(:func:`model_description`, through
:func:`fmu_tools.model_description.postprocess_model_description`).
"""
from __future__ import annotations

import hashlib
import math
import shutil
import struct
import subprocess
import tempfile
import uuid
import zipfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
NATIVE_DIR = ROOT / "native"
MODEL_IDENTIFIER = "CatamaranMotionsNative"
DATABASE_RESOURCE = "catamaran_database.bin"
#: the kernel (no FMI layer): the one simulator (simulator.c), its two radiation strategies
#: (radiation_frequency.c, radiation_memory.c), the sea (sea_state.c: the components,
#: sea_excitation.c: their exciting forces), the hull and its tables (model.c), the sectional
#: values at one point of the database axes that both strategies gather (section_values.c), the
#: hooks
KERNEL_SOURCES = ("simulator.c", "radiation_frequency.c", "radiation_memory.c", "sea_state.c",
                  "sea_excitation.c", "model.c", "validity.c", "viscous.c", "physical_range.c",
                  "step_rule.c", "wave_table.c", "pytext.c", "pcg64.c", "loads.c",
                  "section_values.c")
#: the model (both FMI versions: the slave's checks and messages, the FMU-state box) and kernel;
#: the generic layer of each version is LAYERS[version]
MODEL_SOURCES = ("catamaran_fmu.c", "fmu_state.c") + KERNEL_SOURCES
MODEL_HEADERS = ("model.h", "simulator.h", "validity.h", "viscous.h", "sea.h", "wave_table.h",
                 "pytext.h", "pytext_printable.h", "pcg64.h", "physical_range.h", "step_rule.h",
                 "fmu_model.h", "fmu_state.h", "loads.h", "section_values.h")
#: per FMI version: the layer's sources and headers (its fmu_types.h: the interface's types)
LAYERS = {"2.0": (("fmi2/fmi2Functions.c",), ("fmi2/fmu_types.h",)),
          "3.0": (("fmi3/fmi3Functions.c",), ("fmi3/fmu_types.h", "fmi3/fmi3Functions.h",
                                              "fmi3/fmi3FunctionTypes.h",
                                              "fmi3/fmi3PlatformTypes.h"))}
SOURCES = LAYERS["2.0"][0] + MODEL_SOURCES
HEADERS = MODEL_HEADERS + LAYERS["2.0"][1]
#: the table of str.isprintable() the C code's repr() uses (native/pytext.c), generated from this
#: Python by python_printable_header(); tests/test_fmu_hardening_native2.py checks it is current
PRINTABLE_HEADER = "pytext_printable.h"
MINGW_CC = "x86_64-w64-mingw32-gcc"
FMI_HEADERS = ("fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h")
SOURCES_BUILD_NOTE = """Rebuild the binary of this FMU from these sources (C99, libc/libm only):

  cc -std=c99 -O2 -shared -fPIC -I. -Ifmi2 fmi2/fmi2Functions.c catamaran_fmu.c fmu_state.c \\
     simulator.c radiation_frequency.c radiation_memory.c sea_state.c sea_excitation.c \\
     model.c validity.c viscous.c physical_range.c step_rule.c wave_table.c pytext.c pcg64.c \\
     loads.c section_values.c -o CatamaranMotionsNative.so -lm

variables.h is generated from the FMU's variable table; docs/native_fmu.md of the
catamaran-motions project describes the kernel and the resource layout.
"""

#: the non-output FMU variables the C code implements (catamaran_fmu.c reads them as VR_<name>;
#: outputs must be in fmu_src.model.OUTPUT_NAMES, the O_* of native/model.h)
NATIVE_VARIABLES = frozenset((
    "wave_amplitude", "wave_frequency", "mode", "ramp_periods", "sinkage", "trim",
    "max_step_fraction", "start_from_linear", "point_x", "x_bow", "forward_speed",
    "heave_force_external", "pitch_moment_external", "froude_krylov_form", "validity",
    "excitation_form", "hull_interaction", "viscous_damping", "viscous_damping_factor",
    "radiation_speed_terms", "sea_state", "significant_wave_height", "peak_period",
    "peak_enhancement", "wave_seed", "wave_components", "wave_table", "radiation_model",
    "memory_speed_terms", "load_x", "loads"))

#: The native FMU is a declared SUBSET of the pythonfmu FMU: these variables of
#: fmu_src/catamaran_slave.py VARIABLES are not (yet) ported to native/, so the native FMU does not
#: have them (absent from its modelDescription; their value references are unknown to it).  Its
#: results equal the pythonfmu FMU's when these parameters are at their start values (tested).
#: Every other variable must be implemented (check_ported): nothing is silently ignored.
NOT_YET_NATIVE = frozenset()      # everything up to issues 9, 10 and 20 (loads.c) is ported

#: What the native memory model (radiation_model = 'memory', native/radiation_memory.c) refuses, in this
#: order, from this one table (generated into variables.h as MEMORY_REFUSES): (variable, the
#: values allowed there, why).  The message is fmi2Error "<name> = '<value>' is not
#: available with radiation_model = 'memory' (allowed there: <values>): <why>", the same
#: text as fmu_src/catamaran_slave.py for what the Python SeaSimulator refuses too
#: (radiation_speed_terms); the rest are options the pythonfmu FMU has and the native kernel
#: does not yet have with the memory model (docs/native_fmu.md).
NOT_PORTED_TO_NATIVE_MEMORY = ("not ported to the native FMU's memory model yet (it needs {what}); "
                               "the pythonfmu FMU CatamaranMotions.fmu has it")
MEMORY_MODEL_ONLY = (
    ("radiation_speed_terms", ("stf",), None),   # None: fmu_src.sea_options' reason
    ("hull_interaction", ("full", "none"), NOT_PORTED_TO_NATIVE_MEMORY.format(
        what="the non-negative least-squares refit of the blended coefficients at each forward "
             "speed (hull_interaction = 'speed_dependent'); the resource carries the fits of "
             "'full' and 'none' only")),
)


def memory_refusal_reason(name, reason):
    """The reason text of a MEMORY_MODEL_ONLY entry (None: the Python model's own reason)."""
    if reason is None:
        from fmu_src.sea_options import GERRITSMA_BEUKELMAN_REASON  # noqa: PLC0415
        return {"radiation_speed_terms": GERRITSMA_BEUKELMAN_REASON}[name]
    return reason


#: String variables without choices (free text) the C code stores (catamaran_fmu.c)
FREE_STRINGS = ("wave_table",)

#: the values of the String variables the C code implements
NATIVE_CHOICES = {"mode": ("linear", "quasi_nonlinear"),
                  "froude_krylov_form": ("complete", "paper"),
                  "validity": ("warn", "error", "ignore"),
                  # in this order: the index is CAT_EXC_* of native/model.h
                  "excitation_form": ("paper", "wave_frequency", "no_speed_terms", "zero_speed",
                                      "relative_motion"),
                  "radiation_speed_terms": ("stf", "gerritsma_beukelman"),   # = CAT_RS_*
                  "hull_interaction": ("full", "none", "speed_dependent"),   # = CAT_HI_*
                  "viscous_damping": ("off", "on"),
                  "sea_state": ("regular", "jonswap", "pierson_moskowitz", "table"),  # CAT_SEA_*
                  "radiation_model": ("frequency", "memory"),
                  # any order: MEMORY_SPEED_FORMS of variables.h follows the table's choices
                  "memory_speed_terms": ("convected", "infinite_frequency", "stf")}


#: the most values a String variable of the native FMU may have (VarInfo.choices)
MAX_CHOICES = 8


class NativePortMissing(RuntimeError):
    """The VARIABLES table has a variable the native kernel does not implement (not ported)."""


def check_ported(variables):
    """Raise :class:`NativePortMissing` naming every variable of ``variables`` that the C code
    does not implement: a new parameter must never be silently ignored by the native FMU."""
    from fmu_src.model import OUTPUT_NAMES  # noqa: PLC0415
    missing = [v.name for v in variables if v.name not in NOT_YET_NATIVE
               and (v.name not in OUTPUT_NAMES if v.causality == "output"
                    else v.name not in NATIVE_VARIABLES)]
    missing += [f"{v.name} = {c!r}" for v in variables if v.name in NATIVE_CHOICES
                for c in (v.choices or ()) if c not in NATIVE_CHOICES[v.name]]
    missing += [f"{v.name} choices {tuple(v.choices)} (native/model.h CAT_EXC_* expects "
                f"{NATIVE_CHOICES[v.name]})" for v in variables
                if v.name in ("excitation_form", "hull_interaction", "radiation_speed_terms",
                              "sea_state")
                and tuple(v.choices) != NATIVE_CHOICES[v.name]]
    if missing:
        raise NativePortMissing(
            f"CatamaranMotionsNative.fmu not built: the FMU variable(s) {', '.join(missing)} of "
            f"fmu_src/catamaran_slave.py VARIABLES are not implemented in native/ (port them: "
            f"docs/native_fmu.md, 'Porting later model changes') or declare them in "
            f"fmu_tools/native.py NOT_YET_NATIVE")


def native_variables(variables):
    """The variables the native FMU has: every one but :data:`NOT_YET_NATIVE`, in the table's
    order, each with its value reference in the full table (= the pythonfmu FMU's)."""
    return [(vr, v) for vr, v in enumerate(variables) if v.name not in NOT_YET_NATIVE]


#: header: magic, byte-order mark, layout version, n_x, n_draught, n_omega, n_wavenumber
DB_MAGIC = b"CATMDB\x00\x01"
DB_LAYOUT_VERSION = 6
DB_ATTRIBUTES = ("n_hulls", "mass", "vcg", "pitch_radius_of_gyration", "rho", "g",
                 "design_draught", "length", "max_froude_number", "deck_height",
                 "wetdeck_height", "separation")
DB_ARRAYS = ("x", "draught", "omega", "wavenumber", "added_mass", "radiation_damping",
             "froude_krylov", "froude_krylov_moment", "diffraction_re", "diffraction_im",
             "added_mass_isolated", "radiation_damping_isolated", "diffraction_isolated_re",
             "diffraction_isolated_im", "waterline_beam", "section_area", "section_centroid_z")
#: layout 4: the memory-radiation fit (fmu_src/memory_radiation.py, computed here at build time)
#: after the arrays: n_levels and n_states (as float64), then these arrays (docs/native_fmu.md);
#: layout 5: one such block per hull_interaction of MEMORY_FITS, in that order
MEMORY_FITS = ("full", "none")     # hull_interaction values with a memory fit in the resource
DB_MEMORY_ARRAYS = ("memory_levels", "memory_poles_re", "memory_poles_im", "memory_a_inf",
                    "memory_rho_re", "memory_rho_im", "memory_m_re", "memory_m_im")
#: layout 6: after the memory fits, the weight curve of the sectional loads (issue 20): a flag
#: (1.0: the database has ``mass_per_length``, 0.0: an older build without it, then zeros),
#: then mass_per_length (n_x)


def mass_per_length_block(db) -> np.ndarray:
    """Layout 6's last block: [flag, mass_per_length (n_x)] (zeros with flag 0 when absent)."""
    m = getattr(db, "mass_per_length", None)
    if m is None:
        return np.zeros(1 + db.x.size)
    return np.concatenate(([1.0], np.asarray(m, float)))


# ------------------------------------------------------------------------------ database
def database_resource_bytes(db) -> bytes:
    """The binary layout of docs/native_fmu.md: 32-byte header, 12 float64 attributes, the
    arrays of fmu_src.database.VARIABLES (float64, C order, little-endian)."""
    arrays = {"diffraction_re": db.diffraction.real, "diffraction_im": db.diffraction.imag,
              "diffraction_isolated_re": db.diffraction_isolated.real,
              "diffraction_isolated_im": db.diffraction_isolated.imag}
    head = DB_MAGIC + struct.pack("<6I", 0x01020304, DB_LAYOUT_VERSION, db.x.size, db.draught.size,
                                  db.omega.size, db.wavenumber.size)
    attrs = [float(db.n_hulls), db.mass, db.vcg, db.pitch_radius_of_gyration, db.rho, db.g,
             db.design_draught, db.length, db.max_froude_number,
             float(db.attrs.get("deck_height", -1.0)), float(db.attrs.get("wetdeck_height", -1.0)),
             float(db.attrs.get("separation", 0.0))]
    parts = [head, np.asarray(attrs, dtype="<f8").tobytes()]
    for name in DB_ARRAYS:
        a = arrays.get(name, None)
        if a is None:
            a = getattr(db, name)
        parts.append(np.ascontiguousarray(a, dtype="<f8").tobytes())
    parts += [np.ascontiguousarray(a, dtype="<f8").tobytes()
              for hi in MEMORY_FITS for a in memory_fit_arrays(db, hi)]
    parts.append(np.ascontiguousarray(mass_per_length_block(db), dtype="<f8").tobytes())
    return b"".join(parts)


def memory_fit_arrays(db, hull_interaction="full"):
    """The memory fit of SeaSimulator for ``hull_interaction`` ("full": the twin sections,
    "none": the isolated demi-hulls) as data for the native kernel: [n_levels, n_states], the
    draught levels (n_lv,), the state poles (n_x, n_s) (re, im), a_inf (n_x, n_lv) and the
    read-out rho, m (n_x, n_lv, n_s) (re, im) of RadiationFit.readout (the last state is the
    integral of V, pole 0)."""
    from fmu_src.model import HullModel  # noqa: PLC0415
    from fmu_src.sea_simulator import radiation_fit  # noqa: PLC0415
    hull = HullModel(db)
    fit = radiation_fit(db, hull, hull_interaction)
    rho, m = fit.readout()
    poles = fit.state_poles
    levels = np.asarray(hull.levels, float)
    return [np.array([levels.size, poles.shape[1]], float), levels, poles.real, poles.imag,
            fit.a_inf, rho.real, rho.imag, m.real, m.imag]


def write_database_resource(db, path) -> Path:
    path = Path(path)
    path.write_bytes(database_resource_bytes(db))
    return path


# ------------------------------------------------------------------------------ variables.h
_TYPES = {"Real": "T_REAL", "Integer": "T_INTEGER", "Boolean": "T_BOOLEAN", "String": "T_STRING"}
_CAUS = {"parameter": "C_PARAMETER", "calculatedParameter": "C_CALCULATED_PARAMETER",
         "input": "C_INPUT", "output": "C_OUTPUT"}
_VARI = {"constant": "V_CONSTANT", "fixed": "V_FIXED", "tunable": "V_TUNABLE",
         "discrete": "V_DISCRETE", "continuous": "V_CONTINUOUS"}


def _c_double(v) -> str:
    v = float(v)
    if math.isinf(v):
        return "HUGE_VAL" if v > 0 else "-HUGE_VAL"
    return repr(v)


def _c_string(s) -> str:
    return '"' + str(s).replace("\\", "\\\\").replace('"', '\\"') + '"'


def variables_header(variables, guid: str) -> str:
    """C header of the variable table (value reference = position in the table)."""
    from fmu_src.model import OUTPUT_NAMES  # noqa: PLC0415
    lines = ["/* generated by fmu_tools/native.py from fmu_src/catamaran_slave.py VARIABLES:",
             " * do not edit */", "#ifndef CATAMARAN_VARIABLES_H", "#define CATAMARAN_VARIABLES_H",
             "#include <math.h>", "", f"#define MAX_CHOICES {MAX_CHOICES}",
             "enum { T_REAL, T_INTEGER, T_BOOLEAN, T_STRING };",
             "enum { C_PARAMETER, C_CALCULATED_PARAMETER, C_INPUT, C_OUTPUT };",
             "enum { V_CONSTANT, V_FIXED, V_TUNABLE, V_DISCRETE, V_CONTINUOUS };",
             "typedef struct {", "    const char *name;", "    int type, causality, variability;",
             "    double start;", "    int has_min; double min; int min_exclusive;",
             "    int has_max; double max; int max_exclusive;", "    const char *unit;",
             "    int n_choices; const char *choices[MAX_CHOICES];",
             "    int output;   /* index in fmu_src.model.OUTPUT_NAMES (= O_* of model.h), -1 */",
             "    int native;   /* 0: in fmu_tools/native.py NOT_YET_NATIVE (not in this FMU) */",
             "} VarInfo;", "",
             f"#define VARIABLES_GUID {_c_string(guid)}", f"#define N_VARS {len(variables)}"]
    for i, v in enumerate(variables):
        lines.append(f"#define VR_{v.name} {i}")
    lines.append("static const VarInfo VARS[N_VARS] = {")
    for v in variables:
        if v.type == "String" and not v.choices:     # a free string: stored by catamaran_fmu.c
            if v.name not in NOT_YET_NATIVE and v.name not in FREE_STRINGS:
                raise NativePortMissing(f"{v.name}: a String variable without choices is not "
                                        f"supported by native/ (declare it in NOT_YET_NATIVE)")
            if v.start:
                raise NativePortMissing(f"{v.name}: the native FMU's free strings start empty")
            start = 0.0
        elif v.type == "String":
            start = v.choices.index(v.start)
        elif v.start is None:
            start = 0.0
        else:
            start = float(v.start)
        choices = tuple(v.choices or ())
        if len(choices) > MAX_CHOICES:
            raise ValueError(f"{v.name}: at most {MAX_CHOICES} choices in the native FMU")
        ch = ", ".join(_c_string(c) for c in choices) or "0"
        lines.append(
            f"    {{{_c_string(v.name)}, {_TYPES[v.type]}, {_CAUS[v.causality]}, "
            f"{_VARI[v.variability]}, {_c_double(start)}, "
            f"{int(v.min is not None)}, {_c_double(v.min or 0.0)}, {int(v.min_exclusive)}, "
            f"{int(v.max is not None)}, {_c_double(v.max or 0.0)}, {int(v.max_exclusive)}, "
            f"{_c_string(v.unit) if v.unit else '0'}, {len(choices)}, {{{ch}}}, "
            f"{OUTPUT_NAMES.index(v.name) if v.name in OUTPUT_NAMES else -1}, "
            f"{int(v.name not in NOT_YET_NATIVE)}}},")
    lines += ["};", "", "/* fmu_tools/native.py MEMORY_MODEL_ONLY: with radiation_model = 'memory' "
              "only these values */",
              "typedef struct { int vr, n_allowed, allowed[4]; const char *allowed_text; "
              "const char *reason; } MemoryRefuses;",
              f"#define N_MEMORY_REFUSES {len(MEMORY_MODEL_ONLY)}",
              "static const MemoryRefuses MEMORY_REFUSES[N_MEMORY_REFUSES] = {"]
    by_name = {v.name: v for v in variables}
    for name, allowed, reason in MEMORY_MODEL_ONLY:
        idx = ", ".join(str(by_name[name].choices.index(a)) for a in allowed)
        lines.append(f"    {{VR_{name}, {len(allowed)}, {{{idx}}}, {_c_string(repr(allowed))}, "
                     f"{_c_string(memory_refusal_reason(name, reason))}}},")
    lines += ["};", ""]
    lines += memory_speed_forms_lines(by_name["memory_speed_terms"])
    lines += ["#endif", ""]
    return "\n".join(lines)


def memory_speed_forms_lines(variable):
    """variables.h: the switches of fmu_src/memory_speed.py MemorySpeedForm per choice of
    ``memory_speed_terms`` (in the variable's order: the index is its stored value)."""
    from fmu_src.memory_speed import memory_speed_form  # noqa: PLC0415
    rows = [f"    {{{_c_double(f.input_speed)}, {int(f.convect_memory)}}},   /* {c} */"
            for c in variable.choices for f in (memory_speed_form(c),)]
    return ["/* fmu_src/memory_speed.py MemorySpeedForm per memory_speed_terms choice: the memory",
            " * input W + input_speed U xi5, the memory momentum convected (convect_memory) */",
            "typedef struct { double input_speed; int convect_memory; } MemorySpeedForm;",
            f"static const MemorySpeedForm MEMORY_SPEED_FORMS[{len(rows)}] = {{", *rows, "};"]


# ------------------------------------------------------------------------------ modelDescription
def model_description(variables, guid: str, cls) -> bytes:
    """modelDescription.xml from the variable table (the same post-processing as the pythonfmu
    FMU: units, ranges, ModelStructure)."""
    from lxml import etree  # noqa: PLC0415
    from fmu_tools import model_description as md  # noqa: PLC0415
    root = etree.Element("fmiModelDescription", fmiVersion="2.0", modelName=MODEL_IDENTIFIER,
                         guid=guid, generationTool="catamaran-motions fmu_tools.native",
                         variableNamingConvention="flat", numberOfEventIndicators="0")
    etree.SubElement(root, "CoSimulation", modelIdentifier=MODEL_IDENTIFIER,
                     needsExecutionTool="false", canBeInstantiatedOnlyOncePerProcess="false",
                     canNotUseMemoryManagementFunctions="true")
    cats = etree.SubElement(root, "LogCategories")
    for name, text in (("logStatusWarning", "Log messages with fmi2Warning status."),
                       ("logStatusDiscard", "Log messages with fmi2Discard status."),
                       ("logStatusError", "Log messages with fmi2Error status."),
                       ("logStatusFatal", "Log messages with fmi2Fatal status."),
                       ("logAll", "Log all messages.")):
        etree.SubElement(cats, "Category", name=name, description=text)
    mv = etree.SubElement(root, "ModelVariables")
    present = native_variables(variables)
    for i, v in present:
        sv = etree.SubElement(mv, "ScalarVariable", name=v.name, valueReference=str(i))
        etree.SubElement(sv, v.type)
    etree.SubElement(root, "ModelStructure")
    xml = etree.tostring(root, xml_declaration=True, encoding="UTF-8")
    attrs = {"description": getattr(cls, "description", None) + " Native C99 build (no Python "
             "needed).", "author": getattr(cls, "author", None),
             "version": getattr(cls, "version", None)}
    return md.postprocess_model_description(
        xml, [v for _, v in present], default_experiment=getattr(cls, "DEFAULT_EXPERIMENT", None),
        model_attributes=attrs)


def python_printable_header() -> str:
    """native/pytext_printable.h: the code points for which this Python's str.isprintable() is
    false, as sorted ranges (repr() escapes them; the pythonfmu FMU's messages use repr)."""
    import sys  # noqa: PLC0415
    import unicodedata  # noqa: PLC0415
    ranges, start = [], None
    for cp in range(0x110000):
        if not chr(cp).isprintable():
            start = cp if start is None else start
        elif start is not None:
            ranges.append((start, cp - 1))
            start = None
    if start is not None:
        ranges.append((start, 0x10FFFF))
    rows = [f"    {{0x{a:X}, 0x{b:X}}}," for a, b in ranges]
    return "\n".join([
        f"/* generated by fmu_tools/native.py python_printable_header() from Python "
        f"{sys.version_info[0]}.{sys.version_info[1]} (Unicode {unicodedata.unidata_version}):",
        " * the ranges [first, last] of code points that str.isprintable() rejects; do not edit */",
        "#ifndef CATAMARAN_PYTEXT_PRINTABLE_H", "#define CATAMARAN_PYTEXT_PRINTABLE_H",
        f"static const uint32_t PY_NONPRINTABLE[{len(ranges)}][2] = {{", *rows, "};", "#endif",
        ""])


# ------------------------------------------------------------------------------ compilation
def compilers() -> dict:
    """{platform: compiler} available on this machine (linux64: gcc, win64: mingw-w64)."""
    found = {}
    if shutil.which("gcc"):
        found["linux64"] = "gcc"
    if shutil.which(MINGW_CC):
        found["win64"] = MINGW_CC
    return found


def compile_library(platform: str, include_dir: Path, output: Path, cc=None,
                    fmi_version="2.0") -> Path:
    """Compile the FMU's shared library for ``platform`` ('linux64' or 'win64') with the
    generic layer of ``fmi_version`` (LAYERS: native/fmi2 or native/fmi3)."""
    from fmu_tools.shim import fmi_headers_dir  # noqa: PLC0415
    cc = cc or compilers().get(platform)
    if cc is None:
        raise RuntimeError(f"no compiler for {platform} (gcc / {MINGW_CC})")
    layer = "fmi2" if fmi_version == "2.0" else "fmi3"
    cmd = [cc, "-std=c99", "-O2", "-Wall", "-Wextra", "-Wno-unused-parameter", "-shared",
           # a missing prototype is an error: an implicit int return silently breaks numbers
           "-Werror=implicit-function-declaration",
           "-I", str(include_dir), "-I", str(NATIVE_DIR), "-I", str(NATIVE_DIR / layer)]
    if layer == "fmi2":
        cmd += ["-I", str(fmi_headers_dir())]
    if platform == "linux64":
        cmd += ["-fPIC", "-fvisibility=hidden", "-D_POSIX_C_SOURCE=200112L"]
    else:
        cmd += ["-static-libgcc"]
    cmd += [str(NATIVE_DIR / s) for s in LAYERS[fmi_version][0] + MODEL_SOURCES]
    cmd += ["-o", str(output), "-lm"]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"compilation for {platform} failed:\n{' '.join(cmd)}\n{res.stderr}")
    return Path(output)


# ------------------------------------------------------------------------------ FMU
def _guid(*blobs) -> str:
    h = hashlib.sha256()
    for b in blobs:
        h.update(b)
    return "{" + str(uuid.UUID(bytes=h.digest()[:16], version=4)) + "}"


def native_guid(blob: bytes, variables) -> str:
    """The GUID of the native FMU of a database resource ``blob`` (database_resource_bytes)
    built from this tree's native/ sources and the database's variable table ``variables``
    (fmu_src.catamaran_slave.hull_variables): equal GUIDs, equal FMUs (the irregular study
    uses it to reuse a built FMU, catamaran_study/runners.py)."""
    sources = b"".join((NATIVE_DIR / s).read_bytes() for s in SOURCES + HEADERS)
    return _guid(blob, sources, variables_header(variables, "").encode())


def build_native_fmu(database, out, platforms=None, log=print) -> Path:
    """Write ``<out>/CatamaranMotionsNative.fmu`` from a database file (.nc) or a loaded
    SectionDatabase.  ``platforms``: default every platform with a compiler here (a missing
    mingw-w64 is reported, not fatal)."""
    from fmu_src.catamaran_slave import CatamaranMotions, hull_variables  # noqa: PLC0415
    from fmu_src.database import SectionDatabase, load_database  # noqa: PLC0415
    db = database if isinstance(database, SectionDatabase) else load_database(database)
    VARIABLES = hull_variables(db)      # this database's table (load_x, the hull's loads)
    check_ported(VARIABLES)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    blob = database_resource_bytes(db)
    guid = native_guid(blob, VARIABLES)
    available = compilers()
    if platforms is None:
        platforms = [p for p in ("linux64", "win64") if p in available]
        if "win64" not in available and log:
            log(f"    win64 binary skipped: {MINGW_CC} not found (Debian: apt-get install "
                f"gcc-mingw-w64-x86-64)")
    fmu = out / f"{MODEL_IDENTIFIER}.fmu"
    with tempfile.TemporaryDirectory(prefix="native_fmu_") as tmp:
        tmp = Path(tmp)
        (tmp / "variables.h").write_text(variables_header(VARIABLES, guid))
        libs = {}
        for p in platforms:
            ext = ".so" if p == "linux64" else ".dll"
            libs[p] = compile_library(p, tmp, tmp / f"{p}{ext}")
        xml = model_description(VARIABLES, guid, CatamaranMotions)
        part = fmu.with_name(fmu.name + ".part")
        with zipfile.ZipFile(part, "w", compression=zipfile.ZIP_DEFLATED) as zf:
            zf.writestr("modelDescription.xml", xml)
            zf.writestr(f"resources/{DATABASE_RESOURCE}", blob)
            for p, lib in libs.items():
                ext = ".so" if p == "linux64" else ".dll"
                zf.write(lib, f"binaries/{p}/{MODEL_IDENTIFIER}{ext}")
            for s in SOURCES + HEADERS:
                zf.write(NATIVE_DIR / s, f"sources/{s}")
            zf.write(tmp / "variables.h", "sources/variables.h")
            from fmu_tools.shim import fmi_headers_dir  # noqa: PLC0415
            for h in FMI_HEADERS:         # the FMI 2.0 headers (2-clause BSD, text inside)
                zf.write(fmi_headers_dir() / h, f"sources/fmi2/{h}")
            zf.writestr("sources/BUILD.txt", SOURCES_BUILD_NOTE)
        part.replace(fmu)
    return fmu
