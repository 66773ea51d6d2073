"""Port tables of an FMU, vectors grouped (``eta[1..6]``), as Markdown.

    python -m orchestration.describe build/fmus/TDCController.fmu
    python -m orchestration.describe --update-docs [PAGE [FMU ...]]   # docs/interfaces.md from build/fmus/
"""
from __future__ import annotations

import re
import sys
from collections import OrderedDict
from pathlib import Path
from typing import Any

from fmpy import read_model_description

INDEXED = re.compile(r"^(.*)\[(\d+)\]$")


def port_groups(path: Path | str) -> tuple[Any, list]:
    """[(name, causality, units, starts, description)] with structured vectors grouped."""
    md = read_model_description(str(path))
    groups = OrderedDict()
    for v in md.modelVariables:
        m = INDEXED.match(v.name)
        base = m.group(1) if m else v.name
        g = groups.setdefault((base, v.causality), {"n": 0, "units": [], "starts": [], "descs": [],
                                                    "indexed": bool(m), "type": v.type})
        g["descs"].append(v.description or "")
        g["n"] += 1
        g["units"].append(v.unit or "")
        g["starts"].append(v.start)
    rows = []
    for (base, causality), g in groups.items():
        name = f"{base}[1..{g['n']}]" if g["indexed"] else base
        desc = _common_description(g["descs"])
        units = ", ".join(OrderedDict.fromkeys(u for u in g["units"] if u)) or "-"
        rows.append((name, causality, g["type"], units, g["starts"], desc))
    return md, rows


def _common_description(descs: list[str]) -> str:
    """What the elements' descriptions share, cut back to a word or comma boundary."""
    if len(descs) == 1:
        return descs[0]
    prefix = descs[0]
    for d in descs[1:]:
        while not d.startswith(prefix):
            prefix = prefix[:-1]
    if prefix != descs[0]:
        cut = prefix.rfind(", ")
        prefix = prefix[:cut] if cut > 0 else prefix[:prefix.rfind(" ")] if " " in prefix else prefix
    return prefix.strip(" ,")


def _fmt_start(starts: list) -> str:
    if starts[0] is None:
        return ""
    vals = [float(s) if s not in ("true", "false") else s for s in starts]
    if len(set(vals)) == 1:
        return f"{vals[0]:.6g}" + (" (all)" if len(vals) > 1 else "")
    return ", ".join(f"{v:.6g}" for v in vals)


def markdown(path: Path | str) -> str:
    md, rows = port_groups(path)
    lines = [f"### `{(md.coSimulation or md.modelExchange).modelIdentifier}`", "", md.description or "", "",
             "| variable | causality | type | unit | default | description |", "|---|---|---|---|---|---|"]
    order = {"input": 0, "output": 1, "parameter": 2}
    for name, causality, typ, units, starts, desc in sorted(rows, key=lambda r: order.get(r[1], 3)):
        start = _fmt_start(starts) if causality in ("parameter", "input") else ""
        desc = desc.replace("|", "\\|")
        lines.append(f"| `{name}` | {causality} | {typ} | {units} | {start} | {desc} |")
    return "\n".join(lines) + "\n"


MARKER = "<!-- port tables below are generated: python -m orchestration.describe --update-docs -->"


def update_docs(page: Path | str, fmu_paths: list[Path]) -> None:
    page = Path(page)
    head = page.read_text().split(MARKER)[0]
    page.write_text(head + MARKER + "\n\n" + "\n".join(markdown(p) for p in fmu_paths))


if __name__ == "__main__":
    if sys.argv[1:2] == ["--update-docs"]:  # [PAGE [FMU ...]]: by default the built FMUs of build/fmus/
        page = Path(sys.argv[2]) if len(sys.argv) > 2 else Path("docs") / "interfaces.md"
        given = [Path(p) for p in sys.argv[3:]] or list(Path("build", "fmus").glob("*.fmu"))
        update_docs(page, sorted(given, key=lambda p: p.stem))
    else:
        for p in sys.argv[1:]:
            print(markdown(p))
