"""How an FMU runs on this machine, decided once before any run: from its own binary for
this platform, from a binary compiled here from its ``sources/``, from its win64 binary
under wine (orchestration/remote/wine.py), or not at all (with the platforms it has and
what would run it, in one line). In that order: a binary for this platform is the FMU's
own; one compiled here is native and exact; wine is the last resort.

    how = how_it_runs(path, md, interface)     # how.way: "binary", "sources", "wine" or "none"; how.line
    path_to_load = runnable(path, md, interface)   # the FMU itself, or a copy with the compiled binary

A source-code FMU is compiled as the FMI standard asks of an importer: the importer
supplies the FMI headers (FMI 3.0 section 2.5.1.2, "Directory sources"; fmpy ships the
standard's headers), FMI 3.0 sources are compiled with ``FMI3_OVERRIDE_FUNCTION_PREFIX``
(fmi3Functions.h: a shared library uses the actual function names, whatever prefix the
sources define for static linking), and every <SourceFileSet> of the one matching
<BuildConfiguration> is compiled (FMI 3.0 section 2.4.8). FMI 2.0 lists its compilation
units in <SourceFiles> (FMI 2.0.4 sections 3.3.1, 4.3.1). The copy is cached by the
archive's SHA-256 and the compiler, under build/compiled-fmus/ (``TDC_COSIM_CACHE`` moves
it), so a campaign or a validation compiles once; the compiler's log is kept beside it.
"""
from __future__ import annotations

import hashlib
import os
import re
import shlex
import shutil
import subprocess
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path, PurePosixPath
from typing import Any

import fmpy

from .. import archive
from ..errors import BadInput

PROJECT = Path(__file__).resolve().parents[2]
HEADERS = Path(fmpy.__file__).resolve().parent / "c-code"  # the standard's FMI 1.0, 2.0 and 3.0 headers
RECIPE = "2"  # raised when the way of compiling changes: old copies are not reused
COMPILE_TIMEOUT_S = 600
EXTENSIONS = {"linux": ".so", "windows": ".dll", "darwin": ".dylib"}
SYSTEMS = {"linux64": "linux", "linux32": "linux", "win64": "windows", "win32": "windows", "darwin64": "darwin"}
# The language named by a <SourceFileSet> (FMI 3.0 section 2.4.8) as gcc's -std. The GNU
# dialects: C99 and POSIX together, as the sources of FMUs expect (seen: strdup undeclared
# under -std=c99, a pointer cut to an int, a crash on load).
STANDARDS = {"C89": "gnu89", "C90": "gnu89", "C99": "gnu99", "C11": "gnu11", "C17": "gnu17", "C18": "gnu17",
             "C++98": "gnu++98", "C++03": "gnu++03", "C++11": "gnu++11", "C++14": "gnu++14", "C++17": "gnu++17",
             "C++20": "gnu++20"}
# compilerOptions an FMU may pass to the compiler: code generation, optimisation, warnings,
# definitions. Nothing that names a file or a program (-fplugin=, -B, -wrapper, -Wl,...).
SAFE_OPTION = re.compile(r"-(O[0-3sgz]?|f(?!plugin)[a-z0-9-]+(=[A-Za-z0-9_.+-]+)?|m[a-z0-9-]+(=[A-Za-z0-9_.+-]+)?|"
                         r"W(?![lpa],)[a-z0-9-]+(=[0-9]+)?|w|[DU][A-Za-z_][A-Za-z0-9_]*(=[A-Za-z0-9_.+-]*)?|"
                         r"std=[a-z0-9+]+|g[0-3]?|pthread)")
LIBRARY = re.compile(r"(?:lib)?([A-Za-z0-9_+-]+?)(?:\.a|\.so)?")


class CompileError(BadInput):
    """A source-code FMU that cannot be compiled here (exit code 2: nothing ran)."""


@dataclass(frozen=True)
class HowItRuns:
    way: str                  # "binary", "sources", "wine" or "none"
    line: str                 # one line saying so (naming the FMU)
    platforms: tuple[str, ...]  # the binaries' platforms the FMU has


@dataclass(frozen=True)
class SourceSet:
    """One <SourceFileSet> (FMI 2.0: the <SourceFiles>, as one set)."""
    files: tuple[str, ...]
    language: str | None = None
    definitions: tuple[tuple[str, str | None], ...] = ()
    includes: tuple[str, ...] = ()
    options: tuple[str, ...] = ()


@dataclass(frozen=True)
class Build:
    """What to compile: the source sets and the libraries to link (<Library>, FMI 3.0)."""
    sets: tuple[SourceSet, ...]
    libraries: tuple[str, ...] = ()

    @property
    def cplusplus(self) -> bool:
        return any((s.language or "").startswith("C++") for s in self.sets)


def this_platform(md: Any) -> str:
    """This machine's binaries folder for the FMU's FMI version: linux64 (FMI 1.0, 2.0) or
    x86_64-linux (FMI 3.0, section 2.5.1.1)."""
    return fmpy.platform_tuple if md.fmiVersion.startswith("3.") else fmpy.platform


def identifier(md: Any, interface: str) -> str:
    element = md.modelExchange if interface == "model-exchange" else md.coSimulation
    return element.modelIdentifier


def _binaries(names: list[str], model_id: str) -> dict[str, str]:
    """{platform folder: member} of the FMU's binaries of ``model_id``."""
    out = {}
    for name in names:
        parts = name.split("/")
        if len(parts) == 3 and parts[0] == "binaries" and parts[2].rsplit(".", 1)[0] == model_id and \
                "." in parts[2] and "." + parts[2].rsplit(".", 1)[1] in EXTENSIONS.values():
            out[parts[1]] = name
    return out


def _inside(name: str | None, what: str, path: Path) -> str:
    """A path the FMU's build description gives, relative to sources/ and inside it."""
    p = PurePosixPath(str(name or "").replace("\\", "/"))
    if not name or p.is_absolute() or ".." in p.parts or ":" in str(p):
        raise CompileError(f"{path}: its build description names {what} {name!r}: expected a path inside sources/")
    return str(p)


def build_of(path: Path, md: Any, interface: str) -> Build | None:
    """What the FMU says to compile for this platform, or None if it has no sources for it."""
    model_id = identifier(md, interface)
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        if md.fmiVersion.startswith("3."):
            if "sources/buildDescription.xml" not in names:
                return None
            try:
                root = ET.fromstring(z.read("sources/buildDescription.xml"))
            except ET.ParseError as e:
                raise CompileError(f"{path}: sources/buildDescription.xml is not XML: {e}") from None
            return _fmi3_sets(root, model_id, path)
        element = md.modelExchange if interface == "model-exchange" else md.coSimulation
        root = ET.fromstring(z.read("modelDescription.xml"))
    tag = "ModelExchange" if interface == "model-exchange" else "CoSimulation"
    files = [f.get("name") for f in root.findall(f"{tag}/SourceFiles/File")]
    if element is None or not any(f"sources/{f}" in names for f in files):  # listed, but not in the archive
        return None
    return Build((SourceSet(tuple(_inside(f, "the source file", path) for f in files)),))


def _fmi3_sets(root: ET.Element, model_id: str, path: Path) -> Build | None:
    """FMI 3.0 section 2.4.8: the <BuildConfiguration> of the model identifier whose platform
    is this one, else the one without a platform (the fallback)."""
    configs = [c for c in root.findall("BuildConfiguration") if c.get("modelIdentifier") == model_id]
    chosen = next((c for c in configs if c.get("platform") == fmpy.platform_tuple), None) or \
        next((c for c in configs if c.get("platform") is None), None)
    if chosen is None:
        return None
    sets = []
    for s in chosen.findall("SourceFileSet"):
        options = tuple(shlex.split(s.get("compilerOptions") or ""))
        for option in options:
            if not SAFE_OPTION.fullmatch(option):
                raise CompileError(f"{path}: sources/buildDescription.xml: compilerOptions {option!r} is not one "
                                   f"this importer passes on (optimisation, code generation, warnings and "
                                   f"definitions are)")
        sets.append(SourceSet(
            files=tuple(_inside(f.get("name"), "the source file", path) for f in s.findall("SourceFile")),
            language=s.get("language"),
            definitions=tuple((d.get("name") or "", d.get("value")) for d in s.findall("PreprocessorDefinition")
                              if d.get("optional") not in ("true", "1")),
            includes=tuple(_inside(d.get("name"), "the include directory", path)
                           for d in s.findall("IncludeDirectory")),
            options=options))
    for d in (d for s in sets for d, _ in s.definitions):
        if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", d):
            raise CompileError(f"{path}: sources/buildDescription.xml: PreprocessorDefinition {d!r} is not a "
                               f"macro name")
    libraries = []
    for lib in chosen.findall("Library"):
        m = LIBRARY.fullmatch(lib.get("name") or "")
        if not m:
            raise CompileError(f"{path}: sources/buildDescription.xml: Library {lib.get('name')!r} is not a library "
                               f"name")
        libraries.append(m.group(1))
    return Build(tuple(sets), tuple(libraries))


def compiler(cplusplus: bool = False) -> str | None:
    """The host's C (or C++) compiler: $CC / $CXX, else gcc / g++."""
    name = os.environ.get("CXX", "g++") if cplusplus else os.environ.get("CC", "gcc")
    return shutil.which(name)


def how_it_runs(path: Path | str, md: Any, interface: str = "co-simulation") -> HowItRuns:
    """How the FMU at ``path`` will run here, in one line; reads only the archive's listing,
    its model description and its build description."""
    path = Path(path)
    model_id = identifier(md, interface)
    with zipfile.ZipFile(path) as z:
        binaries = _binaries(z.namelist(), model_id)
    have = tuple(sorted(binaries))
    mine = this_platform(md)
    if mine in binaries:
        return HowItRuns("binary", f"{path}: runs from its {mine} binary", have)
    listed = f"binaries for {', '.join(have)}" if have else "no binaries"
    if md.fmiVersion == "1.0":  # FMI 1.0 lists no source files, and wine serves FMI 2.0 only
        return HowItRuns("none", f"{path}: FMI 1.0 with {listed}: an FMI 1.0 FMU runs here from a {mine} binary "
                                 f"only; ask its exporter for one, or for an FMI 2.0 export", have)
    build = build_of(path, md, interface)
    if build is not None:
        if compiler(build.cplusplus) is None:
            return HowItRuns("none", f"{path}: {listed} and sources, but no C compiler here (gcc, or $CC): install "
                                     f"gcc to compile it", have)
        return HowItRuns("sources", f"{path}: {listed}; compiled here from its sources for {mine}", have)
    windows = [p for p in have if SYSTEMS.get(p, p.split("-")[-1]) == "windows"]
    if "win64" in windows and md.fmiVersion.startswith("2.") and interface == "co-simulation":
        lacking = wine_missing()
        if lacking is None:
            return HowItRuns("wine", f"{path}: {listed}; its win64 binary runs under wine, in a process of its "
                                     f"own", have)
        hint = f"; to run its win64 binary under wine, install the Debian packages {lacking}"
    elif windows:
        hint = (f"; a Windows binary runs here under wine for FMI 2.0 co-simulation only, not FMI {md.fmiVersion} "
                f"{interface}; or ask for its exporter's source-code FMU (Simulink: 'source code' FMU; "
                f"OpenModelica: --fmiSources)")
    else:
        hint = f"; ask its exporter for a {mine} binary or a source-code FMU"
    return HowItRuns("none", f"{path}: {listed} and no sources: it cannot run on {mine}{hint}", have)


def wine_missing() -> str | None:
    """The Debian packages this machine lacks to run a win64 FMU under wine (wine, and
    mingw-w64 to compile the server), or None."""
    lacking = [pkg for prog, pkg in (("wine", "wine64 wine"), ("x86_64-w64-mingw32-gcc", "gcc-mingw-w64-x86-64"))
               if shutil.which(prog) is None]
    return " and ".join(lacking) or None


def cache_folder() -> Path:
    given = os.environ.get("TDC_COSIM_CACHE")
    return Path(given) if given else PROJECT / "build" / "compiled-fmus"


@lru_cache(maxsize=None)
def _compiler_identity(cc: str) -> str:
    run = subprocess.run([cc, "--version"], capture_output=True, text=True)
    return f"{cc} {run.stdout.splitlines()[0] if run.stdout else ''}"


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        while chunk := f.read(1 << 20):
            h.update(chunk)
    return h.hexdigest()


def runnable(path: Path | str, md: Any, interface: str = "co-simulation") -> Path:
    """The FMU file to load: ``path`` when it has a binary for this platform or runs under
    wine; for a source-code FMU, a copy with the binary compiled here (cached); else
    CompileError with the one line of how_it_runs."""
    path = Path(path)
    how = how_it_runs(path, md, interface)
    if how.way in ("binary", "wine"):
        return path
    if how.way == "none":
        raise CompileError(how.line)
    build = build_of(path, md, interface)
    assert build is not None  # how_it_runs said "sources"
    cc = compiler(build.cplusplus) or "gcc"
    key = hashlib.sha256(f"{_sha256(path)} {interface} {RECIPE} {_compiler_identity(cc)}".encode()).hexdigest()[:24]
    folder = cache_folder() / key
    target = folder / path.name
    if target.is_file():
        return target
    folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=folder) as tmp:
        work = Path(tmp)
        archive.unpack(path, work, "FMU", lambda m: m.startswith("sources/"))
        model_id = identifier(md, interface)
        system = fmpy.system if fmpy.system in EXTENSIONS else "linux"
        library = work / f"{model_id}{EXTENSIONS[system]}"
        _compile(path, md, build, cc, work / "sources", library, folder / "compile.log")
        staged = work / path.name
        with zipfile.ZipFile(path) as src, zipfile.ZipFile(staged, "w", zipfile.ZIP_DEFLATED) as dst:
            for info in src.infolist():
                dst.writestr(info, src.read(info))
            dst.write(library, f"binaries/{this_platform(md)}/{library.name}")
        os.replace(staged, target)  # atomic: a process compiling the same FMU at once writes the same bytes
    return target


def _compile(path: Path, md: Any, build: Build, cc: str, sources: Path, library: Path, log: Path) -> None:
    """Each source set to objects with its own language, definitions and include folders,
    then one shared library; the log of every command kept in ``log``."""
    fmi3 = md.fmiVersion.startswith("3.")
    objects, lines = [], []
    for n, s in enumerate(build.sets):
        cplusplus = (s.language or "").startswith("C++")
        if s.language and s.language not in STANDARDS:
            raise CompileError(f"{path}: its sources are in {s.language}; this importer compiles "
                               f"{', '.join(STANDARDS)}")
        std = STANDARDS.get(s.language or "C99")
        defines = [f"-D{name}" + (f"={value}" if value is not None else "") for name, value in s.definitions]
        if fmi3:
            defines.append("-DFMI3_OVERRIDE_FUNCTION_PREFIX")  # fmi3Functions.h: the actual names in a shared library
        includes = [f"-I{sources}", *[f"-I{sources / i}" for i in s.includes], f"-I{HEADERS}"]
        for f in s.files:
            if not (sources / f).is_file():
                raise CompileError(f"{path}: its build description lists sources/{f}, which the FMU does not have")
            obj = library.parent / f"set{n}_{len(objects)}.o"
            cmd = [compiler(cplusplus) or cc, f"-std={std}", "-O2", "-fPIC", "-c",
                   "-Werror=implicit-function-declaration" if not cplusplus else "-w", *s.options, *defines,
                   *includes, str(sources / f), "-o", str(obj)]
            _run(cmd, path, lines, log)
            objects.append(str(obj))
    libs = [f"-l{lib}" for lib in (*build.libraries, "m")]
    _run([compiler(build.cplusplus) or cc, "-shared", "-o", str(library), *objects, *libs], path, lines, log)


def _run(cmd: list[str], path: Path, lines: list[str], log: Path) -> None:
    try:
        run = subprocess.run(cmd, capture_output=True, text=True, timeout=COMPILE_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise CompileError(f"{path}: compiling its sources took more than {COMPILE_TIMEOUT_S} s") from None
    lines += ["$ " + shlex.join(cmd), run.stdout, run.stderr]
    log.write_text("\n".join(lines))
    if run.returncode != 0:
        first = next((ln for ln in run.stderr.splitlines() if " error" in ln or "error:" in ln),
                     (run.stderr.strip().splitlines() or ["(no message)"])[0])
        raise CompileError(f"{path}: compiling its sources failed: {' '.join(first.split())} (the whole log: {log})")
