"""Model exchange in the native plant (fmus/native: MODEL_ME, fmi2_shell.c's chapter 3
functions): one FMU, <ModelExchange> beside <CoSimulation>, its states eta and nu with
the outputs eta_dot and nu_dot as their derivatives. Checked against the co-simulation
RK4 run of the same FMU: fmpy's own model-exchange simulation (CVode) of the plant on a
constant command, and our master's model-exchange path (CVode) of the plant in the
paper's loop under the TDC; and the calls that FMI 2.0.4's table (section 3.2.3) does not
allow are refused."""
import ctypes
import subprocess
import zipfile
from pathlib import Path

import c_build
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Model, FMU2Slave, fmi2EventInfo
from fmpy.validation import validate_fmu

from fmus.native import build as native
from orchestration.resolve import resolve
from orchestration.run import simulate
from orchestration.scenario import load, load_data
from study.cli import native_swap

ROOT = Path(__file__).resolve().parent.parent
HELIX = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"
TAU = [80.0, -40.0, 30.0, 2.0, -8.0, 10.0]


@pytest.fixture(scope="module")
def plant(fmus):
    native.build(["UnderwaterVehicle"])
    return native.fmu_path("UnderwaterVehicle")


@pytest.fixture(scope="module", params=[2, 3], ids=["fmi2", "fmi3"])
def plants(fmus, request):
    """The plant's FMI 2.0 and its FMI 3.0 FMU."""
    native.build(["UnderwaterVehicle"])
    return native.fmu_path("UnderwaterVehicle", fmi=request.param)


def test_the_plant_describes_both_interfaces_and_passes_fmpy_validate(plants):
    plant = plants
    md = read_model_description(str(plant))
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.modelExchange.modelIdentifier == md.coSimulation.modelIdentifier  # one binary
    assert md.numberOfContinuousStates == 12 and md.numberOfEventIndicators == 0
    names = [(d.variable.name, d.variable.derivative.name) for d in md.derivatives]
    assert names == [(f"eta_dot[{k}]", f"eta[{k}]") for k in range(1, 7)] + \
        [(f"nu_dot[{k}]", f"nu[{k}]") for k in range(1, 7)]
    assert validate_fmu(str(plant)) == []


def test_fmpys_model_exchange_run_converges_to_the_co_simulation_rk4_run(plants):
    """The plant alone on a constant command, 20 s: fmpy's CVode on the model-exchange
    interface against the FMU's own RK4 at h = 0.0025 s (whose error is below 3e-9 here:
    h = 0.01 s differs from it by 2.2e-9). The gap is CVode's and shrinks with its
    tolerance (seen: 3.7e-6, 2.8e-8, 3.0e-9 at rtol 1e-8, 1e-10, 1e-12)."""
    signal = np.array([(0.0, *TAU)], dtype=[("time", float)] + [(f"tau[{k}]", float) for k in range(1, 7)])
    outputs = [f"eta[{k}]" for k in range(1, 7)] + [f"nu[{k}]" for k in range(1, 7)]
    kw = dict(stop_time=20.0, output_interval=0.1, input=signal, output=outputs)
    cs = simulate_fmu(str(plants), fmi_type="CoSimulation", start_values={"h": 0.0025}, **kw)
    gaps = []
    for rtol in (1e-8, 1e-12):
        me = simulate_fmu(str(plants), fmi_type="ModelExchange", relative_tolerance=rtol, **kw)
        assert np.allclose(me["time"], cs["time"], rtol=0, atol=1e-12)
        gaps.append(max(np.abs(me[n] - cs[n]).max() for n in outputs))
    assert gaps[1] < 1e-8 and gaps[1] < gaps[0] / 100, gaps
    assert np.abs(cs["eta[1]"][-1] - cs["eta[1]"][0]) > 1.0  # it moved: the comparison is not of rest


@pytest.mark.parametrize("fmi", [2, 3])
def test_our_masters_model_exchange_path_in_the_paper_loop_is_the_rk4_run_within_the_tolerances(fmus, plant, fmi):
    """The paper's loop, native, lambda = 0.01 s, 10 s: the plant integrated by the master's
    CVode (rtol 1e-10) between macro steps instead of its RK4 (seen: 6.3e-7 m at most), the
    plant's FMI 2.0 or its FMI 3.0 FMU."""
    sets = ["stop_time=10"]
    swap = {k: (str(native.fmu_path("UnderwaterVehicle", fmi=fmi)) if v == str(plant) else v)
            for k, v in native_swap().items()}
    assert str(native.fmu_path("UnderwaterVehicle", fmi=fmi)) in swap.values()
    cs = resolve(load(HELIX, sets, swap))
    me = resolve(load(HELIX, sets + ["components.plant.interface=model-exchange",
                                     "components.plant.solver={tolerance: 1.0e-10}"], swap))
    assert me.components["plant"].interface == "model-exchange"
    assert me.components["plant"].model_description.fmiVersion == f"{fmi}.0"
    a, ea = simulate(cs)
    b, eb = simulate(me)
    assert ea is None and eb is None
    (ta, va), (tb, vb) = a.recorded(), b.recorded()
    assert np.array_equal(ta, tb)
    names = [f"{c}.{v}" for c, v in cs.record]
    eta = [names.index(f"plant.eta[{k}]") for k in range(1, 7)]
    worst = np.abs(va[:, eta] - vb[:, eta]).max()
    assert worst < 1e-6, worst


def _in_mode(plant, tmp_path, mode):
    """An instance of the plant for model exchange, brought to "event" or "continuous"
    (FMI 2.0.4 section 3.2.3: exitInitializationMode leaves it in Event Mode)."""
    d = tmp_path / mode
    zipfile.ZipFile(plant).extractall(d)
    md = read_model_description(str(plant))
    fmu = FMU2Model(guid=md.guid, unzipDirectory=str(d), modelIdentifier=md.modelExchange.modelIdentifier,
                    instanceName=mode)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    if mode == "continuous":
        fmu.newDiscreteStates()
        fmu.enterContinuousTimeMode()
    fmu.dll.fmi2DoStep.argtypes = [ctypes.c_void_p, ctypes.c_double, ctypes.c_double, ctypes.c_int]
    return fmu, fmu.dll, ctypes.c_void_p(fmu.component)


def test_the_derivatives_follow_the_states_set_as_the_kinematics_says(plant, tmp_path):
    """At eta = 0 the transformation J(eta) of eq. (5) is the identity: eta_dot = nu."""
    fmu, dll, c = _in_mode(plant, tmp_path, "continuous")
    x, dx = (ctypes.c_double * 12)(), (ctypes.c_double * 12)()
    assert dll.fmi2GetContinuousStates(c, x, 12) == 0 and list(x) == [0.0] * 12
    nu = [0.3, -0.2, 0.1, 0.05, -0.04, 0.02]
    x[6:12] = nu
    assert dll.fmi2SetTime(c, ctypes.c_double(0.5)) == 0
    assert dll.fmi2SetContinuousStates(c, x, 12) == 0
    assert dll.fmi2GetDerivatives(c, dx, 12) == 0
    assert list(dx[0:6]) == nu
    assert np.abs(dx[6:12]).max() > 0  # damping and restoring act on the moving vehicle
    assert fmu.getReal([v.valueReference for v in read_model_description(str(plant)).modelVariables
                        if v.name == "eta_dot[1]"]) == [nu[0]]  # the outputs follow at once


@pytest.mark.parametrize("mode, call", [
    ("event", lambda dll, c, x: dll.fmi2SetContinuousStates(c, x, 12)),  # Continuous-Time Mode only
    ("event", lambda dll, c, x: dll.fmi2CompletedIntegratorStep(c, 1, ctypes.byref(ctypes.c_int()),
                                                                ctypes.byref(ctypes.c_int()))),
    ("continuous", lambda dll, c, x: dll.fmi2GetContinuousStates(c, x, 11)),  # nx is 12
    ("continuous", lambda dll, c, x: dll.fmi2DoStep(c, 0.0, 0.1, 1)),  # a co-simulation call
    ("continuous", lambda dll, c, x: dll.fmi2NewDiscreteStates(c, ctypes.byref(fmi2EventInfo()))),
])
def test_a_call_the_state_machine_does_not_allow_is_an_error(plant, tmp_path, mode, call):
    fmu, dll, c = _in_mode(plant, tmp_path, mode)
    assert call(dll, c, (ctypes.c_double * 12)()) == 3  # fmi2Error
    assert dll.fmi2EnterContinuousTimeMode(c) == 3  # and the instance is in its error state


def test_a_co_simulation_instance_has_no_continuous_states(plant, tmp_path):
    d = tmp_path / "cs"
    zipfile.ZipFile(plant).extractall(d)
    md = read_model_description(str(plant))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(d), modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="cs")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    dll, c = fmu.dll, ctypes.c_void_p(fmu.component)
    dll.fmi2GetContinuousStates.argtypes = [ctypes.c_void_p, ctypes.POINTER(ctypes.c_double), ctypes.c_size_t]
    assert dll.fmi2GetContinuousStates(c, (ctypes.c_double * 12)(), 12) == 3
    assert dll.fmi2EnterEventMode(c) == 3


def _c_host_rk4(fmu, tmp_path, sanitize, inputs, h, n):
    """The states after n steps of h of tests/c_host/fmi2_me_host.c's RK4 over ``fmu``'s
    model exchange, compiled from its sources/ (with ``sanitize``: host and FMU under
    -fsanitize=address,undefined, nothing reported); ``inputs``: name -> value."""
    flags = c_build.SANITIZE if sanitize else []
    folder = c_build.unpack_from_sources(fmu, tmp_path / "fmu", "ModelExchange", flags)
    exe = c_build.host("fmi2_me_host", tmp_path, flags)
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    run = subprocess.run([str(exe), str(folder), md.modelExchange.modelIdentifier, md.guid,
                          str(md.numberOfContinuousStates), repr(h), str(n),
                          *[f"{vr[name]}={value!r}" for name, value in inputs.items()]],
                         capture_output=True, text=True, env=c_build.SANITIZED_ENV, timeout=300)
    assert c_build.clean(run), run.stderr[-3000:]
    return np.array([float(v) for v in run.stdout.split()])


@pytest.mark.parametrize("sanitize", [False, True], ids=["plain", "asan-ubsan"])
def test_a_c_hosts_rk4_over_the_derivatives_is_the_fmus_own_rk4_bit_for_bit(plant, tmp_path, sanitize):
    """tests/c_host/fmi2_me_host.c integrates the model-exchange interface with the textbook
    RK4 at the plant's own h = 0.01 s, 20 s on a constant command: the same arithmetic as
    the co-simulation's RK4 (vehicle.c), so the same bits as fmpy's co-simulation run. The
    plant is compiled from its sources/ (and with -fsanitize=address,undefined, the host so
    too: nothing reported)."""
    x = _c_host_rk4(plant, tmp_path, sanitize, {f"tau[{k}]": t for k, t in enumerate(TAU, 1)}, 0.01, 2000)
    signal = np.array([(0.0, *TAU)], dtype=[("time", float)] + [(f"tau[{k}]", float) for k in range(1, 7)])
    outputs = [f"eta[{k}]" for k in range(1, 7)] + [f"nu[{k}]" for k in range(1, 7)]
    cs = simulate_fmu(str(plant), stop_time=20.0, output_interval=20.0, input=signal, output=outputs)
    assert np.array_equal(x, np.array([cs[n][-1] for n in outputs])), x - np.array([cs[n][-1] for n in outputs])


# -- the references: outputs of time alone (HelixTrajectory) and a time event (StepTrajectory)

@pytest.fixture(scope="module", params=[2, 3], ids=["fmi2", "fmi3"])
def references(fmus, request):
    native.build(["HelixTrajectory", "StepTrajectory"])
    return {n: native.fmu_path(n, fmi=request.param) for n in ("HelixTrajectory", "StepTrajectory")}


@pytest.mark.parametrize("name", ["HelixTrajectory", "StepTrajectory"])
def test_the_references_describe_model_exchange_without_states_and_pass_fmpy_validate(references, name):
    md = read_model_description(str(references[name]))
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.numberOfContinuousStates == 0 and md.numberOfEventIndicators == 0 and md.derivatives == []
    assert validate_fmu(str(references[name])) == []


def test_the_helix_for_model_exchange_is_the_papers_helix_at_every_time_the_importer_sets(references):
    """fmpy's model-exchange run, outputs at 0.013 s apart (not the co-simulation's grid),
    against fmus/common/trajectory.py's helix (the Python twin's maths) at the same times,
    through the acceleration, the cruise, the deceleration and past the stop (32 s)."""
    from fmus.common.trajectory import helix
    names = [f"eta_ref[{k}]" for k in range(1, 7)] + [f"eta_ref_dot[{k}]" for k in range(1, 7)]
    res = simulate_fmu(str(references["HelixTrajectory"]), fmi_type="ModelExchange", stop_time=40.0,
                       output_interval=0.013, output=names)
    assert len(res) > 2000
    expected = np.array([[*eta, *eta_dot] for eta, eta_dot, _ in (helix(t) for t in res["time"])])
    got = np.column_stack([res[n] for n in names])
    assert np.allclose(got, expected, rtol=0, atol=1e-12), np.abs(got - expected).max()


def test_the_step_for_model_exchange_is_a_time_event_at_t_step(references):
    """t_step = 0.505 s between output points: fmpy's run stops at the time event, and the
    output is the initial value before it, initial + amplitude from it on (the FMU's text)."""
    start = {"t_step": 0.505, "initial[1]": 1.0, "amplitude[1]": 0.5, "amplitude[6]": -0.25}
    res = simulate_fmu(str(references["StepTrajectory"]), fmi_type="ModelExchange", stop_time=1.0,
                       output_interval=0.1, start_values=start, output=["eta_ref[1]", "eta_ref[6]"])
    t = res["time"]
    assert 0.505 in t  # the importer was told of the event
    before, after = t < 0.505, t > 0.505
    assert np.all(res["eta_ref[1]"][before] == 1.0) and np.all(res["eta_ref[6]"][before] == 0.0)
    assert np.all(res["eta_ref[1]"][after] == 1.5) and np.all(res["eta_ref[6]"][after] == -0.25)
    at = np.nonzero(t == 0.505)[0]
    assert len(at) == 2 and res["eta_ref[1]"][at[0]] == 1.0 and res["eta_ref[1]"][at[1]] == 1.5  # left, right limit


def _fmi3_in_mode(tmp_path, mode):
    """The plant's FMI 3.0 FMU instantiated for model exchange, brought to "instantiated",
    "event" or "continuous" (FMI 3.0 section 2.3: exitInitializationMode leaves a
    model-exchange instance in Event Mode): the FMU object (which must outlive the calls: it
    holds the logger callback the FMU calls; dropped, the FMU calls freed memory), its raw
    library and instance."""
    from fmpy.fmi3 import FMU3Model
    path = native.fmu_path("UnderwaterVehicle", fmi=3)
    d = tmp_path / mode
    zipfile.ZipFile(path).extractall(d)
    md = read_model_description(str(path))
    fmu = FMU3Model(guid=md.guid, unzipDirectory=str(d), modelIdentifier=md.modelExchange.modelIdentifier,
                    instanceName=mode)
    fmu.instantiate()
    if mode != "instantiated":
        fmu.enterInitializationMode(startTime=0.0)
        fmu.exitInitializationMode()
    if mode == "continuous":
        fmu.updateDiscreteStates()
        fmu.enterContinuousTimeMode()
    return fmu, fmu.dll, ctypes.c_void_p(fmu.component)


B = ctypes.c_bool


@pytest.mark.parametrize("mode, call, allowed", [
    # FMI 3.0 section 2.3, Instantiated and Event Mode: the numbers of states and indicators
    ("instantiated", lambda dll, c: dll.fmi3GetNumberOfContinuousStates(c, ctypes.byref(ctypes.c_size_t())), True),
    ("event", lambda dll, c: dll.fmi3GetNumberOfEventIndicators(c, ctypes.byref(ctypes.c_size_t())), True),
    ("continuous", lambda dll, c: dll.fmi3GetNumberOfContinuousStates(c, ctypes.byref(ctypes.c_size_t())), False),
    # section 3.2, Continuous-Time Mode only
    ("event", lambda dll, c: dll.fmi3SetContinuousStates(c, (ctypes.c_double * 12)(), ctypes.c_size_t(12)), False),
    ("event", lambda dll, c: dll.fmi3SetTime(c, ctypes.c_double(0.1)), False),
    ("continuous", lambda dll, c: dll.fmi3SetTime(c, ctypes.c_double(0.1)), True),
    ("continuous", lambda dll, c: dll.fmi3CompletedIntegratorStep(c, B(True), ctypes.byref(B()), ctypes.byref(B())),
     True),
    # section 2.3, Event Mode only
    ("continuous", lambda dll, c: dll.fmi3UpdateDiscreteStates(c, *[ctypes.byref(B()) for _ in range(5)],
                                                               ctypes.byref(ctypes.c_double())), False),
    ("continuous", lambda dll, c: dll.fmi3EnterContinuousTimeMode(c), False),
    # the wrong number of states, in a state that allows the call
    ("continuous", lambda dll, c: dll.fmi3GetContinuousStates(c, (ctypes.c_double * 12)(), ctypes.c_size_t(11)),
     False),
])
def test_the_fmi3_model_exchange_state_machine_is_the_standards(tmp_path, mode, call, allowed):
    fmu, dll, c = _fmi3_in_mode(tmp_path, mode)
    assert call(dll, c) == (0 if allowed else 3)  # fmi3OK, or fmi3Error
    if not allowed:  # an error leaves the instance Terminated (section 2.3): Event Mode is no longer reachable
        assert dll.fmi3EnterContinuousTimeMode(c) == 3
    fmu.freeInstance()


# -- the thrusters: a lag state per thruster (Thrusters_<vehicle>) -------------------------

RAW = [3000.0, -2000.0, 1500.0, 200.0, -300.0, 400.0]  # beyond one RexROV thruster's 2000 N


def _rexrov_command(tau_c):
    """(T, u_c, how many saturate) of the command tau_c, from the vehicle file, by numpy's
    least squares (the allocation's definition: the least-norm u with T u = tau_c)."""
    from fmus import vehicles
    t = vehicles.load("rexrov").thrusters
    r, d = np.array(t["positions"]), np.array(t["directions"])
    T = np.vstack([d.T, np.cross(r, d).T])
    raw = np.linalg.lstsq(T, np.array(tau_c), rcond=None)[0]
    lo, hi = np.array(t["f_min"]), np.array(t["f_max"])
    return T, np.clip(raw, lo, hi), int(np.sum((raw < lo) | (raw > hi))), t["time_constant"]


@pytest.fixture(scope="module", params=[2, 3], ids=["fmi2", "fmi3"])
def thrusters(fmus, request):
    native.build(["Thrusters_rexrov", "Thrusters_bluerov2_heavy"])
    return {v: native.fmu_path(f"Thrusters_{v}", fmi=request.param) for v in ("rexrov", "bluerov2_heavy")}


def test_the_thrusters_describe_their_lag_states_and_pass_fmpy_validate(thrusters):
    md = read_model_description(str(thrusters["rexrov"]))
    assert md.modelExchange is not None and md.coSimulation is not None
    assert md.numberOfContinuousStates == 8 and md.numberOfEventIndicators == 0
    assert [(d.variable.name, d.variable.derivative.name) for d in md.derivatives] == \
        [(f"thrust_rate[{k}]", f"thrust[{k}]") for k in range(1, 9)]
    assert validate_fmu(str(thrusters["rexrov"])) == []


def test_fmpys_model_exchange_run_of_the_thrusters_is_the_first_order_lag(thrusters):
    """A constant command beyond one thruster's limit, 0.5 s (ten time constants) from rest:
    each thrust u_c (1 - e^(-t/T_u)), CVode's gap shrinking with its tolerance (seen:
    8.1e-3 N and 8.8e-7 N at rtol 1e-6 and 1e-10, of 2000 N); tau = T thrust at every
    point; the discrete outputs saturated and tau_limited = T u_c from the event iteration
    after initialization on."""
    T, u_c, beyond, T_u = _rexrov_command(RAW)
    assert beyond == 1 and T_u == 0.05
    outputs = [f"thrust[{k}]" for k in range(1, 9)] + [f"tau[{i}]" for i in range(1, 7)] + \
        [f"tau_limited[{i}]" for i in range(1, 7)] + ["saturated"]
    gaps = []
    for rtol in (1e-6, 1e-10):
        r = simulate_fmu(str(thrusters["rexrov"]), fmi_type="ModelExchange", stop_time=0.5, output_interval=0.01,
                         start_values={f"tau_c[{k}]": x for k, x in enumerate(RAW, 1)}, relative_tolerance=rtol,
                         output=outputs)
        thrust = np.column_stack([r[f"thrust[{k}]"] for k in range(1, 9)])
        exact = np.outer(1.0 - np.exp(-r["time"] / T_u), u_c)
        gaps.append(np.abs(thrust - exact).max())
        tau = np.column_stack([r[f"tau[{i}]"] for i in range(1, 7)])
        assert np.allclose(tau, thrust @ T.T, rtol=1e-12, atol=1e-9)
        assert list(r["saturated"]) == [beyond] * len(r)
        assert np.allclose(np.column_stack([r[f"tau_limited[{i}]"] for i in range(1, 7)]), T @ u_c, rtol=1e-9)
    assert gaps[1] < 1e-9 * 2000.0 * 10 and gaps[1] < gaps[0] / 1000, gaps


def test_our_masters_model_exchange_thrusters_follow_the_co_simulation_lag(thrusters, tmp_path):
    """Commands changed at 0.1 s and 0.25 s (the second within every limit): the lag state
    the master's CVode (rtol 1e-10) integrates equals, at each communication point, the
    co-simulation FMU's exact lag of the held command to 1e-8 of the largest thrust (seen:
    2.3e-6 N of 2000 N, the global error of CVode's local tolerance); the discrete outputs
    follow each change from its communication point on, as the event after new inputs
    updates them."""
    T, u_c, beyond, _ = _rexrov_command(RAW)
    small = [10.0, 0.0, -5.0, 0.0, 1.0, 0.0]
    runs = {}
    for interface in ("co-simulation", "model-exchange"):
        comp = {"fmu": str(thrusters["rexrov"]), "interface": interface}
        if interface == "model-exchange":
            comp["solver"] = {"tolerance": 1e-10}
        data = {"start_time": 0.0, "stop_time": 0.5, "step": 0.01, "components": {"thr": comp},
                "changes": [{"at": 0.1, "set": {f"thr.tau_c[{k}]": x for k, x in enumerate(RAW, 1)}},
                            {"at": 0.25, "set": {f"thr.tau_c[{k}]": x for k, x in enumerate(small, 1)}}],
                "record": [f"thr.thrust[{k}]" for k in range(1, 9)] + ["thr.saturated", "thr.tau_limited[1]"]}
        s = resolve(load_data(data, tmp_path, interface))
        series, error = simulate(s)
        assert error is None, error
        runs[interface] = series.recorded()
    (tc, vc), (tm, vm) = runs["co-simulation"], runs["model-exchange"]
    assert np.array_equal(tc, tm)
    largest = np.abs(vc[:, :8]).max()
    assert np.abs(vm[:, :8] - vc[:, :8]).max() < 1e-8 * largest and largest > 1000.0
    k = np.rint(tm / 0.01).astype(int)
    assert vm[:, 8].tolist() == np.where((k >= 10) & (k < 25), beyond, 0).tolist()
    assert np.allclose(vm[k == 20, 9], (T @ u_c)[0], rtol=1e-9)


def test_model_exchange_refuses_thrusters_without_a_lag_in_one_line(thrusters, tmp_path):
    """BlueROV2 Heavy's thrusters have no lag (time_constant 0): no state to integrate."""
    data = {"start_time": 0.0, "stop_time": 0.1, "step": 0.01,
            "components": {"thr": {"fmu": str(thrusters["bluerov2_heavy"]), "interface": "model-exchange"}}}
    series, error = simulate(resolve(load_data(data, tmp_path, "nolag")))
    assert error is not None
    message = str(error)
    assert "model exchange needs time_constant > 0" in message and "\n" not in message.strip(), message


@pytest.mark.parametrize("sanitize", [False, True], ids=["plain", "asan-ubsan"])
def test_a_c_hosts_rk4_over_the_thrusters_is_rk4_of_the_lag_exactly(fmus, tmp_path, sanitize):
    """tests/c_host/fmi2_me_host.c, RK4 at h = 0.01 s for 0.5 s, on the thrusters compiled
    from their sources/ (and with the sanitizers: nothing reported): RK4 of the linear
    T_u x' = u_c - x multiplies x - u_c by R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, z = -h/T_u,
    per step, so x_50 = u_c (1 - R^50): to 1e-9 N."""
    native.build(["Thrusters_rexrov"])
    x = _c_host_rk4(native.fmu_path("Thrusters_rexrov"), tmp_path, sanitize,
                    {f"tau_c[{k}]": t for k, t in enumerate(RAW, 1)}, 0.01, 50)
    _, u_c, _, T_u = _rexrov_command(RAW)
    z = -0.01 / T_u
    R = 1 + z + z ** 2 / 2 + z ** 3 / 6 + z ** 4 / 24
    assert len(x) == 8 and np.abs(x - u_c * (1 - R ** 50)).max() < 1e-9
