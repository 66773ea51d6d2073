"""Native FMUs compiled again from their own sources/ and the small C hosts of
tests/c_host/, optionally under AddressSanitizer and UndefinedBehaviorSanitizer, as the
tests that check the C's memory use build them."""
from __future__ import annotations

import subprocess
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SANITIZE = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-g"]
# what a sanitized run needs and nothing of this process's environment
SANITIZED_ENV = {"PATH": "/usr/bin:/bin", "ASAN_OPTIONS": "detect_leaks=1:abort_on_error=0",
                 "UBSAN_OPTIONS": "print_stacktrace=1"}


def unpack_from_sources(fmu: Path, folder: Path, interface: str, flags: list[str]) -> Path:
    """``fmu`` unpacked into ``folder``, its linux64 binary compiled anew from exactly the
    units its <SourceFiles> of ``interface`` (CoSimulation, ModelExchange) lists."""
    zipfile.ZipFile(fmu).extractall(folder)
    element = ET.parse(folder / "modelDescription.xml").getroot().find(interface)
    units = [f.get("name") for f in element.iter("File")]
    so = folder / "binaries" / "linux64" / f"{element.get('modelIdentifier')}.so"
    subprocess.run(["gcc", "-std=c99", "-O2", "-ffp-contract=off", "-Wall", "-Wextra", "-Werror", "-fPIC", "-shared",
                    *flags, *units, "-o", str(so), "-lm"], check=True, cwd=folder / "sources")
    return folder


def host(name: str, out: Path, flags: list[str]) -> Path:
    """tests/c_host/<name>.c compiled into ``out``/<name>."""
    exe = out / name
    subprocess.run(["gcc", "-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", "-pedantic", *flags, "-o", str(exe),
                    str(ROOT / "tests" / "c_host" / f"{name}.c"), "-ldl", "-lm"], check=True)
    return exe


def clean(run: subprocess.CompletedProcess) -> bool:
    """A run that exited 0 with nothing from the sanitizers."""
    return run.returncode == 0 and "runtime error" not in run.stderr and "ERROR" not in run.stderr
