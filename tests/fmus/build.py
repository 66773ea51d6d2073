"""Build the test FMUs of this folder: each <Model>.c with its <Model>.xml becomes
<Model>.fmu (binaries/linux64/<Model>.so, the model description) with the system
compiler, C99 and warning-free under -Wall -Wextra -Werror."""
import subprocess
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
CFLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-O1", "-fPIC", "-shared", "-fvisibility=hidden"]


def models():
    return sorted(p.stem for p in HERE.glob("*.xml"))


def build(name, out, extra_flags=()):
    out = Path(out)
    so = out / f"{name}.so"
    subprocess.run(["gcc", *CFLAGS, *extra_flags, f"-I{HERE}", "-o", str(so), str(HERE / f"{name}.c"), "-lm"],
                   check=True, capture_output=True, text=True)
    fmu = out / f"{name}.fmu"
    fmi3 = 'fmiVersion="3.0"' in (HERE / f"{name}.xml").read_text()
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(HERE / f"{name}.xml", "modelDescription.xml")
        z.write(so, f"binaries/{'x86_64-linux' if fmi3 else 'linux64'}/{name}.so")
    return fmu


def build_all(out):
    return {name: build(name, out) for name in models()}
