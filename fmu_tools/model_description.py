"""Post-processor for pythonfmu's modelDescription.xml (build time only; needs lxml and fmpy).

pythonfmu 0.7.0 writes no units (its ``ScalarVariable`` has no unit attribute and there is no
``UnitDefinitions`` support), no ``InitialUnknowns`` (so fmpy reports "ModelStructure/
InitialUnknowns does not contain the expected set of variables"), no output dependencies, and
``canGetAndSetFMUstate`` / ``canSerializeFMUstate`` false unless asked.  This module rewrites the
modelDescription from the slave's variable table (:class:`fmu_src.fmi_slave.FmuVariable`),
so that the metadata is written once, in the slave:

* ``UnitDefinitions`` with the SI base-unit exponents of every unit used (parsed from the unit
  string, e.g. ``"N.s/m"`` -> kg=1, s=-1), ``unit``/``displayUnit``/``min``/``max``/``nominal``
  on every Real;
* causality / variability / initial / description from the table (checked against what pythonfmu
  registered: same names, same order);
* ``ModelStructure``: ``Outputs`` (all outputs, ascending index, ``dependencies`` when declared)
  and ``InitialUnknowns`` per FMI 2.0.4 section 2.2.8: outputs with initial approx/calculated,
  all calculatedParameters (and, for Model Exchange only, states/derivatives: none here);
* ``DefaultExperiment``; the CoSimulation capability flags.

``validate_fmu(path)`` runs fmpy's validation and the FMI 2.0 XML schema shipped with fmpy.
"""
from __future__ import annotations

import math
import os
import re
import shutil
import tempfile
import zipfile
from pathlib import Path
from typing import Iterable, Mapping, Optional, Sequence

from lxml import etree

# SI base units of FMI 2.0 (plus rad); a unit symbol -> (exponents, factor)
_BASE = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")
UNIT_SYMBOLS: dict = {
    "kg": ({"kg": 1}, 1.0), "g": ({"kg": 1}, 1e-3), "t": ({"kg": 1}, 1e3),
    "m": ({"m": 1}, 1.0), "mm": ({"m": 1}, 1e-3), "cm": ({"m": 1}, 1e-2), "km": ({"m": 1}, 1e3),
    "s": ({"s": 1}, 1.0), "min": ({"s": 1}, 60.0), "h": ({"s": 1}, 3600.0),
    "A": ({"A": 1}, 1.0), "K": ({"K": 1}, 1.0), "mol": ({"mol": 1}, 1.0), "cd": ({"cd": 1}, 1.0),
    "rad": ({"rad": 1}, 1.0), "deg": ({"rad": 1}, math.pi / 180.0),
    "N": ({"kg": 1, "m": 1, "s": -2}, 1.0), "kN": ({"kg": 1, "m": 1, "s": -2}, 1e3),
    "Pa": ({"kg": 1, "m": -1, "s": -2}, 1.0), "J": ({"kg": 1, "m": 2, "s": -2}, 1.0),
    "W": ({"kg": 1, "m": 2, "s": -3}, 1.0), "Hz": ({"s": -1}, 1.0),
    "kn": ({"m": 1, "s": -1}, 1852.0 / 3600.0), "1": ({}, 1.0),
}
#: default display units per unit (name -> [(display name, factor, offset)])
DISPLAY_UNITS: dict = {
    "rad": [("deg", 180.0 / math.pi, 0.0)],
    "rad/s": [("deg/s", 180.0 / math.pi, 0.0)],
    "rad/s2": [("deg/s2", 180.0 / math.pi, 0.0)],
    "m/s": [("kn", 3600.0 / 1852.0, 0.0)],
}

_TOKEN = re.compile(r"^([A-Za-z]+|1)(-?\d+)?$")


def parse_unit(unit: str) -> tuple:
    """``"N.s/m"`` -> ({"kg": 1, "s": -1}, 1.0).  Grammar: factors separated by '.', at most one
    '/', each factor a symbol of UNIT_SYMBOLS with an optional integer exponent (``m2``, ``s-1``).
    """
    if unit.count("/") > 1:
        raise ValueError(f"unit {unit!r}: at most one '/'")
    num, _, den = unit.partition("/")
    exps = {b: 0 for b in _BASE}
    factor = 1.0
    for part, sign in ((num, 1), (den, -1)):
        if not part:
            continue
        for tok in part.split("."):
            m = _TOKEN.match(tok)
            if not m or m.group(1) not in UNIT_SYMBOLS:
                raise ValueError(f"unit {unit!r}: unknown symbol {tok!r}")
            power = int(m.group(2) or 1) * sign
            base, f = UNIT_SYMBOLS[m.group(1)]
            for k, e in base.items():
                exps[k] += e * power
            factor *= f ** power
    return {k: e for k, e in exps.items() if e}, factor


def _fmt(x) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, int):
        return str(x)
    return repr(float(x))


def _unit_element(name: str, display_units=None) -> etree._Element:
    exps, factor = parse_unit(name)
    unit = etree.Element("Unit", name=name)
    base = etree.SubElement(unit, "BaseUnit")
    for k in _BASE:
        if exps.get(k):
            base.set(k, str(exps[k]))
    if factor != 1.0:
        base.set("factor", _fmt(factor))
    for dname, dfactor, doffset in (display_units or []):
        du = etree.SubElement(unit, "DisplayUnit", name=dname)
        du.set("factor", _fmt(dfactor))
        if doffset:
            du.set("offset", _fmt(doffset))
    return unit


def _default_initial(causality: str, variability: str) -> Optional[str]:
    """FMI 2.0 table of the default of 'initial' (section 2.2.7)."""
    if causality in ("parameter", "structuralParameter"):
        return "exact"
    if causality == "calculatedParameter":
        return "calculated"
    if causality == "input" or causality == "independent":
        return None
    if variability == "constant":
        return "exact"
    return "calculated"  # output / local, non-constant


def postprocess_model_description(xml: bytes, variables: Sequence, *,
                                  default_experiment: Optional[Mapping] = None,
                                  cosim_options: Optional[Mapping] = None,
                                  model_attributes: Optional[Mapping] = None,
                                  display_units: Optional[Mapping] = None) -> bytes:
    """Return the rewritten modelDescription.xml (bytes) for the variable table ``variables``."""
    parser = etree.XMLParser(remove_blank_text=True)
    root = etree.fromstring(xml, parser)
    display_units = dict(DISPLAY_UNITS if display_units is None else display_units)

    for key, value in (model_attributes or {}).items():
        if value is not None:
            root.set(key, str(value))

    cs = root.find("CoSimulation")
    options = {"canHandleVariableCommunicationStepSize": True, "canGetAndSetFMUstate": True,
               "canSerializeFMUstate": True, "canInterpolateInputs": False,
               "canBeInstantiatedOnlyOncePerProcess": False}
    options.update(cosim_options or {})
    for key, value in options.items():
        cs.set(key, _fmt(bool(value)) if isinstance(value, bool) else str(value))

    # ---------------------------------------------------------------- ModelVariables
    mv = root.find("ModelVariables")
    svs = mv.findall("ScalarVariable")
    table = {v.name: v for v in variables}
    xml_names = [sv.get("name") for sv in svs]
    if sorted(xml_names) != sorted(table):
        missing = sorted(set(table) - set(xml_names))
        extra = sorted(set(xml_names) - set(table))
        raise ValueError(f"modelDescription and variable table differ: missing in XML {missing}, "
                         f"not in table {extra}")
    index = {name: i + 1 for i, name in enumerate(xml_names)}
    units_used = []
    for sv in svs:
        var = table[sv.get("name")]
        type_el = sv[0]
        if type_el.tag != var.type:
            raise ValueError(f"{var.name}: type {type_el.tag} in XML, {var.type} in the table")
        sv.set("causality", var.causality)
        sv.set("variability", var.variability)
        sv.set("description", var.description)
        initial = var.initial
        if initial is None:
            sv.attrib.pop("initial", None)
        else:
            sv.set("initial", initial)
        effective_initial = initial or _default_initial(var.causality, var.variability)
        needs_start = effective_initial in ("exact", "approx") or var.causality == "input"
        if not needs_start:
            type_el.attrib.pop("start", None)
        elif var.start is not None:
            type_el.set("start", _fmt(var.start) if var.type != "String" else str(var.start))
        elif type_el.get("start") is None:
            raise ValueError(f"{var.name}: a start value is required")
        if var.type == "Real":
            if var.unit:
                type_el.set("unit", var.unit)
                if var.unit not in units_used:
                    units_used.append(var.unit)
                du = var.display_unit
                if du:
                    if du not in [d[0] for d in display_units.get(var.unit, [])]:
                        raise ValueError(f"{var.name}: display unit {du!r} not defined for "
                                         f"{var.unit!r}")
                    type_el.set("displayUnit", du)
        for attr in ("min", "max", "nominal"):
            value = getattr(var, attr)
            if value is not None and var.type in ("Real", "Integer"):
                type_el.set(attr, _fmt(value))
        # attribute order in the type element: keep start last for readability
        start = type_el.attrib.pop("start", None)
        if start is not None:
            type_el.set("start", start)

    # ---------------------------------------------------------------- UnitDefinitions
    for old in root.findall("UnitDefinitions"):
        root.remove(old)
    if units_used:
        ud = etree.Element("UnitDefinitions")
        for name in sorted(units_used):
            ud.append(_unit_element(name, display_units.get(name)))
        root.insert(list(root).index(cs) + 1, ud)

    # ---------------------------------------------------------------- DefaultExperiment
    for old in root.findall("DefaultExperiment"):
        root.remove(old)
    if default_experiment:
        de = etree.Element("DefaultExperiment")
        for key in ("startTime", "stopTime", "tolerance", "stepSize"):
            if default_experiment.get(key) is not None:
                de.set(key, _fmt(float(default_experiment[key])))
        root.insert(list(root).index(mv), de)

    # ---------------------------------------------------------------- ModelStructure
    for old in root.findall("ModelStructure"):
        root.remove(old)
    ms = etree.SubElement(root, "ModelStructure")
    outputs = [v for v in variables if v.causality == "output"]
    outputs.sort(key=lambda v: index[v.name])
    if outputs:
        out_el = etree.SubElement(ms, "Outputs")
        for v in outputs:
            u = etree.SubElement(out_el, "Unknown", index=str(index[v.name]))
            if v.depends_on is not None:
                deps = sorted(index[n] for n in v.depends_on)
                for n in v.depends_on:
                    if table[n].causality != "input":
                        raise ValueError(f"{v.name}: depends_on {n!r} is not an input")
                u.set("dependencies", " ".join(map(str, deps)))
    initial_unknowns = []
    for v in variables:
        init = v.initial or _default_initial(v.causality, v.variability)
        if v.causality == "output" and init in ("approx", "calculated"):
            initial_unknowns.append(v)
        elif v.causality == "calculatedParameter":
            initial_unknowns.append(v)
    initial_unknowns.sort(key=lambda v: index[v.name])
    if initial_unknowns:
        iu = etree.SubElement(ms, "InitialUnknowns")
        for v in initial_unknowns:
            etree.SubElement(iu, "Unknown", index=str(index[v.name]))

    return etree.tostring(root, xml_declaration=True, encoding="UTF-8", pretty_print=True)


def read_model_description_xml(fmu_path) -> bytes:
    with zipfile.ZipFile(fmu_path) as zf:
        return zf.read("modelDescription.xml")


def replace_in_zip(zip_path, replacements: Mapping[str, bytes], remove: Iterable[str] = (),
                   add_files: Mapping[str, Path] = None):
    """Rewrite ``zip_path`` with members replaced / removed / added (atomically)."""
    zip_path = Path(zip_path)
    remove = set(remove)
    add_files = dict(add_files or {})
    fd, tmp = tempfile.mkstemp(suffix=".fmu", dir=zip_path.parent)
    os.close(fd)
    try:
        with zipfile.ZipFile(zip_path) as src, \
                zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as dst:
            for item in src.infolist():
                if item.filename in remove or item.filename in add_files:
                    continue
                data = replacements.get(item.filename)
                if data is None:
                    data = src.read(item.filename)
                dst.writestr(item.filename, data, compress_type=zipfile.ZIP_DEFLATED)
            for name, data in replacements.items():
                if name not in src.namelist():
                    dst.writestr(name, data, compress_type=zipfile.ZIP_DEFLATED)
            for name, path in add_files.items():
                dst.write(path, arcname=name, compress_type=zipfile.ZIP_DEFLATED)
        mode = zip_path.stat().st_mode & 0o777      # mkstemp creates 0600: keep the mode
        shutil.move(tmp, zip_path)
        os.chmod(zip_path, mode)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def postprocess_fmu(fmu_path, variables: Sequence, **kwargs) -> bytes:
    """Rewrite the modelDescription.xml of the FMU at ``fmu_path`` in place; returns the XML."""
    xml = postprocess_model_description(read_model_description_xml(fmu_path), variables, **kwargs)
    replace_in_zip(fmu_path, {"modelDescription.xml": xml})
    return xml


def schema_path() -> Path:
    """fmpy ships the FMI 2.0 XSD files: fmpy/schema/fmi2/fmi2ModelDescription.xsd."""
    import fmpy  # noqa: PLC0415
    return Path(fmpy.__file__).parent / "schema" / "fmi2" / "fmi2ModelDescription.xsd"


def schema_errors(xml: bytes) -> list:
    """Messages of the FMI 2.0 XML-schema validation (empty list: valid)."""
    schema = etree.XMLSchema(etree.parse(str(schema_path())))
    doc = etree.fromstring(xml)
    if schema.validate(doc):
        return []
    return [f"line {e.line}: {e.message}" for e in schema.error_log]


def validate_fmu(fmu_path) -> list:
    """fmpy.validation.validate_fmu messages + XML-schema messages (empty: fully valid)."""
    from fmpy.validation import validate_fmu as fmpy_validate  # noqa: PLC0415
    problems = list(fmpy_validate(str(fmu_path)))
    problems += schema_errors(read_model_description_xml(fmu_path))
    return problems
