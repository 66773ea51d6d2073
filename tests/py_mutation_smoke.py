"""The Python mutation smoke (docs/testing.md, in .ci/run): a fixed sample of mutants of the
Python that the full mutation run (mutmut) saw killed, each written again into a copy of
this checkout and run against the tests that killed it; the smoke fails if one survives,
so that a change that weakens the tests shows up in CI without the full run.

    python tests/py_mutation_smoke.py [--out DIR]

tests/py_mutants_smoke.txt names the mutants, one per line:
``path | the line's text | the mutated text | the tests  # what it breaks``; the line is
found by its text (stripped) in the file as it is now (``text  [k of n]`` where n lines
read alike), and its indentation kept.
"""
from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SMOKE = Path(__file__).with_name("py_mutants_smoke.txt")
COPIED = ["orchestration", "fmus", "study", "tests", "scenarios", "vehicles", "docs", "README.md", "pyproject.toml",
          "orchestrate.py", "build/fmus", "build/fmus-native"]


def entries(text: str) -> list[tuple[str, str, str, list[str], str]]:
    """(path, line, mutated, test arguments, why) of each line of the smoke list."""
    out = []
    for line in text.splitlines():
        entry, _, why = line.partition("  #")
        if entry.strip() and not entry.lstrip().startswith("#"):
            path, original, mutated, tests = (s.strip() for s in entry.split(" | "))
            out.append((path, original, mutated, tests.split(), why.strip()))
    return out


def mutated(source: str, original: str, replacement: str, where: str) -> str:
    """``source`` with its line whose stripped text is ``original`` replaced, indented alike; a
    text on several lines is told by its place, ``text  [k of n]``, as tests/c_mutation.py does."""
    text, _, place = original.partition("  [")
    lines = source.split("\n")
    at = [k for k, x in enumerate(lines) if x.strip() == text]
    index, of = (int(x) for x in place.rstrip("]").split(" of ")) if place else (1, 1)
    if len(at) != of:
        raise SystemExit(f"{SMOKE}: {where}: {len(at)} lines read {text!r}, not {of} (the code changed?)")
    k = at[index - 1]
    lines[k] = lines[k][:len(lines[k]) - len(lines[k].lstrip())] + replacement
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default=str(ROOT / "build" / "py-mutation-smoke"))
    args = p.parse_args(argv)
    copy = Path(args.out).resolve() / "checkout"
    shutil.rmtree(copy, ignore_errors=True)
    for name in COPIED:
        if (ROOT / name).is_dir():
            shutil.copytree(ROOT / name, copy / name, ignore=shutil.ignore_patterns("__pycache__"))
        elif (ROOT / name).exists():
            (copy / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / name, copy / name)
    env = dict(os.environ, PYTHONPATH=str(copy), PYTHONDONTWRITEBYTECODE="1")
    survivors = []
    for path, original, replacement, tests, why in entries(SMOKE.read_text()):
        target = copy / path
        source = target.read_text()
        target.write_text(mutated(source, original, replacement, path))
        t0 = time.perf_counter()
        try:
            r = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *tests],
                               cwd=copy, env=env, capture_output=True, text=True, timeout=900)
        finally:
            target.write_text(source)
        status = "survived" if r.returncode == 0 else "killed" if r.returncode == 1 else f"error {r.returncode}"
        print(f"{status:9} {path} | {original} | {replacement}  ({time.perf_counter() - t0:.0f} s; {why})", flush=True)
        if r.returncode != 1:  # 1: tests failed; anything else (no tests, a usage error) proves nothing
            survivors.append(f"{path} | {original} | {replacement}: {status}\n{r.stdout[-1500:]}")
    if survivors:
        print("not killed, though the smoke sample is of mutants the tests killed:\n" + "\n".join(survivors),
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
