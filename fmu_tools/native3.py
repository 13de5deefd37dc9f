"""Build of the FMI 3.0 co-simulation variant of the native FMU, ``CatamaranMotionsNative3.fmu``:
the same model and kernel as ``CatamaranMotionsNative.fmu`` (native/catamaran_fmu.c, model.c,
...) behind the generic FMI 3.0 layer native/fmi3/fmi3Functions.c (docs/native_fmu.md, "The FMI
3.0 FMU").  Build time only.

    from fmu_tools.native3 import build_native_fmu3
    fmu = build_native_fmu3("database.nc", "dist/")

The modelDescription is the FMI 2.0 native FMU's (fmu_tools.native.model_description: the one
VARIABLES table, its units, ranges, start values, ModelStructure) written in FMI 3.0's schema by
:func:`fmi3_model_description`: Real -> Float64, Integer -> Int32, Boolean, String (the choice
variables stay Strings: the same names and values as the FMI 2.0 FMUs, the hosts' parameter
sets and the SSP packages give strings); the value references are the FMI 2.0 FMU's.  FMI 3.0
adds the independent variable ``time``, the array outputs of :data:`ARRAYS` and the
wave-component table as the fixed array parameters of :data:`TABLE_ARRAYS`, sized by the
structural parameter :data:`TABLE_COUNT` (set in Configuration Mode; docs/native_fmu.md).
"""
from __future__ import annotations

import tempfile
import zipfile
from pathlib import Path

from fmu_tools import native

MODEL_IDENTIFIER = "CatamaranMotionsNative3"
FMI_VERSION = "3.0"
#: FMI 3.0 platform tuples (section 2.5.1.1) of fmu_tools.native's platforms
PLATFORM_TUPLES = {"linux64": "x86_64-linux", "win64": "x86_64-windows"}
EXTENSIONS = {"linux64": ".so", "win64": ".dll"}
SOURCES_BUILD_NOTE = """Rebuild the binary of this FMU from these sources (C99, libc/libm only):

  cc -std=c99 -O2 -shared -fPIC -I. -Ifmi3 fmi3/fmi3Functions.c catamaran_fmu.c fmu_state.c \\
     simulator.c radiation_frequency.c radiation_memory.c sea_state.c sea_excitation.c \\
     model.c validity.c viscous.c physical_range.c step_rule.c wave_table.c pytext.c pcg64.c \\
     loads.c section_values.c -o CatamaranMotionsNative3.so -lm

fmi3/fmi3*.h are the FMI 3.0 headers (Modelica Association Project "FMI", 2-clause BSD licence,
text inside), vendored from github.com/modelica/Reference-FMUs include/.  variables.h is
generated from the FMU's variable table; docs/native_fmu.md of the catamaran-motions project
describes the kernel, the resource layout and what of FMI 3.0 the FMU uses.
"""
#: Category descriptions of the FMI 3.0 FMU (the names are the FMI 2.0 FMU's: fmi3Functions.c)
LOG_CATEGORIES = (("logStatusWarning", "Log messages with fmi3Warning status."),
                  ("logStatusDiscard", "Log messages with fmi3Discard status."),
                  ("logStatusError", "Log messages with fmi3Error status."),
                  ("logStatusFatal", "Log messages with fmi3Fatal status."),
                  ("logAll", "Log all messages."))
#: FMI 3.0's independent variable (the FMI 2.0 FMU has none): the FMU time, read-only, by
#: fmi3GetFloat64 (TIME_VR of the generated fmi3_arrays.h)
TIME_VALUE_REFERENCE = 999999
#: FMI 3.0 array variables (each element one scalar output of the FMI 2.0 FMU, read in one
#: fmi3GetFloat64 call; native/fmi3/fmi3Functions.c expands them from the generated
#: fmi3_arrays.h): (name, value reference, unit, element variables, description)
FORCE_PARTS = ("froude_krylov", "diffraction", "radiation", "hydrostatic", "viscous")
ARRAYS = (
    ("heave_force_parts", 1000000, "N", tuple(f"heave_force_{p}" for p in FORCE_PARTS),
     "The hydrodynamic heave force on the hull by part, positive up: [Froude-Krylov, "
     "diffraction, radiation, hydrostatic, viscous] (the outputs heave_force_<part>)"),
    ("pitch_moment_parts", 1000001, "N.m", tuple(f"pitch_moment_{p}" for p in FORCE_PARTS),
     "The hydrodynamic pitch moment about the centre of gravity by part, positive bow down: "
     "[Froude-Krylov, diffraction, radiation, hydrostatic, viscous] (the outputs "
     "pitch_moment_<part>)"),
)
#: the most elements of an array variable (fmi3_arrays.h)
MAX_ARRAY_ELEMENTS = 8
#: sea_state = 'table' as arrays (used when wave_table = ""): the structural parameter of their
#: size (FMI 3.0 causality structuralParameter, a <Dimension valueReference=...>): name, value
#: reference, start, max (fmu_model.h CAT_MAX_TABLE_COMPONENTS), description
TABLE_COUNT = ("wave_component_count", 1000100, 1, 5000,
               "Number of wave components of the arrays wave_component_frequency, _amplitude, "
               "_phase (sea_state = 'table' with wave_table = \"\"; structural parameter: set in "
               "Configuration Mode)")
#: the three fixed array parameters: name, value reference, unit, the variable whose start value
#: the start elements take (the regular wave's; None: 0), description
TABLE_ARRAYS = (
    ("wave_component_frequency", 1000101, "rad/s", "wave_frequency",
     "Absolute circular frequencies of the wave components (sea_state = 'table' with "
     "wave_table = \"\"; each inside the database range at forward_speed)"),
    ("wave_component_amplitude", 1000102, "m", "wave_amplitude",
     "Amplitudes of the wave components (>= 0; sea_state = 'table' with wave_table = \"\")"),
    ("wave_component_phase", 1000103, "rad", None,
     "Phases of the wave components (sea_state = 'table' with wave_table = \"\")"),
)
_TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean", "String": "String"}


def fmi3_model_description(fmi2_xml: bytes, guid: str) -> bytes:
    """The FMI 2.0 modelDescription ``fmi2_xml`` of the native FMU in FMI 3.0's schema."""
    from lxml import etree  # noqa: PLC0415
    src = etree.fromstring(fmi2_xml)
    root = etree.Element("fmiModelDescription")
    root.set("fmiVersion", FMI_VERSION)
    for key in ("modelName", "description", "author", "version", "generationTool",
                "variableNamingConvention"):
        if src.get(key) is not None:
            root.set(key, src.get(key))
    root.set("modelName", MODEL_IDENTIFIER)
    root.set("instantiationToken", guid)
    root.set("generationTool", "catamaran-motions fmu_tools.native3")
    cs2 = src.find("CoSimulation")
    etree.SubElement(
        root, "CoSimulation", modelIdentifier=MODEL_IDENTIFIER, needsExecutionTool="false",
        canBeInstantiatedOnlyOncePerProcess="false", canGetAndSetFMUState="true",
        canSerializeFMUState="true", providesDirectionalDerivatives="false",
        providesAdjointDerivatives="false", providesPerElementDependencies="false",
        canHandleVariableCommunicationStepSize=cs2.get("canHandleVariableCommunicationStep"
                                                       "Size", "true"),
        maxOutputDerivativeOrder="0", providesIntermediateUpdate="false",
        mightReturnEarlyFromDoStep="false", canReturnEarlyAfterIntermediateUpdate="false",
        hasEventMode="false", providesEvaluateDiscreteStates="false")
    units = src.find("UnitDefinitions")
    if units is not None:
        root.append(units)                         # the same schema in FMI 3.0
    cats = etree.SubElement(root, "LogCategories")
    for name, text in LOG_CATEGORIES:
        etree.SubElement(cats, "Category", name=name, description=text)
    exp = src.find("DefaultExperiment")
    if exp is not None:
        root.append(exp)
    mv = etree.SubElement(root, "ModelVariables")
    etree.SubElement(mv, "Float64", name="time", valueReference=str(TIME_VALUE_REFERENCE),
                     causality="independent", variability="continuous", unit="s",
                     description="Simulation time (the FMU time after the last step)")
    index_vr = {}
    for i, sv in enumerate(src.find("ModelVariables").findall("ScalarVariable"), start=1):
        typed = sv[0]
        index_vr[str(i)] = sv.get("valueReference")
        var = etree.SubElement(mv, _TYPES[typed.tag])
        for key in ("name", "valueReference", "description", "causality", "variability",
                    "initial"):
            if sv.get(key) is not None:
                var.set(key, sv.get(key))
        start = typed.get("start")
        for key, value in typed.attrib.items():
            if key != "start":
                var.set(key, value)           # unit, displayUnit, min, max, nominal, declaredType
        if start is not None:
            if typed.tag == "String":
                etree.SubElement(var, "Start", value=start)
            else:
                var.set("start", start)
    by_name = {v.get("name"): v for v in mv}
    name, vr, start, hi, text = TABLE_COUNT
    by_name["wave_table"].addnext(etree.Element(
        "UInt64", name=name, valueReference=str(vr), description=text,
        causality="structuralParameter", variability="fixed", start=str(start), min="1",
        max=str(hi)))
    anchor = by_name["wave_table"].getnext()
    for name, vr, unit, of, text in TABLE_ARRAYS:
        value = by_name[of].get("start") if of else "0.0"
        el = etree.Element("Float64", name=name, valueReference=str(vr), description=text,
                           causality="parameter", variability="fixed", unit=unit,
                           start=" ".join([value] * start))
        etree.SubElement(el, "Dimension", valueReference=str(TABLE_COUNT[1]))
        anchor.addnext(el)
        anchor = el
    for name, vr, unit, elements, text in ARRAYS:
        first = by_name[elements[0]]
        el = etree.SubElement(mv, "Float64", name=name, valueReference=str(vr),
                              description=text, causality="output",
                              variability=first.get("variability"), unit=unit)
        etree.SubElement(el, "Dimension", start=str(len(elements)))
    ms = etree.SubElement(root, "ModelStructure")
    ms2 = src.find("ModelStructure")
    for group, tag in (("Outputs", "Output"), ("InitialUnknowns", "InitialUnknown")):
        for u in ms2.findall(f"{group}/Unknown"):
            el = etree.SubElement(ms, tag, valueReference=index_vr[u.get("index")])
            deps = u.get("dependencies")
            if deps is not None and deps.strip():
                el.set("dependencies", " ".join(index_vr[d] for d in deps.split()))
            elif deps is not None:
                el.set("dependencies", "")
    outputs = ms.findall("Output")
    initial = ms.findall("InitialUnknown")
    for name, vr, *_ in ARRAYS:        # after the scalar outputs, in the order of ModelVariables
        outputs[-1].addnext(etree.Element("Output", valueReference=str(vr), dependencies=""))
        outputs = ms.findall("Output")
        if initial:
            initial[-1].addnext(etree.Element("InitialUnknown", valueReference=str(vr)))
            initial = ms.findall("InitialUnknown")
    etree.indent(root, space="  ")
    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def arrays_header(variables) -> str:
    """fmi3_arrays.h: the array variables of :data:`ARRAYS` as value references of their
    elements (the FMI 2.0 FMU's scalars) and the independent variable's value reference."""
    vr = {v.name: i for i, v in enumerate(variables)}
    start = {v.name: v.start for v in variables}
    rows = []
    for name, ref, _, elements, _ in ARRAYS:
        if len(elements) > MAX_ARRAY_ELEMENTS:
            raise ValueError(f"{name}: at most {MAX_ARRAY_ELEMENTS} elements")
        refs = ", ".join(f"{vr[e]}u" for e in elements)
        rows.append(f"    {{{ref}u, {len(elements)}, {{{refs}}}, \"{name}\"}},")
    return "\n".join([
        "/* generated by fmu_tools/native3.py from ARRAYS: do not edit */",
        "#ifndef FMI3_ARRAYS_H", "#define FMI3_ARRAYS_H",
        f"#define TIME_VR {TIME_VALUE_REFERENCE}u   /* the independent variable 'time' */",
        f"#define MAX_ARRAY_ELEMENTS {MAX_ARRAY_ELEMENTS}",
        "typedef struct { unsigned vr; int n; unsigned element[MAX_ARRAY_ELEMENTS]; "
        "const char *name; } ArrayVariable;",
        f"#define N_ARRAYS {len(ARRAYS)}",
        "static const ArrayVariable ARRAYS[N_ARRAYS] = {", *rows, "};",
        f"#define TABLE_COUNT_VR {TABLE_COUNT[1]}u   /* {TABLE_COUNT[0]} */",
        f"#define TABLE_COUNT_START {TABLE_COUNT[2]}",
        "static const unsigned TABLE_VR[3] = {"
        + ", ".join(f"{t[1]}u" for t in TABLE_ARRAYS) + "};",
        "static const char *const TABLE_NAMES[3] = {"
        + ", ".join(f'"{t[0]}"' for t in TABLE_ARRAYS) + "};",
        *(f"static const double TABLE_START_{i}[{TABLE_COUNT[2]}] = {{"
          + ", ".join([repr(float(start[t[3]]) if t[3] else 0.0)] * TABLE_COUNT[2]) + "};"
          for i, t in enumerate(TABLE_ARRAYS)),
        "static const double *const TABLE_START[3] = {TABLE_START_0, TABLE_START_1, "
        "TABLE_START_2};", "#endif", ""])


def build_native_fmu3(database, out, platforms=None, log=print) -> Path:
    """Write ``<out>/CatamaranMotionsNative3.fmu`` (FMI 3.0 co-simulation) from a database file
    (.nc): the resource, variables.h and kernel of the FMI 2.0 native FMU, the FMI 3.0 layer.
    ``platforms``: default every platform with a compiler here."""
    from fmu_src.catamaran_slave import CatamaranMotions, hull_variables  # noqa: PLC0415
    from fmu_src.database import load_database  # noqa: PLC0415
    db = load_database(database)
    VARIABLES = hull_variables(db)      # this database's table (load_x, the hull's loads)
    native.check_ported(VARIABLES)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    blob = native.database_resource_bytes(db)
    layer_sources, layer_headers = native.LAYERS[FMI_VERSION]
    files = layer_sources + native.MODEL_SOURCES + native.MODEL_HEADERS + layer_headers
    sources = b"".join((native.NATIVE_DIR / s).read_bytes() for s in files)
    guid = native._guid(FMI_VERSION.encode(), blob, sources,
                        native.variables_header(VARIABLES, "").encode(),
                        arrays_header(VARIABLES).encode())
    available = native.compilers()
    if platforms is None:
        platforms = [p for p in ("linux64", "win64") if p in available]
        if "win64" not in available and log:
            log(f"    win64 binary of {MODEL_IDENTIFIER} skipped: {native.MINGW_CC} not found")
    fmu = out / f"{MODEL_IDENTIFIER}.fmu"
    with tempfile.TemporaryDirectory(prefix="native_fmu3_") as tmp:
        tmp = Path(tmp)
        (tmp / "variables.h").write_text(native.variables_header(VARIABLES, guid))
        (tmp / "fmi3_arrays.h").write_text(arrays_header(VARIABLES))
        libs = {p: native.compile_library(p, tmp, tmp / f"{p}{EXTENSIONS[p]}",
                                          fmi_version=FMI_VERSION) for p in platforms}
        xml = fmi3_model_description(native.model_description(VARIABLES, guid,
                                                               CatamaranMotions), guid)
        part = fmu.with_name(fmu.name + ".part")
        with zipfile.ZipFile(part, "w", compression=zipfile.ZIP_DEFLATED) as zf:
            zf.writestr("modelDescription.xml", xml)
            zf.writestr(f"resources/{native.DATABASE_RESOURCE}", blob)
            for p, lib in libs.items():
                zf.write(lib, f"binaries/{PLATFORM_TUPLES[p]}/{MODEL_IDENTIFIER}{EXTENSIONS[p]}")
            for s in files:
                zf.write(native.NATIVE_DIR / s, f"sources/{s}")
            zf.write(tmp / "variables.h", "sources/variables.h")
            zf.write(tmp / "fmi3_arrays.h", "sources/fmi3_arrays.h")
            zf.writestr("sources/BUILD.txt", SOURCES_BUILD_NOTE)
        part.replace(fmu)
    return fmu


def validate_fmu3(fmu_path) -> list:
    """fmpy.validation.validate_fmu messages + the FMI 3.0 XML-schema messages (fmpy's
    schema/fmi3/fmi3ModelDescription.xsd); empty: valid."""
    import fmpy  # noqa: PLC0415
    from fmpy.validation import validate_fmu as fmpy_validate  # noqa: PLC0415
    from lxml import etree  # noqa: PLC0415
    problems = list(fmpy_validate(str(fmu_path)))
    xsd = Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3ModelDescription.xsd"
    schema = etree.XMLSchema(etree.parse(str(xsd)))
    with zipfile.ZipFile(fmu_path) as zf:
        doc = etree.fromstring(zf.read("modelDescription.xml"))
    if not schema.validate(doc):
        problems += [f"line {e.line}: {e.message}" for e in schema.error_log]
    return problems
