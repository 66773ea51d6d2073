"""``orchestrate.py`` / ``orchestrate``: run a scenario, build the FMUs, and the tooling.

Exit codes: 0 success; 1 the simulation failed (an FMU error; partial results kept);
2 bad input (the message names the file and the key; nothing is written).
"""
import argparse
import sys
from pathlib import Path

USAGE = """orchestrate.py SCENARIO.yaml [--set KEY=VALUE ...] [--out DIR] [--mat] [--quiet]
       orchestrate.py build [--force] [NAME ...]
       orchestrate.py describe FMU ...
       orchestrate.py report FOLDER --out DIR [--jobs N | --scheduler tcp://HOST:PORT]
       orchestrate.py campaign SCENARIO_OR_FOLDER ... --out DIR [--jobs N | --scheduler tcp://HOST:PORT]
       orchestrate.py validate CONTROLLER.fmu [--map MAP.yaml] [--suite SUITE.yaml] [--out DIR]
       orchestrate.py export-ssp SCENARIO.yaml -o SYSTEM.ssp
       orchestrate.py SYSTEM.ssp [--set KEY=VALUE ...]

Co-simulate FMI co-simulation FMUs as a scenario describes (docs/scenarios.md), or
build this project's FMUs into build/fmus/.

commands:
  SCENARIO.yaml   run a scenario (the default command; also 'run SCENARIO.yaml');
                  an SSP archive (.ssp) runs the same way, its parameter bindings applied
  build           build the FMUs that are missing or stale (python -m orchestration.build)
  describe        print the port tables of FMUs as Markdown
  report          run every scenario of a folder in parallel processes and write a report
                  (figures, tables, the paper's claims measured)
  campaign        run many scenarios (files, or folders of them) in local processes or on a
                  Dask cluster; each run's results and a campaign.csv summary in --out
  validate        check a controller FMU and run it against the reference plants
                  (docs/validation.md); exit 0 pass, 1 fail, 2 bad input
  export-ssp      write a scenario as an SSP 1.0 archive (SystemStructure.ssd and the FMUs),
                  which libcosim and other SSP tools run (docs/interop.md)
"""


class BadInput(Exception):
    pass


def _run_parser():
    p = argparse.ArgumentParser(prog="orchestrate.py", usage="orchestrate.py SCENARIO.yaml [options]",
                                description="Run a co-simulation scenario.")
    p.add_argument("scenario", help="the scenario: a YAML file, or an SSP archive (.ssp)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a value: step=0.1, plant.current[1]=0.5, controller.Kp=[1,1,1,1,1,1]")
    p.add_argument("--out", help="output folder (default: the scenario's 'output', else results/<name>)")
    p.add_argument("--mat", action="store_true", help="also write results.mat (MATLAB)")
    p.add_argument("--no-plots", action="store_true", help="skip the PNG figures")
    p.add_argument("--quiet", action="store_true", help="no progress bar, no summary table")
    p.add_argument("--debug", action="store_true", help="show tracebacks")
    return p


def load_scenario(path, overrides=()):
    """A YAML scenario, or an SSP archive (.ssp, or an unpacked SystemStructure.ssd)."""
    from . import ssp
    from .scenario import load
    try:
        if Path(path).suffix in (".ssp", ".ssd"):
            return ssp.load(path, overrides)
        return load(path, overrides)
    except ssp.SSPError as e:
        raise BadInput(str(e))


def cmd_run(argv):
    args = _run_parser().parse_args(argv)
    import shutil
    from .scenario import resolve
    data, source = load_scenario(args.scenario, args.set)
    try:
        resolved = resolve(data, source)
        out = Path(args.out or data.get("output") or Path("results") / resolved.name)
        return execute(resolved, out, args)
    finally:
        if data.get("_cleanup"):
            shutil.rmtree(data["_cleanup"], ignore_errors=True)


def execute(resolved, out, args):
    from . import run
    quiet = args.quiet or not sys.stderr.isatty()

    def on_log(slave, status, category, message):
        if status == 1:
            print(f"warning: component '{slave.name}': {message.strip()}", file=sys.stderr)

    bar = None
    if not quiet:
        from tqdm import tqdm
        bar = tqdm(total=resolved.n_steps, unit="step", desc=resolved.name, leave=False, file=sys.stderr)

    def progress(k, last=[0]):
        if k - last[0] >= 50 or k == resolved.n_steps:
            bar.update(k - last[0])
            last[0] = k

    tool = [c for c, md in resolved.model_descriptions.items() if md.coSimulation.needsExecutionTool]
    if tool and not args.quiet:
        print(f"note: {', '.join(tool)} declare needsExecutionTool (pythonfmu FMUs need a Python runtime); "
              f"it is present here", file=sys.stderr)
    try:
        result = run.run(resolved, out, mat=args.mat, plots=not args.no_plots,
                         progress=progress if bar else None, on_log=on_log)
    finally:
        if bar:
            bar.close()
    if result.error:
        kept = f"; partial results in {out}/" if result.series.rows else "; nothing was written"
        print(f"error: {result.error}{kept}", file=sys.stderr)
        return 1
    if not args.quiet:
        print(summary(resolved, result))
    return 0


def summary(resolved, result):
    m = result.metrics
    lines = [f"{resolved.name}: {resolved.n_steps} steps of {resolved.step:g} s in {m['wall_time_s']:.2f} s "
             f"wall time (real-time factor {m['real_time_factor']:.1f}); results in {result.out_dir}/"]
    if "tracking" in m:
        tr = m["tracking"]
        lines.append(f"  {'axis':<6}{'max':>12}{'rms':>12}")
        for axis, v in tr["per_axis"].items():
            unit = "m" if axis in "xyz" else "rad"
            lines.append(f"  {axis:<6}{v['max']:>12.3e}{v['rms']:>12.3e}  {unit}")
        lines.append(f"  position error max {tr['position_error_max_m']:.3e} m, rms {tr['position_error_rms_m']:.3e} m;"
                     f" attitude error max {tr['attitude_error_max_rad']:.3e} rad, rms "
                     f"{tr['attitude_error_rms_rad']:.3e} rad")
    return "\n".join(lines)


def cmd_build(argv):
    from . import build
    return build.main(argv)


def cmd_describe(argv):
    from .describe import markdown
    if not argv or argv[0] in ("-h", "--help"):
        print("usage: orchestrate.py describe FMU ...")
        return 0 if argv else 2
    for p in argv:
        if not Path(p).exists():
            raise BadInput(f"{p}: no such FMU file")
        print(markdown(p))
    return 0


def _parallel_options(p):
    p.add_argument("--jobs", type=int, help="parallel local processes (default: the machine's cores)")
    p.add_argument("--scheduler", help="run on a Dask cluster instead: the scheduler's address, tcp://HOST:PORT")
    p.add_argument("--quiet", action="store_true")
    p.add_argument("--debug", action="store_true")


def cmd_campaign(argv):
    p = argparse.ArgumentParser(prog="orchestrate.py campaign", description="Run many scenarios.")
    p.add_argument("scenarios", nargs="+", help="scenario files, or folders of them (_*.yaml are partials)")
    p.add_argument("--out", required=True, help="each run's results in OUT/<name>/, the summary in OUT/campaign.csv")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override in every run")
    _parallel_options(p)
    args = p.parse_args(argv)
    from .campaign import run_many, scenario_files, summary_table
    paths = []
    for item in args.scenarios:
        if Path(item).is_dir():
            paths += scenario_files(item)
        elif Path(item).exists():
            paths.append(Path(item))
        else:
            raise BadInput(f"{item}: no such scenario file or folder")
    if not paths:
        raise BadInput(f"{' '.join(args.scenarios)}: no scenarios to run")
    results = run_many(paths, args.out, args.jobs, args.set, args.quiet, args.scheduler)
    table = summary_table(results, args.out)
    failed = [r for r in results if r.error]
    print(f"{len(results) - len(failed)} of {len(results)} runs finished; summary in {table}"
          + "".join(f"\n  {r.name}: {r.error}" for r in failed))
    return 1 if failed else 0


def cmd_report(argv):
    p = argparse.ArgumentParser(prog="orchestrate.py report", description="Run a folder of scenarios and report.")
    p.add_argument("folder", help="a folder of scenarios (files named _*.yaml are partials, not run)")
    p.add_argument("--out", required=True, help="where README.md and the figures go")
    p.add_argument("--runs", help="where the runs' results go (default results/report-<folder>)")
    _parallel_options(p)
    args = p.parse_args(argv)
    if not Path(args.folder).is_dir():
        raise BadInput(f"{args.folder}: not a folder of scenarios")
    from .report import generate
    try:
        readme, failed = generate(args.folder, args.out, args.runs, args.jobs, args.quiet, args.scheduler)
    except ValueError as e:
        raise BadInput(str(e))
    print(f"wrote {readme}" + (f"; {len(failed)} run(s) failed: " + ", ".join(c.name for c in failed) if failed else ""))
    return 1 if failed else 0


def cmd_validate(argv):
    p = argparse.ArgumentParser(prog="orchestrate.py validate",
                                description="Validate a controller FMU against the reference plants (docs/validation.md).")
    p.add_argument("fmu", help="the controller FMU (FMI 2.0 or 3.0 co-simulation)")
    p.add_argument("--map", help="map of the standard ports onto the FMU's variables (docs/validation.md)")
    p.add_argument("--suite", help="the suite file (default scenarios/validation/suite.yaml)")
    p.add_argument("--sample-period", type=float, help="s (default: the FMU's default experiment step, else 0.01)")
    p.add_argument("--out", help="report folder (default results/validation-<fmu name>)")
    p.add_argument("--jobs", type=int, help="cases run in parallel (default 2)")
    p.add_argument("--quiet", action="store_true")
    p.add_argument("--debug", action="store_true")
    args = p.parse_args(argv)
    from .validation.harness import validate
    from .validation.ports import BadInput as ValidationInput
    try:
        report, code = validate(args.fmu, args.map, args.suite, args.sample_period, args.out, args.jobs,
                                log=(lambda *a: None) if args.quiet else print)
    except ValidationInput as e:
        raise BadInput(str(e).replace("\n", "; "))
    out = Path(args.out) if args.out else None
    n_pass = sum(c["passed"] for c in report["cases"])
    print(f"{'PASS' if code == 0 else 'FAIL'}: {n_pass} of {len(report['cases'])} cases passed"
          + ("" if report["static_checks_passed"] else "; a static check failed")
          + f"; report in {out or 'results/validation-' + Path(args.fmu).stem}/report.md")
    return code


def cmd_export_ssp(argv):
    p = argparse.ArgumentParser(prog="orchestrate.py export-ssp", description="Export a scenario as SSP 1.0.")
    p.add_argument("scenario")
    p.add_argument("-o", "--output", required=True, help="the .ssp archive to write")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--debug", action="store_true")
    args = p.parse_args(argv)
    from . import ssp
    from .scenario import resolve
    data, source = load_scenario(args.scenario, args.set)
    path = ssp.export(resolve(data, source), args.output)
    print(f"wrote {path}")
    return 0


COMMANDS = {"campaign": cmd_campaign, "export-ssp": cmd_export_ssp, "run": cmd_run, "build": cmd_build, "describe": cmd_describe, "report": cmd_report,
            "validate": cmd_validate}


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if not argv or argv[0] in ("-h", "--help"):
        print(USAGE)
        return 0 if argv else 2
    command = COMMANDS.get(argv[0])
    rest = argv[1:] if command else argv
    command = command or cmd_run
    debug = "--debug" in argv
    from .build import BuildError
    from .campaign import CampaignError
    from .scenario import ScenarioError
    try:
        return command(rest)
    except (ScenarioError, BadInput, BuildError, CampaignError) as e:
        if debug:
            raise
        print(f"error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
