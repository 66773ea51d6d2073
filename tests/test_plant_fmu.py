"""The plant as an FMU: valid, runnable by fmpy, self-contained, errors reported."""
import math
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET
import zipfile

import pytest
from fmi_helpers import FMICallException, SingleFMU, vec
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu


def test_plant_fmu_is_valid(fmus):
    assert validate_fmu(str(fmus["UnderwaterVehicle"])) == []


def test_model_description_declares_units_and_no_feedthrough(fmus):
    with zipfile.ZipFile(fmus["UnderwaterVehicle"]) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    units = {u.get("name") for u in root.find("UnitDefinitions")}
    svs = {sv.get("name"): sv for sv in root.find("ModelVariables")}
    assert svs["eta[1]"].find("Real").get("unit") == "m"
    assert svs["eta[6]"].find("Real").get("unit") == "rad"
    assert svs["tau[4]"].find("Real").get("unit") == "N.m"
    assert svs["m"].find("Real").get("unit") == "kg"
    for name, sv in svs.items():
        assert sv.find("Real").get("unit") in units, name
        assert sv.get("description"), name
    outputs = root.find("ModelStructure/Outputs")
    assert len(outputs) == 30
    assert all(u.get("dependencies") == "" for u in outputs)


def test_simulate_fmu_surge_decay_matches_the_exponential(fmus):
    d, m_plus_a = 10.0, 268.34437249412815 + 21.885429097196653
    start = {"nu0[1]": 1.0, "D_lin[1]": d, **{f"D_quad[{i}]": 0.0 for i in range(1, 7)}}
    res = simulate_fmu(str(fmus["UnderwaterVehicle"]), stop_time=5.0, output_interval=0.5,
                       start_values=start, output=["nu[1]", "eta[1]"])
    for t, u, x in zip(res["time"], res["nu[1]"], res["eta[1]"]):
        assert u == pytest.approx(math.exp(-d * t / m_plus_a), abs=1e-8)
        assert x == pytest.approx(m_plus_a / d * (1 - math.exp(-d * t / m_plus_a)), abs=1e-8)


@pytest.mark.parametrize("param, value, words", [
    ("m", -1.0, "m = -1.0 must be positive"),
    ("I[3]", 0.0, "I[3] = 0.0 must be positive"),
    ("added_mass[2]", -5.0, "added_mass[2] = -5.0 must not be negative"),
    ("D_lin[4]", -1.0, "D_lin[4] = -1.0 must not be negative"),
    ("h", 0.0, "h = 0.0 s: the RK4 step must be at least 1e-06 s"),
    ("h", 1.0e-9, "h = 1e-09 s: the RK4 step must be at least 1e-06 s"),
    ("eta0[2]", float("inf"), "eta0[2] = inf is not finite"),
])
def test_bad_parameter_fails_initialization_with_its_message(fmus, unzipped, param, value, words):
    f = SingleFMU(fmus["UnderwaterVehicle"], unzipped(fmus["UnderwaterVehicle"]), name="plant",
                  initialize=False)
    with pytest.raises(FMICallException):
        f.initialize({param: value})
    assert any(status == 3 and "'plant'" in m and words in m for status, m in f.log), f.log


def test_nan_input_makes_do_step_fail_with_a_message(fmus, unzipped):
    f = SingleFMU(fmus["UnderwaterVehicle"], unzipped(fmus["UnderwaterVehicle"]))
    f.set({"tau[2]": float("nan")})
    with pytest.raises(FMICallException, match="discard"):
        f.step(0.01)
    assert "tau[2] = nan is not finite" in f.messages()


def test_euler_singularity_makes_do_step_fail_with_a_message(fmus, unzipped):
    f = SingleFMU(fmus["UnderwaterVehicle"], unzipped(fmus["UnderwaterVehicle"]))
    f.set({"tau[5]": 400.0})
    with pytest.raises(FMICallException):
        for _ in range(300):
            f.step(0.1)
    assert "singularity" in f.messages()
    assert 0.5 < f.t < 2.0  # q' = 400 / (I_y + M_q') = 4.4 rad/s2 reaches 89 deg after about 0.84 s


def test_outputs_at_initialization_and_after_a_step(fmus, unzipped):
    f = SingleFMU(fmus["UnderwaterVehicle"], unzipped(fmus["UnderwaterVehicle"]),
                  parameters={"eta0[1]": 3.0, "eta0[6]": 1.0, "nu0[1]": 0.5, "tau[1]": 50.0})
    eta, nu = f.get(vec("eta")), f.get(vec("nu"))
    assert eta == [3.0, 0, 0, 0, 0, 1.0] and nu == [0.5, 0, 0, 0, 0, 0]
    # eta_dot = J nu: surge 0.5 m/s at heading 1 rad
    assert f.get(vec("eta_dot"))[:2] == pytest.approx([0.5 * math.cos(1.0), 0.5 * math.sin(1.0)])
    # nu_dot with the initial input: (tau - d_l u - d_q u|u|) / (m + a)
    m_a = 268.34437249412815 + 21.885429097196653
    assert f.get(["nu_dot[1]"])[0] == pytest.approx((50.0 - 10 * 0.5 - 20.12582793705961 * 0.25) / m_a)
    f.step(0.01)
    assert f.get(["eta[1]"])[0] > 3.0


def test_fmu_runs_self_contained_in_an_isolated_interpreter(fmus, tmp_path):
    """No import of this project from outside the FMU: run it with the repository off
    sys.path (-I, another cwd) and check where the maths was loaded from."""
    script = textwrap.dedent(f"""
        import sys
        from fmpy import simulate_fmu, extract
        d = extract({str(fmus["UnderwaterVehicle"])!r}, unzipdir={str(tmp_path / "x")!r})
        r = simulate_fmu(d, stop_time=1.0, start_values={{"tau[1]": 100.0}}, output=["eta[1]"])
        ours = [m for m in sys.modules if m.startswith("_UnderwaterVehicle_")]
        assert ours and "fmus" not in sys.modules  # its own copy of the maths, not this project's
        mod = sys.modules[[m for m in ours if m.endswith(".vehicle")][0]].__file__
        assert mod.startswith({str(tmp_path / "x")!r}), mod
        print(r[-1][1])
    """)
    out = subprocess.run([sys.executable, "-I", "-c", script], cwd=tmp_path, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert float(out.stdout.split()[-1]) > 0.0


def test_fmu_code_imports_only_the_standard_library(fmus):
    """The maths an FMU carries must not need numpy or any package a host lacks."""
    allowed = set(sys.stdlib_module_names) | {"pythonfmu"}
    with zipfile.ZipFile(fmus["UnderwaterVehicle"]) as z:
        for name in z.namelist():
            if name.endswith(".py") and "/pythonfmu/" not in name:
                import ast
                tree = ast.parse(z.read(name))
                for node in ast.walk(tree):
                    if isinstance(node, ast.Import):
                        mods = [a.name for a in node.names]
                    elif isinstance(node, ast.ImportFrom) and node.level == 0:
                        mods = [node.module]
                    else:
                        continue
                    for mod in mods:  # _UnderwaterVehicle_<digest>: its own copy of fmus/common
                        assert mod.split(".")[0] in allowed or mod.startswith("_UnderwaterVehicle_"), \
                            f"{name} imports {mod}"
