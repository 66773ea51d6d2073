"""Random FMI 2.0 co-simulation call sequences against one FMU, through the raw C functions
(no fmpy wrapper in between): random order, random value references (unknown ones too),
values including NaN and infinities, steps of every sign and size, calls after an error.
Every call must return a status (0..4); the process must neither crash nor hang.

The sequences keep to what FMI 2.0 allows after a failure: after fmi2Error only the
get functions, fmi2GetStatus, fmi2Reset and fmi2FreeInstance; after fmi2Fatal nothing (the
sequence ends there, its instance abandoned, and the next one is a new instance).

    python tests/fmi_fuzz.py FMU SEED SEQUENCES CALLS   -> one line per sequence on stdout
"""
import ctypes
import math
import os
import random
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

TRACE = bool(os.environ.get("FMI_FUZZ_TRACE"))
VALUES = [0.0, -0.0, 1.0, -1.0, 1e-300, 1e300, -1e300, math.nan, math.inf, -math.inf, 5e-324]
ANY = ["setup", "enter", "exit", "setReal", "getReal", "setInteger", "getInteger", "setBoolean", "getBoolean",
       "doStep", "doStep", "doStep", "reset", "terminate", "getStatus"]
AFTER_ERROR = ["getReal", "getInteger", "getBoolean", "getStatus", "reset"]
STEPS = [0.01, 0.0, -0.01, 1e-9, 1e3, 1e300, math.nan, math.inf, -math.inf]


def one_sequence(fmu, md, rng, calls):
    dll, c = fmu.dll, fmu.component
    vrs = [v.valueReference for v in md.modelVariables]
    by_type = {t: [v.valueReference for v in md.modelVariables if v.type == t] for t in ("Real", "Integer", "Boolean")}
    t = 0.0
    statuses = []

    def vr_array(kind):
        """Mostly variables of the call's type; now and then any variable, or none at all."""
        r = rng.random()
        pool = [10 ** 6, 2 ** 32 - 1] if r < 0.03 else vrs if r < 0.08 else (by_type[kind] or vrs)
        n = rng.randint(1, 8)
        return n, (ctypes.c_uint * n)(*[rng.choice(pool) for _ in range(n)])

    error = False
    kinds = {op: op[3:] for op in ANY if op[3:] in by_type}
    for _ in range(calls):
        op = rng.choice(AFTER_ERROR if error else ANY)
        while op in kinds and not by_type[kinds[op]] and rng.random() < 0.9:  # a type it has not: now and then
            op = rng.choice(AFTER_ERROR if error else ANY)
        if op == "setup":
            s = dll.fmi2SetupExperiment(c, rng.randint(0, 1), rng.choice(VALUES), rng.choice([0.0, -1.0, math.nan]),
                                        rng.randint(0, 1), rng.choice([1.0, 1e9, -1.0, math.inf]))
        elif op == "enter":
            s = dll.fmi2EnterInitializationMode(c)
        elif op == "exit":
            s = dll.fmi2ExitInitializationMode(c)
        elif op in ("setReal", "getReal"):
            n, vr = vr_array("Real")
            buf = (ctypes.c_double * n)(*[rng.choice(VALUES) for _ in range(n)])
            s = getattr(dll, "fmi2" + op[0].upper() + op[1:])(c, vr, n, buf)
        elif op in ("setInteger", "getInteger"):
            n, vr = vr_array("Integer")
            buf = (ctypes.c_int * n)(*[rng.choice([0, 1, -1, 2 ** 31 - 1, -2 ** 31]) for _ in range(n)])
            s = getattr(dll, "fmi2" + op[0].upper() + op[1:])(c, vr, n, buf)
        elif op in ("setBoolean", "getBoolean"):
            n, vr = vr_array("Boolean")
            buf = (ctypes.c_int * n)(*[rng.choice([0, 1, 2, -1]) for _ in range(n)])
            s = getattr(dll, "fmi2" + op[0].upper() + op[1:])(c, vr, n, buf)
        elif op == "doStep":
            h = rng.choice(STEPS)
            s = dll.fmi2DoStep(c, t, h, 1)
            if s == 0 and math.isfinite(h):
                t += h
        elif op == "reset":
            s = dll.fmi2Reset(c)
            t = 0.0
        elif op == "terminate":
            s = dll.fmi2Terminate(c)
        else:
            status = ctypes.c_int(0)
            s = dll.fmi2GetStatus(c, 0, ctypes.byref(status))  # fmi2DoStepStatus
        if TRACE:
            print(op, s, file=sys.stderr, flush=True)
        assert isinstance(s, int) and 0 <= s <= 4, f"{op} returned {s!r}"
        statuses.append(s)
        if s == 4:
            return statuses, False
        if op == "reset":
            error = s == 3
        elif s == 3:
            error = True
    return statuses, True


def main(path, seed, sequences, calls):
    md = read_model_description(path)
    unzipped = extract(path)
    rng = random.Random(int(seed))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="fuzz")
    for k in range(int(sequences)):
        fmu.instantiate(loggingOn=False)
        statuses, may_free = one_sequence(fmu, md, rng, int(calls))
        if may_free:
            fmu.dll.fmi2FreeInstance(fmu.component)
        print(k, " ".join(map(str, statuses)), flush=True)


if __name__ == "__main__":
    main(*sys.argv[1:])
    os._exit(0)  # not through pythonfmu's exit handler, a known crash (orchestration.fmi.exit_process)
