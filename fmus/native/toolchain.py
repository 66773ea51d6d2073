"""The C of a native FMU and how it is compiled: which files are its compilation units and
headers for each FMI version, the compilers of each platform, and the one gcc call that
makes a binary of exactly what an FMU's ``sources/`` folder holds."""
from __future__ import annotations

import shutil
import subprocess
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


def compile_binary(sources_dir: Path, name: str, platform: str, out: Path, fmi: int = 2) -> None:
    """gcc of exactly the compilation units in ``sources_dir``; raises with gcc's message."""
    cc, _, flags = PLATFORMS[platform]
    units, _ = source_files(name, fmi)
    cmd = [cc, *CFLAGS, *flags, "-shared", "-I", str(sources_dir), *[str(Path(sources_dir) / u) for u in units],
           "-o", str(out), "-lm"]
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        raise NativeBuildError(f"compiling {name} (FMI {fmi}.0) for {platform} failed:\n{run.stderr.strip()}")
