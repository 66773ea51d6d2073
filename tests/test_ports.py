"""The validation's ports and static checks (study/validation/ports.py) in this process: map
files written by hand onto our TDC FMU's variables (docs/validation.md: a standard port to
the FMU's name, a vector shorthand, a factor and an offset per element or for all, a port
left unused), and what the static checks find before anything runs, each finding against
the FMU's model description as fmpy reads it and the rule docs/validation.md states."""
import difflib
import math
import zipfile

import pytest

from orchestration.errors import BadInput
from study.validation import ports


@pytest.fixture
def tdc(fmus):
    return fmus["TDCController"]


def write(tmp_path, text):
    path = tmp_path / "map.yaml"
    path.write_text(text)
    return path


def test_a_map_names_each_standard_port_or_leaves_it_to_the_standard_name(tmp_path, tdc):
    path = write(tmp_path, "ports:\n  eta: {variable: y, factor: [1000, 1000, 1000, 1, 1, 1], offset: 2}\n"
                           "  eta_dot[3]: {variable: w, factor: -1, offset: [0.5]}\n  eta_ref_ddot: null\n"
                           "  tau: F\nparameters: {Kp: [1, 2, 3, 4, 5, 6]}\ninertia_parameter: M\n"
                           "sample_period_parameter: false\n")
    spec = ports.controller_spec(tdc, path)
    assert spec.ports["eta[1]"] == ports.Port("eta[1]", "y[1]", 1000.0, 2.0)
    assert spec.ports["eta[6]"] == ports.Port("eta[6]", "y[6]", 1.0, 2.0)
    assert spec.ports["eta_dot[3]"] == ports.Port("eta_dot[3]", "w", -1.0, 0.5)
    assert spec.ports["eta_dot[2]"] == ports.Port("eta_dot[2]", "eta_dot[2]")  # not in the map: its standard name
    assert [spec.ports[f"eta_ref_ddot[{i}]"].variable for i in range(1, 7)] == [None] * 6
    assert spec.ports["tau[4]"] == ports.Port("tau[4]", "F[4]")
    assert (spec.parameters, spec.inertia_parameter, spec.map_file, spec.sample_period_parameter) == \
        ({"Kp": [1, 2, 3, 4, 5, 6]}, "M", str(path), False)
    assert sorted(spec.ports) == sorted(ports.port_names()) and len(spec.ports) == 7 * 6
    plain = ports.controller_spec(tdc)
    assert all(p.variable == name and (p.factor, p.offset) == (1.0, 0.0) for name, p in plain.ports.items())
    assert plain.map_file is None and plain.parameters == {}


@pytest.mark.parametrize("text, words", [
    ("ports:\n  etaa: y\n", ": ports.etaa: not a standard port (did you mean 'eta'?); standard ports: eta, eta_dot, "
                            "eta_ddot, eta_ref, eta_ref_dot, eta_ref_ddot, tau"),
    ("ports:\n  zzz: y\n", ": ports.zzz: not a standard port; standard ports: eta,"),
    ("ports:\n  eta: {variable: y, factor: [1, 2]}\n", ": ports.eta.factor: 2 values; expected 6 (one per element) or "
                                                       "one number"),
    ("ports:\n  eta: {variable: y, offset: [1, 2, 3, 4, 5, 6, 7]}\n", ": ports.eta.offset: 7 values; expected 6"),
    ("ports:\n  eta[2]: {variable: y, factor: .inf}\n", ": ports.eta[2].factor = inf: expected a finite number"),
    ("ports:\n  eta[2]: {variable: y, offset: .nan}\n", ": ports.eta[2].offset = nan: expected a finite number"),
    ("ports:\n  tau: {variable: y, factor: [1, 1, 1, 1, 1, .inf]}\n", ": ports.tau.factor = inf: expected a finite"),
    # the schema (study/validation/map_schema.json) refuses what is not a number, with its line
    ("ports:\n  tau: {variable: y, factor: [1, 1, 1, 1, 1, true]}\n", ":2: ports.tau.factor.5: True is not of type "
                                                                     "'number'"),
])
def test_a_bad_map_is_one_line_naming_the_key(tmp_path, text, words):
    path = write(tmp_path, text)
    with pytest.raises(BadInput) as e:
        ports.load_map(path)
    assert str(e.value).startswith(f"{path}{words}"), str(e.value)
    assert "\n" not in str(e.value)


def test_units_and_their_spellings():
    """docs/interfaces.md: positions in m and rad, rates in m/s and rad/s, accelerations in
    m/s2 and rad/s2, the command in N and N.m; the first three elements are the linear ones."""
    assert [ports.expected_unit(f"eta[{i}]") for i in range(1, 7)] == ["m"] * 3 + ["rad"] * 3
    assert [ports.expected_unit(f"tau[{i}]") for i in (3, 4)] == ["N", "N.m"]
    assert ports.expected_unit("eta_ddot[1]") == "m/s2" and ports.expected_unit("eta_ref_dot[6]") == "rad/s"
    assert ports.same_unit("N.m", "Nm") and ports.same_unit("m/s^2", "m/s2") and ports.same_unit("m", "m")
    assert not ports.same_unit("N", "N.m") and not ports.same_unit("rad/s2", "m/s2") and not ports.same_unit("mm", "m")


def found(findings, check):
    return [(f.ok, f.message, f.fatal) for f in findings if f.check == check]


def test_our_tdc_passes_every_static_check(tdc):
    findings = ports.static_checks(ports.controller_spec(tdc), 0.05, [0.01, 0.025])
    assert all(f.ok for f in findings), [f for f in findings if not f.ok]
    assert found(findings, "fmpy validate") == [(True, "no problems", False)]
    assert found(findings, "FMI version") == [(True, "FMI 2.0 co-simulation", False)]
    assert found(findings, "sample period") == [(True, "0.05 s = 5 plant steps of 0.01 s", False),
                                                (True, "0.05 s = 2 plant steps of 0.025 s", False)]
    assert found(findings, "capabilities") == [
        (True, "needsExecutionTool: the tool must be installed where the FMU runs", False)]  # pythonfmu's
    assert not any(f.check.startswith(("port ", "unit ", "parameter ")) for f in findings)


@pytest.mark.parametrize("period, h", [(0.05, 0.02), (0.005, 0.01), (0.0, 0.01), (0.03 + 1e-6, 0.01), (1e-12, 0.01)])
def test_a_sample_period_that_is_not_a_whole_number_of_plant_steps_is_fatal(tdc, period, h):
    """docs/validation.md: the controller's sample period is a whole number (>= 1) of the
    reference plant's RK4 steps, within 1e-9 of the ratio."""
    (finding,) = found(ports.static_checks(ports.controller_spec(tdc), period, [h]), "sample period")
    assert finding == (False, f"--sample-period {period} s is not a whole number (>= 1) of the plant's {h} s RK4 "
                              "steps", True)


def test_a_period_within_rounding_of_a_whole_number_of_steps_passes(tdc):
    (ok, message, _), = found(ports.static_checks(ports.controller_spec(tdc), 0.3, [0.1]), "sample period")
    assert ok and message == "0.3 s = 3 plant steps of 0.1 s"  # 0.3 / 0.1 = 2.9999999999999996


def test_ports_and_parameters_the_fmu_does_not_have_are_fatal_and_named(tmp_path, tdc):
    path = write(tmp_path, "ports:\n  eta[1]: et[1]\n  eta[4]: qqqqqqqq\n  eta[2]: tau[1]\n  tau[1]: eta[3]\n  tau[2]: null\n"
                           "  eta_ref[1]: acceleration_source\nparameters: {'Kp[7]': 1, delay_samples: 1.5, Kd: [1, 2], zzzzzzzz: 1}\n")
    findings = ports.static_checks(ports.controller_spec(tdc, path), 0.01, [0.01])
    from fmpy import read_model_description
    names = [v.name for v in read_model_description(str(tdc)).modelVariables]
    close = lambda name: ", ".join(difflib.get_close_matches(name, names, 3))  # the three nearest of the FMU's names
    assert found(findings, "port eta[1]") == [(False, f"{path}: eta[1] -> 'et[1]': the FMU has no such variable "
                                                      f"(close: {close('et[1]')})", True)]
    assert found(findings, "port eta[4]") == [(False, f"{path}: eta[4] -> 'qqqqqqqq': the FMU has no such variable",
                                               True)]  # nothing close: no list
    assert found(findings, "port eta[2]") == [(False, f"{path}: eta[2] -> 'tau[1]' is output; expected an input",
                                               True)]
    assert found(findings, "port tau[1]") == [(False, f"{path}: tau[1] -> 'eta[3]' is input; expected an output",
                                               True)]
    assert found(findings, "port tau[2]") == [(False, f"{path}: tau[2] is the command; it cannot be unused", True)]
    assert found(findings, "port eta_ref[1]") == [(False, f"{path}: eta_ref[1] -> 'acceleration_source' is "
                                                           "parameter; expected an input", True)]
    assert found(findings, "parameter Kp[7]") == [(False, f"{path}: parameters.Kp[7]: the FMU has no such variable "
                                                        f"(close: {close('Kp[7]')})", True)]
    assert found(findings, "parameter zzzzzzzz") == [(False, f"{path}: parameters.zzzzzzzz: the FMU has no such "
                                                             "variable", True)]  # nothing close: no list
    assert close("qqqqqqqq") == close("zzzzzzzz") == "" and close("Kp[7]").count("Kp[") == 3
    assert found(findings, "parameter delay_samples") == [
        (False, f"{path}: parameters.delay_samples: delay_samples is Integer; 1.5 is not a whole number", True)]
    assert found(findings, "parameter Kd") == []  # two elements given: each a number
    assert all(f.fatal for f in findings if not f.ok)


def test_a_unit_other_than_the_ports_is_a_warning_unless_the_map_converts_it(tmp_path, fmus):
    """The PD controller's eta[1] is in m; mapped onto eta_dot[1] (m/s) without a factor the
    unit check fails (not fatal: the run is the judge), with one it says how it converts."""
    pd = fmus["PDController"]
    path = write(tmp_path, "ports:\n  eta_dot[1]: eta[1]\n  eta_dot[2]: {variable: 'eta[2]', factor: 2.5, offset: 1}\n")
    findings = ports.static_checks(ports.controller_spec(pd, path), 0.01, [0.01])
    assert found(findings, "unit eta_dot[1]") == [
        (False, "'eta[1]' is in m, eta_dot[1] in m/s: give a factor (and offset) in the map to convert", False)]
    assert found(findings, "unit eta_dot[2]") == [
        (True, "'eta[2]' is in m, eta_dot[2] in m/s: converted by the map's factor 2.5 and offset 1", False)]


def test_an_fmu_file_that_is_not_there_or_not_an_fmu_is_fatal(tmp_path, tdc):
    spec = ports.controller_spec(tdc)
    spec.fmu = tmp_path / "none.fmu"
    assert [(f.check, f.ok, f.message, f.fatal) for f in ports.static_checks(spec, 0.01, [0.01])] == [
        ("file", False, f"{spec.fmu}: no such FMU file", True)]
    (tmp_path / "junk.fmu").write_bytes(b"not a zip")
    spec.fmu = tmp_path / "junk.fmu"
    (finding,) = ports.static_checks(spec, 0.01, [0.01])
    assert (finding.check, finding.ok, finding.fatal) == ("modelDescription", False, True)
    assert finding.message.startswith(f"{spec.fmu}: not a readable FMU: ")


def test_a_source_fmu_is_compiled_in_the_static_checks_and_one_that_does_not_compile_is_fatal(
        tmp_path, tdc, c_fmu_builder, monkeypatch):
    """A source-code FMU (FMI 3.0 section 2.4.9's sources/, tests/fmus/Scale3) is compiled
    once, before any case; one whose header lost a semicolon ends the checks there, fatal,
    with the compiler's message, and nothing is checked after it."""
    monkeypatch.setenv("TDC_COSIM_CACHE", str(tmp_path / "cache"))
    spec = ports.controller_spec(tdc)
    spec.fmu = c_fmu_builder.source_fmu("Scale3", tmp_path)
    (ok, message, fatal), = found(ports.static_checks(spec, 0.01, [0.01]), "runs here")
    assert ok and not fatal and "sources" in message
    broken = tmp_path / "broken"
    broken.mkdir()
    spec.fmu = c_fmu_builder.source_fmu("Scale3", broken, drop=("include/scale.h",))
    with zipfile.ZipFile(spec.fmu, "a") as z:
        z.writestr("sources/include/scale.h", "#define SCALE_OFFSET 0.5\nchar *scale_label(void)  /* ; lost */\n")
    findings = ports.static_checks(spec, 0.01, [0.01])
    last = findings[-1]
    assert (last.check, last.ok, last.fatal) == ("runs here", False, True)
    assert "compiling its sources failed: " in last.message and "error" in last.message
    assert [f.check for f in findings] == ["fmpy validate", "FMI version", "runs here"]


def test_an_fmu_with_nothing_that_runs_here_is_fatal(tmp_path, tdc, c_fmus):
    """Dahlquist without its binaries/ (and no sources/): no way to run it here
    (orchestration/fmi/binaries.py), the last finding, fatal, naming this platform."""
    import fmpy
    spec = ports.controller_spec(tdc)
    spec.fmu = tmp_path / "Dahlquist.fmu"
    with zipfile.ZipFile(c_fmus["Dahlquist"]) as src, zipfile.ZipFile(spec.fmu, "w") as dst:
        for info in src.infolist():
            if not info.filename.startswith("binaries/"):
                dst.writestr(info, src.read(info))
    findings = ports.static_checks(spec, 0.01, [0.01])
    last = findings[-1]
    assert (last.check, last.ok, last.fatal) == ("runs here", False, True) and len(findings) == 3
    assert fmpy.platform in last.message or fmpy.platform_tuple in last.message, last.message


def test_an_fmu_without_co_simulation_is_fatal(tdc, c_fmus):
    """The harness steps the controller as a co-simulation slave (docs/validation.md): an
    FMU of model exchange only (tests/fmus/BouncingBall) ends the checks, fatal."""
    spec = ports.controller_spec(tdc)
    spec.fmu = c_fmus["BouncingBall"]
    last = ports.static_checks(spec, 0.01, [0.01])[-1]
    assert (last.check, last.ok, last.fatal) == ("co-simulation", False, True)
    assert last.message == "BouncingBall.fmu has no co-simulation interface"


def test_the_inertia_estimate_is_the_maps_or_the_fmus_start_values(tmp_path, tdc):
    """Condition (26) reads M_bar[1..6] (or the map's inertia_parameter): given whole, given
    by element, or the FMU's start values; none where the FMU has no such six."""
    from fmpy import read_model_description
    start = [float(v.start) for v in read_model_description(str(tdc)).modelVariables if v.name.startswith("M_bar[")]
    spec = ports.controller_spec(tdc)
    assert ports.inertia_estimate(spec) == start
    spec.parameters = {"M_bar": [1, 2, 3, 4, 5, 6]}
    assert ports.inertia_estimate(spec) == [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    spec.parameters = {"M_bar[2]": 9}
    assert ports.inertia_estimate(spec) == [start[0], 9.0, *start[2:]]
    spec.parameters = {"M_bar[6]": math.inf}
    assert ports.inertia_estimate(spec) is None
    spec.parameters, spec.inertia_parameter = {}, "Kp"
    assert ports.inertia_estimate(spec) == [2.25] * 6
    spec.inertia_parameter = "tau_ma"
    assert ports.inertia_estimate(spec) is None
    assert ports.default_sample_period(tdc) == 0.01  # its DefaultExperiment's stepSize


def test_an_integer_port_may_drive_a_real_one_but_not_be_driven_by_one(tmp_path, c_fmus):
    """The master's rule (docs/scenarios.md) at the controller's ports: its Integer output may
    drive the plant's Real tau (an integer into a Real); its Integer input cannot take the
    plant's Real eta."""
    fmu = c_fmus["Feedthrough"]
    path = write(tmp_path, "ports:\n  eta[1]: int_in\n  tau[1]: int_out\n")
    findings = ports.static_checks(ports.controller_spec(fmu, path), 0.01, [0.01])
    assert found(findings, "port eta[1]") == [(False, f"{path}: eta[1] -> 'int_in' is Integer: only the same type is "
                                                      "connected, or an integer into a Real/Float64 and a Float32 into "
                                                      "a Float64 (docs/scenarios.md)", True)]
    assert found(findings, "port tau[1]") == []


def test_an_empty_map_file_maps_nothing_and_a_folder_is_no_map(tmp_path):
    """A map file with nothing in it (or only comments) leaves every port to its standard
    name, as no map does (docs/validation.md: "Without --map the standard names are
    expected"); a folder given as the map file is named so."""
    path = write(tmp_path, "# nothing mapped yet\n")
    assert ports.load_map(path) == ({}, {}, None, None)
    with pytest.raises(BadInput) as e:
        ports.load_map(tmp_path)
    assert str(e.value) == f"{tmp_path}: not a regular file; a map is a text file"


@pytest.mark.parametrize("attribute, given, words", [
    # "only one instance per FMU is possible": the harness runs every case in a process of its own
    ("canBeInstantiatedOnlyOncePerProcess", "true", "canBeInstantiatedOnlyOncePerProcess: every case runs in its "
                                                    "own process"),
    # the harness steps at one fixed period
    ("canHandleVariableCommunicationStepSize", "false", "fixed communication step: the harness never varies it"),
])
def test_a_capability_the_harness_meets_is_a_passed_finding_that_says_how(tmp_path, tdc, attribute, given, words):
    """FMI 2.0.4 section 4.3.1's capability flags, set in a copy of our TDC's description."""
    import re

    from test_fmi_world import _rewritten
    spec = ports.controller_spec(tdc)
    spec.fmu = _rewritten(tdc, tmp_path / "Flagged.fmu", lambda xml: re.sub(
        f'{attribute}="[a-z]+"'.encode(), f'{attribute}="{given}"'.encode(), xml))
    found = [(f.ok, f.message) for f in ports.static_checks(spec, 0.01, [0.01]) if f.check == "capabilities"]
    assert (True, words) in found, found
