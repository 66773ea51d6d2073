"""Build the native FMUs: every component a second time, from the C of fmus/native/,
into ``build/fmus-native/<ModelIdentifier>.fmu`` (FMI 2.0) and
``build/fmus-native/fmi3/<ModelIdentifier>.fmu`` (FMI 3.0).

    python -m fmus.native.build [--force] [NAME ...]    (also: python orchestrate.py build --native)

Each native FMU has its pythonfmu twin's model description (the same variables, value
references, units, defaults and model structure; built first if needed; descriptions.py),
with ``needsExecutionTool="false"``. It holds a binary for each platform whose compiler
this machine has (gcc; the MinGW-w64 cross compiler for win64) and ``sources/``: the
compilation units and headers of its FMI version (toolchain.py), listed in
``<SourceFiles>`` (FMI 2.0) or ``sources/buildDescription.xml`` (FMI 3.0). The binaries
are compiled from exactly that folder.
"""
from __future__ import annotations

import argparse
import hashlib
import os
import shutil
import sys
import tempfile
import zipfile
from pathlib import Path
from typing import Callable, Iterable

from orchestration.errors import BadInput, RunFailure

from .. import build as python_build
from . import descriptions
from .toolchain import NATIVE, binary_member, compile_binary, platforms, source_files

BUILD_DIR = python_build.ROOT / "build" / "fmus-native"


def names() -> list[str]:
    """The components that have a native twin: fmus/native/<ModelIdentifier>.c, and the
    per-vehicle variants the Python build makes of it (fmus/build.py's PER_VEHICLE, such as
    UnderwaterVehicle_<vehicle> or Thrusters_<vehicle with thrusters>: the same C with its
    twin's start values)."""
    have_c = {p.stem for p in NATIVE.glob("*.c") if p.stem[:1].isupper()}
    return sorted(n for n, source in python_build.sources().items() if (source.template or n) in have_c)


def template(name: str) -> str:
    """The C file of component ``name``: its own, or its template's for a per-vehicle variant."""
    return next((t for t in python_build.PER_VEHICLE if name.startswith(t + "_")), name)


def fmu_path(name: str, build_dir: Path | str = BUILD_DIR, fmi: int = 2) -> Path:
    return Path(build_dir) / ("fmi3" if fmi == 3 else "") / f"{name}.fmu"


def _twin_description(name: str) -> str:
    twin = python_build.build([name])[name]
    with zipfile.ZipFile(twin) as z:
        return z.read("modelDescription.xml").decode("utf-8")


def _digest(xml: str, targets: list[str]) -> str:
    """What a built FMU is made of: the twin's description, the platforms, every C file and
    this package's Python."""
    h = hashlib.sha256(xml.encode())
    h.update(" ".join(targets).encode())
    for f in sorted(NATIVE.glob("*.[ch]")) + sorted(NATIVE.glob("*.py")):
        h.update(f.name.encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def _stage_sources(folder: Path, name: str, xml: str, fmi: int) -> list[str]:
    """The FMU's sources/ folder; returns its files. A vehicle's plant is the plant's C,
    including its own <id>_vars.h."""
    units, headers = source_files(name, fmi)
    folder.mkdir(parents=True)
    base = template(name)
    (folder / units[0]).write_text((NATIVE / f"{base}.c").read_text().replace(f'"{base}_vars.h"', f'"{name}_vars.h"'))
    (folder / headers[0]).write_text(descriptions.vars_header(xml))
    for f in units[1:] + headers[1:]:
        shutil.copy2(NATIVE / f, folder / f)
    return units + headers


def _write_fmu(path: Path, members: dict[str, Path | str]) -> None:
    """The FMU at ``path``, written whole or not at all: {member: file, or text}."""
    path.parent.mkdir(parents=True, exist_ok=True)
    staged = path.with_name(f".{path.name}.part")
    with zipfile.ZipFile(staged, "w", zipfile.ZIP_DEFLATED) as z:
        for member, content in members.items():
            if isinstance(content, Path):
                z.write(content, member)
            else:
                z.writestr(member, content)
    os.replace(staged, path)  # never a half-written FMU


def build_one(name: str, build_dir: Path | str = BUILD_DIR, force: bool = False) -> tuple[Path, list[str]]:
    """(path, platforms built) of the native FMU ``name``; rebuilt only when stale."""
    build_dir = Path(build_dir)
    build_dir.mkdir(parents=True, exist_ok=True)
    xml = _twin_description(name)
    targets = platforms()
    stamp, path = build_dir / f".{name}.sha256", fmu_path(name, build_dir)
    digest = _digest(xml, targets)
    if not force and path.exists() and fmu_path(name, build_dir, 3).exists() and stamp.exists() \
            and stamp.read_text().strip() == digest:
        return path, targets
    with tempfile.TemporaryDirectory(prefix="native_") as tmp:
        for fmi in (2, 3):
            src = Path(tmp, f"fmi{fmi}", "sources")
            files = _stage_sources(src, name, xml, fmi)
            units, _ = source_files(name, fmi)
            members: dict[str, Path | str] = {}
            fmi2_xml = descriptions.model_description(xml, units, descriptions.CONTINUOUS_STATES.get(template(name)),
                                                      descriptions.CONTINUOUS_OUTPUTS.get(template(name), ()))
            if fmi == 2:
                members["modelDescription.xml"] = fmi2_xml
            else:
                members["modelDescription.xml"] = descriptions.model_description_fmi3(fmi2_xml)
                members["sources/buildDescription.xml"] = descriptions.build_description(name, units)
            for platform in targets:
                binary = src.parent / binary_member(name, platform, fmi).replace("/", "_")
                compile_binary(src, name, platform, binary, fmi)
                members[binary_member(name, platform, fmi)] = binary
            members.update({f"sources/{f}": src / f for f in files})
            _write_fmu(fmu_path(name, build_dir, fmi), members)
    stamp.write_text(digest + "\n")
    return path, targets


def build(names_: Iterable[str] | None = None, force: bool = False, build_dir: Path | str = BUILD_DIR,
          log: Callable[[str], None] | None = None) -> dict[str, Path]:
    """Build the named native FMUs (default: all); return name -> path of the FMI 2.0 FMU."""
    wanted = list(names_ or names())
    unknown = [n for n in wanted if n not in names()]
    if unknown:
        raise BadInput(f"no native source for {unknown}; native components: {names()}")
    out = {}
    for n in wanted:
        out[n], targets = build_one(n, build_dir, force)
        if log:
            log(f"{n}: {out[n]} ({', '.join(targets)})")
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m fmus.native.build", description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help="ModelIdentifiers to build (default: all)")
    parser.add_argument("--force", action="store_true", help="rebuild even when up to date")
    args = parser.parse_args(argv)
    try:
        build(args.names, force=args.force, log=print)
    except (BadInput, RunFailure) as e:
        print(f"error: {e}", file=sys.stderr)
        return e.exit_code
    return 0


if __name__ == "__main__":
    sys.exit(main())
