"""Build every FMU source into ``build/fmus/<ModelIdentifier>.fmu``.

    python -m fmus.build [--force] [NAME ...]      (also: python orchestrate.py build)

An FMU source is ``fmus/<kind>/<ModelIdentifier>.py``. Each vehicle file
``vehicles/<vehicle>.yaml`` (fmus/vehicles.py) adds ``UnderwaterVehicle_<vehicle>``, the plant
with the vehicle's coefficients as its parameters' start values, ``ComputedTorqueController_<vehicle>``,
the baseline with that vehicle as its nominal model, and, when the vehicle has thrusters,
``Thrusters_<vehicle>`` (``Thrusters`` alone has no layout and is not built). Each FMU carries the shared
maths of ``fmus/common`` in its resources, under a package name of its own
(``_<ModelIdentifier>_<digest>``, the script's ``fmus.common`` imports rewritten to it):
FMUs loaded into one process then never share modules, so none depends on another's
extraction folder or build, and the FMU runs without this project installed. A source is
rebuilt only when its digest (its script, ``fmus/common``, this file and the pythonfmu
version) changed. Each build runs pythonfmu in a fresh process: pythonfmu imports the
script, and Python's module cache would otherwise mix builds.
"""
import argparse
import functools
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from orchestration.errors import BadInput, RunFailure

ROOT = Path(__file__).resolve().parent.parent
SOURCES = ROOT / "fmus"
COMMON = SOURCES / "common"
BUILD_DIR = ROOT / "build" / "fmus"


class BuildError(RunFailure):
    """A build that failed (pythonfmu's message inside)."""


# script -> the constant a vehicle file sets in it
PER_VEHICLE = {"UnderwaterVehicle": "VEHICLE", "ComputedTorqueController": "VEHICLE", "Thrusters": "LAYOUT"}
VEHICLE_ONLY = {"Thrusters"}


class Source(str):
    """An FMU script's path; a per-vehicle variant also has the template's class name, the
    constant to set and the vehicle file."""
    template = constant = vehicle = None


def sources():
    """ModelIdentifier -> Source, for every FMU source and per-vehicle variant."""
    scripts = sorted(p for p in SOURCES.glob("*/*.py") if p.parent != COMMON and p.stem[:1].isupper())
    from . import vehicles
    files = tuple((p, p.stat().st_mtime_ns) for p in sorted(vehicles.VEHICLES.glob("*.yaml")))
    return dict(_sources(tuple(scripts), files))


@functools.lru_cache(maxsize=8)
def _sources(scripts, vehicle_files):
    """sources() of these scripts and vehicle files (their modification times in the key):
    every is_stale() asks, and reading the vehicle files each time would slow every start."""
    from . import vehicles
    found = {}
    for script in scripts:
        if script.stem in found:
            raise BadInput(f"two FMU sources named {script.stem}: {found[script.stem]} and {script}")
        if script.stem not in VEHICLE_ONLY:
            found[script.stem] = Source(script)
        if script.stem in PER_VEHICLE:
            for path, _ in vehicle_files:
                if script.stem == "Thrusters" and "thrusters" not in (vehicles.raw(path) or {}):
                    continue
                variant = Source(script)
                variant.template, variant.constant, variant.vehicle = script.stem, PER_VEHICLE[script.stem], path
                found[f"{script.stem}_{path.stem}"] = variant
    return found


def script_text(name, source):
    """The script pythonfmu builds: a variant's class renamed and its constant set from the
    vehicle file (loaded and checked here, so a bad file fails the build with its message)."""
    text = Path(source).read_text()
    if source.template is None:
        return text
    from . import vehicles
    v = vehicles.load(source.vehicle)
    value = v.parameters if source.constant == "VEHICLE" else v.thrusters
    text, n = re.subn(rf"^{source.constant} = None$", f"{source.constant} = {value!r}", text, flags=re.M)
    text, m = re.subn(rf"^class {source.template}\(", f"class {name}(", text, flags=re.M)
    if n != 1 or m != 1:
        raise BuildError(f"{source}: expected one '{source.constant} = None' line and one class {source.template}")
    return text


def _common_files():
    return sorted(p for p in COMMON.glob("*.py"))


def digest(script):
    import pythonfmu
    h = hashlib.sha256(pythonfmu.__version__.encode())
    extra = [script.vehicle, SOURCES / "vehicles.py"] if getattr(script, "vehicle", None) else []
    for f in [Path(script), Path(__file__), SOURCES / "__init__.py", *_common_files(), *extra]:
        h.update(f.name.encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def fmu_path(name, build_dir=BUILD_DIR):
    return Path(build_dir) / f"{name}.fmu"


def _stamp(name, build_dir):
    return Path(build_dir) / f".{name}.sha256"


def is_stale(name, build_dir=BUILD_DIR):
    script = sources()[name]
    stamp = _stamp(name, build_dir)
    return not (fmu_path(name, build_dir).exists() and stamp.exists()
                and stamp.read_text().strip() == digest(script))


def build_one(name, build_dir=BUILD_DIR):
    script = sources()[name]
    build_dir = Path(build_dir)
    build_dir.mkdir(parents=True, exist_ok=True)
    stamp = digest(script)
    package = common_package(name, stamp)
    with tempfile.TemporaryDirectory(prefix=f"build_{name}_") as tmp:
        stage, out = Path(tmp, "stage"), Path(tmp, "out")
        (stage / package).mkdir(parents=True)
        out.mkdir()
        staged = stage / f"{name}.py"
        staged.write_text(re.sub(r"\bfmus\.common\b", package, script_text(name, script)))
        for f in _common_files():  # relative imports inside: they work under any package name
            shutil.copy2(f, stage / package / f.name)
        cmd = [sys.executable, "-m", "pythonfmu", "build", "-f", str(staged), "--handle-state",
               "--serialize-state", "-d", str(out), str(stage / package)]  # FMU state: slavebase.py
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        run = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True, env=env)
        built = out / f"{name}.fmu"
        if run.returncode != 0 or not built.exists():
            raise BuildError(f"building {name} ({Path(script).relative_to(ROOT)}) failed:\n{run.stderr.strip()}")
        os.replace(built, fmu_path(name, build_dir))  # never a half-written FMU
    _stamp(name, build_dir).write_text(stamp + "\n")
    return fmu_path(name, build_dir)


def common_package(name, stamp):
    """The name under which FMU ``name`` carries fmus/common."""
    return f"_{name}_{stamp[:12]}"


def build(names=None, force=False, build_dir=BUILD_DIR, log=None):
    """Build the named FMUs (default: all) that are stale; return name -> path."""
    names = list(sources()) if not names else list(names)
    unknown = [n for n in names if n not in sources()]
    if unknown:
        raise BadInput(f"unknown FMU source(s) {unknown}; known: {sorted(sources())}")
    todo = [n for n in names if force or is_stale(n, build_dir)]
    with ThreadPoolExecutor(max_workers=max(1, min(len(todo), os.cpu_count() or 1))) as pool:
        for path in pool.map(lambda n: build_one(n, build_dir), todo):
            if log:
                log(f"built {path.relative_to(ROOT) if path.is_relative_to(ROOT) else path}")
    return {n: fmu_path(n, build_dir) for n in names}


def ensure_built(paths):
    """Build what is missing or stale among ``paths`` that point into build/fmus/ (the
    scenarios name our FMUs there; a clean checkout has none yet). Other paths are left."""
    names = []
    for path in paths:
        try:
            rel = Path(path).resolve().relative_to(BUILD_DIR.resolve())
        except ValueError:
            continue
        if rel.suffix == ".fmu" and len(rel.parts) == 1 and rel.stem in sources() and is_stale(rel.stem):
            names.append(rel.stem)
    if names:
        build(names)


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m fmus.build", description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help="ModelIdentifiers to build (default: all)")
    parser.add_argument("--force", action="store_true", help="rebuild even when up to date")
    args = parser.parse_args(argv)
    try:
        paths = build(args.names, force=args.force, log=print)
    except (BadInput, RunFailure) as e:
        print(f"error: {e}", file=sys.stderr)
        return e.exit_code
    for name, path in paths.items():
        print(f"{name}: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
