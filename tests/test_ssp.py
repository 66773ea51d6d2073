"""SSP exchange (orchestration/ssp.py) in this process: an export read back with
ElementTree against the SSP 1.0 standard's elements (SystemStructureDescription,
Component, Connector, ParameterBindings with an inline ssv:ParameterSet,
Connection with ssc:LinearTransformation, DefaultExperiment) and the OSP annotations
libcosim reads (FixedStepAlgorithm, StepSizeHint); an export loaded again is the same
scenario; SSDs written by hand for what another tool writes (a binding from an .ssv file
with a prefix, Boolean and Integer values, the FMUs' own names) and for what we refuse,
each in one line naming the file and the element."""
import json
import xml.etree.ElementTree as ET
import zipfile
from pathlib import Path

import pytest
import yaml

from orchestration import ssp
from orchestration.resolve import resolve
from orchestration.scenario import load
from orchestration.ssp import SSPError

NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",  # SSP 1.0, section 5
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
      "osp": "https://opensimulationplatform.com/xsd/OspSystemStructure"}


def _scenario(c_fmus, tmp_path, **extra):
    data = {"name": "pair", "description": "a pair of test FMUs", "step": 0.1, "stop_time": 1.0, "seed": 7,
            "components": {
                "a": {"fmu": str(c_fmus["Dahlquist"]), "parameters": {"k": -0.5}},
                "ft": {"fmu": str(c_fmus["Feedthrough"]), "step_multiple": 2,
                       "parameters": {"real_param": 0.1, "int_param": 3, "bool_param": True, "string_param": "hi"}}},
            "connections": [{"from": "a.x", "to": "ft.real_in", "factor": 2.0, "offset": 0.5}],
            "record": ["a.x", "ft.real_out"], **extra}
    path = tmp_path / "pair.yaml"
    path.write_text(yaml.safe_dump(data))
    return data, resolve(load(path))


def test_an_export_has_the_standards_elements(c_fmus, tmp_path):
    data, resolved = _scenario(c_fmus, tmp_path)
    out = ssp.export(resolved, tmp_path / "pair.ssp")
    with zipfile.ZipFile(out) as z:
        names = sorted(z.namelist())
        root = ET.fromstring(z.read("SystemStructure.ssd"))
        fmus = {n: z.read(n) for n in names if n.endswith(".fmu")}
    assert names == ["SystemStructure.ssd", "resources/Dahlquist.fmu", "resources/Feedthrough.fmu"]
    assert fmus["resources/Dahlquist.fmu"] == c_fmus["Dahlquist"].read_bytes()
    assert root.tag == f"{{{NS['ssd']}}}SystemStructureDescription"
    assert (root.get("name"), root.get("version")) == ("pair", "1.0")
    system = root.find("ssd:System", NS)
    assert (system.get("name"), system.get("description")) == ("pair", "a pair of test FMUs")
    comps = {c.get("name"): c for c in system.find("ssd:Elements", NS)}
    assert [(n, c.get("source"), c.get("type")) for n, c in comps.items()] == [
        ("a", "resources/Dahlquist.fmu", "application/x-fmu-sharedlibrary"),
        ("ft", "resources/Feedthrough.fmu", "application/x-fmu-sharedlibrary")]
    connectors = {(c.get("name"), c.get("kind"), c[0].tag.split("}")[1]) for c in comps["ft"].find("ssd:Connectors", NS)}
    assert {("real_in", "input", "Real"), ("int_out", "output", "Integer"), ("bool_param", "parameter", "Boolean"),
            ("string_in", "input", "String"), ("enum_in", "input", "Integer")} <= connectors
    params = comps["ft"].find("ssd:ParameterBindings/ssd:ParameterBinding/ssd:ParameterValues/ssv:ParameterSet", NS)
    assert (params.get("version"), params.get("name")) == ("1.0", "ft")
    values = {p.get("name"): (p[0].tag.split("}")[1], p[0].get("value")) for p in params.find("ssv:Parameters", NS)}
    assert values == {"real_param": ("Real", "0.1"), "int_param": ("Integer", "3"), "bool_param": ("Boolean", "true"),
                      "string_param": ("String", "hi")}
    hint = comps["ft"].find("ssd:Annotations/ssc:Annotation/osp:StepSizeHint", NS)
    assert comps["ft"].find("ssd:Annotations/ssc:Annotation", NS).get("type") == "com.opensimulationplatform"
    assert float(hint.get("value")) == pytest.approx(0.2, abs=1e-15)  # 2 steps of 0.1 s
    assert comps["a"].find("ssd:Annotations", NS) is None  # a step multiple of 1: no hint
    (conn,) = system.find("ssd:Connections", NS)
    assert [conn.get(k) for k in ("startElement", "startConnector", "endElement", "endConnector")] == \
        ["a", "x", "ft", "real_in"]
    lt = conn.find("ssc:LinearTransformation", NS)
    assert (lt.get("factor"), lt.get("offset")) == ("2.0", "0.5")
    de = root.find("ssd:DefaultExperiment", NS)
    assert (float(de.get("startTime")), float(de.get("stopTime"))) == (0.0, 1.0)
    anns = de.findall("ssd:Annotations/ssc:Annotation", NS)
    fixed = anns[0].find("osp:Algorithm/osp:FixedStepAlgorithm", NS)
    assert anns[0].get("type") == "com.opensimulationplatform" and float(fixed.get("baseStepSize")) == 0.1
    ours = json.loads(anns[1][0].text)
    assert anns[1].get("type") == "org.tdc-cosim.scenario"
    assert ours == {"step": 0.1, "algorithm": resolved.algorithm, "order": resolved.order,
                    "record": ["a.x", "ft.real_out"], "metrics": {}, "seed": 7, "labels": None}
    assert not list(tmp_path.glob("*.partial"))


def test_a_connection_without_a_factor_or_offset_has_no_transformation(c_fmus, tmp_path):
    _, resolved = _scenario(c_fmus, tmp_path, connections=[{"from": "a.x", "to": "ft.real_in"}])
    with zipfile.ZipFile(ssp.export(resolved, tmp_path / "p.ssp")) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    assert root.find(".//ssc:LinearTransformation", NS) is None


@pytest.mark.parametrize("factor, offset", [(1.0, 0.25), (-1.0, 0.0)])
def test_a_factor_or_an_offset_alone_is_a_transformation(c_fmus, tmp_path, factor, offset):
    _, resolved = _scenario(c_fmus, tmp_path, connections=[
        {"from": "a.x", "to": "ft.real_in", "factor": factor, "offset": offset}])
    with zipfile.ZipFile(ssp.export(resolved, tmp_path / "p.ssp")) as z:
        lt = ET.fromstring(z.read("SystemStructure.ssd")).find(".//ssc:LinearTransformation", NS)
    assert (float(lt.get("factor")), float(lt.get("offset"))) == (factor, offset)


def test_two_fmu_files_of_one_name_are_two_resources(c_fmus, tmp_path):
    other = tmp_path / "copy" / "Dahlquist.fmu"
    other.parent.mkdir()
    other.write_bytes(c_fmus["Dahlquist"].read_bytes() + b"")  # another file, the same name
    third = tmp_path / "copy" / "c_Dahlquist.fmu"  # a name that clashes with nothing, kept
    third.write_bytes(other.read_bytes())
    _, resolved = _scenario(c_fmus, tmp_path, components={
        "a": {"fmu": str(c_fmus["Dahlquist"])}, "b": {"fmu": str(other)}, "c": {"fmu": str(c_fmus["Dahlquist"])},
        "d": {"fmu": str(third)}}, connections=[], record=["a.x"])
    with zipfile.ZipFile(ssp.export(resolved, tmp_path / "p.ssp")) as z:
        sources = {c.get("name"): c.get("source") for c in ET.fromstring(z.read("SystemStructure.ssd")).iter(
            f"{{{NS['ssd']}}}Component")}
        names = sorted(z.namelist())
    assert sources == {"a": "resources/Dahlquist.fmu", "b": "resources/b_Dahlquist.fmu",
                       "c": "resources/Dahlquist.fmu", "d": "resources/c_Dahlquist.fmu"}  # one file, one resource
    assert names == ["SystemStructure.ssd", "resources/Dahlquist.fmu", "resources/b_Dahlquist.fmu",
                     "resources/c_Dahlquist.fmu"]


def test_an_export_loads_as_the_same_scenario(c_fmus, tmp_path):
    data, resolved = _scenario(c_fmus, tmp_path)
    with ssp.load(ssp.export(resolved, tmp_path / "pair.ssp")) as loaded:
        back = loaded.data
        assert back["name"] == "pair" and back["description"] == "a pair of test FMUs"
        assert (back["step"], back["start_time"], back["stop_time"], back["seed"]) == (0.1, 0.0, 1.0, 7)
        assert back["components"]["ft"]["parameters"] == data["components"]["ft"]["parameters"]
        assert back["components"]["a"]["parameters"] == {"k": -0.5}
        assert back["components"]["ft"]["step_multiple"] == 2 and "step_multiple" not in back["components"]["a"]
        assert back["connections"] == [{"from": "a.x", "to": "ft.real_in", "factor": 2.0, "offset": 0.5}]
        assert back["record"] == ["a.x", "ft.real_out"]
        for name in ("a", "ft"):  # unpacked, the same bytes
            fmu = back["components"][name]["fmu"]
            assert open(fmu, "rb").read() == c_fmus["Dahlquist" if name == "a" else "Feedthrough"].read_bytes()
        workdir = loaded.workdir
    assert workdir and not Path(workdir).exists()  # unpacked, and removed with the scenario


SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="{ssd}" xmlns:ssc="{ssc}" xmlns:ssv="{ssv}" xmlns:osp="{osp}"
    name="{name}" version="1.0">
  <ssd:System name="sys">
    <ssd:Elements>{elements}</ssd:Elements>
    <ssd:Connections>{connections}</ssd:Connections>
  </ssd:System>
  {experiment}
</ssd:SystemStructureDescription>"""
EXPERIMENT = """<ssd:DefaultExperiment startTime="0.5" stopTime="2.5"><ssd:Annotations>
  <ssc:Annotation type="com.opensimulationplatform"><osp:Algorithm><osp:FixedStepAlgorithm baseStepSize="0.05"/>
  </osp:Algorithm></ssc:Annotation></ssd:Annotations></ssd:DefaultExperiment>"""


def _ssd(tmp_path, c_fmus, elements=None, connections="", experiment=EXPERIMENT, name="hand"):
    (tmp_path / "resources").mkdir(exist_ok=True)
    for n in ("Dahlquist", "Feedthrough"):
        (tmp_path / "resources" / f"{n}.fmu").write_bytes(c_fmus[n].read_bytes())
    if elements is None:
        elements = '<ssd:Component name="a" source="resources/Dahlquist.fmu"/>'
    path = tmp_path / "SystemStructure.ssd"
    path.write_text(SSD.format(**NS, name=name, elements=elements, connections=connections, experiment=experiment))
    return path


def test_a_hand_written_ssd_with_a_binding_file_and_a_prefix(c_fmus, tmp_path):
    """What another tool writes: the parameters in an .ssv file of their own, bound with a
    prefix; the OSP base step; a step size hint of 3 base steps; no annotation of ours."""
    (tmp_path / "ft.ssv").write_text(f"""<?xml version="1.0"?>
<ssv:ParameterSet xmlns:ssv="{NS['ssv']}" version="1.0" name="p"><ssv:Parameters>
  <ssv:Parameter name="param"><ssv:Real value="1.5"/></ssv:Parameter>
  <ssv:Parameter name="int_param"><ssv:Integer value="-4"/></ssv:Parameter>
</ssv:Parameters></ssv:ParameterSet>""")
    elements = """<ssd:Component name="a" source="resources/Dahlquist.fmu"/>
      <ssd:Component name="ft" source="resources/Feedthrough.fmu">
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="ft.ssv" prefix="real_"/>
          <ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="q"><ssv:Parameters>
            <ssv:Parameter name="bool_param"><ssv:Boolean value="1"/></ssv:Parameter>
            <ssv:Parameter name="string_param"><ssv:String value="a b"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>
        </ssd:ParameterBindings>
        <ssd:Annotations><ssc:Annotation type="com.opensimulationplatform"><osp:StepSizeHint value="0.15"/>
        </ssc:Annotation></ssd:Annotations>
      </ssd:Component>"""
    connections = ('<ssd:Connection startElement="a" startConnector="x" endElement="ft" endConnector="real_in">'
                   '<ssc:LinearTransformation factor="3"/></ssd:Connection>')
    with ssp.load(_ssd(tmp_path, c_fmus, elements, connections)) as s:
        d = s.data
    assert d["name"] == "hand" and "description" not in d
    assert (d["step"], d["start_time"], d["stop_time"]) == (0.05, 0.5, 2.5)
    assert d["components"]["ft"]["parameters"] == {"real_param": 1.5, "real_int_param": -4, "bool_param": True,
                                                   "string_param": "a b"}
    assert d["components"]["ft"]["step_multiple"] == 3 and d["components"]["a"]["parameters"] == {}
    assert d["connections"] == [{"from": "a.x", "to": "ft.real_in", "factor": 3.0, "offset": 0.0}]
    assert "record" not in d and "seed" not in d


@pytest.mark.parametrize("value, expected", [("true", True), ("1", True), (" TRUE ", True), ("false", False),
                                             ("0", False)])
def test_an_ssv_boolean_is_true_or_1(c_fmus, tmp_path, value, expected):
    elements = f"""<ssd:Component name="ft" source="resources/Feedthrough.fmu"><ssd:ParameterBindings>
      <ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="q"><ssv:Parameters>
      <ssv:Parameter name="bool_param"><ssv:Boolean value="{value}"/></ssv:Parameter>
      </ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>"""
    with ssp.load(_ssd(tmp_path, c_fmus, elements)) as s:
        assert s.data["components"]["ft"]["parameters"] == {"bool_param": expected}


def test_overrides_and_our_old_annotation_form(c_fmus, tmp_path):
    """--set applies after reading; an archive of before 2026-12 kept our JSON as the
    annotation's text."""
    old = EXPERIMENT.replace("</ssd:Annotations>", '<ssc:Annotation type="org.tdc-cosim.scenario">'
                             '{"step": 0.02, "seed": 3}</ssc:Annotation></ssd:Annotations>')
    with ssp.load(_ssd(tmp_path, c_fmus, experiment=old), ["stop_time=4"]) as s:
        assert (s.data["step"], s.data["seed"], s.data["stop_time"]) == (0.02, 3, 4)


def _refused(path, words, **kw):
    with pytest.raises(SSPError) as e:
        ssp.load(path, **kw)
    assert str(e.value) == words, str(e.value)


PARAM = ('<ssd:Component name="ft" source="resources/Feedthrough.fmu"><ssd:ParameterBindings><ssd:ParameterBinding>'
         '<ssd:ParameterValues><ssv:ParameterSet version="1.0" name="q"><ssv:Parameters>{}</ssv:Parameters>'
         '</ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings></ssd:Component>')


@pytest.mark.parametrize("elements, connections, experiment, words", [
    ('<ssd:SignalDictionary name="d" source="x"/>', "", EXPERIMENT,
     "component 'd': only ssd:Component elements with a source FMU are supported"),
    ('<ssd:Component name="a"/>', "", EXPERIMENT,
     "component 'a': only ssd:Component elements with a source FMU are supported"),
    (PARAM.format('<ssv:Parameter name="int_param"><ssv:Integer value="2.5"/></ssv:Parameter>'), "", EXPERIMENT,
     "component 'ft': parameter 'int_param' = '2.5': expected a number"),
    (PARAM.format('<ssv:Parameter name="real_param"><ssv:Real value="nan"/></ssv:Parameter>'), "", EXPERIMENT,
     "component 'ft': parameter 'real_param' = 'nan': expected a finite number"),
    (PARAM.format('<ssv:Parameter name="real_param"><ssv:Enumeration value="x"/></ssv:Parameter>'), "", EXPERIMENT,
     "component 'ft': parameter 'real_param' has no ssv:Real/Integer/Boolean/String value"),
    ('<ssd:Component name="ft" source="resources/Feedthrough.fmu"><ssd:ParameterBindings><ssd:ParameterBinding>'
     '<ssd:ParameterMapping/></ssd:ParameterBinding></ssd:ParameterBindings></ssd:Component>', "", EXPERIMENT,
     "component 'ft': ssd:ParameterMapping is not supported; bind the FMU's own names"),
    ('<ssd:Component name="a" source="resources/Dahlquist.fmu"><ssd:Annotations><ssc:Annotation '
     'type="com.opensimulationplatform"><osp:StepSizeHint value="fast"/></ssc:Annotation></ssd:Annotations>'
     '</ssd:Component>', "", EXPERIMENT, "component 'a': osp:StepSizeHint value = 'fast': expected a number"),
    (None, '<ssd:Connection startElement="a" startConnector="x" endElement="a" endConnector="k">'
     '<ssc:LinearTransformation offset="inf"/></ssd:Connection>', EXPERIMENT,
     "connection a.x -> a.k: ssc:LinearTransformation offset = 'inf': expected a finite number"),
    (None, '<ssd:Connection startElement="a" startConnector="x" endElement="a" endConnector="k">'
     '<ssc:LinearTransformation factor="twice"/></ssd:Connection>', EXPERIMENT,
     "connection a.x -> a.k: ssc:LinearTransformation factor = 'twice': expected a number"),
    (None, "", EXPERIMENT.replace('stopTime="2.5"', 'stopTime="later"'),
     "DefaultExperiment stopTime = 'later': expected a number"),
    (None, "", EXPERIMENT.replace('startTime="0.5"', 'startTime="soon"'),
     "DefaultExperiment startTime = 'soon': expected a number"),
    (None, "", EXPERIMENT.replace('baseStepSize="0.05"', ""),
     "osp:FixedStepAlgorithm baseStepSize = None: expected a number"),
    (None, "", EXPERIMENT.replace('stopTime="2.5"', ""),
     "no stop time (DefaultExperiment stopTime): give --set stop_time=T"),
    (None, "", "", "no step size (no osp:FixedStepAlgorithm annotation): give --set step=H"),
    (None, "", EXPERIMENT.replace("</ssd:Annotations>", '<ssc:Annotation type="org.tdc-cosim.scenario">{not json'
                                  '</ssc:Annotation></ssd:Annotations>'),
     "the org.tdc-cosim.scenario annotation is not JSON: Expecting property name enclosed in double quotes: "
     "line 1 column 2 (char 1)"),
])
def test_what_we_do_not_read_is_one_line_naming_the_file_and_element(c_fmus, tmp_path, elements, connections,
                                                                     experiment, words):
    path = _ssd(tmp_path, c_fmus, elements, connections, experiment)
    _refused(path, f"{path}: {words}")


def test_a_source_outside_the_archive_is_refused_unless_allowed(c_fmus, tmp_path):
    elements = f'<ssd:Component name="a" source="{c_fmus["Dahlquist"]}"/>'
    path = _ssd(tmp_path, c_fmus, elements)
    _refused(path, f"{path}: component 'a': source {str(c_fmus['Dahlquist'])!r} points outside the archive; an "
                   "SSP's files are its own (--ssp-outside-sources allows it)")
    with ssp.load(path, outside_sources=True) as s:
        assert s.data["components"]["a"]["fmu"] == str(c_fmus["Dahlquist"].resolve())
    sub = tmp_path / "sub"
    sub.mkdir()
    (sub / "x.ssd").write_text((tmp_path / "SystemStructure.ssd").read_text().replace(
        str(c_fmus["Dahlquist"]), "../resources/Dahlquist.fmu"))
    _refused(sub / "x.ssd", f"{sub / 'x.ssd'}: component 'a': source '../resources/Dahlquist.fmu' points outside "
                            "the archive; an SSP's files are its own (--ssp-outside-sources allows it)")


def test_a_binding_file_that_is_missing_or_not_xml_is_named(c_fmus, tmp_path):
    elements = ('<ssd:Component name="ft" source="resources/Feedthrough.fmu"><ssd:ParameterBindings>'
                '<ssd:ParameterBinding source="p.ssv"/></ssd:ParameterBindings></ssd:Component>')
    path = _ssd(tmp_path, c_fmus, elements)
    _refused(path, f"{path}: component 'ft': parameter binding source p.ssv: not found")
    (tmp_path / "p.ssv").write_text("<unclosed")
    with pytest.raises(SSPError) as e:
        ssp.load(path)
    assert str(e.value).startswith(f"{path}: component 'ft': parameter binding source p.ssv: not valid XML: ")
    (tmp_path / "p.ssv").unlink()
    (tmp_path / "p.ssv").mkdir()
    _refused(path, f"{path}: component 'ft': parameter binding source p.ssv: not a regular file")


def test_an_ssd_without_a_system_or_not_found(c_fmus, tmp_path):
    path = tmp_path / "SystemStructure.ssd"
    path.write_text(f'<ssd:SystemStructureDescription xmlns:ssd="{NS["ssd"]}" name="x" version="1.0"/>')
    _refused(path, f"{path}: SystemStructure.ssd has no ssd:System")
    _refused(tmp_path / "none.ssd", f"{tmp_path / 'none.ssd'}: SystemStructure.ssd: not found at the archive's root")


def _ssp_dirs():
    from orchestration.fmi import work_folder
    return sorted(p.name for p in work_folder().glob("*"))


def test_an_archive_that_is_not_one_or_whose_ssd_is_wrong_leaves_nothing_unpacked(c_fmus, tmp_path):
    """The unpacked archive goes in this process's work folder as ssp_*, and is removed when
    loading fails; a file that is not a zip is said to be no SSP archive."""
    before = _ssp_dirs()
    (tmp_path / "x.ssp").write_bytes(b"not a zip")
    with pytest.raises(Exception) as e:
        ssp.load(tmp_path / "x.ssp")
    assert str(e.value).startswith(f"{tmp_path / 'x.ssp'}: not a readable SSP archive (a zip file): ")
    with zipfile.ZipFile(tmp_path / "y.ssp", "w") as z:
        z.writestr("SystemStructure.ssd", "<not-closed")
    with pytest.raises(SSPError):
        ssp.load(tmp_path / "y.ssp")
    assert _ssp_dirs() == before
    _, resolved = _scenario(c_fmus, tmp_path)
    with ssp.load(ssp.export(resolved, tmp_path / "pair.ssp")) as s:
        assert Path(s.workdir).name.startswith("ssp_") and Path(s.workdir).parent.name.startswith("tdc-cosim-")
        assert (s.file, s.source is not None) == ((tmp_path / "pair.ssp").resolve(), True)


def test_an_ssd_that_fails_the_scenario_schema_is_named(c_fmus, tmp_path):
    path = _ssd(tmp_path, c_fmus)
    with pytest.raises(Exception) as e:
        ssp.load(path, ["algorithm=sideways"])
    assert str(e.value).startswith(f"{path}: ") and "algorithm" in str(e.value), str(e.value)


def test_the_rest_of_what_another_tool_may_write(c_fmus, tmp_path):
    """An annotation of another type holding a StepSizeHint (not ours to read), a hint
    shorter than the step (one step), an offset without a factor (factor 1), a start time
    left out (0), an empty ParameterSet, an Integer read as an int, a binding source
    outside the archive when allowed, our annotation empty or with every key."""
    outside = tmp_path.parent / f"{tmp_path.name}-outside.ssv"
    outside.write_text(f'<ssv:ParameterSet xmlns:ssv="{NS["ssv"]}" version="1.0" name="p"><ssv:Parameters>'
                       '<ssv:Parameter name="int_param"><ssv:Integer value="7"/></ssv:Parameter>'
                       '</ssv:Parameters></ssv:ParameterSet>')
    elements = f"""<ssd:Component name="a" source="resources/Dahlquist.fmu"><ssd:Annotations>
        <ssc:Annotation type="org.other"><osp:StepSizeHint value="0.5"/></ssc:Annotation></ssd:Annotations>
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="e"/>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings></ssd:Component>
      <ssd:Component name="ft" source="resources/Feedthrough.fmu"><ssd:Annotations>
        <ssc:Annotation type="com.opensimulationplatform"><osp:StepSizeHint value="0.01"/></ssc:Annotation>
        </ssd:Annotations><ssd:ParameterBindings><ssd:ParameterBinding source="{outside}"/></ssd:ParameterBindings>
      </ssd:Component>"""
    connections = ('<ssd:Connection startElement="a" startConnector="x" endElement="ft" endConnector="real_in">'
                   '<ssc:LinearTransformation offset="-0.25"/></ssd:Connection>')
    ours = {"algorithm": "jacobi", "order": ["ft", "a"], "metrics": {"actual": "a.x"}, "labels": {"figures": [1]}}
    experiment = EXPERIMENT.replace('startTime="0.5" ', "").replace(
        "</ssd:Annotations>", f'<ssc:Annotation type="org.tdc-cosim.scenario"><tdc:Scenario '
        f'xmlns:tdc="https://tdc-cosim.org/ssp/scenario">{json.dumps(ours)}</tdc:Scenario></ssc:Annotation>'
        "</ssd:Annotations>")
    path = _ssd(tmp_path, c_fmus, elements, connections, experiment)
    with ssp.load(path, outside_sources=True) as s:
        d = s.data
    assert "step_multiple" not in d["components"]["a"] and d["components"]["ft"]["step_multiple"] == 1
    assert d["components"]["a"]["parameters"] == {}
    assert d["components"]["ft"]["parameters"] == {"int_param": 7}
    assert type(d["components"]["ft"]["parameters"]["int_param"]) is int
    assert d["connections"][0]["factor"] == 1.0 and d["connections"][0]["offset"] == -0.25
    assert d["start_time"] == 0.0 and {k: d[k] for k in ours} == ours
    _refused(path, f"{path}: component 'ft': parameter binding source {str(outside)!r} points outside the archive; "
                   "an SSP's files are its own (--ssp-outside-sources allows it)")
    empty = EXPERIMENT.replace("</ssd:Annotations>", '<ssc:Annotation type="org.tdc-cosim.scenario"/>'
                               "</ssd:Annotations>")
    with ssp.load(_ssd(tmp_path, c_fmus, experiment=empty)) as s:
        assert s.data["step"] == 0.05  # the OSP base step: our annotation says nothing


def test_an_ssd_that_is_a_folder_is_named_at_the_archives_root(tmp_path):
    (tmp_path / "SystemStructure.ssd").mkdir()
    _refused(tmp_path / "SystemStructure.ssd",
             f"{tmp_path / 'SystemStructure.ssd'}: SystemStructure.ssd: not a regular file at the archive's root")


def test_an_export_is_utf8_xml_with_only_the_ports_and_exact_tags(c_fmus, tmp_path):
    """The SSD opens with an XML declaration naming UTF-8 (SSP 1.0 section 5.1) and keeps a
    description that is not ASCII; connectors for inputs, outputs and parameters only, under
    the standard's tag names; a Real given as an integer written as a Real; text kept as it
    is; the labels in our annotation; no description: an empty one."""
    data, resolved = _scenario(c_fmus, tmp_path, description="Fossen's vehicle, ø and é", labels={"figures": [3]})
    data["components"]["ft"]["parameters"].update(real_param=3, string_param="Mixed Case")
    (tmp_path / "pair.yaml").write_text(yaml.safe_dump(data))
    resolved = resolve(load(tmp_path / "pair.yaml"))
    with zipfile.ZipFile(ssp.export(resolved, tmp_path / "p.ssp")) as z:
        raw = z.read("SystemStructure.ssd")
        info = z.getinfo("SystemStructure.ssd")
    assert raw.startswith(b"<?xml version='1.0' encoding='UTF-8'?>") and info.compress_type == zipfile.ZIP_DEFLATED
    root = ET.fromstring(raw)
    system = root.find("ssd:System", NS)
    assert system.get("description") == "Fossen's vehicle, ø and é"
    comps = {c.get("name"): c for c in system.find("ssd:Elements", NS)}
    assert {c.tag for c in comps.values()} == {f"{{{NS['ssd']}}}Component"}
    kinds = {v.causality for v in resolved.components["a"].model_description.modelVariables}
    assert "local" in kinds  # Dahlquist has a local der(x): no connector for it
    connectors = comps["a"].find("ssd:Connectors", NS)
    assert {c.tag for c in connectors} == {f"{{{NS['ssd']}}}Connector"}
    assert sorted(c.get("name") for c in connectors) == ["fail_at", "fail_call", "k", "stop_at", "x"]
    (conn,) = system.find("ssd:Connections", NS)
    assert conn.tag == f"{{{NS['ssd']}}}Connection"
    params = {p.get("name"): p[0].get("value") for p in comps["ft"].iter(f"{{{NS['ssv']}}}Parameter")}
    assert params["real_param"] == "3.0" and params["string_param"] == "Mixed Case"
    ours = json.loads(root.find("ssd:DefaultExperiment/ssd:Annotations", NS)[1][0].text)
    assert ours["labels"] == {"figures": [3]}
    data.pop("description")
    (tmp_path / "pair.yaml").write_text(yaml.safe_dump(data))
    with zipfile.ZipFile(ssp.export(resolve(load(tmp_path / "pair.yaml")), tmp_path / "q.ssp")) as z:
        assert ET.fromstring(z.read("SystemStructure.ssd")).find("ssd:System", NS).get("description") == ""


def test_the_metrics_roles_go_by_their_vectors_names(fmus, tmp_path):
    """The paper's helix: metrics.actual is plant.eta (eta[1]..eta[6] when resolved), and the
    annotation gives the vector's name back, as the scenario file has it."""
    helix = Path(__file__).resolve().parent.parent / "scenarios" / "paper" / "helix_lambda0.01.yaml"
    resolved = resolve(load(helix, ["stop_time=0.1"]))
    with zipfile.ZipFile(ssp.export(resolved, tmp_path / "h.ssp")) as z:
        root = ET.fromstring(z.read("SystemStructure.ssd"))
    ours = json.loads(root.find("ssd:DefaultExperiment/ssd:Annotations", NS)[1][0].text)
    assert ours["metrics"] == {"actual": "plant.eta", "reference": "reference.eta_ref", "command": "controller.tau"}


@pytest.mark.parametrize("call", ["__init__", "write"])  # before the part exists, and while it is written
def test_an_export_that_fails_leaves_the_earlier_archive_and_no_part(c_fmus, tmp_path, monkeypatch, call):
    _, resolved = _scenario(c_fmus, tmp_path)
    out = tmp_path / "out"
    out.mkdir()
    (out / "pair.ssp").write_bytes(b"the earlier export")

    def full(*args, **kwargs):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(zipfile.ZipFile, call, full)
    with pytest.raises(OSError, match="No space left") as raised:
        ssp.export(resolved, out / "pair.ssp")
    assert raised.value.errno == 28  # the fault itself, not one of the cleaning up
    assert sorted(p.name for p in out.iterdir()) == ["pair.ssp"]
    assert (out / "pair.ssp").read_bytes() == b"the earlier export"
