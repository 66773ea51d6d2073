"""Algebraic loops solved under Gauss-Seidel (orchestration/loops.py, the scenario's loops:).
Against closed forms: two affine feedthrough blocks of ours (tests/fmus/Affine.c) feeding
each other through a linear transformation, whose loop is solved by hand at every time; a
nonlinear loop against numpy's roots of its cubic; a stiff loop where the fixed point
diverges (ended in one line naming the loop, the residual and the step), Newton converges
and a relaxed fixed point converges too. The third-party case of issue 25: an oscillator and
a damper of pythonfmu (tests/third_party), which declares every output dependent on every
input, run under Gauss-Seidel without an order, against the exact zero-order-hold
recursion of the mass-spring-damper (scipy's expm) and against the continuous solution."""
import json

import numpy as np
import pytest
import yaml
from scipy.linalg import expm

from orchestration.errors import BadInput
from orchestration.resolve import resolve
from orchestration.run import run
from orchestration.scenario import load

A = {"k": 0.5, "c3": 0.0, "b": 1.0, "slope": 2.0}
B = {"k": -0.8, "c3": 0.0, "b": 0.3, "slope": -1.0}
FACTOR, OFFSET = 2.0, 0.1  # a.u = 2 b.y + 0.1


def _scenario(tmp_path, c_fmus, a=A, b=B, loops=None, **top):
    data = {"name": "loop", "step": 0.1, "stop_time": 1.0,
            "components": {"a": {"fmu": str(c_fmus["Affine"]), "parameters": dict(a)},
                           "b": {"fmu": str(c_fmus["Affine"]), "parameters": dict(b)}},
            "connections": ["a.y -> b.u", {"from": "b.y", "to": "a.u", "factor": FACTOR, "offset": OFFSET}],
            "record": ["a.y", "b.y", "a.u", "b.u"], **top}
    if loops is not None:
        data["loops"] = loops
    path = tmp_path / f"s{len(list(tmp_path.glob('s*.yaml')))}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _run(path, tmp_path, overrides=()):
    out = tmp_path / f"out{len(list(tmp_path.glob('out*')))}"
    result = run(resolve(load(path, list(overrides))), out, plots="none")
    return result, (json.loads((out / "metrics.json").read_text()) if (out / "metrics.json").exists() else None)


def test_a_linear_loop_is_its_closed_form_at_every_communication_point(c_fmus, tmp_path):
    """y_a = k_a (F (k_b y_a + c_b) + O) + c_a with c = b + slope t: by hand,
    y_a = (k_a (F c_b + O) + c_a) / (1 - k_a F k_b); y_b = k_b y_a + c_b."""
    for solver in ("newton", "fixed-point"):
        result, metrics = _run(_scenario(tmp_path, c_fmus, loops={"solver": solver, "max_iterations": 200}), tmp_path)
        assert result.error is None, result.error
        t = result.series.time[:result.series.rows]
        ca, cb = A["b"] + A["slope"] * t, B["b"] + B["slope"] * t
        ya = (A["k"] * (FACTOR * cb + OFFSET) + ca) / (1 - A["k"] * FACTOR * B["k"])
        np.testing.assert_allclose(result.series.column("a.y"), ya, rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(result.series.column("b.y"), B["k"] * ya + cb, rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(result.series.column("a.u"), FACTOR * result.series.column("b.y") + OFFSET,
                                   rtol=1e-10, atol=1e-10)
        loop = metrics["loops"][0]
        assert loop["components"] == ["a", "b"] and loop["torn_at"] == ["b.y -> a.u"]
        assert loop["solved"] == 11 and loop["residual_max"] <= 1e-10 * 10  # every point, the last one too
        if solver == "newton":  # linear: one update would do with the exact Jacobian; the difference
            # quotient's rounding (about 1e-16 / 1e-7 of it) leaves ~1e-9 of the residual, which a second removes
            assert 1 <= loop["iterations_max"] <= 2
        else:  # the loop gain k_a F k_b = -0.8: the error shrinks by 0.8 an update, about 100 of them
            assert 20 < loop["iterations_max"] <= 200


def test_a_nonlinear_loop_converges_by_newton_to_the_root_of_its_cubic(c_fmus, tmp_path):
    """a: y = 0.5 u + 1 (+ 0.2 t); b: y = -0.3 u^3; a.u = b.y: x = y_a solves
    x = 0.5 (-0.3 x^3) + 1 + 0.2 t, one real root (numpy's roots)."""
    a, b = {"k": 0.5, "c3": 0.0, "b": 1.0, "slope": 0.2}, {"k": 0.0, "c3": -0.3, "b": 0.0, "slope": 0.0}
    path = _scenario(tmp_path, c_fmus, a=a, b=b)
    data = yaml.safe_load(path.read_text())
    data["connections"][1] = "b.y -> a.u"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    result, metrics = _run(path, tmp_path)
    assert result.error is None, result.error
    for t, x in zip(result.series.time[:result.series.rows], result.series.column("a.y")):
        roots = np.roots([0.15, 0.0, 1.0, -(1.0 + 0.2 * t)])
        real = roots[np.abs(roots.imag) < 1e-12].real
        assert len(real) == 1 and abs(x - real[0]) <= 1e-10
    assert 1 <= metrics["loops"][0]["iterations_max"] <= 6


def test_a_stiff_loop_fixed_point_diverges_newton_converges_and_relaxation_helps(c_fmus, tmp_path):
    """Loop gain k_a F k_b = -3 * 1 * 2 = -6: x <- g(x) multiplies the error by -6 each
    time; relaxed by w, by 1 - 7 w (w = 0.2: -0.4, convergent); Newton: one update."""
    a, b = {"k": -3.0, "c3": 0.0, "b": 1.0, "slope": 0.0}, {"k": 2.0, "c3": 0.0, "b": 0.0, "slope": 0.0}
    path = _scenario(tmp_path, c_fmus, a=a, b=b)
    data = yaml.safe_load(path.read_text())
    data["connections"][1] = "b.y -> a.u"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    exact = 1.0 / 7.0  # x = -3 (2 x) + 1
    result, metrics = _run(path, tmp_path, ["loops={solver: fixed-point}"])
    assert result.error and "\n" not in result.error
    assert "the algebraic loop of a, b (torn at b.y -> a.u): no convergence at t = 0 s (macro step 0)" in result.error
    assert "after 20 fixed-point iterations (tolerance 1e-10)" in result.error and "residual " in result.error
    assert result.series.rows == 0  # it failed at the first point: nothing was recorded, nothing written
    result, metrics = _run(path, tmp_path, ["loops={solver: newton}"])
    assert result.error is None and abs(result.series.column("a.y") - exact).max() <= 1e-12
    result, metrics = _run(path, tmp_path, ["loops={solver: fixed-point, relaxation: 0.2, max_iterations: 60}"])
    assert result.error is None and abs(result.series.column("a.y") - exact).max() <= 1e-9
    assert metrics["loops"][0]["iterations_max"] > 20  # 0.4^n down to 1e-10: about 25


def test_a_loop_that_ends_the_run_later_keeps_what_was_recorded(c_fmus, tmp_path):
    """y = t - y^3 (a: y = u + t, b: y = -u^3): the fixed point on a.u contracts by 3 y^2,
    below 1 only while y < 0.577, that is t < 0.77; it fails at t = 0.8 s, the 8 rows before
    stay, and metrics.json has the error."""
    a, b = {"k": 1.0, "c3": 0.0, "b": 0.0, "slope": 1.0}, {"k": 0.0, "c3": -1.0, "b": 0.0, "slope": 0.0}
    path = _scenario(tmp_path, c_fmus, a=a, b=b, loops={"solver": "fixed-point", "max_iterations": 1000},
                     stop_time=3.0)
    data = yaml.safe_load(path.read_text())
    data["connections"][1] = "b.y -> a.u"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    result, metrics = _run(path, tmp_path)
    assert result.error and "no convergence at t = 0.8 s (macro step 8)" in result.error and result.series.rows == 8
    assert metrics["error"] == result.error


def test_a_loop_that_fails_at_the_last_point_names_it_and_keeps_the_rows_before(c_fmus, tmp_path):
    """The cubic loop above, with a's disturbance d set to 1e6 at the stop time: from the
    last point's solution Newton needs about 25 updates to reach the new root (by hand:
    0.15 x^3 + x = 1e6 + 1.2 from x = 1.3), more than the 20 allowed. The failure is at the
    last point, where nothing steps (GaussSeidel.finish), and says so; the ten rows before
    stay."""
    a, b = {"k": 0.5, "c3": 0.0, "b": 1.0, "slope": 0.2}, {"k": 0.0, "c3": -0.3, "b": 0.0, "slope": 0.0}
    path = _scenario(tmp_path, c_fmus, a=a, b=b, changes=[{"at": 1.0, "set": {"a.d": 1e6}}])
    data = yaml.safe_load(path.read_text())
    data["connections"][1] = "b.y -> a.u"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    result, metrics = _run(path, tmp_path)
    assert result.error and "no convergence at t = 1 s (macro step 10)" in result.error
    assert "after 20 newton iterations" in result.error and result.series.rows == 10
    roots = [np.roots([0.15, 0.0, 1.0, -(1.0 + 0.2 * t)]) for t in result.series.time[:10]]
    assert np.allclose(result.series.column("a.y"), [r[np.abs(r.imag) < 1e-12].real[0] for r in roots],
                       rtol=0, atol=1e-10)
    assert metrics["error"] == result.error


def test_a_component_fed_by_itself_is_a_loop_of_one(c_fmus, tmp_path):
    """a.u = 0.5 a.y + 0.1 with a: y = 0.5 u + 1 + 2 t: by hand y = (1.05 + 2 t) / 0.75."""
    data = yaml.safe_load(_scenario(tmp_path, c_fmus).read_text())
    del data["components"]["b"]
    data["connections"] = [{"from": "a.y", "to": "a.u", "factor": 0.5, "offset": 0.1}]
    data["record"] = ["a.y", "a.u"]
    data["components"]["a"]["parameters"] = {"k": 0.5, "b": 1.0, "slope": 2.0}
    path = tmp_path / "self.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    result, metrics = _run(path, tmp_path)
    assert result.error is None, result.error
    t = result.series.time[:result.series.rows]
    np.testing.assert_allclose(result.series.column("a.y"), (1.05 + 2 * t) / 0.75, rtol=1e-10)
    assert metrics["loops"][0]["components"] == ["a"] and metrics["loops"][0]["torn_at"] == ["a.y -> a.u"]
    assert metrics["loops"][0]["solved"] == 11


def test_refused_loops_say_the_three_ways_and_bad_settings_are_one_line(c_fmus, tmp_path):
    with pytest.raises(BadInput) as e:
        resolve(load(_scenario(tmp_path, c_fmus, loops={"solver": "refuse"})))
    message = str(e.value)
    assert "a.y -> b.u" in message and "b.y -> a.u" in message and "\n" not in message
    assert "loops: {solver: newton}" in message and "algorithm: jacobi" in message and "order:" in message
    for bad, says in ((["loops={tolerance: 0}"], "loops.tolerance = 0: expected a number > 0"),
                      (["loops={max_iterations: 0}"], "loops.max_iterations = 0: expected an integer >= 1"),
                      (["loops={relaxation: 2.5}"], "loops.relaxation = 2.5: expected a number between 0 and 2"),
                      (["loops={solver: kinsol}"], "loops.solver")):
        with pytest.raises(BadInput) as e:
            resolve(load(_scenario(tmp_path, c_fmus), bad))
        assert says in str(e.value) and "\n" not in str(e.value)


def test_a_loop_run_with_jacobi_or_an_order_is_not_solved(c_fmus, tmp_path):
    """The other two ways: a delay of one step, as asked, and no loop in metrics.json."""
    for overrides in (["algorithm=jacobi"], ["order=[a, b]"]):
        result, metrics = _run(_scenario(tmp_path, c_fmus), tmp_path, overrides)
        assert result.error is None and "loops" not in metrics


def test_the_third_party_oscillator_and_damper_run_under_gauss_seidel(third_party, tmp_path):
    """m x'' = F - k x, F = -c v. At t_k the loop gives F_k = -c v_k (v is a state: it does
    not depend on F_k), held over the step: exactly the zero-order-hold recursion
    z_{k+1} = Phi z_k + Gamma F_k, Phi = expm(A H), Gamma = A^-1 (Phi - I) [0, 1/m]."""
    m, k, c, x0, H, T = 1.0, 4.0, 0.5, 1.0, 0.01, 5.0
    path = tmp_path / "osc.yaml"
    path.write_text(yaml.safe_dump({
        "name": "oscillator", "step": H, "stop_time": T,
        "components": {"mass": {"fmu": str(third_party["Oscillator"]), "parameters": {"m": m, "k": k, "x0": x0}},
                       "damper": {"fmu": str(third_party["Damper"]), "parameters": {"c": c}}},
        "connections": ["mass.v -> damper.v", "damper.F -> mass.F"], "record": ["mass.x", "mass.v", "damper.F"]},
        sort_keys=False))
    result, metrics = _run(path, tmp_path)
    assert result.error is None, result.error
    assert metrics["loops"][0]["components"] == ["mass", "damper"]
    assert metrics["loops"][0]["iterations_max"] == 1  # F does not move v: one update
    Am = np.array([[0.0, 1.0], [-k / m, 0.0]])
    Phi = expm(Am * H)
    Gamma = np.linalg.solve(Am, Phi - np.eye(2)) @ np.array([0.0, 1.0 / m])
    z, zs = np.array([x0, 0.0]), []
    for _ in range(int(round(T / H)) + 1):
        zs.append(z)
        z = Phi @ z + Gamma * (-c * z[1])
    zs = np.array(zs)
    x, v = result.series.column("mass.x"), result.series.column("mass.v")
    np.testing.assert_allclose(x, zs[:, 0], rtol=0, atol=1e-9)  # RK4 in 20 substeps: ~1e-12 a step
    np.testing.assert_allclose(result.series.column("damper.F"), -c * v, rtol=0, atol=1e-12)
    # and the continuous mass-spring-damper, within the hold's O(H)
    wn, zeta = np.sqrt(k / m), c / (2 * np.sqrt(k * m))
    wd = wn * np.sqrt(1 - zeta ** 2)
    t = result.series.time[:result.series.rows]
    continuous = x0 * np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))
    assert np.abs(x - continuous).max() < 5 * c * H
