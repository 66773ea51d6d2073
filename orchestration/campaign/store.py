"""A campaign's results folder: ``runs.csv`` written a row at a time as runs finish, so an
interruption keeps every finished run, and ``--resume`` finds what is missing.

    table = RunsTable(out / "runs.csv", columns)
    done = table.finished()     # {run id: row}; a row torn by a kill is dropped
    table.append(row)           # one write(2) of a whole line, then fsync

A row is appended with a single ``write`` on a file opened O_APPEND and made durable with
fsync before the next; a process killed mid-write leaves at most a last line without its
newline, which ``finished`` cuts off.
"""
from __future__ import annotations

import csv
import importlib.metadata as im
import io
import json
import os
import platform
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any, Iterable

import yaml

from ..errors import BadInput
from .worker import digest

LEADING = ["run", "status", "pass", "reason", "wall_s"]


class StoreError(BadInput):
    pass


def cell(v: Any) -> str:
    """A value as runs.csv shows it: floats as repr (round-trips exactly), lists as JSON."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (list, tuple)):
        return json.dumps(list(v))  # a float (numpy's too) as its repr
    return "" if v is None else str(v)


class RunsTable:
    def __init__(self, path: Path | str, columns: list[str]):
        self.path, self.columns = Path(path), list(columns)

    def finished(self) -> dict[str, dict]:
        """{run id: row} of the complete rows, after cutting off a torn last line."""
        if not self.path.exists():
            return {}
        raw = self.path.read_bytes()
        if raw and not raw.endswith(b"\n"):  # a line a kill interrupted: not a run
            raw = raw[:raw.rfind(b"\n") + 1]
            with open(self.path, "r+b") as f:
                f.truncate(len(raw))
        rows = list(csv.reader(io.StringIO(raw.decode("utf-8"))))
        if not rows:
            return {}
        if rows[0] != self.columns:
            raise StoreError(f"{self.path}: its columns are not this campaign's (another campaign's results?): "
                             f"start anew in another --out")
        return {r[0]: dict(zip(self.columns, r)) for r in rows[1:] if len(r) == len(self.columns)}

    def start(self) -> None:
        if not self.path.exists() or self.path.stat().st_size == 0:
            self._write(self.columns)

    def append(self, values: dict) -> None:
        self._write([cell(values.get(c)) for c in self.columns])

    def _write(self, fields: list[str]) -> None:
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerow(fields)
        fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
        try:
            os.write(fd, buf.getvalue().encode("utf-8"))
            os.fsync(fd)
        finally:
            os.close(fd)


def write_atomically(path: Path | str, text_or_bytes: str | bytes) -> None:
    path = Path(path)
    part = path.with_name(f".{path.name}.partial")
    if isinstance(text_or_bytes, bytes):
        part.write_bytes(text_or_bytes)
    else:
        part.write_text(text_or_bytes)
    os.replace(part, path)


def write_folder(folder: Path | str, files: dict[str, bytes]) -> None:
    """A run's folder ({file name: bytes}, as a worker sent it) written whole: staged beside
    it, then put in place of what was there, so that a reader never sees half of it."""
    folder = Path(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    stage = folder.with_name(f".{folder.name}.partial")
    shutil.rmtree(stage, ignore_errors=True)
    stage.mkdir()
    for name, data in files.items():
        (stage / Path(name).name).write_bytes(data)  # a file name, never a path out of the folder
    old = folder.with_name(f".{folder.name}.old")
    if folder.exists():
        shutil.rmtree(old, ignore_errors=True)
        os.replace(folder, old)
    os.replace(stage, folder)
    shutil.rmtree(old, ignore_errors=True)


def provenance(campaign: Any, files: dict, argv: Iterable[str]) -> dict:
    """campaign.resolved.yaml's content: what ran, from which files, on what."""

    def version(pkg: str) -> str | None:
        try:
            return im.version(pkg)
        except im.PackageNotFoundError:
            return None
    root = Path(__file__).resolve().parents[2]
    try:
        commit = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True,
                                timeout=10).stdout.strip() or None
        dirty = bool(subprocess.run(["git", "-C", str(root), "status", "--porcelain"], capture_output=True,
                                    text=True, timeout=10).stdout.strip()) if commit else None
    except (OSError, subprocess.SubprocessError):
        commit = dirty = None
    return {
        "campaign": str(campaign.file),
        "campaign_sha256": _sha(campaign.file),
        "base": str(campaign.base_file),
        "base_sha256": _sha(campaign.base_file),
        "definition": campaign.data,
        "runs": len(campaign.runs),
        "grid_points": len(campaign.runs) // campaign.samples,
        "samples_per_point": campaign.samples,
        "plan_sha256": campaign.plan_hash(),
        "files": {p: sha for p, sha in files.items()},
        "command": " ".join(argv),
        "software": {"tdc-cosim": version("tdc-cosim"), "commit": commit, "uncommitted_changes": dirty,
                     "python": platform.python_version(), "numpy": version("numpy"), "fmpy": version("fmpy"),
                     "pythonfmu": version("pythonfmu")},
        "machine": {"system": platform.platform(), "cpus": os.cpu_count(), "executable": sys.executable},
    }


def _sha(path: Path | str) -> str:
    return digest(path)


def check_resumable(out: Path, prov: dict) -> None:
    """Refuse to resume into a folder whose campaign, or whose FMUs, differ from these."""
    f = Path(out) / "campaign.resolved.yaml"
    if not f.exists():
        raise StoreError(f"{out}: no campaign.resolved.yaml, so nothing to resume; run without --resume")
    old = yaml.safe_load(f.read_text()) or {}
    if old.get("plan_sha256") != prov["plan_sha256"]:
        raise StoreError(f"{f}: its runs are not this campaign's (plan_sha256 {str(old.get('plan_sha256'))[:12]} "
                         f"against {prov['plan_sha256'][:12]}: the campaign file, its base or the seed changed); "
                         f"start anew in another --out")
    for p, sha in prov["files"].items():
        if (old.get("files") or {}).get(p) not in (None, sha):
            raise StoreError(f"{f}: {p} changed since the campaign started (sha256 {sha[:12]}, was "
                             f"{old['files'][p][:12]}); results would mix two versions of it: start anew in "
                             f"another --out")
