"""Vehicle files: ``vehicles/<name>.yaml``, a published vehicle's coefficients, each with
its unit and its source (docs/plant.md, "Vehicle files").

    load(path) -> VehicleFile: .parameters (the plant's, by name), .thrusters (or None),
    .rigid_body_diagonal (the TDC's M_bar), .name, .title

A file gives coefficients in its own body axes (``frame``): Fossen's (x forward, y
starboard, z down) or ROS/Gazebo's (``x-forward-y-left-z-up``), turned here into
Fossen's. Added mass and damping are the positive numbers of M_A, D_L and D_Q (SNAME's
derivatives negated); each may be a diagonal (6 numbers) or a full 6 x 6 matrix.
"""
import json
import math
from dataclasses import dataclass
from pathlib import Path

from orchestration.errors import BadInput
from orchestration.yamlio import load_checked

from .common.kinetics import MRB

ROOT = Path(__file__).resolve().parent.parent
VEHICLES = ROOT / "vehicles"
SCHEMA = json.loads(Path(__file__).with_name("vehicle_schema.json").read_text())  # a vehicle file's keys and types

SIZES = {"m": 1, "volume": 1, "I": 3, "I_prod": 3, "r_g": 3, "r_b": 3, "added_mass": 6, "D_lin": 6, "D_quad": 6}
UNITS = {  # coefficient -> unit (one for all elements) or per element
    "m": "kg", "volume": "m3", "I": "kg.m2", "I_prod": "kg.m2", "r_g": "m", "r_b": "m",
    "added_mass": ["kg"] * 3 + ["kg.m2"] * 3,
    "D_lin": ["N.s/m"] * 3 + ["N.m.s/rad"] * 3,
    "D_quad": ["N.s2/m2"] * 3 + ["N.m.s2/rad2"] * 3,
}
MATRIX_UNIT = "SI"  # a full 6 x 6 matrix: the blocks' SI units of docs/plant.md
ENVIRONMENT = {"rho": "kg/m3", "g": "m/s2"}
FRAMES = {"fossen": (1.0, 1.0, 1.0), "x-forward-y-left-z-up": (1.0, -1.0, -1.0)}


class VehicleFileError(BadInput):
    pass


@dataclass
class VehicleFile:
    name: str
    title: str
    path: Path
    parameters: dict     # the plant's parameters (fmus/common/vehicle_parameters.ALL), Fossen's axes
    thrusters: dict      # positions, directions (n x 3), f_max, f_min (n), time_constant; or None

    @property
    def rigid_body_diagonal(self):
        """diag(M_RB) about the body origin: what the suite tells a TDC as its M_bar."""
        p = self.parameters
        M = MRB(p["m"], p["r_g"], p["I"], p["I_prod"])
        return [M[i][i] for i in range(6)]


def names():
    return sorted(p.stem for p in VEHICLES.glob("*.yaml"))


def path_of(name):
    """vehicles/<name>.yaml, or a path given as such."""
    p = Path(name)
    if p.suffix in (".yaml", ".yml") and p.exists():
        return p
    p = VEHICLES / f"{name}.yaml"
    if not p.exists():
        raise VehicleFileError(f"no vehicle '{name}': vehicles/ has {names()}")
    return p


def raw(name):
    """The file's YAML as read, or None when it cannot be read (load() then says why)."""
    try:
        return read(path_of(name), name)
    except BadInput:
        return None


def read(path, where):
    """A vehicle file's data, read by the master's hardened YAML reader (a regular UTF-8
    file, bounded, a key given twice refused) and checked against vehicle_schema.json, its
    errors one line naming ``where``, the line and the key."""
    return load_checked(path, SCHEMA, "vehicle file", VehicleFileError, shown=where)


def load(name_or_path):
    path = path_of(name_or_path)
    where = str(path.relative_to(ROOT)) if path.resolve().is_relative_to(ROOT) else str(path)
    data = read(path, where)
    r = _Reader(where, data)
    flip = FRAMES[data["frame"]]
    env = {k: r.coefficient(f"environment.{k}", u, 1)[0] for k, u in ENVIRONMENT.items()}
    c = {k: r.coefficient(f"coefficients.{k}", u, SIZES[k], matrix=SIZES[k] == 6) for k, u in UNITS.items()}
    vec = lambda v: [s * x + 0.0 for s, x in zip(flip, v)]  # + 0.0: no -0.0
    s6 = list(flip) * 2  # the sign of each of nu's elements in the file's axes
    mat = lambda M: [[s6[i] * s6[j] * M[i][j] for j in range(6)] for i in range(6)]
    m, V = c["m"][0], c["volume"][0]
    params = {"m": m, "I": c["I"], "r_g": vec(c["r_g"]), "r_b": vec(c["r_b"]),
              # a product of inertia changes sign with each of its two axes flipped
              "I_prod": [flip[0] * flip[1] * c["I_prod"][0], flip[0] * flip[2] * c["I_prod"][1],
                         flip[1] * flip[2] * c["I_prod"][2]],
              "W": m * env["g"], "B": env["rho"] * env["g"] * V}
    for k in ("added_mass", "D_lin", "D_quad"):
        M = mat(c[k])
        params[k] = [M[i][i] for i in range(6)]
        params[{"added_mass": "added_mass_coupling", "D_lin": "D_lin_coupling", "D_quad": "D_quad_coupling"}[k]] = \
            [[0.0 if i == j else M[i][j] for j in range(6)] for i in range(6)]
    thrusters = _thrusters(r, vec) if "thrusters" in data else None
    return VehicleFile(path.stem, data["title"], path, params, thrusters)


def _thrusters(r, vec):
    units = r.data["thrusters"]["units"]
    pos, dirs = [], []
    for k, u in enumerate(units, 1):
        key = f"thrusters.units[{k}]"
        p = r.numbers(f"{key}.position", u["position"], 3)
        if "rpy_deg" in u:  # thrust along the x axis of Rz(yaw) Ry(pitch) Rx(roll), URDF's joint origin
            _, pitch, yaw = (math.radians(a) for a in r.numbers(f"{key}.rpy_deg", u["rpy_deg"], 3))
            d = [math.cos(yaw) * math.cos(pitch), math.sin(yaw) * math.cos(pitch), -math.sin(pitch)]
        else:
            d = r.numbers(f"{key}.direction", u["direction"], 3)
        norm = math.sqrt(sum(x * x for x in d))
        if norm == 0.0:
            raise VehicleFileError(f"{r.where}: {key}.direction: a zero vector")
        pos.append(vec(p))
        dirs.append(vec([x / norm for x in d]))
    f_max = r.coefficient("thrusters.max_forward", "N", 1)[0]
    f_rev = r.coefficient("thrusters.max_reverse", "N", 1)[0]
    tc = r.coefficient("thrusters.time_constant", "s", 1)[0]
    if f_max <= 0.0 or f_rev <= 0.0 or tc < 0.0:
        raise VehicleFileError(f"{r.where}: thrusters: max_forward and max_reverse must be positive, "
                               f"time_constant not negative")
    n = len(units)
    return {"positions": pos, "directions": dirs, "f_max": [f_max] * n, "f_min": [-f_rev] * n,
            "time_constant": tc}


class _Reader:
    """Reads the coefficients of a vehicle file whose structure the schema checked: their
    sizes, units and finiteness, each error naming the file and the key."""

    def __init__(self, where, data):
        self.where, self.data = where, data

    def _lookup(self, key):
        node = self.data
        for part in key.split("."):
            node = node[part]
        return node

    def numbers(self, key, v, n):
        if not isinstance(v, list) or len(v) != n or not all(isinstance(x, (int, float)) and
                                                              not isinstance(x, bool) for x in v):
            raise VehicleFileError(f"{self.where}: {key}: expected {n} numbers, got {v!r}")
        if not all(math.isfinite(x) for x in v):
            raise VehicleFileError(f"{self.where}: {key}: not finite: {v!r}")
        return [float(x) for x in v]

    def coefficient(self, key, unit, n, matrix=False):
        """{value, unit, source or estimated}: the value (a list; 6 x 6 nested when full)."""
        node = self._lookup(key)
        v = node["value"]
        if matrix and isinstance(v, list) and v and isinstance(v[0], list):
            if node["unit"] != MATRIX_UNIT:
                raise VehicleFileError(f"{self.where}: {key}.unit: a 6 x 6 matrix has unit {MATRIX_UNIT!r} "
                                       f"(its blocks' SI units, docs/plant.md), got {node['unit']!r}")
            if len(v) != 6:
                raise VehicleFileError(f"{self.where}: {key}: expected 6 rows of 6 numbers")
            return [self.numbers(f"{key}.value[{i}]", row, 6) for i, row in enumerate(v, 1)]
        v = v if isinstance(v, list) else [v]
        values = self.numbers(f"{key}.value", v, n)
        want = unit if isinstance(unit, list) else [unit] * n
        got = node["unit"] if isinstance(node["unit"], list) else [node["unit"]] * n
        if got != want:
            raise VehicleFileError(f"{self.where}: {key}.unit: expected {unit!r}, got {node['unit']!r}")
        if matrix:  # a diagonal
            return [[values[i] if i == j else 0.0 for j in range(6)] for i in range(6)]
        return values
