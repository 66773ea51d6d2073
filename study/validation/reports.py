"""The validation's reports: report.md and report.html for a person, report.json for a
program, junit.xml for a CI system. Text that came from the FMU (its log in a reason) is
escaped for each format (orchestration/text.py): control characters as visible escapes,
'|' in Markdown tables, markup in HTML; every file parses back."""
from __future__ import annotations

import html
import json
from pathlib import Path
from typing import Any
from xml.etree.ElementTree import Element, SubElement, tostring

from orchestration.text import printable

from .criteria import CRITERIA

HEADLINE = {"pass": "PASS", "fail": "FAIL", "not judged": "NOT JUDGED", "not run": "NOT RUN"}  # by verdict


def _v(x: Any) -> str:
    return "" if x is None else (f"{x:.4g}" if isinstance(x, float) else str(x))


def _md(x: Any) -> str:
    """For a Markdown table cell: one line, control characters escaped, '|' escaped."""
    return printable(x).replace("|", "\\|")


def _crit_label(name: str) -> str:
    unit = CRITERIA.get(name, ("",))[0]
    return f"{name}" + (f" ({unit})" if unit else "")


def write_reports(report: dict, out: Path | str) -> None:
    out = Path(out)
    (out / "report.json").write_text(json.dumps(report, indent=2) + "\n")
    (out / "report.md").write_text(markdown(report))
    (out / "report.html").write_text(to_html(report))
    (out / "junit.xml").write_bytes(junit(report))


def _sandbox_line(r: dict) -> str:
    if r.get("protected"):
        return (f"- sandbox: `{r['sandbox']}` for every case: the controller ran alone in its sandbox, the plant, "
                f"the recording and these files out of its reach")
    return (f"- sandbox: **`{r.get('sandbox')}`: the controller was not isolated** (--no-sandbox): it could "
            f"have written these files itself; this verdict is not protected")


def markdown(r: dict) -> str:
    lines = [f"# Validation of `{_md(Path(r['fmu']).name)}`: {HEADLINE[r['verdict']]}", "",
             f"- FMU: `{_md(r['fmu'])}` (SHA-256 `{r['sha256'][:16]}...`)",
             f"- map: `{_md(r['map'] or 'none (standard names)')}`",
             f"- suite: `{_md(r['suite'])}`", f"- sample period: {r['sample_period_s']:g} s", _sandbox_line(r)]
    lowered = sorted({n for c in r["cases"] for n in (c.get("controller") or {}).get("limits_lowered") or []})
    if lowered:
        lines.append(f"- the sandbox's limits, lowered to this machine's: {_md('; '.join(lowered))}")
    if r.get("interrupted"):
        lines.append("- **interrupted** (Ctrl-C): the cases not run are marked so")
    smoke = r.get("smoke")
    if smoke:
        lines.append(f"- smoke case ({_md(smoke['case'])}, its first {smoke['stop_time_s']:g} s): {smoke['result']}"
                     + (f": {_md(smoke['reason'])}" if smoke["reason"] else ""))
    lines += ["", "## Cases"]
    for vehicle in r.get("vehicles") or ["spheroid"]:  # a section per vehicle (docs/validation.md)
        mine = [c for c in r["cases"] if c.get("vehicle", "spheroid") == vehicle]
        n = sum(c["passed"] for c in mine)
        lines += ["", f"### {vehicle}: {n} of {len(mine)} passed", "",
                  "| case | result | controller CPU (s) | reason |", "|---|---|---|---|"]
        for c in mine:
            result = c["result"] if c["passed"] else f"**{c['result'].upper()}**"
            lines.append(f"| {_md(c['name'])} | {result} | {_v((c.get('controller') or {}).get('cpu_s'))} | "
                         f"{_md(c['reason'] or '')} |")
    lines += ["", "## Static checks", "", "| check | result | detail |", "|---|---|---|"]
    for f in r["static_checks"]:
        lines.append(f"| {_md(f['check'])} | {'ok' if f['ok'] else '**FAIL**'} | {_md(f['message'])} |")
    c26 = r.get("condition_26")
    lines += ["", "## Stability condition (26)", ""]
    if c26:
        lines.append(f"Eigenvalues of I - M^-1 M_bar with the FMU's M_bar = {[round(x, 4) for x in c26['M_bar']]} "
                     "on the spheroid, and each other vehicle's diag(M_RB), which the suite gives the controller; "
                     "the time-delay estimate converges when they lie in the unit disc.")
        lines += ["", "| reference plant | eigenvalues | in the unit disc |", "|---|---|---|"]
        for p in c26["plants"]:
            lines.append(f"| {p.get('vehicle', 'spheroid')}, {p['plant']} | {', '.join(_v(e) for e in p['eigenvalues'])} | {'yes' if p['in_unit_disc'] else '**no**'} |")
    else:
        lines.append("The FMU has no diagonal inertia estimate parameter (M_bar[1..6], or the map's "
                     "`inertia_parameter`): not applicable.")
    lines += ["", "## Criteria per case", ""]
    for c in r["cases"]:
        lines += [f"### {_md(c['name'])}: {c['result']}", ""]
        if c["description"]:
            lines += [_md(c["description"]), ""]
        if c["criteria"]:
            lines += ["| criterion | value | threshold | result |", "|---|---|---|---|"]
            lines += [f"| {_crit_label(k['name'])} | {_v(k['value'])} | {_v(k['threshold'])} | "
                      f"{'ok' if k['passed'] else '**FAIL**'} |" for k in c["criteria"]] + [""]
        if c.get("plot"):
            lines += [f"![{_md(c['name'])}]({c['plot']})", ""]
    return "\n".join(lines).rstrip("\n") + "\n"


def to_html(r: dict) -> str:
    def e(x: Any) -> str:
        return html.escape(printable(x))
    rows = "".join(f"<tr class='{'ok' if c['passed'] else 'fail'}'><td>{e(c['name'])}</td><td>{e(c['result'])}"
                   f"</td><td>{e(c['reason'] or '')}</td></tr>" for c in r["cases"])
    static = "".join(f"<tr class='{'ok' if f['ok'] else 'fail'}'><td>{e(f['check'])}</td><td>{'ok' if f['ok'] else 'FAIL'}</td>"
                     f"<td>{e(f['message'])}</td></tr>" for f in r["static_checks"])
    details = ""
    for c in r["cases"]:
        crit = "".join(f"<tr class='{'ok' if k['passed'] else 'fail'}'><td>{e(_crit_label(k['name']))}</td><td>{_v(k['value'])}"
                       f"</td><td>{_v(k['threshold'])}</td><td>{'ok' if k['passed'] else 'FAIL'}</td></tr>" for k in c["criteria"])
        img = f"<img src='{e(c['plot'])}' alt='{e(c['name'])}'>" if c.get("plot") else ""
        details += (f"<h3>{e(c['name'])}: {e(c['result'])}</h3><p>{e(c['description'] or '')}</p>"
                    f"<table><tr><th>criterion</th><th>value</th><th>threshold</th><th>result</th></tr>{crit}</table>{img}")
    c26 = r.get("condition_26")
    cond = "<p>Not applicable: no inertia estimate parameter.</p>" if not c26 else "<table><tr><th>plant</th><th>eigenvalues</th><th>in the unit disc</th></tr>" + "".join(
        f"<tr><td>{e(p.get('vehicle', 'spheroid'))}, {e(p['plant'])}</td><td>{e(', '.join(_v(x) for x in p['eigenvalues']))}</td><td>{'yes' if p['in_unit_disc'] else 'no'}</td></tr>"
        for p in c26["plants"]) + "</table>"
    sandbox = e(_sandbox_line(r)[2:].replace("`", "").replace("*", ""))
    return f"""<!DOCTYPE html><html><head><meta charset="utf-8"><title>Validation of {e(Path(r['fmu']).name)}</title>
<style>body{{font-family:sans-serif;max-width:60em;margin:2em auto}}table{{border-collapse:collapse;margin:1em 0}}
td,th{{border:1px solid #ccc;padding:.3em .6em}}tr.fail td{{background:#fdd}}tr.ok td:nth-child(2){{color:#070}}img{{max-width:100%}}</style></head><body>
<h1>Validation of <code>{e(Path(r['fmu']).name)}</code>: {HEADLINE[r['verdict']]}</h1>
<p>FMU <code>{e(r['fmu'])}</code>, map <code>{e(r['map'] or 'none')}</code>, suite <code>{e(r['suite'])}</code>, sample period {r['sample_period_s']:g} s.</p>
<p>{sandbox}</p>
<h2>Cases</h2><table><tr><th>case</th><th>result</th><th>reason</th></tr>{rows}</table>
<h2>Static checks</h2><table><tr><th>check</th><th>result</th><th>detail</th></tr>{static}</table>
<h2>Stability condition (26)</h2>{cond}<h2>Criteria per case</h2>{details}</body></html>
"""


def junit(r: dict) -> bytes:
    name = Path(r["fmu"]).name
    cls = f"validation.{printable(Path(name).stem)}"
    failed = [c for c in r["cases"] if c["result"] == "fail"]
    errors = [c for c in r["cases"] if c["result"] == "not judged"]
    skipped = [c for c in r["cases"] if c["result"] == "not run"]
    smoke = r.get("smoke")
    suite = Element("testsuite", {"name": f"validation of {printable(name)}",
                                  "tests": str(len(r["cases"]) + 1 + bool(smoke)),
                                  "failures": str(len(failed) + (not r["static_checks_passed"])
                                                  + bool(smoke and smoke["result"] == "fail")),
                                  "errors": str(len(errors) + bool(smoke and smoke["result"] == "not judged")),
                                  "skipped": str(len(skipped))})
    tc = SubElement(suite, "testcase", {"classname": cls, "name": "static_checks"})
    bad = [f for f in r["static_checks"] if not f["ok"]]
    if bad:
        SubElement(tc, "failure", {"message": printable("; ".join(f["message"] for f in bad))}).text = \
            printable("\n".join(f"{f['check']}: {f['message']}" for f in bad), newlines=True)
    if smoke:
        tc = SubElement(suite, "testcase", {"classname": cls, "name": "smoke"})
        if smoke["result"] != "pass":
            SubElement(tc, "failure" if smoke["result"] == "fail" else "error",
                       {"message": printable(smoke["reason"] or smoke["result"])})
    for c in r["cases"]:
        cpu = (c.get("controller") or {}).get("cpu_s")
        tc = SubElement(suite, "testcase", {"classname": cls, "name": printable(c["name"]),
                                            "time": f"{cpu:.3f}" if isinstance(cpu, float) else "0"})
        message = printable(c["reason"] or "a criterion failed")
        if c["result"] == "fail":
            SubElement(tc, "failure", {"message": message}).text = printable("\n".join(
                f"{k['name']}: {_v(k['value'])} (threshold {_v(k['threshold'])})" for k in c["criteria"] if not k["passed"]),
                newlines=True)
        elif c["result"] == "not judged":
            SubElement(tc, "error", {"message": message})
        elif c["result"] == "not run":
            SubElement(tc, "skipped", {"message": message})
    return tostring(suite, encoding="utf-8", xml_declaration=True)
