"""A campaign's summary.md and figures (orchestration/campaign/summary.py) in this process,
from rows of runs.csv written by hand: the counts by status, the pass rate and its rule,
each metric's percentiles over the finished runs (numpy's), the table by grid point, the
worst runs by the ranking metric, the runs that did not finish (a '|' in a reason made
'/'), and the figures it names, each a PNG in figures/."""
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from orchestration.campaign import summary

METRIC = "position_error_max_m"


def campaign(tmp_path, grid=None, passes=None):
    return SimpleNamespace(file=tmp_path / "sweep.yaml", base_file=tmp_path / "base.yaml", seed=7,
                           runs=[None] * 6, passes=passes or {}, axes=["K", "seed"], grid=grid or {},
                           rank_by=METRIC, data={"description": "A  sweep\nof K."})


def rows():
    out = []
    for j, (k, err, status) in enumerate([(1.0, 0.3, "ok"), (1.0, 0.1, "ok"), (2.0, 0.2, "ok"), (2.0, 0.4, "ok"),
                                          (2.0, "", "failed")]):
        out.append({"run": f"{j:02d}", "status": status, "reason": "" if status == "ok" else "it | broke " + "x" * 400,
                    "K": str(k), "seed": str(10 + j), METRIC: str(err), "attitude_error_max_rad": str(err / 10)
                    if err != "" else "", "pass": "true" if err != "" and err <= 0.25 else "false"})
    return out


@pytest.fixture
def figs(monkeypatch):
    """The figures' artists by file name, kept before they are saved (the last of a name)."""
    kept = {}
    monkeypatch.setattr(summary, "_save", lambda fig, folder, name: kept.__setitem__(name, fig) or name)
    return kept


def table(md, heading):
    """The Markdown table under ``heading``: its header and rows; its separator row has a
    '---' per column."""
    lines = md.splitlines()
    at = lines.index(heading)
    rows_ = []
    for line in lines[at + 2:]:
        if not line.startswith("|"):
            break
        rows_.append([c.strip() for c in line.strip("|").split("|")])
    assert lines[at + 3] == "|---" * len(rows_[0]) + "|", lines[at + 3]
    return rows_[0], rows_[2:]


def test_the_summary_says_what_the_rows_say(tmp_path):
    c = campaign(tmp_path, grid={"K": [1.0, 2.0]}, passes={METRIC: 0.25})
    summary.write_summary(c, tmp_path, rows()[::-1], [METRIC, "attitude_error_max_rad", "unused_metric"],
                          "orchestrate.py campaign sweep.yaml")
    md = (tmp_path / "summary.md").read_text()
    lines = md.splitlines()
    assert lines[:3] == ["# Campaign sweep", "", "A sweep of K."]
    assert lines[4] == ("Made by `orchestrate.py campaign sweep.yaml` from `sweep.yaml` (base scenario `base.yaml`, "
                        "master seed 7); every run's parameters and metrics are in `runs.csv`, the provenance in "
                        "`campaign.resolved.yaml`.")
    assert "**5 of 6 runs** recorded: 1 failed, 4 ok." in lines
    assert "**Pass rate: 2 of 5** (40.0 %); a run passes when it finished and `position_error_max_m` <= 0.25." in lines
    head, body = table(md, "## Metrics over the 4 runs that finished")
    assert head == ["metric", "min", "p5", "p50", "p95", "max", "mean"]
    v = np.array([0.3, 0.1, 0.2, 0.4])
    assert body[0] == [METRIC] + [f"{x:.4g}" for x in np.percentile(v, (0, 5, 50, 95, 100))] + [f"{v.mean():.4g}"]
    assert [r[0] for r in body] == [METRIC, "attitude_error_max_rad"]  # a metric no run has is left out
    head, body = table(md, "## By grid point")
    assert head == ["K", "runs", "finished", "pass", f"{METRIC} p50", "p95", "max"]
    p = lambda *x: [f"{y:.4g}" for y in np.percentile(np.array(x), (50, 95, 100))]
    assert body == [["1", "2", "2", "1", *p(0.3, 0.1)], ["2", "3", "2", "1", *p(0.2, 0.4)]]
    head, body = table(md, f"## The worst runs by {METRIC}")
    assert head == ["run", METRIC, "K", "seed"]
    assert body == [["03", "0.4", "2", "13"], ["00", "0.3", "1", "10"], ["02", "0.2", "2", "12"],
                    ["01", "0.1", "1", "11"]]
    head, body = table(md, "## Runs that did not finish")
    assert head == ["run", "status", "reason"]
    assert body == [["04", "failed", ("it / broke " + "x" * 400)[:300]]]
    figures = [line for line in lines if line.startswith("![")]
    assert figures == ["![errors_histogram.png](figures/errors_histogram.png)",
                       "![errors_vs_K.png](figures/errors_vs_K.png)", "![errors_vs_seed.png](figures/errors_vs_seed.png)"]
    for f in figures:
        png = tmp_path / f[f.index("(") + 1:-1]
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in (tmp_path / "figures").iterdir()) == ["errors_histogram.png", "errors_vs_K.png",
                                                                       "errors_vs_seed.png"]
    assert md.endswith("\n") and not md.endswith("\n\n")


def test_a_summary_without_passes_grid_or_finished_runs_says_only_what_there_is(tmp_path):
    c = campaign(tmp_path)
    bad = [dict(r, status="diverged", reason="nan") for r in rows()[:2]]
    summary.write_summary(c, tmp_path, bad, [METRIC], "cmd")
    md = (tmp_path / "summary.md").read_text()
    assert "**2 of 6 runs** recorded: 2 diverged." in md.splitlines()
    assert "Pass rate" not in md and "## By grid point" not in md and "## The worst runs" not in md
    assert "## Figures" not in md and list((tmp_path / "figures").iterdir()) == []
    assert table(md, "## Metrics over the 0 runs that finished")[1] == []


def test_more_than_fifty_failures_are_cut_with_a_count(tmp_path):
    c = campaign(tmp_path)
    many = [dict(rows()[4], run=f"{j:03d}") for j in range(53)]
    summary.write_summary(c, tmp_path, many, [METRIC], "cmd")
    _, body = table((tmp_path / "summary.md").read_text(), "## Runs that did not finish")
    assert len(body) == 51 and body[-1] == ["...", "", "3 more in runs.csv"] and body[0][0] == "000"
    summary.write_summary(c, tmp_path, many[:50], [METRIC], "cmd")  # again into the same folder: fifty, all shown
    _, body = table((tmp_path / "summary.md").read_text(), "## Runs that did not finish")
    assert len(body) == 50 and body[-1][0] == "049"


def test_a_pass_map_of_two_grid_axes_and_values_as_printed(tmp_path):
    c = campaign(tmp_path, grid={"K": [1.0, 2.0], "seed": [10.0, 11.0, 12.0, 13.0, 14.0]}, passes={METRIC: 0.25})
    summary.write_summary(c, tmp_path, rows(), [METRIC, "attitude_error_max_rad"], "cmd")
    assert (tmp_path / "figures" / "pass_rate_map.png").read_bytes()[:4] == b"\x89PNG"
    assert summary._short("-12") == "-12" and summary._short("0.123456789") == "0.1235"
    assert summary._short("x" * 45) == "x" * 37 + "..." and summary._short("abc") == "abc"
    assert summary._file_name("plant.D_lin[1]") == "plant.D_lin_1_"
    assert summary.passes(c, "ok", {METRIC: "0.25"}) and not summary.passes(c, "ok", {METRIC: "0.2500001"})
    assert not summary.passes(c, "failed", {METRIC: "0.1"}) and not summary.passes(c, "ok", {})
    assert Path(tmp_path / "summary.md").exists()


def test_errors_spread_over_decades_are_binned_on_a_log_scale(tmp_path):
    """A metric whose largest value is more than 30 times its smallest positive one: the
    histogram's bins are geometric (numpy.geomspace), and the figure is drawn."""
    wide = [dict(r, **{METRIC: str(x)}) for r, x in zip(rows()[:4], (1e-4, 1e-3, 1e-2, 1.0))]
    summary.write_summary(campaign(tmp_path), tmp_path, wide, [METRIC, "attitude_error_max_rad"], "cmd")
    assert (tmp_path / "figures" / "errors_histogram.png").read_bytes()[:4] == b"\x89PNG"


def test_the_figures_say_what_they_show(tmp_path, figs):
    """The figures' artists, kept before they are saved: the histograms' axes named by their
    metric and 'runs', the bars translucent (groups overlaid), and the pass map's cells
    their pass rate and the median of the ranking metric (numpy's), in small type."""
    c = campaign(tmp_path, grid={"K": [1.0, 2.0], "seed": [10.0, 11.0, 12.0, 13.0, 14.0]}, passes={METRIC: 0.25})
    summary.write_summary(c, tmp_path, rows(), [METRIC, "attitude_error_max_rad"], "cmd")
    hist = figs["errors_histogram.png"].axes
    assert [(ax.get_xlabel(), ax.get_ylabel()) for ax in hist[:2]] == [(METRIC, "runs"), ("attitude_error_max_rad", "runs")]
    assert all(0 < p.get_alpha() < 1 for p in hist[0].patches)  # translucent: overlaid groups show through
    (ax, _) = figs["pass_rate_map.png"].axes  # the map and its colour bar
    cells = {(round(t.get_position()[0]), round(t.get_position()[1])): t.get_text() for t in ax.texts}
    # K = 1 (x 0) with seeds 10, 11 (y 0, 1); K = 2 (x 1) with 12, 13 finished and 14 failed
    assert cells == {(0, 0): "0 %\n0.3", (0, 1): "100 %\n0.1", (1, 2): "100 %\n0.2", (1, 3): "0 %\n0.4", (1, 4): "0 %"}
    import matplotlib
    assert all(t.get_fontsize() < matplotlib.rcParams["font.size"] for t in ax.texts)  # small type: two lines a cell


def test_the_errors_plotted_against_a_parameter_are_its_runs_as_points(tmp_path, figs):
    """errors_vs_<parameter>.png: one point per finished run at (its parameter value, its
    error), points and no line (the runs are independent, not a series), a group per grid
    point; the histograms have the grid points' legend and a title with the count of runs."""
    c = campaign(tmp_path, grid={"K": [1.0, 2.0]})
    summary.write_summary(c, tmp_path, rows(), [METRIC, "attitude_error_max_rad"], "cmd")
    seed_axes = figs["errors_vs_seed.png"].axes
    points = {(line.get_label(), tuple(line.get_xdata()), tuple(line.get_ydata())) for line in seed_axes[0].lines}
    assert points == {("K = 1", (10.0, 11.0), (0.3, 0.1)), ("K = 2", (12.0, 13.0), (0.2, 0.4))}
    assert all((line.get_marker(), line.get_linestyle()) == (".", "None") for line in seed_axes[0].lines)
    assert seed_axes[0].get_legend() is not None  # seed is no grid axis: the groups need naming
    hist = figs["errors_histogram.png"]
    assert hist.axes[0].get_legend() is not None and [t.get_text() for t in hist.axes[0].get_legend().texts] == \
        ["K = 1", "K = 2"]
    assert hist._suptitle.get_text() == "sweep: errors over 4 runs"


def test_the_histogram_turns_logarithmic_only_beyond_a_factor_of_30(tmp_path, figs):
    """"More than 30 times" (the rule above): a largest error exactly 30 times the smallest
    keeps linear bins; a little more, logarithmic."""
    for top, scale in ((30.0, "linear"), (30.000001, "log")):  # 30.0 / 1.0 is 30 exactly
        spread = [dict(r, **{METRIC: str(x)}) for r, x in zip(rows()[:4], (1.0, 2.0, 10.0, top))]
        summary.write_summary(campaign(tmp_path), tmp_path, spread, [METRIC, "attitude_error_max_rad"], "cmd")
        ax = figs["errors_histogram.png"].axes[0]
        assert ax.get_xlabel() == METRIC and ax.get_xscale() == scale, top


def test_the_figures_are_pngs_of_their_documented_size_without_the_tools_version(tmp_path):
    """docs/campaigns.md: the histogram 990 x 715 px, each errors_vs_ 990 x 385 px (9 x 6.5
    and 9 x 3.5 inches at 110 dpi), read from each PNG's IHDR chunk (the PNG specification:
    width and height, 4 bytes each, big-endian, at bytes 16 to 24); no tEXt chunk naming
    the software, so that the same rows give the same bytes under another matplotlib."""
    import struct
    summary.write_summary(campaign(tmp_path, grid={"K": [1.0, 2.0]}), tmp_path, rows(), [METRIC], "cmd")
    sizes = {}
    for png in (tmp_path / "figures").iterdir():
        data = png.read_bytes()
        assert data[12:16] == b"IHDR" and b"Software" not in data and b"atplotlib" not in data, png.name
        sizes[png.name] = struct.unpack(">II", data[16:24])
    assert sizes == {"errors_histogram.png": (990, 715), "errors_vs_K.png": (990, 385), "errors_vs_seed.png": (990, 385)}


def test_one_run_passing_is_a_pass_rate_of_100_percent_and_figures_follow_their_heading(tmp_path):
    c = campaign(tmp_path, passes={METRIC: 0.25})
    summary.write_summary(c, tmp_path, rows()[1:2], [METRIC], "cmd")
    lines = (tmp_path / "summary.md").read_text().splitlines()
    assert "**Pass rate: 1 of 1** (100.0 %); a run passes when it finished and `position_error_max_m` <= 0.25." in lines
    summary.write_summary(campaign(tmp_path, grid={"K": [1.0, 2.0]}), tmp_path, rows(), [METRIC], "cmd")
    lines = (tmp_path / "summary.md").read_text().splitlines()
    at = lines.index("## Figures")  # the last section: its heading, a blank line, the images
    assert lines[at:] == ["## Figures", "", "![errors_histogram.png](figures/errors_histogram.png)",
                          "![errors_vs_K.png](figures/errors_vs_K.png)", "![errors_vs_seed.png](figures/errors_vs_seed.png)"]


def test_one_group_has_no_legend_and_the_pass_map_is_the_share_of_runs_on_a_0_to_1_scale(tmp_path, figs):
    """Without a grid every run is one group, 'all runs': no legend names it. The pass map's
    cell is the share of its runs that pass (one of two: 50 %), coloured on the scale 0 to 1
    whatever the shares present; a text of 40 characters or more is cut to 37 and '...'."""
    summary.write_summary(campaign(tmp_path), tmp_path, rows(), [METRIC], "cmd")
    assert figs["errors_vs_K.png"].axes[0].get_legend() is None
    two = [dict(r, seed="10") for r in rows()[:2]]  # K = 1, seed 10 twice: 0.3 fails, 0.1 passes
    c = campaign(tmp_path, grid={"K": [1.0], "seed": [10.0]}, passes={METRIC: 0.25})
    summary.write_summary(c, tmp_path, two, [METRIC], "cmd")
    (ax, _) = figs["pass_rate_map.png"].axes
    assert [t.get_text() for t in ax.texts] == ["50 %\n0.2"] and ax.images[0].get_clim() == (0.0, 1.0)
    assert summary._short("x" * 40) == "x" * 37 + "..." and summary._short("x" * 39) == "x" * 39
