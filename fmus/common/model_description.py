"""What pythonfmu's modelDescription lacks and this project's FMUs declare: units
(<UnitDefinitions> and each Real's unit), outputs without direct feedthrough, and
<InitialUnknowns> with the parameters and inputs each output's initial value is computed
from."""
from xml.etree.ElementTree import Element, SubElement

# unit name -> SI base-unit exponents, for <UnitDefinitions>
UNITS = {
    "m": {"m": 1}, "rad": {"rad": 1}, "s": {"s": 1}, "kg": {"kg": 1},
    "m/s": {"m": 1, "s": -1}, "rad/s": {"rad": 1, "s": -1},
    "m/s2": {"m": 1, "s": -2}, "rad/s2": {"rad": 1, "s": -2},
    "N": {"kg": 1, "m": 1, "s": -2}, "N/s": {"kg": 1, "m": 1, "s": -3}, "N.m": {"kg": 1, "m": 2, "s": -2},
    "kg.m2": {"kg": 1, "m": 2}, "kg.m": {"kg": 1, "m": 1},
    "N.s": {"kg": 1, "m": 1, "s": -1}, "N.s/rad": {"kg": 1, "m": 1, "s": -1, "rad": -1},
    "N.s2/m": {"kg": 1}, "N.s2/rad2": {"kg": 1, "m": 1, "rad": -2},
    "N.s/m": {"kg": 1, "s": -1}, "N.m.s/rad": {"kg": 1, "m": 2, "s": -1, "rad": -1},
    "N.s2/m2": {"kg": 1, "m": -1}, "N.m.s2/rad2": {"kg": 1, "m": 2, "rad": -2},
    "1": {}, "1/s": {"s": -1}, "1/s2": {"s": -2}, "1/s3": {"s": -3},
}


SAMPLED_TOOL = "org.tdc-cosim"  # <VendorAnnotations><Tool name=...><Sampled/></Tool>: the master reads it


def complete(root, units, initial_dependencies, sampled=False, starts=None):
    """``root`` (pythonfmu's <fmiModelDescription>) completed; ``units`` maps variable names
    to unit names of UNITS; ``initial_dependencies`` maps output vectors to the variables
    their initial value depends on (None: every parameter). ``sampled``: the outputs after
    doStep(t, H) are the component's sample of t (docs/interfaces.md), said in a vendor
    annotation, as FMI has no attribute for it. ``starts``: variable name -> its exact start
    value, written as Python's repr (pythonfmu writes 16 significant digits, which do not
    always read back as the value the FMU starts from)."""
    used = sorted(set(units.values()))
    if used:
        defs = Element("UnitDefinitions")
        for u in used:
            SubElement(SubElement(defs, "Unit", {"name": u}), "BaseUnit", {k: str(v) for k, v in UNITS[u].items()})
        root.insert(list(root).index(root.find("CoSimulation")) + 1, defs)
    for sv in root.find("ModelVariables"):
        unit = units.get(sv.get("name"))
        if unit and sv.find("Real") is not None:
            sv.find("Real").set("unit", unit)
        real = sv.find("Real")
        if real is not None and real.get("start") is not None and sv.get("name") in (starts or {}):
            real.set("start", repr(float(starts[sv.get("name")])))
    structure = root.find("ModelStructure")
    outputs = structure.find("Outputs")
    if outputs is not None:
        for unknown in outputs:  # no output changes when an input is set between steps
            unknown.set("dependencies", "")
        initial_unknowns(root, structure, initial_dependencies)
    if sampled:
        vendor = root.find("VendorAnnotations")
        if vendor is None:
            vendor = Element("VendorAnnotations")
            root.insert(list(root).index(root.find("ModelVariables")), vendor)
        SubElement(SubElement(vendor, "Tool", {"name": SAMPLED_TOOL}), "Sampled")
    return root


def initial_unknowns(root, structure, initial_dependencies):
    """<InitialUnknowns>: every output, with the parameters and inputs its initial value
    is computed from (ModelVariables indices, 1-based, ascending)."""
    index = {sv.get("name"): i for i, sv in enumerate(root.find("ModelVariables"), 1)}
    base = lambda name: name.split("[")[0]
    params = [n for n, sv in zip(index, root.find("ModelVariables")) if sv.get("causality") == "parameter"]
    node = SubElement(structure, "InitialUnknowns")
    for unknown in structure.find("Outputs"):
        name = next(n for n, i in index.items() if i == int(unknown.get("index")))
        if initial_dependencies is None:
            deps = params
        else:
            wanted = set(initial_dependencies.get(base(name), []))
            deps = [n for n in index if base(n) in wanted]
        SubElement(node, "Unknown", {"index": unknown.get("index"),
                                     "dependencies": " ".join(str(index[d]) for d in sorted(deps, key=index.get))})
