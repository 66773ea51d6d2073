"""Mutation testing of the native FMUs' C (fmus/native/, docs/testing.md): each mutant of a C
file, made by universalmutator's C rules and kept if it compiles as the build compiles
(-std=c99 -Wall -Wextra -Werror), put into a copy of this checkout, and the tests that
exercise the native FMUs run there against it (they rebuild the FMUs from the mutated C).

    python tests/c_mutation.py [FILE ...] [--jobs 2] [--sample N] [--seed S] [--out DIR]
    python tests/c_mutation.py --smoke        # CI: the fixed sample of tests/c_mutants_smoke.txt
    python tests/c_mutation.py --again        # the survivors and crashes of DIR/results.jsonl, run again
    python tests/c_mutation.py --again survivors   # the survivors only
    python tests/c_mutation.py --score        # the table of DIR/results.jsonl

A mutant is killed when the tests fail, run past ten times their time on the original or
crash (a signal); it survives when they pass. Results go one line per mutant into DIR/results.jsonl (default
build/c-mutation/); a second run with the same DIR skips the mutants it holds (resumable).
Score = killed / (killed + survived), per file, equivalent mutants left out. A mutant is
named by its file, its line's text and the mutated text (``file | line | mutated``), which
stay true while other lines change: tests/equivalent_c_mutants.txt lists the equivalent
ones so, with the reason after a '#'; ``--smoke`` runs those of tests/c_mutants_smoke.txt,
each seen killed, and fails if one survives, so that a change that weakens the tests shows
up in CI without a full run.
"""
from __future__ import annotations

import argparse
import json
import os
import random
import shutil
import subprocess
import sys
import tarfile
import tempfile
import threading
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Callable, Iterable

ROOT = Path(__file__).resolve().parent.parent
NATIVE = ROOT / "fmus" / "native"
sys.path.insert(0, str(ROOT))
from fmus.native.toolchain import CFLAGS  # noqa: E402

# the maths and the shells (issue 28); every native FMU compiles all of them
FILES = ["kinematics.c", "kinetics.c", "vehicle.c", "control.c", "trajectory.c", "noise.c", "linalg.c", "thrusters.c",
         "fmi2_shell.c", "fmi3_shell.c", "shell_common.c"]
# what exercises the native C: the twins' parity, messages and statuses, the sources compiled
# under ASan and UBSan (what only a sanitizer sees: a read out of bounds) and two hosts under
# valgrind (a read of memory never written), model exchange, FMU state, the allowed-state
# checks and the shells' own errors; not the slow hosts (wine, libcosim, the C hosts, validate)
TESTS = ["tests/test_native.py", "tests/test_model_exchange.py", "tests/test_fmu_state.py", "tests/test_fmi_states.py",
         "tests/test_shell_errors.py", "-k",
         "not windows and not wine and not libcosim and not c_host and not orchestrate and not validate and not ssp"]
EQUIVALENT = Path(__file__).with_name("equivalent_c_mutants.txt")
SMOKE = Path(__file__).with_name("c_mutants_smoke.txt")


def compiles(mutant: Path) -> bool:
    """The mutant compiles as the build compiles it (warnings are errors there too)."""
    return subprocess.run(["gcc", *CFLAGS, "-fsyntax-only", "-I", str(NATIVE), str(mutant)],
                          capture_output=True).returncode == 0


def mutants(file: str, folder: Path, check: bool = True) -> list[Path]:
    """The mutants of fmus/native/``file`` that compile as the build compiles, in ``folder``
    (universalmutator's C rules; its --cmd check drops the others; ``check`` False: all it
    makes, unchecked, in a second)."""
    src, stem = folder / file, Path(file).stem
    made = sorted(folder.glob(f"{stem}.mutant.*.c"), key=lambda p: int(p.name.split(".")[-2]))
    if made and src.is_file() and src.read_bytes() == (NATIVE / file).read_bytes():
        return made  # made before from the same C
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    shutil.copy2(NATIVE / file, src)
    # the command compiles the file in place (universalmutator 1.14.1 moves each mutant there;
    # a command naming MUTANT fails in its clean-up)
    gcc = " ".join(["gcc", *CFLAGS, "-fsyntax-only", "-I", str(NATIVE), str(src)])
    subprocess.run([sys.executable, "-c", "import sys; from universalmutator.genmutants import main; sys.exit(main())",
                    str(src), "c", "--mutantDir", str(folder), *(["--cmd", gcc] if check else ["--noCheck"])],
                   cwd=folder, capture_output=True, text=True, check=True)
    return sorted(folder.glob(f"{stem}.mutant.*.c"), key=lambda p: int(p.name.split(".")[-2]))


def diff_line(original: Path, mutant: Path) -> tuple[int, str, str]:
    """(line, its text, the mutated text) of a mutant: universalmutator changes one line. A
    text the file has on more than one line is told by its place, ``text  [2 of 3]``, so
    that alike lines are alike mutants no more."""
    a, b = original.read_text().splitlines(), mutant.read_text().splitlines()
    for k, (x, y) in enumerate(zip(a, b), 1):
        if x != y:
            text = x.strip()
            alike = [n for n, line in enumerate(a, 1) if line.strip() == text]
            place = f"  [{alike.index(k) + 1} of {len(alike)}]" if len(alike) > 1 else ""
            return k, text + place, y.strip()
    return 0, "", ""


def named(text: str) -> dict[tuple[str, str, str], str]:
    """{(file, line, mutated): the comment} of a list of mutants, one per line as
    ``file | line | mutated  # why``."""
    out = {}
    for line in text.splitlines():
        entry, _, why = line.partition("  #")
        if entry.strip() and not entry.lstrip().startswith("#"):
            file, original, mutated = (s.strip() for s in entry.split(" | "))
            out[(file, original, mutated)] = why.strip()
    return out


def equivalent() -> Callable[[tuple[str, str, str]], bool]:
    """Whether a mutant is listed in tests/equivalent_c_mutants.txt: by its name, or by its
    line's bare text (the reason then holds on every line of that text)."""
    listed = set(named(EQUIVALENT.read_text()))
    return lambda k: k in listed or (k[0], k[1].split("  [")[0], k[2]) in listed


def key(r: dict) -> tuple[str, str, str]:
    """A result's name: its file, line text and mutated text (for a result of an earlier
    format, the line's text read back by its number, and its place among alike lines)."""
    lines = [x.strip() for x in (NATIVE / r["file"]).read_text().splitlines()]
    original = r.get("original") or lines[r["line"] - 1]
    if "  [" not in original and lines.count(original) > 1 and lines[r["line"] - 1] == original:
        alike = [n for n, x in enumerate(lines, 1) if x == original]  # a result of before places: its line's
        original += f"  [{alike.index(r['line']) + 1} of {len(alike)}]"
    return r["file"], original, r["mutated"]


def _copied(t: tarfile.TarInfo) -> tarfile.TarInfo | None:
    """What a worker's copy takes of build/: the pythonfmu FMUs and the native objects, not
    the native FMUs (rebuilt from the mutant), the other tools' caches or earlier runs."""
    parts = t.name.split("/")
    return None if parts[0] == "build" and len(parts) > 1 and parts[1] not in ("fmus", "native-objects") else t


class Worker:
    """A copy of this checkout as it is now (no .git, no .venv; the pythonfmu FMUs already
    built), made anew for each run so that the tests and C are the checkout's, in which one
    mutant at a time replaces its file."""

    def __init__(self, base: Path, index: int):
        self.root = base / f"worker-{index}"
        shutil.rmtree(self.root, ignore_errors=True)
        self.root.mkdir(parents=True)
        with tempfile.TemporaryFile() as buf:
            with tarfile.open(fileobj=buf, mode="w") as tar:
                for p in sorted(ROOT.iterdir()):
                    if p.name not in (".git", ".venv", "results") and not p.name.startswith(".mutmut"):
                        tar.add(p, arcname=p.name, filter=_copied)
            buf.seek(0)
            with tarfile.open(fileobj=buf) as tar:
                tar.extractall(self.root, filter="data")
        self.env = dict(os.environ, PYTHONPATH=str(self.root), PYTHONDONTWRITEBYTECODE="1")

    def test(self, file: str, mutant: Path | None, timeout: float | None) -> tuple[str, float]:
        """("killed", "survived" or "timeout"; seconds) of the tests with ``mutant`` in
        place of ``file`` (None: the original)."""
        target = self.root / "fmus" / "native" / file
        original = (NATIVE / file).read_bytes()
        if mutant is not None:
            target.write_bytes(mutant.read_bytes())
        t0 = time.perf_counter()
        try:
            r = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *TESTS],
                               cwd=self.root, env=self.env, capture_output=True, text=True, timeout=timeout)
            status = "survived" if r.returncode == 0 else "killed" if r.returncode == 1 else \
                "crashed" if r.returncode < 0 else f"error {r.returncode}"  # a signal: the tests crashed
            if mutant is None and r.returncode != 0:
                raise SystemExit(f"the tests fail on the original C (exit {r.returncode}):\n{r.stdout[-3000:]}\n"
                                 f"{r.stderr[-3000:]}")
        except subprocess.TimeoutExpired:
            status = "timeout"
        finally:
            target.write_bytes(original)
        return status, time.perf_counter() - t0


def _caught(status: str) -> bool:
    """Killed: the tests failed, ran past their time or crashed (a signal; "error -6" in
    the results of the first version)."""
    return status in ("killed", "timeout", "crashed") or status.startswith("error -")


def score(results: list[dict]) -> str:
    """The table of docs/testing.md: per file, killed (timeouts and crashes included), survived,
    score."""
    same = equivalent()
    rows = ["| C file | mutants run | killed | of them, crashes | survived | equivalent | score |",
            "|---|---|---|---|---|---|---|"]
    for file in sorted({r["file"] for r in results}):
        mine = [r for r in results if r["file"] == file and r["status"] != "no longer compiles"]
        eq = sum(same(key(r)) for r in mine)
        killed = sum(_caught(r["status"]) for r in mine if not same(key(r)))
        survived = sum(r["status"] == "survived" for r in mine if not same(key(r)))
        crashes = sum(r["status"] == "crashed" or r["status"].startswith("error -") for r in mine if not same(key(r)))
        pct = f"{100.0 * killed / (killed + survived):.1f} %" if killed + survived else "-"
        rows.append(f"| {file} | {len(mine)} | {killed} | {crashes} | {survived} | {eq} | {pct} |")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("files", nargs="*", help=f"C files of fmus/native/ (default: {' '.join(FILES)})")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--sample", type=int, help="this many mutants per file, drawn with --seed")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", default=str(ROOT / "build" / "c-mutation"))
    p.add_argument("--smoke", action="store_true", help="the fixed sample of tests/c_mutants_smoke.txt")
    p.add_argument("--score", action="store_true", help="only print the table of DIR/results.jsonl")
    p.add_argument("--again", nargs="?", const="all", choices=["all", "survivors"],
                   help="run the survivors and the crashes of DIR/results.jsonl again (new tests); "
                        "'survivors': those only")
    args = p.parse_args(argv)
    out = Path(args.out).resolve()  # universalmutator runs in the mutants' folder
    out.mkdir(parents=True, exist_ok=True)
    log = out / ("smoke.jsonl" if args.smoke else "results.jsonl")
    if args.smoke and log.exists():
        log.unlink()
    results = [json.loads(x) for x in log.read_text().splitlines()] if log.exists() else []
    results = list({key(r): r for r in results}.values())  # a mutant run again: its last result
    if args.score:
        print(score(results))
        return 0
    if args.smoke:
        work = _by_name(out / "smoke-mutants", named(SMOKE.read_text()), SMOKE)
    elif args.again:  # their new results are appended, and count (the last of a name does)
        same = equivalent()
        # and the crashes: before tests/conftest.py ended the test process as orchestrate.py does,
        # pythonfmu's exit abort (exit 134) after passing tests counted as one
        rerun = ("survived",) if args.again == "survivors" else ("survived", "crashed", "error -")
        again = {key(r) for r in results if r["status"].startswith(rerun) and not same(key(r))}
        work = _by_name(out / "again-mutants", again, log)
        results[:] = [r for r in results if key(r) not in again]
    else:
        work = _work(out, args.files or FILES, args.sample, args.seed, results)
    workers = [Worker(out, k) for k in range(args.jobs)]
    _, t_base = workers[0].test(FILES[0], None, None)  # the tests pass on the original: what a kill means
    print(f"{len(work)} mutants to run; the tests take {t_base:.0f} s on the original C", flush=True)
    lock, free = threading.Lock(), list(workers)

    def one(item: tuple[str, Path]) -> None:
        file, mutant = item
        if not compiles(mutant):  # found by name (--smoke, --again) in the C as it is now: it may no longer
            status, seconds = "no longer compiles", 0.0
        else:
            with lock:
                w = free.pop()
            try:
                status, seconds = w.test(file, mutant, timeout=10 * t_base + 60)
            finally:
                with lock:
                    free.append(w)
        line, original, mutated = diff_line(mutant.parent / file, mutant)  # the C it was made from
        r = {"file": file, "mutant": int(mutant.name.split(".")[-2]), "line": line, "original": original,
             "mutated": mutated, "status": status, "seconds": round(seconds, 1)}
        with lock:
            with open(log, "a") as f:
                f.write(json.dumps(r) + "\n")
            results.append(r)
            print(f"{status:9} {file} | {original} | {mutated}  (line {line})", flush=True)

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        list(pool.map(one, work))
    print(score(results))
    if args.smoke:
        survivors = [f"{' | '.join(key(r))} ({r['status']})" for r in results if not _caught(r["status"])]
        if survivors:
            print(f"not killed, though the smoke sample is of mutants the tests killed: {survivors}", file=sys.stderr)
            return 1
    return 0


def _number(m: Path) -> int:
    return int(m.name.split(".")[-2])


def _work(out: Path, files: list[str], sample: int | None, seed: int, results: list[dict]) -> list[tuple[str, Path]]:
    """The mutants of ``files`` not run yet (``sample`` of each, drawn with ``seed``)."""
    done = {key(r) for r in results}
    work = []
    for file in files:
        if sample:  # drawn from all it makes, checked one by one: a file's thousands need not all compile
            made = mutants(file, out / "sampled" / Path(file).stem, check=False)
            random.Random(f"{seed} {file}").shuffle(made)
            picked = []
            for m in made:
                if len(picked) == sample:
                    break
                if compiles(m):
                    picked.append(m)
            made = sorted(picked, key=_number)
        else:
            made = mutants(file, out / "mutants" / Path(file).stem)
        work += [(file, m) for m in made if (file, *diff_line(NATIVE / file, m)[1:]) not in done]
    return work


def _by_name(folder: Path, wanted: Iterable[tuple[str, str, str]], source: Path) -> list[tuple[str, Path]]:
    """The mutants named (file, line, mutated) by ``source``, found among those universalmutator
    makes of the C as it is now (one per name: two alike lines share one)."""
    wanted, work, found = set(wanted), [], set()
    for file in sorted({f for f, _, _ in wanted}):
        for m in mutants(file, folder / Path(file).stem, check=False):
            name = (file, *diff_line(NATIVE / file, m)[1:])
            if name in wanted and name not in found:
                work.append((file, m))
                found.add(name)
    missing = [" | ".join(k) for k in wanted if k not in found]
    if missing:
        raise SystemExit(f"{source}: no such mutant of the C as it is now (a line changed?): {missing}")
    return work


if __name__ == "__main__":
    sys.exit(main())
