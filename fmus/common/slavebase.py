"""The shell every FMU of this project shares: a thin layer over pythonfmu.

It gives vectors as FMI structured names (``eta[1]`` .. ``eta[6]``), units and
descriptions in the modelDescription, fast value access, and error reporting
through the FMI logger (pythonfmu turns an uncaught exception into "unknown
error"): a bad parameter is logged and fails ``exitInitializationMode``; a
failure during a step is logged and ``doStep`` returns fmi2Discard. FMU state
(FMI 2.0.4 section 2.1.8) is the whole slave: every attribute but pythonfmu's own and the
static tables, serialized with a header naming the format and the FMU's build.
The maths lives in the other modules of this package, free of FMI.
"""
import copy
import functools
import io
import pickle
import traceback

from pythonfmu import Fmi2Causality, Fmi2Initial, Fmi2Slave, Fmi2Variability, Integer, Real
from pythonfmu.enums import Fmi2Status

from . import model_description
from .linalg import check_finite as _check_finite

POSE_UNITS = ["m", "m", "m", "rad", "rad", "rad"]
POSE_RATE_UNITS = ["m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s"]
POSE_ACC_UNITS = ["m/s2", "m/s2", "m/s2", "rad/s2", "rad/s2", "rad/s2"]
WRENCH_UNITS = ["N", "N", "N", "N.m", "N.m", "N.m"]
INERTIA_UNITS = ["kg", "kg", "kg", "kg.m2", "kg.m2", "kg.m2"]
POSE_NAMES = ["x (north)", "y (east)", "z (down)", "phi (roll)", "theta (pitch)", "psi (yaw)"]
BODY_NAMES = ["surge", "sway", "heave", "roll", "pitch", "yaw"]

# pythonfmu's own attributes and the slave's static tables: all else is the FMU's state
_NOT_STATE = frozenset({"vars", "instance_name", "resources", "visible", "log_queue", "guid", "author", "license",
                        "version", "copyright", "modelName", "description", "default_experiment", "_units", "_where",
                        "_plans"})
STATE_MAGIC = b"tdc-cosim pythonfmu FMU state, format 1\n"
# what a state may hold besides built-in values: this package's classes (its name, in an
# FMU, carries the build's source digest) and these; anything else is refused on reading
_STATE_GLOBALS = {("collections", "deque"), ("random", "Random")}


class _StateUnpickler(pickle.Unpickler):
    def find_class(self, module, name):
        if module.split(".")[0] == __package__.split(".")[0] or (module, name) in _STATE_GLOBALS:
            return super().find_class(module, name)
        raise pickle.UnpicklingError(f"an FMU state holds no {module}.{name}")


_CAUSALITY = {"parameter": Fmi2Causality.parameter, "input": Fmi2Causality.input,
              "output": Fmi2Causality.output}


class SlaveError(ValueError):
    """A problem the FMU reports through its logger; the message names the variable."""


check_finite = functools.partial(_check_finite, error=SlaveError, what="input ")  # check_finite(name, values)


class Slave(Fmi2Slave):
    """Base of the project's FMUs. Subclasses declare variables in ``__init__`` with
    ``vector``/``scalar``, and implement ``setup()`` (parameters are set; build the
    model) and ``step(t, H)``."""

    discrete_outputs = True  # sampled components hold outputs between steps
    # output vector -> the variables (vector or scalar names) its initial value depends on,
    # declared in <InitialUnknowns>; None: every parameter
    initial_dependencies = None

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self._units = {}
        self._where = {}   # value reference -> (attribute, index or None)
        self._plans = {}   # tuple of value references -> [(attribute, start, stop)]
        self._initialized = self._stepped = self._in_init = False

    # -- declaring variables -------------------------------------------------
    def vector(self, attr, causality, units, descriptions, start):
        """``attr`` as a list attribute exposed as ``attr[1]`` .. ``attr[n]``."""
        setattr(self, attr, [float(v) for v in start])
        for i in range(len(start)):
            vr = self._register(f"{attr}[{i + 1}]", causality, units[i], descriptions[i],
                                lambda a=attr, i=i: getattr(self, a)[i],
                                lambda v, a=attr, i=i: getattr(self, a).__setitem__(i, v))
            self._where[vr] = (attr, i)

    def matrix(self, attr, causality, units, description, start):
        """``attr`` (``start`` nested, n x m) as a flat row-major list attribute exposed as
        ``attr[1,1]`` .. ``attr[n,m]``, FMI's structured names of a matrix; ``units``
        nested n x m."""
        cols = len(start[0])
        setattr(self, attr, [float(v) for row in start for v in row])
        for k in range(len(start) * cols):
            i, j = divmod(k, cols)
            vr = self._register(f"{attr}[{i + 1},{j + 1}]", causality, units[i][j],
                                f"{description}, row {i + 1} column {j + 1}",
                                lambda a=attr, k=k: getattr(self, a)[k],
                                lambda v, a=attr, k=k: getattr(self, a).__setitem__(k, v))
            self._where[vr] = (attr, k)

    def scalar(self, attr, causality, unit, description, start, integer=False):
        setattr(self, attr, int(start) if integer else float(start))
        vr = self._register(attr, causality, unit, description,
                            lambda a=attr: getattr(self, a),
                            lambda v, a=attr: setattr(self, a, v), integer=integer)
        if not integer:
            self._where[vr] = (attr, None)

    def _register(self, name, causality, unit, description, getter, setter, integer=False):
        kwargs = {"causality": _CAUSALITY[causality], "description": description,
                  "getter": getter, "setter": setter}
        if causality == "parameter":
            kwargs["variability"] = Fmi2Variability.fixed
        elif causality == "output":
            kwargs["initial"] = Fmi2Initial.calculated  # computed from parameters (and inputs)
            kwargs["variability"] = (Fmi2Variability.discrete if (self.discrete_outputs or integer)
                                     else Fmi2Variability.continuous)
        else:
            kwargs["variability"] = Fmi2Variability.discrete if integer else Fmi2Variability.continuous
        var = (Integer if integer else Real)(name, **kwargs)
        self.register_variable(var, nested=False)
        if unit:
            self._units[name] = unit
        return var.value_reference

    # -- FMI calls -----------------------------------------------------------
    def enter_initialization_mode(self):
        self._in_init = True

    def exit_initialization_mode(self):
        self._in_init = False
        try:
            self.setup()
            self._initialized = True
        except Exception as e:  # logged with the reason, then fails the call
            self.log(self._describe(e, "exitInitializationMode"), Fmi2Status.error)
            raise

    def do_step(self, current_time, step_size):
        try:
            self._stepped = True
            self.step(current_time, step_size)
            return True
        except Exception as e:
            self.log(self._describe(e, f"doStep at t = {current_time:.6g} s"), Fmi2Status.error)
            return False

    def _describe(self, e, where):
        if isinstance(e, ValueError):
            return f"{self.modelName} '{self.instance_name}', {where}: {e}"
        return (f"{self.modelName} '{self.instance_name}', {where}: internal error "
                f"{type(e).__name__}: {e}\n{traceback.format_exc()}")

    def setup(self):
        pass

    def inputs_set_before_first_step(self):
        """Between exitInitializationMode and the first doStep a master propagates initial
        values; components whose initial outputs depend on inputs refresh them here."""

    def step(self, t, H):
        raise NotImplementedError

    # A master asks for the same value references every step: each distinct request is
    # turned once into runs of consecutive vector elements, then served by slices.
    def _plan(self, vrs):
        key = tuple(vrs)
        plan = self._plans.get(key)
        if plan is None:
            plan = []
            for vr in key:
                if vr not in self._where:
                    raise TypeError(f"value reference {vr} is not a Real variable of {self.modelName}")
                attr, i = self._where[vr]
                last = plan[-1] if plan else None
                if i is not None and last and last[0] == attr and last[2] == i:
                    plan[-1] = (attr, last[1], i + 1)
                else:
                    plan.append((attr, i, None if i is None else i + 1))
            self._plans[key] = plan
        return plan

    def get_real(self, vrs):
        if self._in_init:
            # InitialUnknowns may be read in initialization mode (a master propagating start
            # values, as libcosim does): compute them from the values set so far. A bad value
            # is reported by exitInitializationMode, with its message.
            try:
                self.setup()
            except Exception:
                pass
        out = []
        for attr, start, stop in self._plan(vrs):
            if start is None:
                out.append(float(getattr(self, attr)))
            else:
                out.extend(getattr(self, attr)[start:stop])
        return out

    def set_real(self, vrs, values):
        j = 0
        for attr, start, stop in self._plan(vrs):
            if start is None:
                setattr(self, attr, float(values[j]))
                j += 1
            else:
                n = stop - start
                getattr(self, attr)[start:stop] = values[j:j + n]
                j += n
        if self._initialized and not self._stepped:
            try:
                self.inputs_set_before_first_step()
            except Exception as e:
                self.log(self._describe(e, "setReal before the first step"), Fmi2Status.error)

    # -- FMU state (pythonfmu calls these for fmi2GetFMUstate and the others) --
    def _identity(self):
        """The FMU this state belongs to: its class and the package it was built with."""
        return f"{type(self).__name__} of {__package__}"

    def _get_fmu_state(self):
        attributes = {k: v for k, v in vars(self).items() if k not in _NOT_STATE}
        return {"identity": self._identity(), "attributes": copy.deepcopy(attributes)}

    def _set_fmu_state(self, state):
        """A state of _get_fmu_state, or of _fmu_state_from_bytes (its attributes still
        pickled: read only once the state is known to be this FMU's)."""
        identity = state.get("identity") if isinstance(state, dict) else None
        if identity != self._identity():  # pythonfmu reports the exception as fmi2Fatal, in one line
            raise SlaveError(f"the FMU state is one of {identity or 'something else'}, not of {self._identity()}")
        if "attributes" in state:
            attributes = copy.deepcopy(state["attributes"])  # a copy: the state can be set again
        else:
            try:
                attributes = _StateUnpickler(io.BytesIO(state["pickled"])).load()
            except Exception as e:  # cut short or altered
                raise SlaveError(f"the serialized FMU state cannot be read: {e}") from None
        for k, v in attributes.items():
            setattr(self, k, v)

    @staticmethod
    def _fmu_state_to_bytes(state):
        return STATE_MAGIC + state["identity"].encode() + b"\n" + pickle.dumps(state["attributes"], protocol=4)

    @staticmethod
    def _fmu_state_from_bytes(data):
        identity, sep, pickled = data[len(STATE_MAGIC):].partition(b"\n")
        if not data.startswith(STATE_MAGIC) or not sep:
            raise SlaveError(f"the bytes are not a serialized state of this format ({STATE_MAGIC.decode().strip()})")
        return {"identity": identity.decode(errors="replace"), "pickled": pickled}

    # -- modelDescription ----------------------------------------------------
    def to_xml(self, model_options=dict()):
        """pythonfmu's modelDescription with units, no direct feedthrough and truthful
        InitialUnknowns (model_description.py)."""
        root = super().to_xml(model_options)  # sets each variable's start from its getter
        starts = {v.name: v.start for v in self.vars.values() if v.start is not None}
        return model_description.complete(root, self._units, self.initial_dependencies,
                                          sampled=self.discrete_outputs, starts=starts)
