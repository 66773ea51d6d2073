"""This project in the FMI cross-check (orchestration/crosscheck.py): the native FMUs of the
paper's loop and the RexROV's thrusters exported with their references (for co-simulation,
and for model exchange where they have it), and our master's results over every other
tool's FMU in the same repository.

    orchestrate.py cross-check --out REPO      # REPO: a cross-check repository (its fmus/, results/)

Each exported FMU's inputs (<model>_in.csv) are what it received in the paper's loop
(native, lambda = 0.01 s, the first 10 s), so the reference exercises it as the paper does;
its reference is our master's run of it alone on them, its parameters at their defaults.
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from fmpy import read_model_description

from fmus import build
from orchestration import api, crosscheck
from orchestration.crosscheck import Imported, Opt

ROOT = Path(__file__).resolve().parents[1]
LOOP = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"
STOP = 10.0
# Model exchange: integrated by the importer's solver; the reference our master's CVode at
# the tolerance of its _ref.opt (restarted at every communication point, where the held
# inputs change: seen 1.5e-6 m from the RK4 run at 1e-10, 1.3e-4 m at 1e-8). The plant not
# on the loop's commands, on which the vehicle alone drifts apart with the integrator
# (seen: CVode at 1e-8 and RK4 3e-6 m apart at 5 s, 0.12 rad in yaw at 10 s: the reference
# would judge the solver, not the FMU), but on a constant command; every 0.02 s, so that
# its _ref.csv stays under the rules' 1 MB.
ME_TOLERANCE = 1e-10
PLANT_ME_OPT = Opt(0.0, 20.0, 0.02, tolerance=ME_TOLERANCE)
PLANT_COMMAND = [80.0, -40.0, 30.0, 2.0, -8.0, 10.0]  # tau: N and N m


# The thrusters (not in the paper's loop): from rest on a constant command that one RexROV
# thruster cannot give (2000 N), 1 s: twenty of their time constants
THRUSTERS = "Thrusters_rexrov"
THRUSTERS_OPT = Opt(0.0, 1.0, 0.01)
THRUSTERS_COMMAND = [3000.0, -2000.0, 1500.0, 200.0, -300.0, 400.0]  # tau_c: N and N m


def _constant_command(name: str, values: list[float], opt: Opt) -> np.ndarray:
    table = np.empty(2, dtype=[("time", float)] + [(f"{name}[{k}]", float) for k in range(1, len(values) + 1)])
    table["time"] = [opt.start, opt.stop]
    for k, value in enumerate(values, 1):
        table[f"{name}[{k}]"] = value
    return table


def _model_exchange(model: str, opt: Opt, inputs: np.ndarray | None) -> tuple[Opt, np.ndarray | None, str]:
    """The experiment of a model-exchange reference, and what its ReadMe says of it."""
    if model.startswith("UnderwaterVehicle"):
        command = _constant_command("tau", PLANT_COMMAND, PLANT_ME_OPT)
        return PLANT_ME_OPT, command, (f" For model exchange its input is a constant command tau = "
                                       f"{PLANT_COMMAND} over {PLANT_ME_OPT.stop:g} s.")
    return Opt(opt.start, opt.stop, opt.step, ME_TOLERANCE), inputs, ""


def _export(repo: Path, md: Any, fmu: Path, opt: Opt, inputs: np.ndarray | None, readme: str) -> list[Path]:
    """One FMU, for co-simulation and for model exchange if it has it."""
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    written = [crosscheck.export(repo, md.coSimulation.modelIdentifier, fmu, opt, outputs, inputs, readme)]
    if md.modelExchange is not None:
        model = md.modelExchange.modelIdentifier
        me_opt, me_inputs, why = _model_exchange(model, opt, inputs)
        written.append(crosscheck.export(repo, model, fmu, me_opt, outputs, me_inputs, readme + why, kind="me"))
    return written


def export_ours(repo: Path, swap: dict) -> list[Path]:
    """The paper loop's native FMUs and the thrusters into ``repo``'s fmus/, with their
    inputs and references."""
    structure = api.simulate(LOOP, [f"stop_time={STOP}"], swap=swap).structure
    feeds = {c: [(k.dst_var, f"{k.src}.{k.src_var}") for k in structure.connections if k.dst == c]
             for c in structure.components}
    scenario = api.scenario_of(LOOP, [f"stop_time={STOP}"], swap)
    scenario.data["record"] = sorted({src for pairs in feeds.values() for _, src in pairs})
    loop = api.simulate(scenario).results
    opt = Opt(0.0, STOP, structure.step)
    written = []
    for name, c in structure.components.items():
        md = c.model_description
        inputs = None
        if feeds[name]:
            inputs = np.empty(len(loop), dtype=[("time", float)] + [(dst, float) for dst, _ in feeds[name]])
            inputs["time"] = loop["time"]
            for dst, src in feeds[name]:
                inputs[dst] = loop[src]
        written += _export(repo, md, c.runnable, opt, inputs,
                           f"In the paper's loop it is the component '{name}' (docs/interfaces.md).")
    fmu = Path(swap[str(build.fmu_path(THRUSTERS).resolve())])
    written += _export(repo, read_model_description(str(fmu)), fmu, THRUSTERS_OPT,
                       _constant_command("tau_c", THRUSTERS_COMMAND, THRUSTERS_OPT),
                       f"The RexROV's thrusters (docs/plant.md), from rest on a constant command tau_c = "
                       f"{THRUSTERS_COMMAND} beyond one thruster's limit, over {THRUSTERS_OPT.stop:g} s.")
    return written


def cross_check(repo: Path, swap: dict) -> tuple[list[Path], list[Imported]]:
    repo.mkdir(parents=True, exist_ok=True)
    return export_ours(repo, swap), crosscheck.import_all(repo, repo)
