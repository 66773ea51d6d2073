"""A Windows FMU on Linux: its DLL loaded by a small C server (fmi2server.c, compiled here
with mingw-w64) that runs under wine, alone in its process, as a remote slave (client.py).

    slave = WineSlave(path, "controller", md, on_log, host=Host(namespaces="bwrap"))

The master reads the model description and sends value references, so the server needs no
XML or JSON; one message per macro step carries the inputs, doStep and the outputs, as for
every remote slave (wire.py). fmpy's remoting (fmpy.util.add_remoting) was the other way:
one message per FMI call, 1-2 ms each under wine, and its server shut itself down early
under wine (issue 23): this is the remote-slave design the hardening asked for, with a
server wine can run.

Wine needs a prefix (its C: drive and registry): one is made once per wine version under the
cache (``prepare``; a few seconds) and given to each server read-only (bwrap); its writes
go nowhere. FMI 2.0 co-simulation only: an FMI 3.0 or model-exchange Windows FMU is refused
by how_it_runs with one line. The same server compiled with gcc (``platform="linux64"``)
runs a Linux FMU the same way: the tests check the protocol with it, under ASan too.
"""
from __future__ import annotations

import dataclasses
import hashlib
import math
import os
import shutil
import struct
import subprocess
import tempfile
from functools import lru_cache
from pathlib import Path, PureWindowsPath
from typing import Any, Callable

import fmpy

from .. import archive
from ..errors import BadInput
from ..fmi import binaries
from ..sandbox import layer
from . import wire
from .client import Host, RemoteSlave

SOURCE = Path(__file__).with_name("fmi2server.c")
# the server's compiler, its file and its flags, by the platform of the FMU's binary
COMPILERS = {"win64": ("x86_64-w64-mingw32-gcc", "fmi2server.exe", []),
             "linux64": ("gcc", "fmi2server", ["-ldl"])}
CFLAGS = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror"]
WINE_ENV = {"WINEDEBUG": "-all", "WINEDLLOVERRIDES": "mscoree,mshtml="}  # quiet; no Mono or Gecko to fetch
# the calls of wire.NCALL, and the kinds of fmi2server.c
LOAD, INSTANTIATE, ENTER, EXIT, SET, CLOSE = 1, 2, 3, 4, 5, 6
CALL_NAMES = {LOAD: "loading its library", INSTANTIATE: "fmi2Instantiate", ENTER: "fmi2EnterInitializationMode",
              EXIT: "fmi2ExitInitializationMode", SET: "fmi2Set", CLOSE: "fmi2Terminate"}
KIND_CODES = {"Real": 0, "Integer": 1, "Boolean": 2, "String": 3}
PACKERS: dict[str, tuple[str, Callable[[Any], Any]]] = {"Real": ("d", float), "Integer": ("i", int),
                                                    "Boolean": ("i", lambda x: int(bool(x)))}


class WineUnavailable(BadInput):
    """What a Windows FMU needs here is missing (exit code 2: nothing ran)."""


def _cached(name: str, key: str, make: Callable[[Path], None]) -> Path:
    """build/compiled-fmus/<name>-<key>, made once by ``make(temporary folder)``, atomically."""
    target = binaries.cache_folder() / f"{name}-{key}"
    if target.exists():
        return target
    target.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=f".{name}-", dir=target.parent))
    try:
        make(work)
        try:
            os.rename(work, target)
        except OSError:  # another process made it first: theirs is the same
            if not target.exists():
                raise
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return target


@lru_cache(maxsize=None)
def server(platform: str = "win64") -> Path:
    """The server for FMUs with ``platform`` binaries, compiled at first use (cached by its
    source and the compiler)."""
    cc, name, libs = COMPILERS[platform]
    if shutil.which(cc) is None:
        raise WineUnavailable(f"no {cc} here to compile the server for {platform} FMUs: install "
                              f"{'gcc-mingw-w64-x86-64' if platform == 'win64' else 'gcc'}")
    key = hashlib.sha256(SOURCE.read_bytes() + " ".join([binaries._compiler_identity(cc), *CFLAGS]).encode())

    def make(folder: Path) -> None:
        run = subprocess.run([cc, *CFLAGS, "-I", str(binaries.HEADERS), str(SOURCE), "-o", str(folder / name), *libs],
                             capture_output=True, text=True)
        if run.returncode:
            raise BadInput(f"compiling {SOURCE.name} with {cc} failed: {(run.stderr.strip() or '?').splitlines()[0]}")
    return _cached(f"fmi2server-{platform}", key.hexdigest()[:16], make) / name


@lru_cache(maxsize=None)
def prefix() -> Path:
    """A wine prefix for the servers, made once per wine version (wineboot, a few seconds)."""
    wine = shutil.which("wine")
    if wine is None:
        raise WineUnavailable("no wine here to run a Windows FMU: install the Debian packages wine64 and wine")
    version = subprocess.run([wine, "--version"], capture_output=True, text=True).stdout.strip() or "wine"

    def make(folder: Path) -> None:
        env = {**os.environ, **WINE_ENV, "WINEPREFIX": str(folder)}
        run = subprocess.run([wine, "wineboot", "--init"], env=env, capture_output=True, text=True, timeout=300)
        subprocess.run(["wineserver", "-w"], env=env, timeout=300)  # its registry written before the folder moves
        if run.returncode or not (folder / "system.reg").is_file():
            raise WineUnavailable(f"wine could not make its prefix ({version}): {run.stderr.strip()[-300:]}")
    return _cached("wine-prefix", hashlib.sha256(version.encode()).hexdigest()[:12], make)


def own_prefix(folder: Path) -> Path:
    """A prefix in ``folder`` whose registry is its own and whose C: drive is the shared
    prefix's (the registry is what wine writes; 1.7 MB with wine 8.0)."""
    shared = prefix()
    (folder / "dosdevices").mkdir(parents=True, exist_ok=True)
    for name in ("system.reg", "user.reg", "userdef.reg", ".update-timestamp"):
        if (shared / name).is_file():
            shutil.copyfile(shared / name, folder / name)
    links = {"drive_c": shared / "drive_c", "dosdevices/c:": Path("../drive_c"), "dosdevices/z:": Path("/")}
    for link, to in links.items():
        if not (folder / link).is_symlink():
            (folder / link).symlink_to(to)
    return folder


def prepare(platform: str = "win64") -> None:
    """Everything a server needs, made now (the static check of validate, resolve), so that
    a failure is said once, before any run."""
    server(platform)
    if platform == "win64":
        prefix()


def _texts(*values: str) -> bytes:
    return wire.pack_texts(values)


class WineSlave(RemoteSlave):
    """An FMI 2.0 co-simulation FMU's ``platform`` binary in fmi2server.c's process: under
    wine for win64, natively for linux64 (the tests)."""

    def __init__(self, path: Path | str, name: str, md: Any, on_log: Callable | None = None,
                 interface: str = "co-simulation", solver: dict | None = None, shapes: dict | None = None,
                 host: Host | None = None, platform: str = "win64"):
        if interface != "co-simulation" or not md.fmiVersion.startswith("2."):
            raise BadInput(f"{path}: a Windows binary runs here for FMI 2.0 co-simulation only, not FMI "
                           f"{md.fmiVersion} {interface}")
        self.platform = platform
        prepare(platform)
        super().__init__(path, name, md, on_log, interface, solver, shapes, host)

    def _start(self) -> None:
        """The FMU unpacked here (its binary and resources, checked as every archive), given
        to the server to read, and wine its prefix; then the server started."""
        self.unpacked = self.folder / f"fmu_{self.name}"
        self.unpacked.mkdir(parents=True, exist_ok=True)
        folder = f"binaries/{self.platform}/"
        archive.unpack(self.path, self.unpacked, "FMU", lambda m: m.startswith((folder, "resources/")))
        (self.unpacked / "resources").mkdir(exist_ok=True)
        h = self.host
        readable = [*h.readable, self.unpacked, server(self.platform)]
        command, env = [str(server(self.platform))], dict(h.env)
        if self.platform == "win64":
            command.insert(0, "wine")
            # bwrap: the prefix itself, read-only, and wine's server in the sandbox's private
            # /tmp; elsewhere a prefix of this slave's own (its wine server is its own)
            in_bwrap = layer(h.namespaces) == "bwrap"
            wine_prefix = prefix() if in_bwrap else own_prefix(self.folder / f"wine_{self.name}")
            env.update(WINE_ENV, WINEPREFIX=str(wine_prefix))
            readable.append(prefix())
        self.host = dataclasses.replace(h, server=command, stdio=True, env=env, readable=readable)
        super()._start()

    def _os_path(self, path: Path) -> str:
        """The path as the FMU's system names it: wine sees the Linux files on drive Z:."""
        return "Z:" + str(path).replace("/", "\\") if self.platform == "win64" else str(path)

    def _resource_uri(self) -> str:
        where = self.unpacked / "resources"
        return PureWindowsPath(self._os_path(where)).as_uri() if self.platform == "win64" else where.as_uri()

    def _n(self, method: int, body: bytes = b"") -> Any:
        return wire.loads(self._exchange(CALL_NAMES[method], wire.frame(wire.NCALL, bytes((method,)) + body)))

    def _vrs(self, names: list[str]) -> bytes:
        vrs = [self.variables[n].valueReference for n in names]
        return wire.U32.pack(len(vrs)) + struct.pack(f"<{len(vrs)}I", *vrs)

    def call(self, method: str, *args: Any) -> Any:
        """The calls of RemoteSlave, as fmi2server.c's messages."""
        model_id = self.md.coSimulation.modelIdentifier
        if method == "load":
            library = self.unpacked / "binaries" / self.platform / (model_id + (".dll" if self.platform == "win64"
                                                                                 else ".so"))
            return self._n(LOAD, _texts(self._os_path(library), model_id))
        if method == "instantiate":
            return self._n(INSTANTIATE, _texts(self.name, self.md.guid, self._resource_uri()))
        if method == "configure":
            return None  # FMI 2.0 has no configuration mode
        if method == "enter_initialization":
            start, stop = args
            return self._n(ENTER, struct.pack("<dd", start, math.nan if stop is None else stop))
        if method == "set_values":
            groups: dict[str, list[str]] = {}
            for name in args[0]:
                groups.setdefault(self.kind_of(name).name, []).append(name)
            for kind, names in groups.items():
                values = [args[0][n] for n in names]
                if kind == "String":
                    data = wire.pack_texts(values)
                else:
                    code, conv = PACKERS[kind]
                    data = struct.pack(f"<{len(values)}{code}", *[conv(v) for v in values])
                self._n(SET, bytes((KIND_CODES[kind],)) + self._vrs(names) + data)
            return None
        if method == "exit_initialization":
            return self._n(EXIT)
        if method == "close":
            return self._n(CLOSE)
        if method == "define":
            pid, kind, names = args
            self._exchange("define", wire.frame(wire.NDEFINE, wire.U16.pack(pid) + bytes((KIND_CODES[kind],))
                                                + self._vrs(names)))
            return names
        raise ValueError(f"no such call {method!r}")


def loader(host: Host, platform: str = "win64") -> Callable[..., WineSlave]:
    """fmi.load's signature, each FMU's ``platform`` binary served by fmi2server.c on ``host``."""
    def load(path: Any, name: str, on_log: Callable | None = None, interface: str = "co-simulation",
             solver: dict | None = None, shapes: dict | None = None, model_description: Any = None) -> WineSlave:
        md = model_description or fmpy.read_model_description(str(path))
        return WineSlave(path, name, md, on_log, interface, solver, shapes, host, platform)
    return load
