"""The master's core (orchestration/algorithm.py, execution.py, the FMI layer's values)
against sequences computed by hand: C integrators (tests/fmus/StateSpace3.c with n = 1,
A = 0, B = 1: x_{k+1} = x_k + h u_k, y = x) in chains whose values each schedule fixes.
Everything runs in this process on C FMUs, so it is fast and a mutation run sees it
(docs/testing.md)."""
import numpy as np
import pytest

from orchestration.algorithm import GaussSeidel
from orchestration.errors import BadInput
from orchestration.execution import Execution
from orchestration.fmi import load as load_slave
from orchestration.loops import order_with_loops, tears
from orchestration.observer import TimeSeries
from orchestration.resolve import resolve
from orchestration.run import build_execution, step_through
from orchestration.scenario import load

H = 0.1
N = 8  # macro steps


def integrator(c_fmus, x0=0.0, u=0.0, **extra):
    entry = {"fmu": str(c_fmus["StateSpace3"]), "parameters": {"n": 1, "A": [[0.0]], "B": [[1.0]], "x0": [x0], "u": [u]}}
    entry.update(extra)
    return entry


def scenario(tmp_path, components, connections, algorithm="gauss-seidel", steps=N, record=None, **top):
    import yaml
    data = {"step": H, "stop_time": steps * H, "algorithm": algorithm, "components": components,
            "connections": connections, **top}
    if record:
        data["record"] = record
    path = tmp_path / f"s{len(list(tmp_path.iterdir()))}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))  # the listing order is the test's
    return resolve(load(path))


def python_loop(resolved, **kw):
    """step_through on the Python step loop (algorithm.py, execution.py: the code this file
    checks); the compiled core, which steps most of these executions by default, gives the
    same bits (tests/test_core.py)."""
    return step_through(resolved, core="python", **kw)


def run(tmp_path, components, connections, *args, stepping="plain", fmus=None, **kw):
    """The recorded rows by name. ``stepping="general"``: beside an algebraic loop (fmus: the
    c_fmus fixture), so that Gauss-Seidel takes its general step, not the specialized one."""
    if stepping == "general":
        components, connections, kw = beside_a_loop(fmus, components, connections, kw)
    series, error, _ = python_loop(scenario(tmp_path, components, connections, *args, **kw))
    assert error is None, error
    t, rows = series.recorded()
    r = {n: rows[:, i] for i, n in enumerate(series.names)}
    if stepping == "general":  # y = 0.5 y' + 1 twice over: y = 2 at every point, by hand
        assert np.allclose(r["la.y"], 2.0, rtol=1e-12) and np.allclose(r["lb.y"], 2.0, rtol=1e-12)
    return t, r


def beside_a_loop(fmus, components, connections, kw):
    """Two affine blocks (tests/fmus/Affine.c) feeding each other, listed first and tied to
    nothing else: the general step (GaussSeidel._plain_plan gives () only where there is a
    loop, and none is solved where an order is given) steps every other component, which
    computes what it computes alone."""
    affine = {"fmu": str(fmus["Affine"]), "parameters": {"k": 0.5, "b": 1.0}}
    kw = {**kw, "loops": {"solver": "newton"}}
    if "record" in kw:
        kw["record"] = ["la.y", "lb.y", *kw["record"]]
    return {"la": affine, "lb": dict(affine), **components}, ["la.y -> lb.u", "lb.y -> la.u", *connections], kw


STEPS = pytest.mark.parametrize("stepping", ["plain", "general"])
ALGORITHMS_AND_STEPS = pytest.mark.parametrize("algorithm, stepping", [("gauss-seidel", "plain"),
                                                                   ("gauss-seidel", "general"), ("jacobi", "plain")])


def ramp(k):
    """a.y at tick k: a integrates u = 1 from 0."""
    return k * H


def test_every_component_is_told_the_runs_start_and_stop_time(c_fmus, tmp_path, monkeypatch):
    """FMI 2.0.4 section 4.2.1 (fmi2SetupExperiment's stopTime) and FMI 3.0 section 2.3.4
    (fmi3EnterInitializationMode's stopTime): the run's end as the master's ticks make it,
    t_N = t_0 + N h, told to each FMU (the shells' trace, tests/fmus/shells.h)."""
    trace = tmp_path / "trace.txt"
    monkeypatch.setenv("TEST_FMU_TRACE", str(trace))
    run(tmp_path, {"a": integrator(c_fmus, u=1.0), "d": {"fmu": str(c_fmus["Dahlquist"])}}, [],
        start_time=0.2, stop_time=0.2 + N * H)
    told = [line for line in trace.read_text().splitlines() if " initialize " in line]
    assert told == [f"{name} initialize from {0.2:.17g} to {0.2 + N * H:.17g}" for name in ("a", "d")]


def test_a_slave_that_fails_to_terminate_is_reported_and_the_others_are_still_shut_down(c_fmus, tmp_path,
                                                                                        monkeypatch):
    """Execution.close: a's fmi2Terminate fails (fail_call 7, tests/fmus/hooks.h); its error
    is returned, a is still freed (FMI 2.0.4 section 2.1.3: fmi2FreeInstance is allowed in
    every state), and b after it is terminated and freed."""
    trace = tmp_path / "trace.txt"
    monkeypatch.setenv("TEST_FMU_TRACE", str(trace))
    dahlquist = {"fmu": str(c_fmus["Dahlquist"])}
    ex = build_execution(scenario(tmp_path, {"a": {**dahlquist, "parameters": {"fail_call": 7}}, "b": dahlquist}, []))
    try:
        ex.initialize()
        ex.run()
    finally:
        errors = ex.close()
    assert len(errors) == 1 and "fmi2Terminate" in str(errors[0]), errors
    assert [line for line in trace.read_text().splitlines() if " initialize " not in line] == [
        "a instantiate", "b instantiate", "a free", "b terminate", "b free"]


def test_a_run_in_two_parts_is_the_run_in_one(c_fmus, tmp_path):
    """Execution.run(end=3), then run(start=3) (how a checkpoint splits a run,
    orchestration/checkpoint.py): 3 ticks, then the rest; the rows are b_{k+1} = b_k + h a_k
    throughout, as one run gives them."""
    resolved = scenario(tmp_path, {"a": integrator(c_fmus, u=1.0), "b": integrator(c_fmus)}, ["a.y -> b.u"])
    ex = build_execution(resolved)
    series = TimeSeries([("a", "y[1]"), ("b", "y[1]")])
    ex.add_observer(series)
    try:
        ex.initialize()
        assert ex.run(end=3) == 3 and series.rows == 4  # t_0 .. t_3
        # what a checkpoint keeps of b besides its FMU's state: its output y at t_3, its input u
        # as the last step (from t_2) took it, its row of t_3; and of a (u unconnected) y and row
        b3 = H * (ramp(0) + ramp(1) + ramp(2))
        assert np.allclose(np.array(ex.buffers()["b"]), [[b3], [ramp(2)], [b3]], rtol=1e-14, atol=0)
        assert np.allclose(np.array(ex.buffers()["a"]), [[ramp(3)], [ramp(3)]], rtol=1e-14, atol=0)
        assert ex.run(start=3) == N and series.rows == N + 1
    finally:
        ex.close()
    b = [0.0]
    for k in range(N):
        b.append(b[-1] + H * ramp(k))
    assert np.allclose(series.column("a.y[1]"), [ramp(k) for k in range(N + 1)], rtol=1e-14, atol=1e-15)
    assert np.allclose(series.column("b.y[1]"), b, rtol=1e-14, atol=1e-15)


def test_time_runs_on_integer_ticks(c_fmus, tmp_path):
    t, _ = run(tmp_path, {"a": integrator(c_fmus, u=1.0)}, [], steps=30)
    assert t.tolist() == [k * H for k in range(31)]  # t_k = t_0 + k H, not a running sum of H


@ALGORITHMS_AND_STEPS
def test_continuous_components_step_with_their_sources_values_of_t_k(c_fmus, tmp_path, algorithm, stepping):
    """a -> b -> c, none sampled: each steps from t_k with the outputs of t_k (known before
    the step), under either algorithm: b_{k+1} = b_k + h a_k, c_{k+1} = c_k + h b_k."""
    _, r = run(tmp_path, {"a": integrator(c_fmus, u=1.0), "b": integrator(c_fmus), "c": integrator(c_fmus, x0=2.0)},
               ["a.y -> b.u", "b.y -> c.u"], algorithm, stepping=stepping, fmus=c_fmus)
    a, b, c = [0.0], [0.0], [2.0]
    for k in range(N):
        a.append(a[-1] + H * 1.0), b.append(b[-1] + H * a[k]), c.append(c[-1] + H * b[k])
    for name, x in (("a", a), ("b", b), ("c", c)):
        assert np.allclose(r[f"{name}.y[1]"], x, rtol=1e-14, atol=1e-15), name


@STEPS
def test_gauss_seidel_passes_a_sampled_output_on_within_the_step(c_fmus, tmp_path, stepping):
    """b sampled: its output after doStep(t_k) is its sample of t_k; c reads it at t_k.
    Rows: b's after its step, c's before its own."""
    _, r = run(tmp_path, {"a": integrator(c_fmus, u=1.0), "b": integrator(c_fmus, sampled=True), "c": integrator(c_fmus)},
               ["a.y -> b.u", "b.y -> c.u"], stepping=stepping, fmus=c_fmus)
    xb, xc, rows_b, rows_c = 0.0, 0.0, [], []
    for k in range(N + 1):
        if k < N:
            xb = xb + H * ramp(k)       # b's step at t_k, with a's value of t_k
        rows_b.append(xb)
        rows_c.append(xc)
        xc = xc + H * xb                # c steps from t_k with b's sample of t_k
    assert np.allclose(r["b.y[1]"], rows_b, rtol=1e-14, atol=1e-15)
    assert np.allclose(r["c.y[1]"], rows_c, rtol=1e-14, atol=1e-15)


def test_jacobi_gives_a_sampled_output_one_step_later(c_fmus, tmp_path):
    """Jacobi: every component reads the outputs held before anyone steps; a sampled b's
    row k is its output before its step at t_k."""
    _, r = run(tmp_path, {"a": integrator(c_fmus, u=1.0), "b": integrator(c_fmus, sampled=True), "c": integrator(c_fmus)},
               ["a.y -> b.u", "b.y -> c.u"], "jacobi")
    xb, xc, rows_b, rows_c = 0.0, 0.0, [], []
    for k in range(N + 1):
        rows_b.append(xb), rows_c.append(xc)
        xb, xc = xb + H * ramp(k), xc + H * xb  # both with the values held at t_k
    assert np.allclose(r["b.y[1]"], rows_b, rtol=1e-14, atol=1e-15)
    assert np.allclose(r["c.y[1]"], rows_c, rtol=1e-14, atol=1e-15)


@STEPS
def test_the_listing_order_does_not_change_gauss_seidel(c_fmus, tmp_path, stepping):
    """c listed before the sampled b it reads: the derived order still puts b first."""
    comps = {"c": integrator(c_fmus), "b": integrator(c_fmus, sampled=True), "a": integrator(c_fmus, u=1.0)}
    _, r1 = run(tmp_path, comps, ["a.y -> b.u", "b.y -> c.u"], stepping=stepping, fmus=c_fmus)
    comps = {"a": comps["a"], "b": comps["b"], "c": comps["c"]}
    _, r2 = run(tmp_path, comps, ["a.y -> b.u", "b.y -> c.u"])
    for n in ("b.y[1]", "c.y[1]"):
        assert np.array_equal(r1[n], r2[n])


def test_a_given_order_is_kept_even_when_it_delays(c_fmus, tmp_path):
    """order: [c, b, a]: c takes its input before the sampled b has stepped: b's sample of
    t_(k-1) (what docs/scenarios.md says 'order' is for: a delay that is meant)."""
    comps = {"a": integrator(c_fmus, u=1.0), "b": integrator(c_fmus, sampled=True), "c": integrator(c_fmus)}
    _, r = run(tmp_path, comps, ["a.y -> b.u", "b.y -> c.u"], order=["c", "b", "a"])
    xb, xc, rows_c = 0.0, 0.0, []
    for k in range(N + 1):
        rows_c.append(xc)
        held = xb
        if k < N:
            xb = xb + H * ramp(k)
        xc = xc + H * held
    assert np.allclose(r["c.y[1]"], rows_c, rtol=1e-14, atol=1e-15)


def test_under_jacobi_a_given_order_is_the_order_of_the_first_inputs(c_fmus, tmp_path):
    """a (y = 5) -> f1 -> f2, affine blocks with y = u, listed backward. Jacobi sets the
    inputs of t_0 in its order (Execution.initialize): with order [a, f1, f2] the chain is
    5 from t_0 on; in the listing order f2 takes f1's output before f1 has its input, 0 at
    t_0, and 5 one step later."""
    def affine(**p):
        return {"fmu": str(c_fmus["Affine"]), "parameters": {"k": 1.0, **p}}
    comps = {"f2": affine(), "f1": affine(), "a": affine(k=0.0, b=5.0)}
    conns = ["a.y -> f1.u", "f1.y -> f2.u"]
    _, given = run(tmp_path, comps, conns, "jacobi", order=["a", "f1", "f2"], record=["f2.y"])
    _, listed = run(tmp_path, comps, conns, "jacobi", record=["f2.y"])
    assert given["f2.y"].tolist() == [5.0] * (N + 1)
    assert listed["f2.y"].tolist() == [0.0] + [5.0] * N


@ALGORITHMS_AND_STEPS
def test_a_step_multiple_steps_every_n_ticks_with_n_h_and_holds_between(c_fmus, tmp_path, algorithm, stepping):
    """b with step_multiple 3 steps at ticks 0, 3, 6 with 3 h, from a's value there; its
    row holds in between. c, after b, steps at every tick all the same."""
    _, r = run(tmp_path, {"a": integrator(c_fmus, u=1.0), "b": integrator(c_fmus, step_multiple=3),
                          "c": integrator(c_fmus, u=-1.0)},
               ["a.y -> b.u"], algorithm, steps=9, stepping=stepping, fmus=c_fmus)
    xb, rows = 0.0, []
    for k in range(10):
        rows.append(xb)
        if k % 3 == 0 and k < 9:
            xb = xb + 3 * H * ramp(k)
    assert np.allclose(r["b.y[1]"], rows, rtol=1e-14, atol=1e-15)
    assert np.allclose(r["a.y[1]"], [ramp(k) for k in range(10)], rtol=1e-14, atol=1e-15)
    assert np.allclose(r["c.y[1]"], [-ramp(k) for k in range(10)], rtol=1e-14, atol=1e-15)


@STEPS
def test_a_sampled_step_multiple_is_recorded_after_its_step_and_held(c_fmus, tmp_path, stepping):
    _, r = run(tmp_path, {"a": integrator(c_fmus, u=1.0), "b": integrator(c_fmus, step_multiple=2, sampled=True)},
               ["a.y -> b.u"], steps=6, stepping=stepping, fmus=c_fmus)
    xb, rows = 0.0, []
    for k in range(7):
        if k % 2 == 0 and k < 6:
            xb = xb + 2 * H * ramp(k)
        rows.append(xb)
    assert np.allclose(r["b.y[1]"], rows, rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_a_connection_applies_its_factor_and_offset(c_fmus, tmp_path, algorithm):
    """input = factor * output + offset, at every tick: b_{k+1} = b_k + h (2 a_k + 0.5)."""
    _, r = run(tmp_path, {"a": integrator(c_fmus, u=1.0), "b": integrator(c_fmus)},
               [{"from": "a.y", "to": "b.u", "factor": 2.0, "offset": 0.5}], algorithm, record=["b.u", "b.y"])
    b = [0.0]
    for k in range(N):
        b.append(b[-1] + H * (2.0 * ramp(k) + 0.5))
    assert np.allclose(r["b.y[1]"], b, rtol=1e-14, atol=1e-15)
    held = [2.0 * ramp(k) + 0.5 for k in range(N)]
    assert np.allclose(r["b.u[1]"], held + held[-1:], rtol=1e-14, atol=1e-15)  # t_N: nothing steps, it holds


@pytest.mark.parametrize("factor, offset", [(1.0, -1.0), (1.0, 1.0), (2.0, 0.0), (0.0, 0.0), (1.0, 0.0)])
def test_only_factor_one_and_offset_zero_is_the_identity(c_fmus, tmp_path, factor, offset):
    _, r = run(tmp_path, {"a": integrator(c_fmus, u=1.0), "b": integrator(c_fmus)},
               [{"from": "a.y", "to": "b.u", "factor": factor, "offset": offset}], record=["b.u"])
    held = [factor * ramp(k) + offset for k in range(N)]
    assert np.allclose(r["b.u[1]"], held + held[-1:], rtol=1e-14, atol=1e-15)


def test_two_sources_into_one_component_keep_their_own_values(c_fmus, tmp_path):
    """c.u[1] from a (u = 1), c.u[2] from b (u = -2): links grouped per pair of ports."""
    two = {"n": 2, "A": [[0.0, 0.0], [0.0, 0.0]], "B": [[1.0, 0.0], [0.0, 1.0]], "x0": [0.0, 0.0], "u": [0.0, 0.0]}
    _, r = run(tmp_path, {"a": integrator(c_fmus, u=1.0), "b": integrator(c_fmus, u=-2.0),
                          "c": {"fmu": str(c_fmus["StateSpace3"]), "parameters": two}},
               ["a.y -> c.u[1]", "b.y -> c.u[2]"], record=["c.u"])
    assert np.allclose(r["c.u[1]"][:N], [ramp(k) for k in range(N)], rtol=1e-14, atol=1e-15)
    assert np.allclose(r["c.u[2]"][:N], [-2.0 * ramp(k) for k in range(N)], rtol=1e-14, atol=1e-15)


@STEPS
def test_a_feedthrough_component_follows_its_inputs_at_every_point_the_last_included(c_fmus, tmp_path, stepping):
    """Feedthrough (real_out = real_in, int_out = int_in, continuous, not sampled) after a
    and with int_in from a file: its outputs at t_k are its inputs at t_k, and at t_N too,
    where nothing steps (GaussSeidel.finish)."""
    (tmp_path / "i.csv").write_text('"time","int_in"\n0.0,3\n0.5,7\n')
    _, r = run(tmp_path, {"a": integrator(c_fmus, u=1.0),
                          "ft": {"fmu": str(c_fmus["Feedthrough"]), "input_file": str(tmp_path / "i.csv")}},
               ["a.y[1] -> ft.real_in"], record=["a.y", "ft.real_out", "ft.int_out"], stepping=stepping, fmus=c_fmus)
    assert np.array_equal(r["ft.real_out"], r["a.y[1]"])
    assert r["ft.int_out"].tolist() == [3.0 if k * H < 0.5 - 1e-9 else 7.0 for k in range(N + 1)]


def test_the_recording_row_is_the_output_buffer_only_for_a_single_float64_port_after_its_step(c_fmus, tmp_path):
    """Component.settle_row: a sampled component whose numeric outputs are one Float64 port
    records from that port's buffer; a sampled one with an Integer port, one with two
    types, or one recorded before its step, copies (docs/performance.md). The values are the
    same either way; this checks the choice."""
    comps = {"a": integrator(c_fmus, u=1.0, sampled=True), "b": integrator(c_fmus),
             "n": {"fmu": str(c_fmus["Counter"]), "sampled": True},
             "ft": {"fmu": str(c_fmus["Feedthrough"]), "sampled": True}}
    resolved = scenario(tmp_path, comps, ["a.y[1] -> ft.real_in", "n.counter -> ft.int_in"],
                        record=["a.y", "b.y", "n.counter", "ft.real_out", "ft.int_out"])
    series, error, _ = python_loop(resolved)
    assert error is None
    ex = build_execution(resolved)
    try:
        ex.initialize()
        buffers = {name: c.row_is_buffer for name, c in ex.components.items()}
    finally:
        ex.close()
    assert buffers == {"a": True, "b": False, "n": False, "ft": False}
    t, rows = series.recorded()
    col = {n: rows[:, i] for i, n in enumerate(series.names)}
    assert np.array_equal(col["ft.real_out"], col["a.y[1]"]) and np.array_equal(col["ft.int_out"], col["n.counter"])


def test_a_recorded_input_is_the_value_the_component_stepped_with(c_fmus, tmp_path):
    """Row k of a connected input: the value set at t_k, under Gauss-Seidel from a sampled
    source's new sample."""
    _, r = run(tmp_path, {"a": integrator(c_fmus, u=1.0, sampled=True), "b": integrator(c_fmus)},
               ["a.y -> b.u"], record=["a.y", "b.u"])
    assert np.array_equal(r["b.u[1]"], r["a.y[1]"])
    assert np.allclose(r["a.y[1]"], [ramp(min(k + 1, N)) for k in range(N + 1)], rtol=1e-14, atol=1e-15)


def test_an_output_into_two_inputs_and_two_outputs_into_one_component(c_fmus, tmp_path):
    """a.y -> b.u[1] and -> b.u[2]; b.y[2] -> c.u[1] with c's u[2] its parameter: links
    grouped per pair of ports keep each element's place."""
    two = {"n": 2, "A": [[0.0, 0.0], [0.0, 0.0]], "B": [[1.0, 0.0], [0.0, 1.0]], "x0": [0.0, 0.0], "u": [0.0, 0.0]}
    b = {"fmu": str(c_fmus["StateSpace3"]), "parameters": dict(two)}
    c = {"fmu": str(c_fmus["StateSpace3"]), "parameters": {**two, "u": [0.0, 3.0]}}
    _, r = run(tmp_path, {"a": integrator(c_fmus, u=1.0), "b": b, "c": c},
               [{"from": "a.y", "to": "b.u[1]", "factor": 1.0}, {"from": "a.y", "to": "b.u[2]", "factor": -1.0},
                "b.y[2] -> c.u[1]"])
    b1, b2, c1, c2 = [0.0], [0.0], [0.0], [0.0]
    for k in range(N):
        b1.append(b1[-1] + H * ramp(k)), b2.append(b2[-1] - H * ramp(k))
        c1.append(c1[-1] + H * b2[k]), c2.append(c2[-1] + H * 3.0)
    for name, x in (("b.y[1]", b1), ("b.y[2]", b2), ("c.y[1]", c1), ("c.y[2]", c2)):
        assert np.allclose(r[name], x, rtol=1e-13, atol=1e-15), name


@ALGORITHMS_AND_STEPS
def test_inputs_from_a_file_are_set_at_each_tick_beside_a_connection(c_fmus, tmp_path, algorithm, stepping):
    """b.u[1] from a CSV (linear between its rows: u = 1 + 5 t up to 0.4 s, then 3), b.u[2]
    connected to a: b_{k+1} = b_k + h u_k, u_k the file's value at t_k."""
    (tmp_path / "u.csv").write_text('"time","u[1]"\n0.0,1.0\n0.4,3.0\n')
    two = {"n": 2, "A": [[0.0, 0.0], [0.0, 0.0]], "B": [[1.0, 0.0], [0.0, 1.0]], "x0": [0.0, 0.0], "u": [0.0, 0.0]}
    b = {"fmu": str(c_fmus["StateSpace3"]), "parameters": two, "input_file": str(tmp_path / "u.csv")}
    _, r = run(tmp_path, {"a": integrator(c_fmus, u=1.0), "b": b}, ["a.y -> b.u[2]"], algorithm, stepping=stepping, fmus=c_fmus)
    b1, b2 = [0.0], [0.0]
    for k in range(N):
        b1.append(b1[-1] + H * (1.0 + 5.0 * k * H if k * H < 0.4 else 3.0)), b2.append(b2[-1] + H * ramp(k))
    assert np.allclose(r["b.y[1]"], b1, rtol=1e-13, atol=1e-15)
    assert np.allclose(r["b.y[2]"], b2, rtol=1e-13, atol=1e-15)


@STEPS
def test_an_fmu_that_asks_to_stop_ends_the_run_at_the_end_of_that_macro_step(c_fmus, tmp_path, stepping):
    """Counter asks to stop when floor(t + h) reaches stop_at = 3; at h = 0.5 that is the
    step from 2.5 s: the last row is t = 3 s, every component stepped to it."""
    t, r = run(tmp_path, {"n": {"fmu": str(c_fmus["Counter"]), "parameters": {"stop_at": 3}},
                          "a": integrator(c_fmus, u=1.0)}, [], step=0.5, stop_time=10.0, stepping=stepping,
               fmus=c_fmus)
    assert t.tolist() == [0.5 * k for k in range(7)]
    assert r["n.counter"].tolist() == [0, 0, 1, 1, 2, 2, 3]
    assert np.allclose(r["a.y[1]"], t, rtol=1e-14, atol=1e-15)


@pytest.mark.parametrize("stepping, core", [("plain", "python"), ("general", "python"), ("plain", "c")])
@pytest.mark.parametrize("other", [{}, {"b": {"step_multiple": 2}}], ids=["b every tick", "b every 2"])
def test_a_sampled_fmu_that_asks_to_stop_is_recorded_after_its_step_and_named(c_fmus, tmp_path, other, stepping,
                                                                              core):
    """Counter, sampled, asks to stop when floor(t + h) reaches 3: its rows are its samples
    (after each step), the run ends at 3 s and says who asked; b beside it with a step
    multiple or without, in either Gauss-Seidel step, and in the compiled core, which hands
    the step back to the Python loop after the stop (GaussSeidel.resume: Counter's Integer
    row is a copy, not its buffer)."""
    comps = {"n": {"fmu": str(c_fmus["Counter"]), "parameters": {"stop_at": 3}, "sampled": True},
             "b": integrator(c_fmus, u=1.0, **other.get("b", {}))}
    comps, conns, top = beside_a_loop(c_fmus, comps, [], {}) if stepping == "general" else (comps, [], {})
    report = {}
    series, error, stopped = step_through(scenario(tmp_path, comps, conns, step=0.5, stop_time=10.0, **top),
                                          core=core, report=report)
    assert report["core"]["path"] == core
    t, rows = series.recorded()
    assert error is None and t.tolist() == [0.5 * k for k in range(7)]
    assert rows[:, series.names.index("n.counter")].tolist() == [0, 1, 1, 2, 2, 3, 3]  # floor(t_k + h)
    m = other.get("b", {}).get("step_multiple", 1)
    xb, expected = 0.0, []
    for k in range(7):
        expected.append(xb)
        if k % m == 0 and k < 6:
            xb += m * 0.5 * 1.0
    assert np.allclose(rows[:, series.names.index("b.y[1]")], expected, rtol=1e-14, atol=1e-15)
    assert stopped == "component 'n' asked to end the simulation (last successful time 3 s); the run ends at t = 3 s"


def test_the_usual_loop_takes_the_specialized_step_and_an_unusual_one_the_general(c_fmus, tmp_path):
    """The specialized Gauss-Seidel step (docs/performance.md) is chosen at the first step
    for an execution without algebraic loops (a step multiple included), and not for one
    with a loop (two affine feedthrough blocks that feed each other)."""
    affine = {"fmu": str(c_fmus["Affine"]), "parameters": {"k": 0.5, "c3": 0.0, "b": 1.0, "slope": 2.0}}
    for comps, conns, plain in (
            ({"a": integrator(c_fmus, u=1.0), "b": integrator(c_fmus, step_multiple=2)}, ["a.y -> b.u"], True),
            ({"a": affine, "b": dict(affine)}, ["a.y -> b.u", "b.y -> a.u"], False)):
        resolved = scenario(tmp_path, comps, conns, **({} if plain else {"loops": {"solver": "newton"}}))
        ex = build_execution(resolved)
        try:
            ex.initialize()
            assert ex.algorithm.plain is None  # not before the first step
            ex.algorithm.step(0)
            assert bool(ex.algorithm.plain) is plain and isinstance(ex.algorithm.plain, tuple)
        finally:
            ex.close()


def test_an_execution_built_by_hand_steps_in_its_listing_order(c_fmus):
    """GaussSeidel() without an order: the components as added; b samples a's output of t_k."""
    from fmpy import read_model_description

    from orchestration.fmi.arrays import shapes
    path = c_fmus["StateSpace3"]
    one = shapes(read_model_description(str(path)), {"n": 1})
    ex = Execution(0.0, H, 3, GaussSeidel())
    for name, sampled in (("a", False), ("b", True)):
        ex.add_component(name, load_slave(path, name, shapes=one), sampled=sampled)
    ex.connect("a", "y[1]", "b", "u[1]")
    ex.components["b"].need_output("y[1]")
    series = TimeSeries([("b", "y[1]")])
    ex.add_observer(series)
    values = {"n": 1, "A[1,1]": 0.0, "B[1,1]": 1.0, "x0[1]": 0.0}
    try:
        ex.initialize({"a": {**values, "u[1]": 1.0}, "b": values})
        assert ex.run() == 3
        expected = [H * 0.0, H * (0.0 + H), H * (0.0 + H + 2 * H), H * (0.0 + H + 2 * H)]  # b's samples; t_3 holds
        assert np.allclose(series.column("b.y[1]"), expected, rtol=1e-14, atol=1e-16)
    finally:
        ex.close()


def test_the_order_puts_each_destination_after_its_sources_and_keeps_ties_listed():
    names = ["d", "c", "b", "a"]
    assert order_with_loops(names, []) == (names, [])
    assert order_with_loops(names, [("a", "b", "a.y -> b.u"), ("b", "c", "b.y -> c.u")]) == (["d", "a", "b", "c"], [])
    assert order_with_loops(["x", "y", "z"], [("z", "x", "z.o -> x.i")]) == (["y", "z", "x"], [])


def test_a_cycle_is_a_loop_whose_members_come_together_after_what_feeds_it():
    """d feeds a, a feeds the cycle b <-> c: the loop is b, c, placed after a; d, which
    nothing feeds, first (the order of names), then a."""
    order, loops = order_with_loops(["a", "b", "c", "d"], [("d", "a", "d.y -> a.u"), ("a", "b", "a.y -> b.u"),
                                                          ("b", "c", "b.y -> c.u"), ("c", "b", "c.y -> b.v")])
    assert order == ["d", "a", "b", "c"] and loops == [["b", "c"]]


def test_loops_are_the_strongly_connected_components_and_a_self_loop_is_one():
    """Two cycles joined one way (a <-> b -> c <-> d), and e feeding itself: three loops, by
    hand; each torn at the connections into a member from one at the same or a later place."""
    constraints = [("a", "b", "a>b"), ("b", "a", "b>a"), ("b", "c", "b>c"), ("c", "d", "c>d"), ("d", "c", "d>c"),
                   ("e", "e", "e>e")]
    order, loops = order_with_loops(["d", "c", "e", "b", "a"], constraints)
    assert sorted(loops) == [["b", "a"], ["d", "c"], ["e"]]
    assert order.index("a") > order.index("b") and order.index("c") > order.index("a")
    assert tears(["b", "a"], constraints) == ["a>b"] and tears(["e"], constraints) == ["e>e"]
    assert tears(["d", "c"], constraints) == ["c>d"]


def test_progress_is_told_each_macro_step_done_or_each_block_of_the_compiled_core(c_fmus, tmp_path):
    """The Python loop after every macro step; the core (orchestration/core) after each block
    of at most core.BLOCK steps."""
    from orchestration import core
    for which, expected in (("python", list(range(1, N + 1))), ("c", [N])):
        seen = []
        series, error, _ = step_through(scenario(tmp_path, {"a": integrator(c_fmus, u=1.0)}, []),
                                        progress=seen.append, core=which)
        assert error is None and seen == expected
    seen = []
    step_through(scenario(tmp_path, {"a": integrator(c_fmus, u=1.0)}, [], steps=600), progress=seen.append, core="c")
    assert seen == [core.BLOCK, 2 * core.BLOCK, 600]


@pytest.mark.parametrize("algorithm", ["gauss-seidel", "jacobi"])
def test_an_input_file_sets_the_initial_inputs_of_a_feedthrough_component(c_fmus, tmp_path, algorithm):
    """real_in and int_in from a file (two ports of two types), real_in 0 at t = 0 rising
    to 1 at t = h, int_in 2 then 5: the feedthrough's outputs at t_0 are the file's first
    row (set before the first step), then the file's values: at once under Gauss-Seidel,
    one step later under Jacobi (its outputs are those read after the previous step)."""
    (tmp_path / "r.csv").write_text(f'"time","real_in","int_in"\n0.0,0.0,2\n{H},1.0,5\n')
    _, r = run(tmp_path, {"ft": {"fmu": str(c_fmus["Feedthrough"]), "input_file": str(tmp_path / "r.csv")}}, [],
               algorithm, record=["ft.real_out", "ft.int_out"])
    late = 1 if algorithm == "jacobi" else 0
    assert r["ft.real_out"].tolist() == [0.0] * (1 + late) + [1.0] * (N - late)
    assert r["ft.int_out"].tolist() == [2.0] * (1 + late) + [5.0] * (N - late)


def test_one_output_into_two_inputs_of_two_types(c_fmus, tmp_path):
    """Counter's Integer counter into Feedthrough's int_in and into its real_in (an Integer
    into a Real, by value): each input gets it."""
    _, r = run(tmp_path, {"n": {"fmu": str(c_fmus["Counter"]), "parameters": {"stop_at": 100}},
                          "ft": {"fmu": str(c_fmus["Feedthrough"])}},
               ["n.counter -> ft.int_in", "n.counter -> ft.real_in"], step=0.5, stop_time=3.0,
               record=["n.counter", "ft.int_out", "ft.real_out"])
    assert r["ft.int_out"].tolist() == r["ft.real_out"].tolist() == r["n.counter"].tolist() == [0, 0, 1, 1, 2, 2, 3]


def test_fixed_size_array_dimensions(c_fmus):
    """A <Dimension start="4"/> gives the size itself; one naming a structural parameter
    takes its value (a model description made here: the test FMUs size by n only)."""
    from types import SimpleNamespace as NS

    from orchestration.fmi.arrays import shapes
    n = NS(name="n", valueReference=7, start="2", dimensions=[])
    md = NS(modelVariables=[n, NS(name="v", valueReference=1, start=None, dimensions=[NS(start="4", valueReference=None)]),
                            NS(name="M", valueReference=2, start=None,
                               dimensions=[NS(start=None, valueReference=7), NS(start="3", valueReference=None)])])
    assert shapes(md) == {"v": (4,), "M": (2, 3)}
    assert shapes(md, {"n": 5}) == {"v": (4,), "M": (5, 3)}


class Variable:
    def __init__(self, type, start):
        self.type, self.start = type, start


@pytest.mark.parametrize("fmi_type, start, size, expected", [
    ("Float64", "1.5 -2 3e-1", 3, [1.5, -2.0, 0.3]),
    ("Float32", "2.5", 3, [2.5, 2.5, 2.5]),             # one start value for every element
    ("Float64", "1 2", 4, [1.0, 2.0, 2.0, 2.0]),        # fewer: the last repeated
    ("Float64", "1 2 3", 2, [1.0, 2.0]),                # more: cut
    ("Float64", None, 2, [0, 0]),                       # none: zeros
    ("Boolean", "true 0 1 false TRUE", 5, [True, False, True, False, True]),
    ("Int32", "4 -5", 2, [4, -5]),
    ("UInt8", "7", 1, [7]),
])
def test_an_arrays_start_values_by_hand(fmi_type, start, size, expected):
    from orchestration.fmi.arrays import start_values
    out = start_values(Variable(fmi_type, start), size)
    assert out == expected and [type(x) for x in out] == [type(x) for x in expected]


def test_array_shapes_from_fixed_sizes_and_structural_parameters(c_fmus):
    """StateSpace3: A and B are n x n, u, y and x0 have n elements, n a structural parameter
    (start 3); the elements are named 1-based, row-major."""
    from fmpy import read_model_description

    from orchestration.fmi.arrays import element_names, elements, shapes
    md = read_model_description(str(c_fmus["StateSpace3"]))
    assert shapes(md) == {"A": (3, 3), "B": (3, 3), "u": (3,), "y": (3,), "x0": (3,)}
    two = shapes(md, {"n": 2})
    assert two == {"A": (2, 2), "B": (2, 2), "u": (2,), "y": (2,), "x0": (2,)}
    assert element_names("A", (2, 3)) == ["A[1,1]", "A[1,2]", "A[1,3]", "A[2,1]", "A[2,2]", "A[2,3]"]
    table = elements(md, two)
    assert [(table[f"A[{i},{j}]"][1], table[f"A[{i},{j}]"][2]) for i in (1, 2) for j in (1, 2)] == \
        [(0, 4), (1, 4), (2, 4), (3, 4)]
    assert table["n"][1:] == (0, 1) and table["y[2]"][1:] == (1, 2) and "A" not in table


# -- changes: inputs set to new values from a time on ----------------------------------

def test_changes_set_inputs_from_the_first_communication_point_at_or_after_their_time(c_fmus, tmp_path):
    """Feedthrough passes each input straight out: its outputs show each change from the
    first t_k >= at on (0.25 -> t_3 = 0.3), a later change of the same input winning; the
    inputs not changed keep their start values; Integer and Boolean inputs too."""
    ft = {"fmu": str(c_fmus["Feedthrough"]), "parameters": {"real_in": 1.5}}
    changes = [{"at": 0.25, "set": {"ft.real_in": 2.0, "ft.int_in": 7}}, {"at": 0.5, "set": {"ft.real_in": -1.0}},
               {"at": 0.6, "set": {"ft.bool_in": True}}]
    t, r = run(tmp_path, {"ft": ft}, [], record=["ft.real_out", "ft.int_out", "ft.bool_out"], changes=changes)
    k = np.arange(N + 1)
    assert r["ft.real_out"].tolist() == np.where(k >= 5, -1.0, np.where(k >= 3, 2.0, 1.5)).tolist()
    assert r["ft.int_out"].tolist() == np.where(k >= 3, 7, 0).tolist()
    assert r["ft.bool_out"].tolist() == np.where(k >= 6, 1, 0).tolist()


@pytest.mark.parametrize("changes, says", [
    ([{"at": 2.0, "set": {"ft.real_in": 1.0}}], "changes[0].at = 2.0: expected a time from 0 s to 0.8 s"),
    ([{"at": 0.1, "set": {"ft.real_param": 1.0}}], "ft.real_param is a parameter"),
    ([{"at": 0.1, "set": {"ft.string_in": "x"}}], "a change sets numeric inputs only"),
    ([{"at": 0.1, "set": {"b.real_in": 1.0}}], "b.real_in is driven by ft.real_out"),
    ([{"at": 0.1, "set": {"ft.nope": 1.0}}], "has no variable 'nope'"),
])
def test_a_bad_change_is_one_line(c_fmus, tmp_path, changes, says):
    comps = {"ft": {"fmu": str(c_fmus["Feedthrough"])}, "b": {"fmu": str(c_fmus["Feedthrough"])}}
    with pytest.raises(BadInput) as e:
        scenario(tmp_path, comps, ["ft.real_out -> b.real_in"], changes=changes)
    assert says in str(e.value) and "\n" not in str(e.value)


@pytest.mark.parametrize("table, changes, says", [
    ('"time","int_in"\n0.0,1\n0.5,2.5\n', [], "row 3, column 'int_in': 2.5: expected a whole number from "
                                                "-2147483648 to 2147483647 (the input is Integer"),
    ('"time","bool_in"\n0.0,1\n0.5,2\n', [], "row 3, column 'bool_in': 2.0: expected 0 or 1 (a Boolean input)"),
    (None, [{"at": 0.1, "set": {"b.uint64_in": 2 ** 53 + 1}}],
     "b.uint64_in = 9007199254740993: expected a whole number from 0 to 9007199254740992 (the input is UInt64, "
     "and an input table holds float64 values, exact up to 2^53)"),
])
def test_an_integer_an_input_table_cannot_hold_is_one_line(c_fmus, tmp_path, table, changes, says):
    """An input table holds float64 values, cast to the input's type at each tick: an integer
    input's value must be whole, in its range and exact in a float64 (a Boolean's 0 or 1),
    or the run would get another value than the file or the change says."""
    comps = {"ft": {"fmu": str(c_fmus["Feedthrough"])}, "b": {"fmu": str(c_fmus["Feedthrough3"])}}
    if table:
        (tmp_path / "in.csv").write_text(table)
        comps["ft"]["input_file"] = str(tmp_path / "in.csv")
    with pytest.raises(BadInput) as e:
        scenario(tmp_path, comps, [], changes=changes)
    assert says in str(e.value) and "\n" not in str(e.value), str(e.value)


def test_a_model_description_is_read_once_per_version_of_its_file(c_fmus, tmp_path):
    """fmi.model_description caches by path, size and modification time: the same file gives
    the same object; a file written anew at the same path is read again."""
    import shutil

    from orchestration import fmi
    path = tmp_path / "x.fmu"
    shutil.copy(c_fmus["Dahlquist"], path)
    first = fmi.model_description(path)
    assert fmi.model_description(path) is first and first.modelName == "Dahlquist"
    shutil.copy(c_fmus["Counter"], path)
    assert fmi.model_description(path).modelName == "Counter"
