"""This project in the FMI cross-check (orchestration/crosscheck.py): the native FMUs of the
paper's loop exported with their references, and our master's results over every other
tool's FMU in the same repository.

    orchestrate.py cross-check --out REPO      # REPO: a cross-check repository (its fmus/, results/)

Each exported FMU's inputs (<model>_in.csv) are what it received in the paper's loop
(native, lambda = 0.01 s, the first 10 s), so the reference exercises it as the paper does;
its reference is our master's run of it alone on them, its parameters at their defaults.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from orchestration import api, crosscheck
from orchestration.crosscheck import Imported, Opt

ROOT = Path(__file__).resolve().parents[1]
LOOP = ROOT / "scenarios" / "paper" / "helix_lambda0.01.yaml"
STOP = 10.0


def export_ours(repo: Path, swap: dict) -> list[Path]:
    """The paper loop's native FMUs into ``repo``'s fmus/, with their inputs and references."""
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
        outputs = [v.name for v in md.modelVariables if v.causality == "output"]
        written.append(crosscheck.export(repo, md.coSimulation.modelIdentifier, c.runnable, opt, outputs, inputs,
                                         f"In the paper's loop it is the component '{name}' (docs/interfaces.md)."))
    return written


def cross_check(repo: Path, swap: dict) -> tuple[list[Path], list[Imported]]:
    repo.mkdir(parents=True, exist_ok=True)
    return export_ours(repo, swap), crosscheck.import_all(repo, repo)
