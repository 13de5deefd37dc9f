"""The ride-control system packages (fmu_tools/ssp.py): RideControlSystem.ssp (SSP 1.0),
OspSystemStructure.xml and the OSP-IS model descriptions, run by three hosts that are not ours -
NTNU's ecos (ecospy), fmpy's SSP master and libcosim (from the SSP and from the OSP file) - and
compared with the Python example (examples/cosim_ride_control.py, libcosimpy wired by hand, the
same one-step-delay schedule; tests/test_fmu.py checks it against direct Python).

FMUs built from the small Wigley database of tests/test_fmu.py (< 2 s).
"""
from __future__ import annotations

import importlib.util
import math
import os
import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

ROOT = Path(__file__).resolve().parents[1]
from fmpy import read_model_description  # noqa: E402

from fmu_tools import ssp as S  # noqa: E402
from fmu_tools import system_hosts as H  # noqa: E402
from test_fmu import BUILD, database, db, work  # noqa: E402, F401  (module fixtures)
import shared_builds  # noqa: E402  (FMUs built once per session)

STOP = 6.0
#: sets run in every host: the default, its free case, and two far-away conditions
SETS = (S.DEFAULT_SET, "Fn0.226_zeta3cm_free", "Fn0.677_zeta4.5cm_free", "Fn0_zeta1cm_controlled")


def _example():
    spec = importlib.util.spec_from_file_location("cosim_ride_control_example",
                                                  ROOT / "examples" / "cosim_ride_control.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def dist(database, db, work):  # noqa: F811
    out = work / "system"
    shared_builds.fmu(BUILD.build_catamaran_fmu, out, database)
    shared_builds.fmu(BUILD.build_ride_control_fmu, out)
    build_native = getattr(BUILD, "build_native_fmu", None)   # the C99 FMU (issue 11), if any
    if build_native is not None:
        shared_builds.fmu(build_native, out, database)
    written = {p.name for p in BUILD.write_system_packages(out, database)}
    assert {"RideControlSystem.ssp", "OspSystemStructure.xml",
            "CatamaranMotions_OspModelDescription.xml",
            "RideControl_OspModelDescription.xml"} <= written
    if (out / "CatamaranMotionsNative.fmu").is_file():
        assert {"RideControlSystemNative.ssp", "OspSystemStructureNative.xml"} <= written
    return out


@pytest.fixture(scope="module")
def ssp(dist):
    return dist / "RideControlSystem.ssp"


@pytest.fixture(scope="module")
def example_runs(dist, ssp):
    """{set name: (k, heave, pitch)} from the Python example with the set's values."""
    ex = _example()
    runs = {}
    for name in SETS:
        values = S.read_parameter_set(ssp, name).values
        t, z, th = ex.run(dist / "CatamaranMotions.fmu", dist / "RideControl.fmu",
                          values[S.RIDE]["heave_gain"], values[S.RIDE]["pitch_gain"],
                          values[S.HULL], S.STEP_SIZE, STOP)
        runs[name] = (np.rint(np.array(t) / S.STEP_SIZE).astype(int), np.array(z),
                      np.array(th))
    return runs


def _schema(name):
    import fmpy  # noqa: PLC0415
    return etree.XMLSchema(file=str(Path(fmpy.__file__).parent / "ssp" / "schema" / name))


# ------------------------------------------------------------------------------ SSP content
def test_ssp_valid_against_ssp10_schemas_and_consistent_with_the_fmus(ssp, db):  # noqa: F811
    ssd_schema = _schema("SystemStructureDescription.xsd")
    ssv_schema = _schema("SystemStructureParameterValues.xsd")
    with zipfile.ZipFile(ssp) as zf:
        names = set(zf.namelist())
        ssd = etree.fromstring(zf.read("SystemStructure.ssd"))
        assert ssd_schema.validate(ssd), ssd_schema.error_log
        ssvs = sorted(n for n in names if n.endswith(".ssv"))
        for n in ssvs:
            doc = etree.fromstring(zf.read(n))
            assert ssv_schema.validate(doc), (n, ssv_schema.error_log)
        tmp = Path(ssp).with_suffix(".unzipped")
        zf.extractall(tmp)
    ns = S.NS
    comps = {c.get("name"): c for c in ssd.iterfind("ssd:System/ssd:Elements/ssd:Component", ns)}
    assert set(comps) == {S.HULL, S.RIDE}
    md = {}
    for inst, comp in comps.items():
        source = comp.get("source")
        assert source in names, source                      # the FMU is inside the package
        md[inst] = {v.name: v for v in read_model_description(str(tmp / source)).modelVariables}
        for c in comp.iterfind("ssd:Connectors/ssd:Connector", ns):
            var = md[inst][c.get("name")]
            assert c.get("kind") == var.causality, c.get("name")
            assert c.find("ssc:Real", ns).get("unit") == var.unit, c.get("name")
        # every reading of the bindings starts from the default set (first and last binding)
        bindings = [b.get("source") for b in comp.iterfind(
            "ssd:ParameterBindings/ssd:ParameterBinding", ns)]
        assert bindings[0] == bindings[-1] == S.ssv_resource(inst, S.DEFAULT_SET)
        assert len(set(bindings)) == 18 and all(b in names for b in bindings)
    units = {u.get("name") for u in ssd.iterfind("ssd:Units/ssc:Unit", ns)}
    conns = ssd.findall("ssd:System/ssd:Connections/ssd:Connection", ns)
    assert len(conns) == 4
    for c in conns:                                         # output -> input, same unit
        out = md[c.get("startElement")][c.get("startConnector")]
        inp = md[c.get("endElement")][c.get("endConnector")]
        assert (out.causality, inp.causality) == ("output", "input")
        assert out.unit == inp.unit and out.unit in units
    # the paper's conditions x free/controlled, from the values themselves
    seen = set()
    for n in ssvs:
        if not n.startswith(f"resources/{S.HULL}_"):
            continue
        name = n[len(f"resources/{S.HULL}_"):-4]
        ps = S.read_parameter_set(ssp, name)
        fn = ps.values[S.HULL]["forward_speed"] / math.sqrt(db.g * db.length)
        z0 = ps.values[S.HULL]["wave_amplitude"]
        gains = (ps.values[S.RIDE]["heave_gain"], ps.values[S.RIDE]["pitch_gain"])
        case = "free" if gains == (0.0, 0.0) else "controlled"
        assert name == f"Fn{round(fn, 3):g}_zeta{z0 * 100:g}cm_{case}"
        seen.add((round(fn, 3), z0, case))
    assert seen == {(fn, z0, case) for fn in (0.0, 0.226, 0.677) for z0 in (0.01, 0.03, 0.045)
                    for case in ("free", "controlled")}
    shutil.rmtree(tmp)


def test_unknown_parameter_set_is_a_clear_error(ssp, capsys):
    with pytest.raises(ValueError, match=r"'Fn9' is not in .*known sets: .*Fn0.677_zeta4.5cm_free"):
        S.read_parameter_set(ssp, "Fn9")
    assert H.main(["libcosim-ssp", str(ssp), "--parameter-set", "Fn9"]) == 2
    assert "known sets" in capsys.readouterr().err


# ------------------------------------------------------------------------------ OSP documents
def test_osp_model_descriptions_declare_ports_by_meaning(dist):
    """OSP-IS rules checked against the FMUs' own modelDescription: every ref exists with its
    unit; in a port the force/torque and the velocity have opposite causalities (hull: force in,
    velocity out; ride control: the reverse), so a VariableGroupConnection closes the loop."""
    ns = {"o": S.OSP_MODEL_NS}
    for fmu, md_file, force_causality in (
            ("CatamaranMotions.fmu", "CatamaranMotions_OspModelDescription.xml", "input"),
            ("RideControl.fmu", "RideControl_OspModelDescription.xml", "output")):
        md = {v.name: v for v in read_model_description(str(dist / fmu)).modelVariables}
        root = etree.parse(str(dist / md_file)).getroot()
        for v in root.iterfind(".//o:Variable", ns):
            assert v.get("ref") in md and v.get("unit") == md[v.get("ref")].unit
        ports = {p.get("name"): p for p in root.iterfind("o:VariableGroups/*", ns)}
        for port, (effort, flow) in (("heave_port", ("Force", "LinearVelocity")),
                                     ("pitch_port", ("Torque", "AngularVelocity"))):
            e = ports[port].find(f"o:{effort}/o:Variable", ns).get("ref")
            f = ports[port].find(f"o:{flow}/o:Variable", ns).get("ref")
            assert md[e].causality == force_causality
            assert {md[e].causality, md[f].causality} == {"input", "output"}
        if fmu == "CatamaranMotions.fmu":
            assert ports["forward_speed"].find("o:Variable", ns).get("ref") == "forward_speed"
            assert md["forward_speed"].causality == "input"
    osp = etree.parse(str(dist / "OspSystemStructure.xml")).getroot()
    assert osp.tag == f"{{{S.OSP_SYSTEM_NS}}}OspSystemStructure"


#: osp-validator's schemas (MPL-2.0, unmodified copies); OSP_IS_SCHEMA_DIR points elsewhere
OSP_IS_SCHEMAS = Path(os.environ.get("OSP_IS_SCHEMA_DIR",
                                     Path(__file__).parent / "references" / "osp_is_schemas"))


def test_osp_documents_valid_against_osp_is_schemas(dist):
    d = OSP_IS_SCHEMAS
    for xsd, doc in (("OspModelDescription-1.0.1.xsd", "CatamaranMotions_OspModelDescription.xml"),
                     ("OspModelDescription-1.0.1.xsd", "RideControl_OspModelDescription.xml"),
                     ("OspSystemStructure.xsd", "OspSystemStructure.xml")):
        schema = etree.XMLSchema(file=str(d / xsd))
        assert schema.validate(etree.parse(str(dist / doc))), (doc, schema.error_log)


# ------------------------------------------------------------------------------ hosts
def _compare(result, reference, label):
    """max |host - example| / range over the common communication points, heave and pitch."""
    k_ref, z_ref, th_ref = reference
    k = np.rint(np.array(result["time"]) / S.STEP_SIZE).astype(int)
    common, ia, ib = np.intersect1d(k, k_ref, return_indices=True)
    assert len(common) >= len(k_ref) - 1, (label, len(common), len(k_ref))
    errs = []
    for key, ref in (("hull.heave", z_ref), ("hull.pitch", th_ref)):
        y = np.asarray(result[key], float)
        assert np.all(np.isfinite(y)), (label, key)
        errs.append(float(np.max(np.abs(y[ia] - ref[ib]))) / float(np.ptp(ref)))
    return errs


@pytest.mark.parametrize("variant", [v for v, _ in S.HULL_VARIANTS])
@pytest.mark.parametrize("host", sorted(H.HOSTS))
def test_host_runs_the_package_like_the_python_example(host, variant, dist, example_runs):
    """Every host, every hull variant (the native FMU's package too, against the example with
    the Python FMU), four sets, 6 s: within 1e-9 of the range."""
    if host == "ecos" and H.ecos_unavailable():
        pytest.skip(H.ecos_unavailable())
    fmu = dict(S.HULL_VARIANTS)[variant]
    if not (dist / fmu).is_file():
        pytest.skip(f"{fmu} not built (build.py has no build_native_fmu): no {variant} package")
    package = dist / (f"OspSystemStructure{variant}.xml" if host == "libcosim-osp"
                      else f"RideControlSystem{variant}.ssp")
    worst = 0.0
    for name in SETS:
        errs = _compare(H.HOSTS[host](package, name, S.STEP_SIZE, STOP), example_runs[name],
                        f"{host} {name}")
        worst = max(worst, *errs)
        assert max(errs) <= 1e-9, (host, name, errs)
    print(f"\n{host} {package.name}: max |host - Python example| / range over {len(SETS)} "
          f"sets, heave and pitch: {worst:.3g}")


def test_the_sets_differ_and_control_damps_heave(example_runs):
    """The comparison above can fail: the sets give different motions (far above 1e-9 of their
    range), and the controlled case has less heave than the free one."""
    _, z_c, _ = example_runs[S.DEFAULT_SET]
    _, z_f, _ = example_runs["Fn0.226_zeta3cm_free"]
    n_last = int(round(2.0 / S.STEP_SIZE))
    a_c, a_f = (0.5 * np.ptp(z[-n_last:]) for z in (z_c, z_f))
    assert a_c < 0.8 * a_f, (a_c, a_f)
    for name in SETS[2:]:
        z = example_runs[name][1]
        assert np.max(np.abs(z - z_c)) > 1e-3 * np.ptp(z_c), name


def test_fmpy_applies_no_binding_of_the_ssd(ssp, dist):
    """Evidence for docs/system_packages.md: fmpy's simulate_ssp without a parameter_set runs
    the FMUs' own start values, not the SSD's (default) ParameterBindings."""
    from fmpy.ssp.simulation import simulate_ssp  # noqa: PLC0415
    res = simulate_ssp(str(ssp), stop_time=1.0 - 0.5 * S.STEP_SIZE, step_size=S.STEP_SIZE)
    hull = {v.name: v for v in read_model_description(str(dist / "CatamaranMotions.fmu"))
            .modelVariables}
    ride = {v.name: v for v in read_model_description(str(dist / "RideControl.fmu"))
            .modelVariables}
    ex = _example()
    t, z, _ = ex.run(dist / "CatamaranMotions.fmu", dist / "RideControl.fmu",
                     float(ride["heave_gain"].start), float(ride["pitch_gain"].start),
                     {k: float(hull[k].start) for k in ("forward_speed", "wave_frequency",
                                                        "wave_amplitude")},
                     S.STEP_SIZE, 1.0)
    np.testing.assert_allclose(res["hull.heave"][:len(z) - 1], z[1:], rtol=0,
                               atol=1e-9 * np.ptp(z))


def test_variant_packaged_when_its_fmu_exists(dist, tmp_path):
    """A hull variant (HULL_VARIANTS, e.g. the native FMU) gets its own SSP and OSP file as
    soon as its FMU is in the folder (here a copy of the Python FMU stands in for it)."""
    for f in ("CatamaranMotions.fmu", "RideControl.fmu"):
        shutil.copy(dist / f, tmp_path / f)
    shutil.copy(dist / "CatamaranMotions.fmu", tmp_path / "CatamaranMotionsNative.fmu")
    written = {p.name for p in S.package_systems(tmp_path, 3.0, 9.81, say=lambda _: None)}
    assert {"RideControlSystemNative.ssp", "OspSystemStructureNative.xml"} <= written
    with zipfile.ZipFile(tmp_path / "RideControlSystemNative.ssp") as zf:
        ssd = etree.fromstring(zf.read("SystemStructure.ssd"))
        assert "resources/CatamaranMotionsNative.fmu" in zf.namelist()
    hull = ssd.find("ssd:System/ssd:Elements/ssd:Component[@name='hull']", S.NS)
    assert hull.get("source") == "resources/CatamaranMotionsNative.fmu"
    osp = etree.parse(str(tmp_path / "OspSystemStructureNative.xml")).getroot()
    sims = {s.get("name"): s.get("source") for s in osp.iter(f"{{{S.OSP_SYSTEM_NS}}}Simulator")}
    assert sims == {"hull": "CatamaranMotionsNative.fmu", "ride": "RideControl.fmu"}


def test_ecos_and_fmpy_step_alike_bit_for_bit(ssp):
    """Both masters pass the step size h itself (libcosim: differences of integer nanoseconds),
    so their heave is identical, not merely close."""
    if H.ecos_unavailable():
        pytest.skip(H.ecos_unavailable())
    a = H.run_ecos(ssp, "Fn0.226_zeta3cm_free", S.STEP_SIZE, STOP)
    b = H.run_fmpy(ssp, "Fn0.226_zeta3cm_free", S.STEP_SIZE, STOP)
    assert np.array_equal(np.array(a["hull.heave"][1:]), np.array(b["hull.heave"]))


def test_osp_structure_is_connected_through_the_model_descriptions(dist, tmp_path):
    """OspSystemStructure.xml connects ports, not variables: without a model description beside
    the FMU libcosim cannot build the system (and says which one is missing)."""
    for f in ("CatamaranMotions.fmu", "RideControl.fmu", "OspSystemStructure.xml",
              "CatamaranMotions_OspModelDescription.xml"):
        shutil.copy(dist / f, tmp_path / f)
    with pytest.raises(RuntimeError, match="model description for ride"):
        H.run_libcosim_osp(tmp_path / "OspSystemStructure.xml", stop=0.1)


def test_ssd_units_are_the_si_units_of_the_variables(ssp):
    """ssd:Units against SI written out by hand (kg, m, s, rad exponents)."""
    si = {"m": {"m": 1}, "rad": {"rad": 1}, "m/s": {"m": 1, "s": -1},
          "rad/s": {"rad": 1, "s": -1}, "N": {"kg": 1, "m": 1, "s": -2},
          "N.m": {"kg": 1, "m": 2, "s": -2}, "N.s/m": {"kg": 1, "s": -1},
          "N.m.s/rad": {"kg": 1, "m": 2, "s": -1, "rad": -1}}
    with zipfile.ZipFile(ssp) as zf:
        ssd = etree.fromstring(zf.read("SystemStructure.ssd"))
    units = {}
    for u in ssd.iterfind("ssd:Units/ssc:Unit", S.NS):
        base = u.find("ssc:BaseUnit", S.NS)
        assert float(base.get("factor", "1")) == 1.0
        units[u.get("name")] = {k: int(v) for k, v in base.attrib.items() if k != "factor"}
    assert units == si


def test_command_line_runs_a_host_and_writes_csv(ssp, tmp_path, capsys):
    out = tmp_path / "run.csv"
    assert H.main(["libcosim-ssp", str(ssp), "--parameter-set", "Fn0_zeta4.5cm_free",
                   "--stop", "1", "--csv", str(out)]) == 0
    text = capsys.readouterr().out
    assert "set Fn0_zeta4.5cm_free" in text and "heave amplitude" in text
    rows = out.read_text().splitlines()
    assert rows[0] == "time,heave,pitch" and len(rows) == 1 + 100


@pytest.mark.parametrize("host", sorted(H.HOSTS))
def test_bad_step_or_stop_is_a_clear_error(host, ssp):
    with pytest.raises(ValueError, match=r"step = 0.0 s: it must be a positive"):
        H.HOSTS[host](ssp, S.DEFAULT_SET, 0.0, 1.0)
    with pytest.raises(ValueError, match=r"stop = -1.0 s: it must be at least one step"):
        H.HOSTS[host](ssp, S.DEFAULT_SET, 0.01, -1.0)
