"""``orchestrate.py``: the generic master's commands (orchestration/cli.py) and this
project's: ``build`` (the FMUs), ``report`` (a folder of scenarios), ``validate`` (a
controller FMU). Scenarios that name our FMUs in build/fmus/ get them built first.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from fmus import build
from fmus.build import ensure_built
from orchestration.cli import Cli, parallel_options
from orchestration.errors import BadInput, RunFailure
from orchestration.text import printable

ROOT = Path(__file__).resolve().parents[1]


def prepare(scenario: Any) -> None:
    """Our FMUs that the scenario names, built when missing or stale."""
    ensure_built(c["fmu"] for c in scenario.data["components"].values() if isinstance(c, dict) and "fmu" in c)


def cmd_build(cli: Cli, argv: list[str]) -> int:
    if "--native" in argv:
        from fmus.native import build as native  # here: the C build, for --native only (start-up time)
        return native.main([a for a in argv if a != "--native"])
    return build.main(argv)


def native_swap() -> dict[str, str]:
    """--native: every build/fmus/<id>.fmu a scenario names swapped for its native twin in
    build/fmus-native/ (built first): the master's FMU-swap map (scenario.load's ``swap``)."""
    from fmus.native import build as native  # here: the C build, for --native only (start-up time)
    paths = native.build()
    return {str(build.fmu_path(n).resolve()): str(p) for n, p in paths.items()}


def cmd_report(cli: Cli, argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="orchestrate.py report", description="Run a folder of scenarios and report.")
    p.add_argument("folder", help="a folder of scenarios (files named _*.yaml are partials, not run)")
    p.add_argument("--out", required=True, help="where README.md and the figures go")
    p.add_argument("--runs", help="where the runs' results go (default results/report-<folder>)")
    parallel_options(p)
    args = p.parse_args(argv)
    if not Path(args.folder).is_dir():
        raise BadInput(f"{args.folder}: not a folder of scenarios")

    from .report import generate  # here: each command imports what it runs (start-up time)
    build.build()
    readme, failed = generate(args.folder, args.out, args.runs, args.jobs, args.quiet, args.scheduler, cli.swap)
    print(f"wrote {readme}"
          + (f"; {len(failed)} run(s) failed: " + ", ".join(c.name for c in failed) if failed else ""))
    return 1 if failed else 0


def cmd_validate(cli: Cli, argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="orchestrate.py validate",
                                description="Validate a controller FMU against the reference plants "
                                            "(docs/validation.md).")
    p.add_argument("fmu", help="the controller FMU (FMI 2.0 or 3.0 co-simulation)")
    p.add_argument("--map", help="map of the standard ports onto the FMU's variables (docs/validation.md)")
    p.add_argument("--suite", help="the suite file (default scenarios/validation/suite.yaml)")
    p.add_argument("--sample-period", type=float, help="s (default: the FMU's default experiment step, else 0.01)")
    p.add_argument("--out", help="report folder (default results/validation-<fmu name>)")
    p.add_argument("--jobs", type=int, help="cases run in parallel (default 2)")
    p.add_argument("--vehicle", action="append", metavar="NAME",
                   help="run the suite's cases of this vehicle only (vehicles/NAME.yaml; repeatable; default: all)")
    p.add_argument("--keep-going", action="store_true",
                   help="run every case, also after one timed out (by default the cases not started yet are "
                        "not run, so that a hanging controller is reported in minutes)")
    p.add_argument("--sandbox", choices=("bwrap", "unshare", "none"), default="bwrap",
                   help="the controller's sandbox (docs/security.md): bwrap (default; refused where bubblewrap "
                        "cannot sandbox); unshare (PID and network namespaces only: it can write your files); none")
    p.add_argument("--no-sandbox", dest="sandbox", action="store_const", const="none",
                   help="run the controller unisolated, on purpose (the report says its verdict is not protected)")
    p.add_argument("--quiet", action="store_true")
    p.add_argument("--debug", action="store_true")
    args = p.parse_args(argv)

    from .validation.harness import default_folder, validate  # here: start-up time (as above)
    from .validation.reports import HEADLINE
    try:
        report, code = validate(args.fmu, args.map, args.suite, args.sample_period, args.out, args.jobs,
                                log=(lambda *a: None) if args.quiet else lambda line: print(printable(line)),
                                vehicles=args.vehicle, sandbox=args.sandbox, keep_going=args.keep_going,
                                swap=cli.swap)
    except BadInput as e:
        raise BadInput(str(e).replace("\n", "; ")) from None
    n_pass = sum(c["passed"] for c in report["cases"])
    print(f"{HEADLINE[report['verdict']]}: {n_pass} of {len(report['cases'])} cases passed"
          + ("" if report["static_checks_passed"] else "; a static check failed")
          + ("; interrupted" if report["interrupted"] else "")
          + ("" if report["protected"] else f"; the controller was not sandboxed ({report['sandbox']})")
          + f"; report in {args.out or default_folder(args.fmu)}/report.md")
    return code


def cmd_cross_check(cli: Cli, argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="orchestrate.py cross-check",
                                description="The FMI cross-check: export our native FMUs with their references "
                                            "and import every other tool's FMU of the repository "
                                            "(docs/interop.md).")
    p.add_argument("--out", required=True, help="the cross-check repository (its fmus/ and results/)")
    p.add_argument("--debug", action="store_true")
    args = p.parse_args(argv)
    from . import crosscheck  # here: start-up time (as above)
    exported, imported = crosscheck.cross_check(Path(args.out), native_swap())
    for f in exported:
        print(f"exported {f}")
    for r in imported:
        kind = r.kind if r.fmi_version == "2.0" else f"{r.kind} (FMI {r.fmi_version})"  # 2.0: the usual case
        print(f"{r.verdict:<9} {kind} {r.tool} {r.tool_version} {r.model}" + (f": {r.why}" if r.why else ""))
    counts = {v: sum(r.verdict == v for r in imported) for v in ("passed", "failed", "rejected")}
    print(f"{len(exported)} FMUs exported; imported {len(imported)}: " + ", ".join(f"{n} {v}" for v, n in
                                                                                  counts.items()))
    return 0


COMMANDS = {
    "build": (cmd_build, "orchestrate.py build [--native] [--force] [NAME ...]",
              "build this project's FMUs that are missing or stale into build/fmus/ (python -m fmus.build);\n"
              "                  --native: their C twins into build/fmus-native/ (python -m fmus.native.build)\n"
              "  --native        (with any command) run our FMUs' native twins instead of the pythonfmu ones"),
    "report": (cmd_report, "orchestrate.py report FOLDER --out DIR [--jobs N | --scheduler tcp://HOST:PORT]",
               "run every scenario of a folder in parallel processes and write its report\n"
               "                  (the folder's _report.yaml: the paper's figures and claims, robustness)"),
    "cross-check": (cmd_cross_check, "orchestrate.py cross-check --out REPO",
                    "the FMI cross-check: our native FMUs with references into REPO/fmus/, our master's\n"
                    "                  results over every other tool's FMU of REPO into REPO/results/"),
    "validate": (cmd_validate,
                 "orchestrate.py validate CONTROLLER.fmu [--map MAP.yaml] [--suite SUITE.yaml] [--out DIR]",
                 "check a controller FMU and run it against the reference plants\n"
                 "                  (docs/validation.md); exit 0 pass, 1 fail, 2 bad input, 3 not judged"),
}


def main(argv: list[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    cli = Cli(COMMANDS, prepare)
    if "--native" in argv and argv[:1] != ["build"]:
        argv.remove("--native")
        try:
            cli.swap.update(native_swap())
        except (BadInput, RunFailure) as e:
            print(f"error: {e}", file=sys.stderr)
            return e.exit_code
    return cli.main(argv)


if __name__ == "__main__":
    from orchestration.fmi import exit_process
    exit_process(main())
