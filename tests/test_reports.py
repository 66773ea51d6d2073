"""The validation's reports (study/validation/reports.py) in this process, on report dicts
written by hand: each of the four files parses back (JSON, Markdown tables, HTML, JUnit
XML) and says what the dict says: the headline of each verdict, a section per vehicle
with its count, every case's row, the static checks, condition (26) or why not, the
criteria with their units, the sandbox's protection, the smoke case; JUnit's counts as
its schema defines them (failures, errors, skipped, tests). Text from the FMU (its name,
a reason, a check's message) carries '|', markup and control characters, which each
format must escape (orchestration/text.py)."""
import json
import xml.etree.ElementTree as ET
from html.parser import HTMLParser

import pytest

from study.validation import reports

HOSTILE = "a|b <script>x<\\script> \x1b[31m\nline"  # a table cell, markup, an ANSI escape, a newline


def _case(name, result, vehicle="spheroid", reason=None, criteria=(), cpu=None, plot=None, description="what"):
    return {"name": name, "vehicle": vehicle, "result": result, "passed": result == "pass", "reason": reason,
            "description": description, "plot": plot, "criteria": [dict(c) for c in criteria],
            "controller": {} if cpu is None else {"cpu_s": cpu, "limits_lowered": ["memory_bytes 8 lowered"]}}


CRIT_OK = {"name": "position_error_max_m", "value": 0.012345678, "threshold": 0.05, "passed": True}
CRIT_BAD = {"name": "overshoot_max", "value": 0.25, "threshold": 0.1, "passed": False}
CRIT_NONE = {"name": "finished", "value": None, "threshold": None, "passed": True}


def report(**change):
    r = {"fmu": f"/x/{HOSTILE}.fmu", "sha256": "0123456789abcdef" * 4, "map": None, "suite": "suite.yaml",
         "sample_period_s": 0.05, "sandbox": "bwrap", "protected": True, "interrupted": False, "smoke": None,
         "static_checks": [{"check": "ports", "ok": True, "message": "all there", "fatal": False},
                           {"check": "units", "ok": False, "message": f"tau in {HOSTILE}", "fatal": False}],
         "static_checks_passed": False, "vehicles": ["spheroid", "rexrov"], "verdict": "fail",
         "condition_26": {"M_bar": [1.23456, 2.0], "plants": [
             {"plant": "nominal", "eigenvalues": [0.5, -0.25], "in_unit_disc": True},
             {"vehicle": "rexrov", "plant": "heavy", "eigenvalues": [1.5], "in_unit_disc": False}]},
         "cases": [_case("helix", "pass", criteria=[CRIT_NONE, CRIT_OK], cpu=1.5, plot="helix/errors.png"),
                   _case(f"step {HOSTILE}", "fail", reason=f"overshoot {HOSTILE}", criteria=[CRIT_OK, CRIT_BAD, CRIT_BAD],
                         cpu=2.0),
                   _case("hang", "not judged", vehicle="rexrov", reason="timed out"),
                   _case("later", "not run", vehicle="rexrov", reason="not started", description=None)]}
    r.update(change)
    return r


def cells(line):
    """A Markdown table row's cells: split at the '|' not escaped."""
    out, cur, k = [], "", 0
    body = line.strip()[1:-1]
    while k < len(body):
        if body[k] == "\\" and k + 1 < len(body) and body[k + 1] == "|":
            cur, k = cur + "|", k + 2
        elif body[k] == "|":
            out, cur, k = out + [cur.strip()], "", k + 1
        else:
            cur, k = cur + body[k], k + 1
    return out + [cur.strip()]


def section(md, title):
    """The lines of the Markdown section whose heading is ``title``, up to the next heading
    of its level or above."""
    lines = md.splitlines()
    start = lines.index(title)
    level = title.split()[0]
    end = next((k for k in range(start + 1, len(lines))
                if lines[k].startswith("#") and len(lines[k].split()[0]) <= len(level)), len(lines))
    return lines[start + 1:end]


def table(lines):
    rows = [cells(line) for line in lines if line.startswith("|")]
    assert rows[1] == ["---"] * len(rows[0])
    return rows[0], rows[2:]


ESCAPED = "a\\|b <script>x<\\script> \\x1b[31m line"  # as a Markdown cell shows it, once unescaped: '|' kept
SHOWN = "a|b <script>x<\\script> \\x1b[31m line"


@pytest.mark.parametrize("verdict, headline", [("pass", "PASS"), ("fail", "FAIL"), ("not judged", "NOT JUDGED"),
                                               ("not run", "NOT RUN")])
def test_each_verdict_has_its_headline_in_every_format(verdict, headline):
    r = report(verdict=verdict)
    md = reports.markdown(r)
    assert md.splitlines()[0] == f"# Validation of `{ESCAPED}.fmu`: {headline}"
    assert f"<h1>Validation of <code>a|b &lt;script&gt;x&lt;\\script&gt; \\x1b[31m line.fmu</code>: {headline}</h1>" \
        in reports.to_html(r)


def test_markdown_head_says_the_fmu_map_suite_period_and_protection():
    md = reports.markdown(report())
    head = md.split("\n## Cases")[0].splitlines()
    assert head[2:8] == [f"- FMU: `/x/{ESCAPED}.fmu` (SHA-256 `0123456789abcdef...`)",
                         "- map: `none (standard names)`", "- suite: `suite.yaml`", "- sample period: 0.05 s",
                         "- sandbox: `bwrap` for every case: the controller ran alone in its sandbox, the plant, "
                         "the recording and these files out of its reach",
                         "- the sandbox's limits, lowered to this machine's: memory_bytes 8 lowered"]
    assert len(head) == 8
    assert "- map: `m.yaml`" in reports.markdown(report(map="m.yaml"))
    unprotected = reports.markdown(report(sandbox="none", protected=False))
    assert "- sandbox: **`none`: the controller was not isolated** (--no-sandbox): it could have written these " \
           "files itself; this verdict is not protected" in unprotected.splitlines()


def test_markdown_says_an_interruption_and_the_smoke_case():
    md = reports.markdown(report(interrupted=True, smoke={"case": "helix", "stop_time_s": 2.5, "result": "fail",
                                                          "reason": f"diverged {HOSTILE}"}))
    lines = md.splitlines()
    assert "- **interrupted** (Ctrl-C): the cases not run are marked so" in lines
    assert f"- smoke case (helix, its first 2.5 s): fail: diverged {ESCAPED}" in lines
    ok = reports.markdown(report(smoke={"case": "helix", "stop_time_s": 2, "result": "pass", "reason": None}))
    assert "- smoke case (helix, its first 2 s): pass" in ok.splitlines()
    assert not any("interrupted" in line for line in ok.splitlines())


def test_markdown_has_a_section_per_vehicle_with_its_count_and_every_case():
    md = reports.markdown(report())
    header, rows = table(section(md, "### spheroid: 1 of 2 passed"))
    assert header == ["case", "result", "controller CPU (s)", "reason"]
    assert rows == [["helix", "pass", "1.5", ""], [f"step {SHOWN}", "**FAIL**", "2", f"overshoot {SHOWN}"]]
    _, rows = table(section(md, "### rexrov: 0 of 2 passed"))
    assert rows == [["hang", "**NOT JUDGED**", "", "timed out"], ["later", "**NOT RUN**", "", "not started"]]
    # a report of before vehicles: one section, the spheroid's
    old = report(vehicles=None, cases=[{k: v for k, v in c.items() if k != "vehicle"} for c in report()["cases"][:2]])
    assert "### spheroid: 1 of 2 passed" in reports.markdown(old).splitlines()


def test_markdown_static_checks_and_condition_26():
    md = reports.markdown(report())
    header, rows = table(section(md, "## Static checks"))
    assert header == ["check", "result", "detail"]
    assert section(md, "## Static checks")[:2] == ["", "| check | result | detail |"]  # the table right after its heading
    assert rows == [["ports", "ok", "all there"], ["units", "**FAIL**", f"tau in {SHOWN}"]]
    lines = section(md, "## Stability condition (26)")
    assert lines[1] == ("Eigenvalues of I - M^-1 M_bar with the FMU's M_bar = [1.2346, 2.0] on the spheroid, and each "
                        "other vehicle's diag(M_RB), which the suite gives the controller; the time-delay estimate "
                        "converges when they lie in the unit disc.")
    header, rows = table(lines)
    assert header == ["reference plant", "eigenvalues", "in the unit disc"]
    assert rows == [["spheroid, nominal", "0.5, -0.25", "yes"], ["rexrov, heavy", "1.5", "**no**"]]
    none = section(reports.markdown(report(condition_26=None)), "## Stability condition (26)")
    assert [line for line in none if line] == [
        "The FMU has no diagonal inertia estimate parameter (M_bar[1..6], or the map's `inertia_parameter`): not "
        "applicable."]


def test_markdown_criteria_per_case_with_units_values_and_plots():
    md = reports.markdown(report())
    helix = section(md, "### helix: pass")
    assert helix[1] == "what"
    header, rows = table(helix)
    assert header == ["criterion", "value", "threshold", "result"]
    assert rows == [["finished", "", "", "ok"], ["position_error_max_m (m)", "0.01235", "0.05", "ok"]]
    assert "![helix](helix/errors.png)" in helix
    _, rows = table(section(md, f"### step {ESCAPED}: fail"))
    assert rows[1] == ["overshoot_max", "0.25", "0.1", "**FAIL**"]  # a criterion without a unit: no "()"
    assert section(md, "### hang: not judged") == ["", "what", ""]
    assert md.endswith("\n### later: not run\n")  # no description, no criteria: nothing under it
    assert "\n\n\n" not in md  # one blank line between blocks


class Tree(HTMLParser):
    """The elements of an HTML page: (tag, attributes, text inside it directly)."""

    def __init__(self, page):
        super().__init__()
        self.elements, self.open = [], []
        self.feed(page)

    def handle_starttag(self, tag, attrs):
        element = [tag, dict(attrs), ""]
        self.elements.append(element)
        if tag not in ("img", "meta"):
            self.open.append(element)

    def handle_endtag(self, tag):
        assert self.open and self.open[-1][0] == tag, f"</{tag}> closes {self.open[-1:]}"
        self.open.pop()

    def handle_data(self, data):
        if self.open:
            self.open[-1][2] += data


def rows_of(tree, table_index):
    tables = [k for k, e in enumerate(tree.elements) if e[0] == "table"]
    start = tables[table_index]
    end = tables[table_index + 1] if table_index + 1 < len(tables) else len(tree.elements)
    out = []
    for e in tree.elements[start:end]:
        if e[0] == "tr":
            out.append((e[1].get("class"), []))
        elif e[0] in ("td", "th"):
            out[-1][1].append(e[2])
    return out


def test_html_is_well_formed_its_fmu_text_escaped_and_its_tables_the_dicts():
    page = reports.to_html(report())
    tree = Tree(page)
    assert not tree.open
    tags = [e[0] for e in tree.elements]
    assert "script" not in tags and "\x1b" not in page
    assert tree.elements[tags.index("title")][2] == f"Validation of {SHOWN}.fmu"
    cases = rows_of(tree, 0)
    assert cases == [(None, ["case", "result", "reason"]), ("ok", ["helix", "pass", ""]),
                     ("fail", [f"step {SHOWN}", "fail", f"overshoot {SHOWN}"]),
                     ("fail", ["hang", "not judged", "timed out"]), ("fail", ["later", "not run", "not started"])]
    static = rows_of(tree, 1)
    assert static == [(None, ["check", "result", "detail"]), ("ok", ["ports", "ok", "all there"]),
                      ("fail", ["units", "FAIL", f"tau in {SHOWN}"])]
    cond = rows_of(tree, 2)
    assert cond == [(None, ["plant", "eigenvalues", "in the unit disc"]), (None, ["spheroid, nominal", "0.5, -0.25", "yes"]),
                    (None, ["rexrov, heavy", "1.5", "no"])]
    helix = rows_of(tree, 3)
    assert helix == [(None, ["criterion", "value", "threshold", "result"]), ("ok", ["finished", "", "", "ok"]),
                     ("ok", ["position_error_max_m (m)", "0.01235", "0.05", "ok"])]
    assert rows_of(tree, 4)[2] == ("fail", ["overshoot_max", "0.25", "0.1", "FAIL"])
    images = [e[1] for e in tree.elements if e[0] == "img"]
    assert images == [{"src": "helix/errors.png", "alt": "helix"}]
    headings = [e[2] for e in tree.elements if e[0] == "h3"]
    assert headings == ["helix: pass", f"step {SHOWN}: fail", "hang: not judged", "later: not run"]
    paragraphs = [e[2] for e in tree.elements if e[0] == "p"]
    assert paragraphs[:2] == ["FMU , map , suite , sample period 0.05 s.",
                              "sandbox: bwrap for every case: the controller ran alone in its sandbox, the plant, "
                              "the recording and these files out of its reach"]
    codes = [e[2] for e in tree.elements if e[0] == "code"]
    assert codes[1:4] == [f"/x/{SHOWN}.fmu", "none", "suite.yaml"]


def test_html_without_condition_26_says_why_and_an_unprotected_run_says_so():
    tree = Tree(reports.to_html(report(condition_26=None, sandbox="none", protected=False, map="m.yaml")))
    paragraphs = [e[2] for e in tree.elements if e[0] == "p"]
    assert "Not applicable: no inertia estimate parameter." in paragraphs
    assert paragraphs[1] == ("sandbox: none: the controller was not isolated (--no-sandbox): it could have "
                             "written these files itself; this verdict is not protected")
    assert [e[2] for e in tree.elements if e[0] == "code"][2] == "m.yaml"


def junit(r):
    return ET.fromstring(reports.junit(r))


def test_junit_counts_are_the_schemas():
    """JUnit XML (the Jenkins / Ant schema): ``tests`` counts every testcase, ``failures``
    those with a <failure>, ``errors`` those with an <error>, ``skipped`` those with a
    <skipped>: the static checks are one testcase, the smoke case another when there is one."""
    for smoke in (None, {"case": "helix", "stop_time_s": 2, "result": "fail", "reason": None},
                  {"case": "helix", "stop_time_s": 2, "result": "not judged", "reason": "hung"},
                  {"case": "helix", "stop_time_s": 2, "result": "pass", "reason": None}):
        for passed in (False, True):
            suite = junit(report(smoke=smoke, static_checks_passed=passed,
                                 static_checks=report()["static_checks"][:1 if passed else 2]))
            cases = suite.findall("testcase")
            assert suite.tag == "testsuite" and int(suite.get("tests")) == len(cases)
            for kind, attr in (("failure", "failures"), ("error", "errors"), ("skipped", "skipped")):
                assert int(suite.get(attr)) == sum(c.find(kind) is not None for c in cases), (kind, smoke, passed)
            assert [c.get("name") for c in cases] == ["static_checks", *(["smoke"] if smoke else []), "helix",
                                                      f"step {SHOWN}", "hang", "later"]


def test_junit_names_messages_and_times():
    suite = junit(report(smoke={"case": "helix", "stop_time_s": 2, "result": "not judged", "reason": None}))
    assert suite.get("name") == f"validation of {SHOWN}.fmu"
    cases = {c.get("name"): c for c in suite.findall("testcase")}
    assert {c.get("classname") for c in cases.values()} == {f"validation.{SHOWN}"}
    static = cases["static_checks"].find("failure")
    assert static.get("message") == f"tau in {SHOWN}"
    assert static.text == f"units: tau in {SHOWN}".replace(" line", "\nline")  # a message's lines kept in the text"
    assert cases["smoke"].find("error").get("message") == "not judged"
    helix, step = cases["helix"], cases[f"step {SHOWN}"]
    assert helix.get("time") == "1.500" and list(helix) == []
    failure = step.find("failure")
    assert failure.get("message") == f"overshoot {SHOWN}"
    assert failure.text == "overshoot_max: 0.25 (threshold 0.1)\novershoot_max: 0.25 (threshold 0.1)"  # a line each
    assert cases["hang"].find("error").get("message") == "timed out" and cases["hang"].get("time") == "0"
    assert cases["later"].find("skipped").get("message") == "not started"
    unreasoned = junit(report(cases=[_case("x", "fail", criteria=[CRIT_BAD])]))
    assert unreasoned.find("testcase[@name='x']/failure").get("message") == "a criterion failed"
    assert reports.junit(report()).startswith(b"<?xml version='1.0' encoding='utf-8'?>")


def test_write_reports_writes_the_four_files_each_parsing_back(tmp_path):
    r = report()
    reports.write_reports(r, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["junit.xml", "report.html", "report.json", "report.md"]
    assert json.loads((tmp_path / "report.json").read_text()) == r
    assert (tmp_path / "report.json").read_text().startswith('{\n  "fmu"')  # indented for a person too
    assert (tmp_path / "report.md").read_text() == reports.markdown(r)
    assert (tmp_path / "report.html").read_text() == reports.to_html(r)
    assert (tmp_path / "junit.xml").read_bytes() == reports.junit(r)


def test_a_value_is_shown_with_four_significant_digits_an_integer_as_it_is():
    """A criterion's value or threshold: a float to 4 significant digits (Python's 'g'), an
    integer whole (a count of steps is not 1.234e+04), nothing for None."""
    assert (reports._v(0.000123456), reports._v(12345.0), reports._v(12345), reports._v(None)) == \
        ("0.0001235", "1.234e+04", "12345", "")
