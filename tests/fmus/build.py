"""Build the test FMUs of this folder: each <Model>.c with its <Model>.xml becomes
<Model>.fmu (binaries/linux64/<Model>.so, the model description) with the system
compiler, C99 and warning-free under -Wall -Wextra -Werror. A folder <Model>/ with its
modelDescription.xml is a source-code FMU: packed with its files (and the shell) under
sources/, no binary, for the importer to compile (source_fmu)."""
import re
import subprocess
import zipfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
CFLAGS = ["-std=c99", "-Wall", "-Wextra", "-Werror", "-O1", "-shared"]


def models():
    return sorted(p.stem for p in HERE.glob("*.xml"))


# the compiler, the binary's extension, the binaries folders (FMI 2.0, 3.0) of each platform
PLATFORMS = {"linux64": (["gcc", "-fPIC", "-fvisibility=hidden"], ".so", "linux64", "x86_64-linux"),
             "win64": (["x86_64-w64-mingw32-gcc"], ".dll", "win64", "x86_64-windows")}


def build(name, out, extra_flags=(), platform="linux64"):
    """<name>.fmu in ``out`` with the binary of ``platform`` only (win64: a Windows-only FMU,
    as Simulink Coder on Windows exports them)."""
    out = Path(out)
    cc, ext, folder2, folder3 = PLATFORMS[platform]
    lib = out / f"{name}{ext}"
    xml = (HERE / f"{name}.xml").read_text()
    guid = re.search(r'(?:guid|instantiationToken)="([^"]*)"', xml)
    # the shells check the GUID (instantiation token) they are given against the description's
    defines = [f'-DMODEL_GUID="{guid.group(1)}"'] if guid else []
    subprocess.run([*cc, *CFLAGS, *defines, *extra_flags, f"-I{HERE}", "-o", str(lib), str(HERE / f"{name}.c"), "-lm"],
                   check=True, capture_output=True, text=True)
    fmu = out / f"{name}.fmu"
    fmi3 = 'fmiVersion="3.0"' in xml
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(HERE / f"{name}.xml", "modelDescription.xml")
        z.write(lib, f"binaries/{folder3 if fmi3 else folder2}/{name}{ext}")
    return fmu


def source_fmu(name, out, drop=()):
    """The source-code FMU of folder <name>/: its model description, and every other file of
    the folder with fmi3_shell.c and shells.h under sources/, but those in ``drop``."""
    folder = HERE / name
    fmu = Path(out) / f"{name}.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.write(folder / "modelDescription.xml", "modelDescription.xml")
        z.write(HERE / "fmi3_shell.c", "sources/fmi3_shell.c")
        z.write(HERE / "shells.h", "sources/shells.h")
        for f in sorted(folder.rglob("*")):
            rel = f.relative_to(folder).as_posix()
            if f.is_file() and rel != "modelDescription.xml" and rel not in drop:
                z.write(f, f"sources/{rel}")
    return fmu


def build_all(out):
    return {name: build(name, out) for name in models()}
