"""Unpacking FMU and SSP archives (zip files) that may be hostile: every member must be a
plain file or folder inside the archive, and the whole must stay below a number of members
and of unpacked bytes (a zip bomb is refused before it fills the disk, and again while
unpacking if its headers lie).

    check(path, "FMU")            # the members' names, kinds, count and declared sizes
    unpack(path, folder, "FMU")   # check, then extract with a byte budget

The limits hold for one archive; a user with a larger one raises them with the
environment variables TDC_COSIM_MAX_MEMBERS and TDC_COSIM_MAX_UNPACKED_BYTES.
"""
from __future__ import annotations

import os
import stat
import zipfile
from pathlib import Path, PurePosixPath
from typing import Callable

from .errors import BadInput, RunFailure

MAX_MEMBERS, MAX_UNPACKED = 10_000, 2 << 30


class ArchiveError(BadInput):
    pass


def limits() -> tuple[int, int]:
    def env(name: str, default: int) -> int:
        text = os.environ.get(name)
        if text is None:
            return default
        if not text.isdigit():
            raise ArchiveError(f"environment variable {name} = {text!r}: expected a whole number")
        return int(text)
    return env("TDC_COSIM_MAX_MEMBERS", MAX_MEMBERS), env("TDC_COSIM_MAX_UNPACKED_BYTES", MAX_UNPACKED)


def _member_problem(info: zipfile.ZipInfo) -> str | None:
    name = info.filename
    if "\\" in name or ":" in name.split("/")[0]:
        return "a path with a backslash or a drive letter"
    if name.startswith("/"):
        return "an absolute path"
    if ".." in PurePosixPath(name).parts:
        return "a path climbing out of the archive ('..')"
    if stat.S_ISLNK(info.external_attr >> 16):
        return "a symbolic link"
    return None


def check(path: Path | str, what: str = "archive") -> list[zipfile.ZipInfo]:
    """The zip file's members, or an ArchiveError naming the file and the member at fault."""
    path = Path(path)
    try:  # a FIFO would hang the reader, a link to /dev/zero grow it: only a regular file is opened
        if not stat.S_ISREG(os.stat(path).st_mode):
            raise ArchiveError(f"{path}: not a regular file; an {what} is a zip file")
    except OSError as e:
        raise ArchiveError(f"{path}: cannot read the {what}: {e.strerror}")
    try:
        z = zipfile.ZipFile(path)
    except (zipfile.BadZipFile, OSError) as e:
        raise ArchiveError(f"{path}: not a readable {what} (a zip file): {e}")
    with z:
        members = z.infolist()
    max_members, max_bytes = limits()
    if len(members) > max_members:
        raise ArchiveError(f"{path}: {len(members)} files; an {what} may hold at most {max_members} "
                           "(TDC_COSIM_MAX_MEMBERS raises it)")
    for info in members:
        problem = _member_problem(info)
        if problem:
            raise ArchiveError(f"{path}: member {info.filename!r} is {problem}; an {what} holds only its own files")
    size = sum(m.file_size for m in members)
    if size > max_bytes:
        raise ArchiveError(f"{path}: unpacks to {size} bytes; an {what} may unpack to at most {max_bytes} "
                           "(TDC_COSIM_MAX_UNPACKED_BYTES raises it)")
    return members


def unpack(path: Path | str, folder: Path | str, what: str = "archive",
           wanted: Callable[[str], bool] | None = None) -> Path:
    """``path`` into the existing ``folder``; returns ``folder``. ``wanted(name)``: unpack only
    the members it accepts (all are checked). What it wrote stays for the caller to remove
    (it owns the folder) when this raises."""
    folder = Path(folder)
    members = check(path, what)
    if wanted is not None:
        members = [m for m in members if wanted(m.filename)]
    budget = limits()[1]
    try:
        with zipfile.ZipFile(path) as z:
            for info in members:
                target = folder / info.filename
                if info.is_dir():
                    target.mkdir(parents=True, exist_ok=True)
                    continue
                target.parent.mkdir(parents=True, exist_ok=True)
                with z.open(info) as src, open(target, "wb") as dst:
                    while chunk := src.read(1 << 20):
                        budget -= len(chunk)
                        if budget < 0:
                            raise ArchiveError(f"{path}: unpacks to more bytes than its headers say and more "
                                               f"than {limits()[1]} (TDC_COSIM_MAX_UNPACKED_BYTES raises it)")
                        dst.write(chunk)
    except (zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, NotImplementedError) as e:
        raise ArchiveError(f"{path}: a damaged {what}: {e}")
    except OSError as e:  # a full disk, say: not the archive's fault
        raise RunFailure(f"{path}: cannot unpack into {folder}: {e.strerror or e}")
    return folder


