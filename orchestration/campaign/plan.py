"""A campaign file (docs/campaigns.md) made into its runs: a grid over values, Monte Carlo
draws, values derived from both, all applied to one base scenario.

    campaign = read(path, overrides)     # checked: one-line errors naming file:line and key
    for run in campaign.runs: run.index, run.id, run.values, run.scenario()

Run i's draws come from its own generator, seeded by (seed, sample number): a run's
parameters depend on the master seed and on nothing else, not on the number of runs or on
where the others ran. Every grid point takes the same N draws (common random numbers),
so differences between grid points are not differences of noise.
"""
from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable, NoReturn

import numpy as np
from fmpy import read_model_description

from .. import analysis
from ..errors import BadInput, CampaignError
from ..resolve import INDEXED
from ..scenario import COMPONENT_KEYS, TOP_KEYS, Scenario, apply_value, check_schema, load, load_mapping
from ..yamlio import check, located, missing
from . import expressions

SCHEMA = json.loads(Path(__file__).with_name("campaign_schema.json").read_text())  # the file's keys and types
MAX_RUNS = 1_000_000
DEFAULT_TIMEOUT = 3600.0


@dataclass
class Run:
    index: int
    id: str
    values: dict             # {key or name: value}: grid axes, draws, derived keys
    overrides: dict          # {scenario key: value}
    base: Any = field(repr=False, default=None)  # the Campaign it belongs to

    def scenario(self) -> Scenario:
        """The base scenario with this run's values applied (from ``from_time`` on, as a
        change of inputs, if the campaign has one), checked against the schema."""
        b = self.base
        data = copy.deepcopy(b.base_data)
        if b.from_time is not None:
            data["changes"] = [*(data.get("changes") or []), {"at": b.from_time, "set": dict(self.overrides)}]
        else:
            for key, v in self.overrides.items():
                apply_value(data, key, v, what=f"{b.file}: run {self.id}:")
        data["name"] = self.id
        check_schema(data, b.base_file, b.base_source)
        return Scenario(data, b.base_source, b.base_file)


@dataclass
class Campaign:
    file: Path
    data: dict
    base_file: Path
    base_data: dict
    base_source: object
    seed: int
    grid: dict               # {key: [values]}
    samples: int             # Monte Carlo samples per grid point (1 without draws)
    draws: dict              # {name: (distribution, [a, b])}
    derive: dict             # {key: expression or [expressions]}
    passes: dict             # {metric: bound}
    timeout: float
    keep_runs: bool
    rank_by: str
    from_time: float | None = None  # the runs differ from this time on only (their values are inputs set then)
    shared_prefix: bool = True      # with from_time: the part before it runs once
    runs: list = field(default_factory=list)

    @property
    def axes(self) -> list[str]:
        """The parameter columns, in order: grid axes, draws, derived keys."""
        return list(self.grid) + list(self.draws) + list(self.derive)

    def plan_hash(self) -> str:
        """What identifies the runs (their ids and values): a resumed campaign must match it."""
        text = json.dumps([[r.id, r.values] for r in self.runs], sort_keys=True, default=repr)
        if self.from_time is not None:  # the same values set from another time are other runs
            text += f"from_time={self.from_time!r}"
        return hashlib.sha256(text.encode()).hexdigest()


def is_campaign_file(path: Path | str) -> bool:
    """A campaign file is a YAML mapping with a ``base`` key (scenarios have none)."""
    try:
        data, _ = load_mapping(Path(path), "campaign")
    except (BadInput, OSError):
        return False
    return "base" in data


def read(path: Path | str, overrides: Iterable[str] = (), swap: dict | None = None) -> Campaign:
    path = Path(path).resolve()
    data, lines = load_mapping(path, "campaign")

    where = located(path, lines)

    def fail(keys: tuple, message: str) -> NoReturn:
        raise CampaignError(f"{where(keys)}: {'.'.join(map(str, keys))}: {message}")

    check(data, SCHEMA, where, CampaignError)  # the structure; what it means, below
    base_file = (path.parent / data["base"]).resolve()
    if missing(base_file):
        fail(("base",), f"no file {base_file}")
    sets = data.get("set") or []
    base = load(base_file, [*sets, *overrides], swap)
    seed = data.get("seed", 0)
    grid = data.get("grid") or {}
    mc = data.get("monte_carlo") or {}
    samples = mc.get("samples", 1)
    draws = {}
    for name, d in (mc.get("draws") or {}).items():
        (kind, args), = d.items()
        try:  # a bound may be an expression: -pi (the schema has an integer's bounds whole numbers)
            args = [expressions.value(a, {}) if isinstance(a, str) else a for a in args]
        except expressions.ExpressionError as err:
            fail(("monte_carlo", "draws", name, kind), str(err))
        if not all(_is_number(a) for a in args):
            fail(("monte_carlo", "draws", name, kind), f"expected finite numbers, not {args!r}")
        if (kind == "normal" and args[1] < 0) or (kind != "normal" and args[1] < args[0]):
            fail(("monte_carlo", "draws", name, kind), f"{args!r}: the second number may not be below the "
                 f"{'zero' if kind == 'normal' else 'first'}")
        if name in grid:
            fail(("monte_carlo", "draws", name), "is a grid axis too")
        draws[name] = (kind, args)

    derive = data.get("derive") or {}
    variables = set(grid) | set(draws)
    used = set()
    for key, ex in derive.items():
        if not _is_scenario_key(key, base.data):
            fail(("derive", key), "expected a scenario key (a top-level key or component.parameter)")
        if key in variables:
            fail(("derive", key), "is a grid axis or a draw too")
        for e in (ex if isinstance(ex, list) else [ex]):
            try:
                names = expressions.names_in(str(e))
            except expressions.ExpressionError as err:
                fail(("derive", key), str(err))
            if names - variables:
                fail(("derive", key), f"{e!r} reads {', '.join(sorted(names - variables))}, which is neither a "
                     f"grid axis nor a draw (they are: {', '.join(sorted(variables)) or 'none'})")
            used |= names
    for name in variables:  # a name that is not a scenario key is a variable: it must be used
        if not _is_scenario_key(name, base.data) and name not in used:
            section = ("grid",) if name in grid else ("monte_carlo", "draws")
            fail((*section, name), "is neither a scenario key (a top-level key or component.parameter) nor "
                 "read by any derive expression")

    passes = data.get("pass") or {}
    for metric, bound in passes.items():
        if not _is_number(bound):
            fail(("pass", metric), f"expected a finite number, not {bound!r}")
    timeout = data.get("timeout", DEFAULT_TIMEOUT)
    if not _is_number(timeout):
        fail(("timeout",), f"expected finite seconds > 0, not {timeout!r}")
    keep = data.get("keep_runs", False)
    rank_by = data.get("rank_by", analysis.default_rank())
    from_time = data.get("from_time")
    if from_time is not None:
        if not _is_number(from_time):
            fail(("from_time",), f"expected a finite time in s, not {from_time!r}")
        top = [k for k in list(grid) + list(draws) + list(derive)
               if _is_scenario_key(k, base.data) and "." not in str(k)]
        if top:
            fail(("from_time",), f"the runs may differ only in inputs set from from_time on; {top[0]} is a "
                 f"top-level key of the scenario")

    n_grid = math.prod(len(v) for v in grid.values())  # Python integers: numpy's product wraps at 2**63
    if n_grid * samples > MAX_RUNS:
        fail(("grid",) if grid else ("monte_carlo", "samples"), f"{n_grid * samples:.3g} runs (at most {MAX_RUNS})")
    c = Campaign(path, data, base_file, base.data, base.source, seed, grid, samples, draws, derive, passes,
                 float(timeout), keep, str(rank_by), None if from_time is None else float(from_time),
                 bool(data.get("shared_prefix", True)))
    c.runs = _runs(c, _nominal(base), fail)
    return c


def _is_number(x: Any) -> bool:
    return isinstance(x, (int, float)) and not isinstance(x, bool) and np.isfinite(x)


def _is_scenario_key(key: str, data: dict) -> bool:
    head, _, rest = str(key).partition(".")
    return (head in TOP_KEYS and head != "components") or (head in (data.get("components") or {}) and bool(rest))


def draw(kind: str, args: list, rng: np.random.Generator) -> Any:
    if kind == "uniform":
        return float(rng.uniform(args[0], args[1]))
    if kind == "normal":
        return float(rng.normal(args[0], args[1]))
    return int(rng.integers(args[0], args[1], endpoint=True))


def sample(campaign: Campaign, j: int) -> dict:
    """The draws of Monte Carlo sample j: its own generator, seeded by (seed, j)."""
    rng = np.random.default_rng(np.random.SeedSequence([campaign.seed, j]))
    return {name: draw(kind, args, rng) for name, (kind, args) in campaign.draws.items()}


def _runs(c: Campaign, nominal: Callable, fail: Callable) -> list[Run]:
    points = list(itertools.product(*c.grid.values())) if c.grid else [()]
    samples = [sample(c, j) for j in range(c.samples)]
    width = len(str(len(points) * c.samples - 1))
    runs = []
    for g, point in enumerate(points):
        for j, drawn in enumerate(samples):
            variables = {**dict(zip(c.grid, point)), **drawn}
            values = dict(variables)
            for key, ex in c.derive.items():
                try:
                    values[key] = ([_derived(e, variables, nominal) for e in ex] if isinstance(ex, list)
                                   else _derived(ex, variables, nominal))
                except expressions.ExpressionError as e:
                    fail(("derive", key), str(e))
            overrides = {k: v for k, v in values.items() if _is_scenario_key(k, c.base_data)}
            i = g * c.samples + j
            runs.append(Run(i, f"run{i:0{width}d}", values, overrides, c))
    return runs


def _derived(ex: Any, variables: dict, nominal: Callable) -> Any:
    if isinstance(ex, (int, float)):
        return ex
    v = expressions.value(ex, variables, nominal)
    return v[0] if isinstance(v, list) and len(v) == 1 else v


def _nominal(base: Scenario) -> Callable[[str], Any]:
    """nominal('component.parameter'): what the base scenario sets it to, else the FMU's
    start values (all elements of an array, as a list); nominal('step'): a top-level key."""
    cache = {}

    def nominal(key: str) -> Any:
        if key in cache:
            return cache[key]
        head, _, rest = key.partition(".")
        comps = base.data.get("components") or {}
        if not rest:
            if head not in base.data or not _is_scenario_key(head, base.data):
                raise expressions.ExpressionError(f"nominal({key!r}): the base scenario has no key {head!r}")
            value = base.data[head]
        elif head in comps and rest not in COMPONENT_KEYS:
            params = comps[head].get("parameters") or {}
            value = params.get(rest)
            element = INDEXED.match(rest)
            if value is None and element and isinstance(params.get(element[1]), list):  # eta0[1] of eta0: [..]
                whole, i = params[element[1]], int(element[2])
                value = whole[i - 1] if 1 <= i <= len(whole) else None
            if value is None:
                value = _start_values(comps[head].get("fmu"), rest, params)
        else:
            raise expressions.ExpressionError(f"nominal({key!r}): expected a top-level key or component.parameter "
                                              f"of the base scenario (its components: {', '.join(comps)})")
        cache[key] = value
        return value
    return nominal


def _start_values(fmu: Any, name: str, params: dict) -> Any:
    """The start values of ``name`` or of its elements name[1..n], the base's element
    settings applied over them."""
    md = read_model_description(str(fmu))
    by_name = {v.name: v for v in md.modelVariables}
    if name in by_name and by_name[name].start is not None:
        return float(by_name[name].start)
    elements = []
    while f"{name}[{len(elements) + 1}]" in by_name:
        k = f"{name}[{len(elements) + 1}]"
        elements.append(float(params.get(k, by_name[k].start)))
    if not elements:
        raise expressions.ExpressionError(f"nominal({name!r}): {fmu} has no variable {name} with a start value")
    return elements
