"""Interoperability with tools nobody in this project wrote: complete modelDescriptions,
SSP export and import, libcosim, and a C host that loads the FMUs as Modelica and Simulink
tools do."""
import subprocess
import sys
import sysconfig
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.util import read_csv

from orchestration import libcosim, ssp
from orchestration.resolve import resolve
from orchestration.run import simulate
from orchestration.scenario import load
from study import cli

ROOT = Path(__file__).resolve().parent.parent
PAPER = ROOT / "scenarios" / "paper"
BASE_UNITS = {"m", "rad", "s", "kg"}


# -- metadata ------------------------------------------------------------------------

def test_every_model_description_is_complete(fmus):
    for name, path in fmus.items():
        with zipfile.ZipFile(path) as z:
            root = ET.fromstring(z.read("modelDescription.xml"))
        units = {u.get("name"): u for u in root.find("UnitDefinitions")}
        for u in units.values():
            assert set(u.find("BaseUnit").attrib) <= {"kg", "m", "s", "rad"}, (name, u.get("name"))
        svs = list(root.find("ModelVariables"))
        index = {i: sv for i, sv in enumerate(svs, 1)}
        for sv in svs:
            assert sv.get("description"), (name, sv.get("name"))
            real = sv.find("Real")
            if real is not None and sv.get("name") not in ("b",):  # b: the helix's climb, dimensionless
                assert real.get("unit") in units, (name, sv.get("name"))
        md = read_model_description(str(path))
        assert float(md.defaultExperiment.stepSize) == 0.01, name  # fmpy keeps it as text
        outputs = [i for i, sv in index.items() if sv.get("causality") == "output"]
        structure = root.find("ModelStructure")
        assert [int(u.get("index")) for u in structure.find("Outputs")] == outputs
        assert all(u.get("dependencies") == "" for u in structure.find("Outputs")), name  # no feedthrough
        initial = structure.find("InitialUnknowns")
        assert [int(u.get("index")) for u in initial] == outputs, name
        for u in initial:
            deps = [int(d) for d in u.get("dependencies").split()]
            assert deps == sorted(deps)
            assert all(index[d].get("causality") in ("parameter", "input") for d in deps), name
        for i in outputs:
            assert index[i].get("initial") == "calculated" and index[i][0].get("start") is None  # [0]: its type element


def test_initial_unknowns_tell_what_the_plant_starts_from(fmus):
    md = read_model_description(str(fmus["UnderwaterVehicle"]))
    by_name = {u.variable.name: [d.name for d in u.dependencies] for u in md.initialUnknowns}
    assert by_name["eta[1]"] == [f"eta0[{i}]" for i in range(1, 7)]
    assert "tau[1]" in by_name["eta_ddot[1]"] and "m" in by_name["eta_ddot[1]"]


def test_outputs_are_valid_in_initialization_mode(fmus, unzipped):
    """What libcosim reads before exitInitializationMode: eta0, not the build-time default."""
    from fmi_helpers import SingleFMU
    f = SingleFMU(fmus["UnderwaterVehicle"], unzipped(fmus["UnderwaterVehicle"]), "plant", initialize=False)
    f.slave.setupExperiment(startTime=0.0)
    f.slave.enterInitializationMode()
    f.set({"eta0[1]": 7.0, "nu0[1]": 1.0})
    assert f.get(["eta[1]", "eta_dot[1]"]) == [7.0, 1.0]
    f.slave.exitInitializationMode()


# -- SSP -------------------------------------------------------------------------------

def resolved(name="helix_lambda0.01.yaml", sets=(), swap=None):
    loaded = load(PAPER / name, list(sets), swap)
    return resolve(loaded)


def test_exported_ssp_has_the_structure_other_tools_read(fmus, tmp_path):
    r = resolved()
    path = ssp.export(r, tmp_path / "system.ssp")
    with zipfile.ZipFile(path) as z:
        names = z.namelist()
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    assert "SystemStructure.ssd" in names
    assert sorted(n for n in names if n.startswith("resources/")) == sorted(
        f"resources/{c.fmu.name}" for c in r.components.values())
    q = ssp.q
    comps = root.findall(f"{q('ssd:System')}/{q('ssd:Elements')}/{q('ssd:Component')}")
    assert sorted(c.get("name") for c in comps) == sorted(r.components)
    plant = next(c for c in comps if c.get("name") == "plant")
    kinds = {c.get("name"): c.get("kind") for c in plant.find(q("ssd:Connectors"))}
    assert kinds["tau[1]"] == "input" and kinds["eta[1]"] == "output" and kinds["m"] == "parameter"
    assert all(c.find(q("ssc:Real")) is not None for c in plant.find(q("ssd:Connectors")))
    values = {p.get("name"): float(p.find(q("ssv:Real")).get("value")) for p in plant.iter(q("ssv:Parameter"))}
    assert values["eta0[6]"] == pytest.approx(np.pi / 2) and values["h"] == 0.01
    conns = root.findall(f"{q('ssd:System')}/{q('ssd:Connections')}/{q('ssd:Connection')}")
    assert len(conns) == len(r.connections) == 60  # ten 6-vector connections, one per scalar
    de = root.find(q("ssd:DefaultExperiment"))
    assert (float(de.get("startTime")), float(de.get("stopTime"))) == (0.0, 32.0)
    fixed = de.find(f".//{q('osp:FixedStepAlgorithm')}")
    assert float(fixed.get("baseStepSize")) == 0.01


def test_scenario_to_ssp_to_run_equals_the_scenario_run(fmus, tmp_path):
    scenario = str(PAPER / "helix_lambda0.01_current_noise.yaml")
    sets = ["--set", "stop_time=4.0"]
    assert cli.main(["export-ssp", scenario, "-o", str(tmp_path / "s.ssp"), "--for", "as-is"] + sets) == 0
    assert cli.main([scenario, "--out", str(tmp_path / "yaml"), "--quiet", "--no-plots"] + sets) == 0
    assert cli.main([str(tmp_path / "s.ssp"), "--out", str(tmp_path / "ssp"), "--quiet", "--no-plots"]) == 0
    assert (tmp_path / "yaml" / "results.csv").read_bytes() == (tmp_path / "ssp" / "results.csv").read_bytes()


def test_a_linear_transformation_survives_the_round_trip(fmus, third_party, tmp_path):
    text = f"""step: 0.1
stop_time: 1.0
components:
  pump: {{fmu: {third_party['FailingAt']}, parameters: {{fail_time: 10.0}}}}
  plant: {{fmu: {fmus['UnderwaterVehicle']}}}
connections:
  - from: pump.y
    to: plant.tau[1]
    factor: 250.0
    offset: 5.0
record:
  - pump.y
  - plant.tau[1]
"""
    (tmp_path / "s.yaml").write_text(text)
    assert cli.main(["export-ssp", str(tmp_path / "s.yaml"), "-o", str(tmp_path / "s.ssp")]) == 0
    with zipfile.ZipFile(tmp_path / "s.ssp") as z:
        lt = ET.fromstring(z.read("SystemStructure.ssd")).find(f".//{ssp.q('ssc:LinearTransformation')}")
    assert (float(lt.get("factor")), float(lt.get("offset"))) == (250.0, 5.0)
    for src, out in (("s.yaml", "a"), ("s.ssp", "b")):
        assert cli.main([str(tmp_path / src), "--out", str(tmp_path / out), "--quiet", "--no-plots"]) == 0
    a, b = (read_csv(str(tmp_path / o / "results.csv")) for o in ("a", "b"))
    assert np.array_equal(a["plant.tau[1]"], b["plant.tau[1]"])
    # the pump follows FMI (y = t after its step to t): over [t_k, t_k + 0.1] the plant takes y(t_k) = t_k
    assert list(b["plant.tau[1]"][:-1]) == pytest.approx([250.0 * t + 5.0 for t in b["time"][:-1]])


SSD_BY_ANOTHER_TOOL = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" name="drift" version="1.0">
  <ssd:System name="drift">
    <ssd:Elements>
      <ssd:Component name="auv" source="resources/UnderwaterVehicle.fmu">
        <ssd:Connectors>
          <ssd:Connector name="eta[1]" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="current[1]" kind="input"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="auv.ssv"/>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0.0" stopTime="2.0"/>
</ssd:SystemStructureDescription>
"""
SSV = """<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="auv">
  <ssv:Parameters>
    <ssv:Parameter name="eta0[1]"><ssv:Real value="3.5"/></ssv:Parameter>
    <ssv:Parameter name="nu0[1]"><ssv:Real value="1.0"/></ssv:Parameter>
    <ssv:Parameter name="D_lin[1]"><ssv:Real value="0.0"/></ssv:Parameter>
    <ssv:Parameter name="D_quad[1]"><ssv:Real value="0.0"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"""


def test_an_ssp_from_another_tool_with_a_separate_ssv_runs_with_its_parameters(fmus, tmp_path):
    path = tmp_path / "drift.ssp"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("SystemStructure.ssd", SSD_BY_ANOTHER_TOOL)
        z.writestr("auv.ssv", SSV)
        z.write(fmus["UnderwaterVehicle"], "resources/UnderwaterVehicle.fmu")
    assert cli.main([str(path), "--set", "step=0.5", "--out", str(tmp_path / "out"), "--quiet", "--no-plots"]) == 0
    rows = read_csv(str(tmp_path / "out" / "results.csv"))
    # no damping in surge: x = 3.5 + 1.0 t exactly as the bound parameters say (fmpy's own
    # simulate_ssp would ignore them and start at x = 0 at rest)
    assert list(rows["auv.eta[1]"]) == pytest.approx([3.5 + t for t in rows["time"]], abs=1e-12)


def test_an_ssp_without_a_step_size_is_refused_clearly(fmus, tmp_path, capsys):
    path = tmp_path / "nostep.ssp"
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("SystemStructure.ssd", SSD_BY_ANOTHER_TOOL)
        z.writestr("auv.ssv", SSV)
        z.write(fmus["UnderwaterVehicle"], "resources/UnderwaterVehicle.fmu")
    assert cli.main([str(path), "--quiet"]) == 2
    assert "no step size" in capsys.readouterr().err


# -- libcosim ---------------------------------------------------------------------------

JACOBI = ["algorithm=jacobi", "controller.delay_samples=3"]
ETA = [("plant", f"eta[{i}]") for i in range(1, 7)]


@pytest.fixture(scope="module")
def jacobi_run(fmus):
    r = resolved(sets=JACOBI + ["record=[plant.eta]"])
    series, error = simulate(r)
    assert error is None
    return r, np.column_stack([series.column(f"plant.{v}") for _, v in ETA])


def test_libcosim_runs_the_exported_ssp_like_our_jacobi_master(jacobi_run, tmp_path):
    r, ours = jacobi_run
    path = ssp.export(r, tmp_path / "system.ssp")
    times, theirs = libcosim.run_ssp(path, ETA, r.n_steps)
    assert np.allclose(times, 0.01 * np.arange(1, 3201))  # the whole 32 s paper loop
    assert np.max(np.abs(theirs - ours[1:])) < 1e-9


def test_libcosim_with_our_fmus_added_one_by_one(jacobi_run):
    r, ours = jacobi_run
    times, theirs = libcosim.run_local_slaves(r, ETA)
    assert np.max(np.abs(theirs - ours[1:])) < 1e-9


# -- a host that is not Python ------------------------------------------------------------

def libpython():
    lib = Path(sysconfig.get_config_var("LIBDIR")) / sysconfig.get_config_var("INSTSONAME")
    return lib if lib.exists() else None


def plan_for_c_host(tmp_path, fmus, folders):
    """The paper loop (lambda = 0.01 s, 32 s; reference, TDC, plant) as a plan for
    tests/c_host/fmi2_host.c with the FMUs unzipped in ``folders``, and the final eta and
    nu the Python master gives for it: (plan file, array of 12)."""
    text = f"""name: c_host_loop
step: 0.01
stop_time: 32.0
order: [reference, controller, plant]
components:
  reference: {{fmu: {fmus['HelixTrajectory']}}}
  controller: {{fmu: {fmus['TDCController']}, parameters: {{sample_period: 0.01}}}}
  plant: {{fmu: {fmus['UnderwaterVehicle']}, parameters: {{eta0: [10.0, 0.0, 0.0, 0.0, 0.0, 1.5707963267948966]}}}}
connections:
  - plant.eta -> controller.eta
  - plant.eta_dot -> controller.eta_dot
  - plant.eta_ddot -> controller.eta_ddot
  - reference.eta_ref -> controller.eta_ref
  - reference.eta_ref_dot -> controller.eta_ref_dot
  - reference.eta_ref_ddot -> controller.eta_ref_ddot
  - controller.tau -> plant.tau
"""
    (tmp_path / "loop.yaml").write_text(text)
    r = resolve(load(tmp_path / "loop.yaml"))
    series, error = simulate(r)
    assert error is None
    state = [f"plant.{n}[{i}]" for n in ("eta", "nu") for i in range(1, 7)]
    python_final = np.array([series.column(s)[-1] for s in state])
    plan = []
    for name, c in r.components.items():
        md = c.model_description
        plan.append(f"load {name} {folders[c.fmu.stem]} {md.coSimulation.modelIdentifier} {md.guid}")
    vr = {n: {v.name: v.valueReference for v in c.model_description.modelVariables} for n, c in r.components.items()}
    for name, c in r.components.items():
        plan += [f"real {name} {vr[name][k]} {v!r}" for k, v in c.values.items()]
    plan += [f"connect {c.src} {vr[c.src][c.src_var]} {c.dst} {vr[c.dst][c.dst_var]}" for c in r.connections]
    plan += ["order reference controller plant", "step 0.01 3200",
             "print plant " + " ".join(str(vr["plant"][s.split(".")[1]]) for s in state)]
    (tmp_path / "plan.txt").write_text("\n".join(plan) + "\n")
    return tmp_path / "plan.txt", python_final


def test_a_c_host_runs_plant_and_tdc_like_the_python_master(fmus, unzipped, tmp_path):
    """gcc compiles tests/c_host/fmi2_host.c; it dlopens the FMUs with a preloaded shared
    libpython, runs the lambda = 0.01 s loop through the FMI C functions, prints the final
    state and exits cleanly; the state equals the Python master's."""
    lib = libpython()
    assert lib is not None, "this Python has no shared libpython (built without --enable-shared)"
    host = tmp_path / "fmi2_host"
    subprocess.run(["gcc", "-O1", "-Wall", "-Werror", "-o", str(host), str(ROOT / "tests" / "c_host" / "fmi2_host.c"),
                    "-ldl"], check=True)
    loop = {n: fmus[n] for n in ("HelixTrajectory", "TDCController", "UnderwaterVehicle")}
    plan, python_final = plan_for_c_host(tmp_path, loop, {n: unzipped(p) for n, p in loop.items()})
    # a bare host environment: the shared libpython preloaded, PYTHONHOME where its standard
    # library is (a Python outside /usr is not found from the host's own path), nothing else
    env = {"LD_PRELOAD": str(lib), "PYTHONHOME": sys.base_prefix, "PATH": "/usr/bin:/bin", "HOME": str(tmp_path)}
    run = subprocess.run([str(host), str(plan)], capture_output=True, text=True, env=env, timeout=300)
    assert run.returncode == 0, f"exit {run.returncode}: {run.stderr[-2000:]}"  # a clean exit, no abort
    c_final = np.array([float(x) for x in run.stdout.split()])
    assert np.max(np.abs(c_final - python_final)) < 1e-9
    assert abs(c_final[0] - 10.0) > 1.0  # it travelled along the helix


def test_every_exported_ssp_passes_fmpy_read_ssd_with_validation(fmus, tmp_path):
    """fmpy validates SystemStructure.ssd against the SSP schema: an annotation holds XML
    elements, not text (ours is a tdc:Scenario element holding the JSON)."""
    from fmpy.ssp.ssd import read_ssd
    for scenario in (ROOT / "scenarios" / "paper" / "helix_lambda0.1_current.yaml",
                     ROOT / "scenarios" / "robustness" / "pd_hydro1.5_lambda0.1.yaml"):
        out = tmp_path / f"{scenario.stem}.ssp"
        assert cli.main(["export-ssp", str(scenario), "-o", str(out)]) == 0
        read_ssd(str(out), validate=True)  # raises on a schema error


def test_the_default_export_is_right_in_a_jacobi_master_and_says_what_it_set(jacobi_run, tmp_path, capsys):
    """An SSP master such as libcosim steps Jacobi-like: export-ssp applies the scenario's
    for_jacobi overrides (the TDC's delay_samples = 3), says so, and libcosim then runs the
    paper's 32 s as our Jacobi master does; --for as-is keeps the scenario as it runs here."""
    r, ours = jacobi_run
    scenario = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"
    assert cli.main(["export-ssp", str(scenario), "-o", str(tmp_path / "j.ssp"), "--set", "record=[plant.eta]"]) == 0
    err = capsys.readouterr().err
    assert "for_jacobi: algorithm=jacobi, controller.delay_samples=3" in err
    times, theirs = libcosim.run_ssp(tmp_path / "j.ssp", ETA, r.n_steps)
    assert np.max(np.abs(theirs - ours[1:])) < 1e-9
    assert cli.main(["export-ssp", str(scenario), "-o", str(tmp_path / "g.ssp"), "--for", "as-is"]) == 0
    assert "note" not in capsys.readouterr().err
    assert ssp.load(tmp_path / "g.ssp").data["algorithm"] == "gauss-seidel"
