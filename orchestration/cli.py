"""``orchestrate.py``: run a scenario, and the generic tooling around it.

Exit codes: 0 success; 1 the run failed (``RunFailure``: an FMU error; partial results
kept); 2 bad input (``BadInput``: the message names the file and the key; nothing is
written); 130 interrupted. A project adds its own commands (study/cli.py does: build,
report, validate) and a ``prepare`` hook that is called with each loaded scenario before
it is resolved (ours builds its FMUs there).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any, Callable, Iterable

from . import analysis
from .describe import markdown
from .errors import BadInput, RunFailure
from .resolve import resolve
from .runfolder import PLOTS, default_folder
from .sandbox import SandboxUnavailable, layer
from .scenario import load
from .yamlio import missing, parse_yaml, read_text

USAGE = """orchestrate.py SCENARIO.yaml [--set KEY=VALUE ...] [--out DIR] [--mat] [--plots none|summary|all] [--quiet]
                             [--checkpoint-at T ...] [--from-checkpoint FILE]
       orchestrate.py SYSTEM.ssp [--set KEY=VALUE ...]
       orchestrate.py describe FMU ...
       orchestrate.py campaign SCENARIO_OR_FOLDER ... --out DIR [--jobs N | --scheduler tcp://HOST:PORT]
       orchestrate.py campaign CAMPAIGN.yaml --out DIR [--workers N | --scheduler tcp://HOST:PORT]
                              [--resume | --overwrite]
       orchestrate.py export-ssp SCENARIO.yaml -o SYSTEM.ssp
       orchestrate.py export-fmu SCENARIO.yaml -o LOOP.fmu
       (any command) --fmu-map MAP.yaml: the FMUs a scenario names as its keys run as its values
{extra_usage}
Co-simulate FMI co-simulation FMUs as a scenario describes (docs/scenarios.md).
A run's results go to --out, by default results/<name>/ under the current directory.

commands:
  SCENARIO.yaml   run a scenario (the default command; also 'run SCENARIO.yaml');
                  an SSP archive (.ssp) runs the same way, its parameter bindings applied
  describe        print the port tables of FMUs as Markdown
  campaign        run many scenarios (files, or folders of them), or the runs of a campaign file
                  (a grid and Monte Carlo draws over one scenario), in local processes or on a
                  Dask cluster; runs.csv and summary.md (or campaign.csv) in --out
  export-ssp      write a scenario as an SSP 1.0 archive (SystemStructure.ssd and the FMUs),
                  which libcosim and other SSP tools run (docs/interop.md)
  export-fmu      write a scenario as one co-simulation FMU (fmpy's container FMU), for a tool
                  that wants the loop as one block: a Simulink FMU Import block (docs/interop.md)
{extra_help}"""


class Progress:
    """A tqdm bar on the terminal, updated every 50 steps, with the live real-time factor
    (simulated seconds per wall-clock second since the first step)."""

    def __init__(self, total: int, name: str, step: float):
        from tqdm import tqdm  # here: only with a terminal
        self.bar = tqdm(total=total, unit="step", desc=name, leave=False, file=sys.stderr)
        self.total, self.shown, self.step = total, 0, step
        self.t0: float | None = None
        self.k0 = 0  # the tick the run started from (a checkpoint's)

    def __call__(self, k: int) -> None:
        now = time.perf_counter()
        if self.t0 is None:
            self.t0, self.k0 = now - 1e-9, k - 1
        if k - self.shown >= 50 or k == self.total:
            factor = (k - self.k0) * self.step / (now - self.t0)
            self.bar.set_postfix_str(f"real-time factor {factor:.2f}", refresh=False)
            self.bar.update(k - self.shown)
            self.shown = k

    def close(self) -> None:
        self.bar.close()


class Cli:
    """The generic commands, plus ``commands`` ({name: (function(cli, argv), usage, help)})."""

    def __init__(self, commands: dict | None = None, prepare: Callable | None = None):
        self.extra = dict(commands or {})
        self.prepare = prepare or (lambda scenario: None)
        self.swap: dict[str, str] = {}  # FMU files swapped for others wherever a scenario names them (--fmu-map)
        self.commands = {"run": cmd_run, "describe": cmd_describe, "campaign": cmd_campaign,
                         "export-ssp": cmd_export_ssp, "export-fmu": cmd_export_fmu,
                         **{k: v[0] for k, v in self.extra.items()}}

    def usage(self) -> str:
        return USAGE.format(extra_usage="".join(f"       {u}\n" for _, u, _ in self.extra.values()),
                            extra_help="".join(f"  {name:<14}  {h}\n" for name, (_, _, h) in self.extra.items()))

    def load(self, path: Path | str, overrides: Iterable[str] = (), outside_sources: bool = False) -> tuple:
        """A scenario (YAML, or an SSP archive), prepared, resolved: (Scenario, SystemStructure);
        ``outside_sources``: an SSP may name files outside itself."""
        from . import ssp  # here: start-up time (as above)
        scenario = ssp.load(path, overrides, outside_sources) if Path(path).suffix in (".ssp", ".ssd") \
            else load(path, overrides, self.swap)
        try:
            self.prepare(scenario)
            return scenario, resolve(scenario)
        except BaseException:
            scenario.close()
            raise

    def main(self, argv: list[str] | None = None) -> int:
        argv = list(sys.argv[1:] if argv is None else argv)
        if not argv or argv[0] in ("-h", "--help"):
            print(self.usage())
            return 0 if argv else 2
        command = self.commands.get(argv[0])
        rest = argv[1:] if command else argv
        try:
            rest = self.take_fmu_map(rest)
            return (command or cmd_run)(self, rest)
        except (BadInput, RunFailure) as e:
            if "--debug" in argv:
                raise
            print(f"error: {e}", file=sys.stderr)
            return e.exit_code
        except KeyboardInterrupt:
            print("interrupted", file=sys.stderr)
            return 130

    def take_fmu_map(self, argv: list[str]) -> list[str]:
        """``--fmu-map FILE`` (any command) into ``swap``; the other arguments."""
        rest = list(argv)
        while "--fmu-map" in rest:
            i = rest.index("--fmu-map")
            if i + 1 >= len(rest):
                raise BadInput("--fmu-map: expected a file")
            self.swap.update(read_fmu_map(rest[i + 1]))
            del rest[i:i + 2]
        return rest


def read_fmu_map(path: Path | str) -> dict[str, str]:
    """``--fmu-map FILE``: a YAML or JSON mapping {FMU path: FMU path}, relative paths from
    the file's folder; each FMU a scenario names as a key runs as its value."""
    path = Path(path)
    data = parse_yaml(read_text(path, "FMU map"), path)
    if not isinstance(data, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in data.items()):
        raise BadInput(f"{path}: an FMU map is a mapping of FMU paths to FMU paths")
    return {str((path.parent / k).resolve()): str((path.parent / v).resolve()) for k, v in data.items()}


def _run_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="orchestrate.py", usage="orchestrate.py SCENARIO.yaml [options]",
                                description="Run a co-simulation scenario.")
    p.add_argument("scenario", help="the scenario: a YAML file, or an SSP archive (.ssp)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a value: step=0.1, plant.current[1]=0.5, controller.Kp=[1,1,1,1,1,1]")
    p.add_argument("--out", help="output folder (default: results/<name> under the current directory)")
    p.add_argument("--mat", action="store_true", help="also write results.mat (MATLAB)")
    p.add_argument("--plots", choices=PLOTS, default="summary",
                   help="figures in OUT/plots/: none; summary (the tracking errors, the default); all "
                        "(also the command and the path)")
    p.add_argument("--no-plots", dest="plots", action="store_const", const="none", help="the same as --plots none")
    p.add_argument("--quiet", action="store_true", help="no progress bar, no summary table")
    p.add_argument("--ssp-outside-sources", action="store_true",
                   help="let an SSP name FMUs and parameter files outside itself (refused by default)")
    p.add_argument("--isolate", action="store_true",
                   help="run every FMU alone in a sandboxed process (bubblewrap: no network, no writable host "
                        "folder), the master and the run folder in this one (docs/security.md)")
    p.add_argument("--checkpoint-at", action="append", type=float, default=[], metavar="T",
                   help="write OUT/checkpoint-T.bin at communication point T (s): every FMU's state, the master's "
                        "and the rows so far (repeatable)")
    p.add_argument("--from-checkpoint", metavar="FILE",
                   help="go on from a checkpoint of this scenario: the same results as the run without a break")
    core_option(p)
    p.add_argument("--debug", action="store_true", help="show tracebacks")
    return p


def core_option(p: argparse.ArgumentParser) -> None:
    p.add_argument("--core", choices=("auto", "c", "python"), default="auto",
                   help="the step loop: auto (the compiled core where it can step the run, the default), c (the "
                        "core, or one line saying why it cannot), python; the same results bit for bit")


def cmd_run(cli: Cli, argv: list[str]) -> int:
    args = _run_parser().parse_args(argv)
    scenario, resolved = cli.load(args.scenario, args.set, args.ssp_outside_sources)  # bad input: here, unsandboxed
    with scenario:
        out = Path(args.out or default_folder(resolved.name))
        if args.isolate:
            try:
                layer("bwrap")  # refused here, in one line, where bubblewrap cannot sandbox
            except SandboxUnavailable as e:
                raise SandboxUnavailable(f"--isolate: {e}; install bubblewrap (apt-get install bubblewrap), or run "
                                         f"without --isolate to load the FMUs into this process") from None
            for c in resolved.components.values():
                c.runs_in = "sandbox"
        return execute(resolved, out, args)


def execute(resolved: Any, out: Path, args: argparse.Namespace) -> int:
    from . import run  # here: each command imports what it runs (start-up time)

    def on_log(slave: Any, status: int, category: str, message: str) -> None:
        if status == 1:
            print(f"warning: component '{slave.name}': {message.strip()}", file=sys.stderr)

    progress = None if args.quiet or not sys.stderr.isatty() else Progress(resolved.n_steps, resolved.name,
                                                                            resolved.step)
    tool = [c.name for c in resolved.components.values() if c.interface_element.needsExecutionTool]
    if tool and not args.quiet:
        print(f"note: {', '.join(tool)} declare needsExecutionTool (pythonfmu FMUs need a Python runtime); "
              f"it is present here", file=sys.stderr)
    try:
        result = run.run(resolved, out, mat=args.mat, plots=args.plots, progress=progress, on_log=on_log,
                         keep_interrupted=args.out is not None, checkpoint_at=args.checkpoint_at,
                         from_checkpoint=args.from_checkpoint, core=args.core)
    finally:
        if progress:
            progress.close()
    if result.interrupted:
        kept = f"the partial results, marked interrupted, are in {out}/" if args.out else \
            f"nothing was written (give --out to keep a partial run); {out}/ is as it was"
        print(f"interrupted: {result.stopped}; {kept}", file=sys.stderr)
        return 130 if result.interrupted == "SIGINT" else 143
    if result.stopped and not args.quiet:
        print(f"note: {result.stopped}", file=sys.stderr)
    if result.checkpoints and not args.quiet:
        print(f"note: checkpoints written: {', '.join(map(str, result.checkpoints))}", file=sys.stderr)
    if result.figures_error:
        print(f"warning: the figures were not drawn: {result.figures_error}", file=sys.stderr)
    if result.error:
        kept = f"; partial results in {out}/" if result.series.rows else "; nothing was written"
        print(f"error: {result.error}{kept}", file=sys.stderr)
        return 1
    if not args.quiet:
        print(summary(resolved, result))
    return 0


def summary(resolved: Any, result: Any) -> str:
    m = result.metrics
    paced = m.get("real_time")
    pacing = "" if not paced else (f"; paced at {paced['target_factor']:g}: {paced['achieved_factor']:.3f} achieved, "
                                   f"{paced['late_steps']} late steps (the latest by {paced['max_lateness_s']:.4f} s)")
    core = m.get("core", {})
    stepped = "; stepped in C" if core.get("path") == "c" else \
        f"; stepped in Python: {core['why']}" if core.get("why") else ""
    lines = [f"{resolved.name}: {resolved.n_steps} steps of {resolved.step:g} s in {m['wall_time_s']:.2f} s "
             f"wall time (real-time factor {m['real_time_factor']:.1f}{pacing}{stepped}); results in "
             f"{result.out_dir}/"]
    lines += [f"algebraic loop of {', '.join(loop['components'])}: {loop['iterations_mean']:.2f} {loop['solver']} "
              f"iterations per communication point (at most {loop['iterations_max']}), largest residual "
              f"{loop['residual_max']:.3g}" for loop in m.get("loops", [])]
    return "\n".join(lines + analysis.summary_lines(m))


def cmd_describe(cli: Cli, argv: list[str]) -> int:
    if not argv or argv[0] in ("-h", "--help"):
        print("usage: orchestrate.py describe FMU ...")
        return 0 if argv else 2
    for p in argv:
        if missing(p):
            raise BadInput(f"{p}: no such FMU file")
        print(markdown(p))
    return 0


def parallel_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--jobs", type=int, help="parallel local processes (default: the machine's cores)")
    p.add_argument("--scheduler", help="run on a Dask cluster instead: the scheduler's address, tcp://HOST:PORT")
    p.add_argument("--quiet", action="store_true")
    p.add_argument("--debug", action="store_true")


def scenario_paths(items: list[str]) -> list[Path]:
    """Scenario files, and the runnable scenarios of folders (campaign.scenario_files)."""
    from .campaign import scenario_files  # here: start-up time (as above)
    paths = []
    for item in items:
        if not missing(item) and Path(item).is_dir():
            paths += scenario_files(item)
        elif not missing(item):
            paths.append(Path(item))
        else:
            raise BadInput(f"{item}: no such scenario file or folder")
    if not paths:
        raise BadInput(f"{' '.join(items)}: no scenarios to run")
    return paths


def prepare_all(cli: Cli, paths: list[Path], overrides: Iterable[str] = ()) -> None:
    """The prepare hook for scenarios that run elsewhere (workers); a bad one is left to its run."""
    for p in paths:
        try:
            cli.prepare(load(p, overrides, cli.swap))
        except BadInput:
            pass


def cmd_campaign(cli: Cli, argv: list[str]) -> int:
    p = argparse.ArgumentParser(prog="orchestrate.py campaign", description="Run many scenarios.")
    p.add_argument("scenarios", nargs="+", help="scenario files, or folders of them (_*.yaml are partials)")
    p.add_argument("--out", required=True, help="each run's results in OUT/<name>/, the summary in OUT/campaign.csv")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override in every run")
    parallel_options(p)
    p.add_argument("--workers", type=int, dest="jobs", help="the same as --jobs")
    p.add_argument("--resume", action="store_true", help="a campaign file: run only the runs OUT lacks")
    p.add_argument("--overwrite", action="store_true", help="a campaign file: discard the results OUT holds first")
    core_option(p)
    args = p.parse_args(argv)
    from . import campaign  # here: start-up time (as above)
    from .campaign import NOT_RUN, not_run, run_many, summary_table  # here: start-up time
    if len(args.scenarios) == 1 and campaign.is_campaign_file(args.scenarios[0]):
        return campaign_file(cli, args, argv)
    if args.resume or args.overwrite:
        raise BadInput("--resume, --overwrite: for a campaign file only (a list of scenarios runs whole)")
    paths = scenario_paths(args.scenarios)
    try:
        prepare_all(cli, paths, args.set)
    except KeyboardInterrupt:  # before any run started: the summary still lists each, as not run
        results = [not_run(p.resolve()) for p in paths]
    else:
        results = run_many(paths, args.out, args.jobs, args.set, args.quiet, args.scheduler, swap=cli.swap,
                           core=args.core)
    table = summary_table(results, args.out, analysis.headline())
    failed = [r for r in results if r.error]
    print(f"{len(results) - len(failed)} of {len(results)} runs finished; summary in {table}"
          + "".join(f"\n  {r.name}: {r.error}" for r in failed))
    if any(r.error == NOT_RUN for r in failed):
        return 130
    return 1 if failed else 0


def campaign_file(cli: Cli, args: argparse.Namespace, argv: list[str]) -> int:
    """``campaign FILE``: the runs of a campaign file (docs/campaigns.md)."""
    from . import campaign  # here: start-up time (as above)
    plan = campaign.read(args.scenarios[0], args.set, cli.swap)
    pool = campaign.DaskPool(args.scheduler) if args.scheduler else campaign.LocalPool(args.jobs)
    report = campaign.run_campaign(plan, args.out, pool, args.resume, args.quiet,
                                   ["python orchestrate.py campaign", *argv], cli.prepare, args.overwrite, args.core)
    print(f"{report.recorded} of {report.total} runs recorded ({report.new} new, {report.failed} did not finish); "
          f"{report.out / 'runs.csv'}, {report.out / 'summary.md'}")
    if report.interrupted:
        print(f"{report.interrupted}: --resume with the same --out runs the {report.total - report.recorded} left",
              file=sys.stderr)
        return 130
    return 0  # every run recorded: one that failed is a result of the campaign (runs.csv says why)


def _export_parser(command: str, what: str, output: str, master: str) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog=f"orchestrate.py {command}", description=what)
    p.add_argument("scenario")
    p.add_argument("-o", "--output", required=True, help=output)
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--for", dest="master", choices=("jacobi", "as-is"), default="jacobi",
                   help=f"jacobi (default): for {master}, with the scenario's for_jacobi overrides; as-is: the "
                        f"scenario as it runs here")
    p.add_argument("--debug", action="store_true")
    return p


def _for_jacobi(cli: Cli, args: argparse.Namespace, master: str) -> tuple[Any, Any, str | None]:
    """(scenario, resolved, note): with --for jacobi, the scenario with its for_jacobi
    overrides, for a master that steps Jacobi-like; the note says what was done."""
    scenario, resolved = cli.load(args.scenario, args.set)
    if args.master != "jacobi" or resolved.algorithm == "jacobi":
        return scenario, resolved, None
    extra = list(resolved.data.get("for_jacobi") or [])
    if not extra:
        return scenario, resolved, (f"this scenario runs {resolved.algorithm} here, and {master} steps it "
                                    "Jacobi-like, with the delays that adds; give the scenario for_jacobi "
                                    "overrides if it needs any")
    scenario.close()
    scenario, resolved = cli.load(args.scenario, [*args.set, *extra])
    return scenario, resolved, (f"exported for a Jacobi master ({master} steps that way) with the scenario's "
                                f"for_jacobi: {', '.join(extra)}; --for as-is exports it as it runs here")


def cmd_export_ssp(cli: Cli, argv: list[str]) -> int:
    args = _export_parser("export-ssp", "Export a scenario as SSP 1.0.", "the .ssp archive to write",
                          "an SSP master that steps Jacobi-like, as libcosim does").parse_args(argv)
    from . import ssp  # here: start-up time (as above)
    scenario, resolved, note = _for_jacobi(cli, args, "an SSP master such as libcosim")
    with scenario:
        print(f"wrote {ssp.export(resolved, args.output)}")
    if note:
        print(f"note: {note}", file=sys.stderr)
    return 0


def cmd_export_fmu(cli: Cli, argv: list[str]) -> int:
    args = _export_parser("export-fmu", "Export a scenario as one co-simulation FMU (fmpy's container FMU).",
                          "the .fmu to write", "fmpy's container, which steps Jacobi-like").parse_args(argv)
    from . import container  # here: start-up time (as above)
    scenario, resolved, note = _for_jacobi(cli, args, "fmpy's container FMU")
    with scenario:
        path = container.export(resolved, args.output)
    print(f"wrote {path} (FMI 2.0 co-simulation; runs where its components have binaries: "
          f"{', '.join(container.platforms(resolved)) or 'nowhere'})")
    if note:
        print(f"note: {note}", file=sys.stderr)
    return 0


def main(argv: list[str] | None = None) -> int:
    """The generic master's command line (no project commands)."""
    return Cli().main(argv)


if __name__ == "__main__":
    from .fmi import exit_process
    exit_process(main())
