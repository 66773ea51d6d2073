"""The FMI cross-check (the rules of modelica/fmi-cross-check, 4.x): the layout in which
tools publish the FMUs they export and the results of importing other tools' FMUs, judged
by one pass band.

    export(out, model, fmu, inputs_csv, opt)      # fmus/2.0/cs/<platform>/tdc-cosim/<version>/<model>/
    results = import_all(tree, out)               # results/2.0/<cs|me>/<platform>/tdc-cosim/<version>/...

An exported FMU gets its reference (<model>_ref.csv) from our master running it alone on
its inputs (<model>_in.csv), with <model>_ref.opt (start, stop, step, tolerance) and a
ReadMe. Importing runs every FMU of another tool's tree (fmus/2.0/{cs,me}/<platform>/
<tool>/<version>/<model>/) with our master: co-simulation as it is, model exchange
integrated by the master at the tolerance of its _ref.opt, its inputs from its _in.csv,
every column of its _ref.csv recorded into <model>_out.csv. The verdict is the rules'
pass band (fmpy.cross_check.validate_result: the reference resampled to 1000 points, an
envelope over 21 neighbours widened by 10 % of the reference's range, at most 10 % of the
samples outside): ``passed``; ``failed`` (outside the band, or the run failed); or
``rejected`` (our master refuses the FMU before any run: the reason is in the ReadMe).
"""
from __future__ import annotations

import csv
import shutil
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path
from typing import Any

import fmpy
import numpy as np
from fmpy.cross_check import validate_result
from fmpy.util import read_ref_opt_file

from . import api
from .errors import BadInput

TOOL = "tdc-cosim"
FMI_VERSION = "2.0"  # what we export; the layout has FMI 1.0 and 2.0 (validate_vendor_repo), we import both
IMPORTED_VERSIONS = ("1.0", "2.0")
VERDICTS = ("passed", "failed", "rejected")


def version() -> str:
    try:
        return metadata.version(TOOL)
    except metadata.PackageNotFoundError:
        return "0"


@dataclass(frozen=True)
class Opt:
    """A <model>_ref.opt: the experiment the reference was computed for."""
    start: float
    stop: float
    step: float
    tolerance: float = 1e-4

    def text(self) -> str:
        return (f"StartTime, {self.start!r}\nStopTime, {self.stop!r}\nStepSize, {self.step!r}\n"
                f"RelTol, {self.tolerance!r}\n")

    @classmethod
    def read(cls, path: Path) -> Opt:
        o = read_ref_opt_file(str(path))
        return cls(float(o["StartTime"]), float(o["StopTime"]), float(o["StepSize"]), float(o.get("RelTol", 1e-4)))


def write_csv(path: Path, table: np.ndarray) -> None:
    """A structured array ("time" first) as the rules' CSV: quoted names, numbers exact."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f, quoting=csv.QUOTE_NONNUMERIC, lineterminator="\n")
        w.writerow(list(table.dtype.names or ()))
        for row in table:
            w.writerow([float(x) for x in row])


def read_csv(path: Path) -> np.ndarray:
    return np.genfromtxt(path, delimiter=",", names=True, deletechars="")


def run(fmu: Path, model: str, opt: Opt, signals: list[str], inputs_csv: Path | None = None,
        interface: str = "co-simulation") -> np.ndarray:
    """Our master on the FMU alone: ``signals`` recorded at every step, as a table."""
    component: dict[str, Any] = {"fmu": str(fmu.resolve()), "interface": interface}
    if interface == "model-exchange":
        component["solver"] = {"tolerance": opt.tolerance}
    if inputs_csv is not None:
        component["input_file"] = str(inputs_csv.resolve())
    scenario = {"name": model, "start_time": opt.start, "stop_time": opt.stop, "step": opt.step,
                "components": {"m": component}, "record": [f"m.{s}" for s in signals]}
    r = api.simulate(scenario)
    if r.error:
        raise RuntimeError(r.error)
    table = np.empty(len(r.results), dtype=[("time", float)] + [(s, float) for s in signals])
    table["time"] = r.results["time"]
    for s in signals:
        table[s] = r.results[f"m.{s}"]
    return table


def model_folder(root: Path, kind: str, *parts: str, fmi_version: str = FMI_VERSION) -> Path:
    return root.joinpath(kind, fmi_version, *parts)


def export(out: Path, model: str, fmu: Path, opt: Opt, outputs: list[str], inputs: np.ndarray | None = None,
           readme: str = "", kind: str = "cs") -> Path:
    """``fmu`` in the layout with its reference: our master's run of it alone on ``inputs``
    (a table, "time" first), ``outputs`` recorded; ``kind`` "me": under fmus/2.0/me/, the
    reference integrated by our master at the tolerance of ``opt``."""
    d = model_folder(out, "fmus", kind, fmpy.platform, TOOL, version(), model)
    d.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(fmu, d / f"{model}.fmu")
    inputs_csv = None
    if inputs is not None:
        inputs_csv = d / f"{model}_in.csv"
        write_csv(inputs_csv, inputs)
    (d / f"{model}_ref.opt").write_text(opt.text())
    write_csv(d / f"{model}_ref.csv", run(d / f"{model}.fmu", model, opt, outputs, inputs_csv,
                                          "model-exchange" if kind == "me" else "co-simulation"))
    (d / "ReadMe.md").write_text(f"# {model}\n\nExported by {TOOL} {version()}; {model}_ref.csv is {TOOL}'s "
                                 f"master running it alone on {model}_in.csv (or without inputs) over "
                                 f"{model}_ref.opt.\n\n{readme}\n")
    return d


@dataclass
class Imported:
    kind: str            # cs or me
    tool: str
    tool_version: str
    model: str
    verdict: str         # passed, failed, rejected
    why: str | None
    fmi_version: str = FMI_VERSION


def import_one(model_dir: Path, out: Path, kind: str, tool: str, tool_version: str,
               fmi_version: str = FMI_VERSION) -> Imported:
    model = model_dir.name
    result_dir = model_folder(out, "results", kind, fmpy.platform, TOOL, version(), tool, tool_version, model,
                              fmi_version=fmi_version)
    if result_dir.exists():
        shutil.rmtree(result_dir)
    result_dir.mkdir(parents=True)
    verdict, why = "passed", None
    try:
        opt = Opt.read(model_dir / f"{model}_ref.opt")
        reference = read_csv(model_dir / f"{model}_ref.csv")
        inputs = model_dir / f"{model}_in.csv"
        table = run(model_dir / f"{model}.fmu", model, opt, list(reference.dtype.names or ())[1:],
                    inputs if inputs.is_file() else None, "model-exchange" if kind == "me" else "co-simulation")
    except BadInput as e:  # the reason, without the place in the one-component scenario made here
        verdict, why = "rejected", str(e).split("components.m.fmu: ", 1)[-1]
    except Exception as e:  # the run failed: the FMU's status, or our master's
        verdict, why = "failed", f"{type(e).__name__}: {e}"
    else:
        write_csv(result_dir / f"{model}_out.csv", table)
        why = validate_result(result=table, reference=reference, t_start=opt.start, t_stop=opt.stop)
        verdict = "failed" if why else "passed"
    (result_dir / verdict).write_text("")
    (result_dir / "ReadMe.md").write_text(f"# {model} from {tool} {tool_version}\n\n{verdict}"
                                          + (f": {why}\n" if why else "\n"))
    return Imported(kind, tool, tool_version, model, verdict, why, fmi_version)


def import_all(tree: Path, out: Path) -> list[Imported]:
    """Every FMU of another tool's cross-check tree ``tree`` (its ``fmus/`` inside) for
    this platform, imported by our master into ``out``'s ``results/``."""
    found = []
    for fmi_version in IMPORTED_VERSIONS:
        for kind in ("cs", "me"):
            base = model_folder(tree, "fmus", kind, fmpy.platform, fmi_version=fmi_version)
            for model_dir in sorted(base.glob("*/*/*")) if base.is_dir() else []:
                tool, tool_version = model_dir.parent.parent.name, model_dir.parent.name
                if tool == TOOL or not (model_dir / f"{model_dir.name}.fmu").is_file():
                    continue
                found.append(import_one(model_dir, out, kind, tool, tool_version, fmi_version))
    return found
