"""The C of a native FMU and how it is compiled: which files are its compilation units and
headers for each FMI version, the compilers of each platform, and the one gcc call that
makes a binary of exactly what an FMU's ``sources/`` folder holds."""
from __future__ import annotations

import hashlib
import os
import shutil
import subprocess
import tempfile
from pathlib import Path

from orchestration.errors import RunFailure

NATIVE = Path(__file__).resolve().parent
MATHS = ["linalg.c", "kinematics.c", "kinetics.c", "vehicle.c", "control.c", "trajectory.c", "noise.c", "thrusters.c",
         "pyrepr.c"]
HEADERS = ["maths.h", "model.h", "controller.h", "vehicle_parameters.h", "shell.h"]
SHELLS = {2: ("fmi2_shell.c", "fmi2.h"), 3: ("fmi3_shell.c", "fmi3.h")}  # FMI version: its shell unit and types
CFLAGS = ["-std=c99", "-O2", "-ffp-contract=off", "-Wall", "-Wextra", "-Werror"]  # no FMA: the twins' bits
PLATFORMS = {"linux64": ("gcc", ".so", ["-fPIC", "-fvisibility=hidden"]),
             "win64": ("x86_64-w64-mingw32-gcc", ".dll", [])}
PLATFORM_TUPLES = {"linux64": "x86_64-linux", "win64": "x86_64-windows"}  # FMI 3.0's names (section 2.5.1)


class NativeBuildError(RunFailure):
    pass


def source_files(name: str, fmi: int = 2) -> tuple[list[str], list[str]]:
    """(compilation units, headers) of component ``name`` for FMI ``fmi``: its file, the
    shared maths, the common shell and the version's shell; its generated ``<id>_vars.h``."""
    shell, types = SHELLS[fmi]
    return [f"{name}.c", *MATHS, "shell_common.c", shell], [f"{name}_vars.h", *HEADERS, types]


def platforms() -> list[str]:
    """The platforms whose compiler this machine has."""
    return [p for p, (cc, _, _) in PLATFORMS.items() if shutil.which(cc)]


def binary_member(name: str, platform: str, fmi: int) -> str:
    """Where the binary goes in the FMU: binaries/linux64/<id>.so, binaries/x86_64-linux/<id>.so."""
    folder = platform if fmi == 2 else PLATFORM_TUPLES[platform]
    return f"binaries/{folder}/{name}{PLATFORMS[platform][1]}"


OBJECTS = NATIVE.parents[1] / "build" / "native-objects"  # the shared units' objects, by content


def compile_binary(sources_dir: Path, name: str, platform: str, out: Path, fmi: int = 2) -> None:
    """gcc of exactly the compilation units in ``sources_dir``, each unit compiled alone and
    the objects linked (as one gcc call over all of them does); the units every component
    shares (the maths and the shells, which never include the component's ``<id>_vars.h``)
    are compiled once per content, compiler and flags, and kept under build/native-objects/.
    Raises with gcc's message."""
    cc, _, flags = PLATFORMS[platform]
    units, headers = source_files(name, fmi)
    sources_dir = Path(sources_dir)
    shared = hashlib.sha256(" ".join([cc, *CFLAGS, *flags]).encode())
    for h in headers[1:]:  # all but the component's <id>_vars.h
        shared.update(h.encode() + (sources_dir / h).read_bytes())
    objects = []
    with tempfile.TemporaryDirectory(prefix="objects_") as tmp:
        for k, unit in enumerate(units):
            text = (sources_dir / unit).read_bytes()
            if k == 0:  # the component's own file: this FMU's alone
                objects.append(_compile(cc, flags, sources_dir, unit, Path(tmp) / f"{Path(unit).stem}.o", name, fmi,
                                        platform))
                continue
            key = shared.copy()
            key.update(unit.encode() + text)
            cached = OBJECTS / f"{Path(unit).stem}-{key.hexdigest()[:24]}.o"
            if not cached.is_file():
                cached.parent.mkdir(parents=True, exist_ok=True)
                made = _compile(cc, flags, sources_dir, unit, Path(tmp) / f"{Path(unit).stem}.o", name, fmi, platform)
                os.replace(made, cached)  # whole or not at all, when two builds make it at once
            objects.append(cached)
        _gcc([cc, *flags, "-shared", *map(str, objects), "-o", str(out), "-lm"], name, fmi, platform)


def _compile(cc: str, flags: list[str], sources_dir: Path, unit: str, obj: Path, name: str, fmi: int,
             platform: str) -> Path:
    _gcc([cc, *CFLAGS, *flags, "-I", str(sources_dir), "-c", str(sources_dir / unit), "-o", str(obj)], name, fmi,
         platform)
    return obj


def _gcc(cmd: list[str], name: str, fmi: int, platform: str) -> None:
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        raise NativeBuildError(f"compiling {name} (FMI {fmi}.0) for {platform} failed:\n{run.stderr.strip()}")
