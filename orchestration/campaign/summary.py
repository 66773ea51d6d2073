"""summary.md and its figures, from runs.csv alone (a campaign resumed or interrupted is
summarized from what its folder holds).

    write_summary(campaign, out, rows, columns)
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from .. import analysis
from .store import write_atomically
from .worker import OK

PERCENTILES = (0, 5, 50, 95, 100)


def _float(s: Any) -> float:
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def _scalar_axes(campaign: Any, rows: list[dict]) -> list[str]:
    """Parameters with one number per run (vector-valued derived keys are left out)."""
    return [a for a in campaign.axes if rows and all(_is_float(r.get(a, "")) for r in rows)]


def _is_float(s: Any) -> bool:
    return not math.isnan(_float(s)) or s == "nan"


def passes(campaign: Any, status: str, metrics: dict) -> bool | None:
    """A run passes when it finished and each ``pass`` metric is at most its bound."""
    return status == OK and all(_float(metrics.get(m)) <= b for m, b in campaign.passes.items())


def write_summary(campaign: Any, out: Path, rows: list[dict], metric_names: list[str], command: str) -> None:
    out = Path(out)
    figures = out / "figures"
    figures.mkdir(exist_ok=True)
    rows = sorted(rows, key=lambda r: r["run"])
    ok = [r for r in rows if r["status"] == OK]
    statuses = {}
    for r in rows:
        statuses[r["status"]] = statuses.get(r["status"], 0) + 1
    present = [m for m in metric_names if any(r.get(m) for r in ok)]
    lines = [f"# Campaign {campaign.file.stem}", ""]
    if campaign.data.get("description"):
        lines += [" ".join(str(campaign.data["description"]).split()), ""]
    lines += [f"Made by `{command}` from `{campaign.file.name}` (base scenario `{campaign.base_file.name}`, "
              f"master seed {campaign.seed}); every run's parameters and metrics are in `runs.csv`, the "
              f"provenance in `campaign.resolved.yaml`.", "",
              f"**{len(rows)} of {len(campaign.runs)} runs** recorded: " +
              ", ".join(f"{n} {s}" for s, n in sorted(statuses.items())) + "."]
    if campaign.passes:
        n_pass = sum(r["pass"] == "true" for r in rows)
        lines += ["", f"**Pass rate: {n_pass} of {len(rows)}** ({100 * n_pass / max(1, len(rows)):.1f} %); a run "
                  "passes when it finished and " + ", ".join(f"`{m}` <= {b:g}" for m, b in campaign.passes.items())
                  + "."]
    lines += ["", f"## Metrics over the {len(ok)} runs that finished", "",
              "| metric | " + " | ".join("min" if p == 0 else "max" if p == 100 else f"p{p}" for p in PERCENTILES)
              + " | mean |", "|---" * (len(PERCENTILES) + 2) + "|"]
    for m in present:
        v = np.array([_float(r[m]) for r in ok])
        lines.append(f"| {m} | " + " | ".join(f"{x:.4g}" for x in np.percentile(v, PERCENTILES))
                     + f" | {np.mean(v):.4g} |")
    if campaign.grid and ok:
        lines += _per_grid_point(campaign, rows)
    rank = campaign.rank_by
    if rank in present:
        worst = sorted(ok, key=lambda r: -_float(r[rank]))[:5]
        lines += ["", f"## The worst runs by {rank}", "", "| run | " + rank + " | " + " | ".join(campaign.axes) + " |",
                  "|---" * (len(campaign.axes) + 2) + "|"]
        for r in worst:
            lines.append(f"| {r['run']} | {_float(r[rank]):.4g} | " + " | ".join(_short(r.get(a, ""))
                                                                               for a in campaign.axes) + " |")
    bad = [r for r in rows if r["status"] != OK]
    if bad:
        lines += ["", "## Runs that did not finish", "", "| run | status | reason |", "|---|---|---|"]
        lines += [f"| {r['run']} | {r['status']} | {r['reason'][:300].replace('|', '/')} |" for r in bad[:50]]
        if len(bad) > 50:
            lines.append(f"| ... | | {len(bad) - 50} more in runs.csv |")
    drawn = _figures(campaign, rows, ok, figures)
    if drawn:
        lines += ["", "## Figures", ""] + [f"![{name}](figures/{name})" for name in drawn]
    write_atomically(out / "summary.md", "\n".join(lines) + "\n")


def _short(s: Any) -> str:
    if s.lstrip("-").isdigit():  # an integer (a seed) as it is
        return s
    f = _float(s)
    return f"{f:.4g}" if not math.isnan(f) else (s if len(s) < 40 else s[:37] + "...")


def _per_grid_point(campaign: Any, rows: list[dict]) -> list[str]:
    rank = campaign.rank_by
    axes = list(campaign.grid)
    head = ["| " + " | ".join(axes) + f" | runs | finished | pass | {rank} p50 | p95 | max |",
            "|---" * (len(axes) + 6) + "|"]
    out = ["", "## By grid point", ""] + head
    groups = {}
    for r in rows:
        groups.setdefault(tuple(r.get(a, "") for a in axes), []).append(r)
    for key, rs in groups.items():
        v = np.array([_float(r.get(rank)) for r in rs if r["status"] == OK])
        stats = " | ".join(f"{x:.4g}" for x in np.percentile(v, (50, 95, 100))) if len(v) else " - | - | -"
        out.append("| " + " | ".join(_short(k) for k in key) + f" | {len(rs)} | {len(v)} | "
                   f"{sum(r['pass'] == 'true' for r in rs)} | {stats} |")
    return out


def _figures(campaign: Any, rows: list[dict], ok: list[dict], folder: Path) -> list[str]:
    import matplotlib  # here: matplotlib's start-up, paid when a summary is drawn
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # here: start-up (as above)
    drawn = []
    errors = [m for m in analysis.headline()[:4] if ok and all(r.get(m) for r in ok)]
    groups = {}
    for r in ok:  # one histogram per grid point, overlaid
        groups.setdefault(", ".join(f"{a} = {_short(r[a])}" for a in campaign.grid) or "all runs", []).append(r)
    if errors:
        fig, axs = plt.subplots(2, 2, figsize=(9, 6.5))
        for ax, m in zip(axs.ravel(), errors):
            allv = np.array([_float(r[m]) for r in ok])
            lo, hi = allv[allv > 0].min(initial=np.inf), allv.max()
            log = np.isfinite(lo) and hi / lo > 30
            bins = np.geomspace(lo, hi, 40) if log else np.linspace(allv.min(), hi, 40)  # one set for all groups
            for label, rs in groups.items():
                ax.hist([_float(r[m]) for r in rs], bins=bins, alpha=0.6, label=label)
            if log:
                ax.set_xscale("log")
            ax.set_xlabel(m)
            ax.set_ylabel("runs")
        if len(groups) > 1:
            axs[0, 0].legend(fontsize=7)
        fig.suptitle(f"{campaign.file.stem}: errors over {len(ok)} runs")
        fig.tight_layout()
        drawn.append(_save(fig, folder, "errors_histogram.png"))
    for a in _scalar_axes(campaign, rows) if errors else []:
        if len({r[a] for r in rows}) < 2:
            continue
        fig, axs = plt.subplots(1, 2, figsize=(9, 3.5))
        for ax, m in zip(axs, ("position_error_max_m", "attitude_error_max_rad")):
            for label, rs in groups.items():
                ax.plot([_float(r[a]) for r in rs], [_float(r[m]) for r in rs], ".", alpha=0.7, label=label)
            ax.set_xlabel(a)
            ax.set_ylabel(m)
            ax.set_yscale("log")
        if len(groups) > 1 and a not in campaign.grid:
            axs[0].legend(fontsize=7)
        fig.tight_layout()
        drawn.append(_save(fig, folder, f"errors_vs_{_file_name(a)}.png"))
    if len(campaign.grid) == 2:
        drawn.append(_pass_map(campaign, rows, folder, plt))
    return drawn


def _pass_map(campaign: Any, rows: list[dict], folder: Path, plt: Any) -> str:
    (xa, xs), (ya, ys) = campaign.grid.items()
    rate = np.full((len(ys), len(xs)), np.nan)
    median = np.full_like(rate, np.nan)
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            rs = [r for r in rows if _float(r[xa]) == float(x) and _float(r[ya]) == float(y)]
            if rs:
                rate[i, j] = sum(r["pass"] == "true" for r in rs) / len(rs)
                v = [_float(r.get(campaign.rank_by)) for r in rs if r["status"] == OK]
                median[i, j] = np.median(v) if v else np.nan
    fig, ax = plt.subplots(figsize=(1.2 * len(xs) + 2.5, 0.8 * len(ys) + 2))
    im = ax.imshow(rate, origin="lower", cmap="RdYlGn", vmin=0, vmax=1, aspect="auto")
    ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs])
    ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys])
    ax.set_xlabel(xa)
    ax.set_ylabel(ya)
    for i in range(len(ys)):
        for j in range(len(xs)):
            if not np.isnan(rate[i, j]):
                text = f"{100 * rate[i, j]:.0f} %" + (f"\n{median[i, j]:.2g}" if np.isfinite(median[i, j]) else "")
                ax.text(j, i, text, ha="center", va="center", fontsize=7)
    fig.colorbar(im, ax=ax, label="pass rate")
    ax.set_title(f"pass rate (and median {campaign.rank_by})", fontsize=9)
    fig.tight_layout()
    return _save(fig, folder, "pass_rate_map.png")


def _file_name(a: str) -> str:
    return "".join(ch if ch.isalnum() or ch in "._-" else "_" for ch in a)


def _save(fig: Any, folder: Path, name: str) -> str:
    import matplotlib.pyplot as plt  # here: start-up (as above)
    part = folder / f".{name}.partial.png"
    fig.savefig(part, dpi=110, metadata={"Software": None})
    plt.close(fig)
    part.replace(folder / name)
    return name
