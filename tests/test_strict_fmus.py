"""The C test FMUs are strict (tests/fmus/fmi1_shell.c, fmi2_shell.c, fmi3_shell.c with
fmi3_me.c): each FMI function begins with its allowed-state check, as the Reference FMUs'
do, so that every test of the master over them also checks that it calls FMI in the
order the standard allows. Here, the check itself: a call the standard forbids in the
state the instance is in returns an error and logs why (FMI 2.0.4 sections 2.1.3, 3.2.3,
4.2.4; FMI 3.0 sections 2.2.3, 3.2, 4.2), and the instance is then in its error state
(FMI 2.0) or Terminated (FMI 3.0), where terminating is no longer allowed."""
import ctypes
import re
from pathlib import Path

import pytest
from fmpy import read_model_description
from test_fmi_world import _rewritten

from orchestration import fmi
from orchestration.fmi import arrays


def close(s):
    s.worst = 3  # after an error: only freeing
    s.close()


def initialized(path, values=None, **load):
    """A slave of the FMU at ``path``, through initialization from 0 s (``values`` set in
    Initialization Mode)."""
    s = fmi.load(path, "s", **load)
    s.instantiate()
    s.enter_initialization(0.0, 1.0)
    if values:
        s.set_values(values)
    s.exit_initialization()
    return s


@pytest.mark.parametrize("model, step_call", [("Dahlquist", "fmi2DoStep"), ("Feedthrough3", "fmi3DoStep"),
                                              ("Dahlquist1", "fmiDoStep")])
def test_a_step_before_initialization_is_refused(c_fmus, model, step_call):
    s = fmi.load(c_fmus[model], "s")
    try:
        s.instantiate()
        with pytest.raises(fmi.FMIError) as e:
            s.do_step(0.0, 0.1)
        assert f"{step_call} is not allowed in" in str(e.value) and "nstantiated" in str(e.value), str(e.value)
    finally:
        close(s)


@pytest.mark.parametrize("model, step_call", [("Dahlquist", "fmi2DoStep"), ("Feedthrough3", "fmi3DoStep"),
                                              ("Dahlquist1", "fmiDoStep")])
def test_a_step_from_another_time_than_the_fmus_is_refused(c_fmus, model, step_call):
    """The FMU is at 0.1 s after its first step; a step from 0.2 s skips one (the Reference
    FMUs refuse it alike), within 1e-9 (1 + |t|) it is the same time."""
    s = fmi.load(c_fmus[model], "s")
    try:
        s.instantiate()
        s.enter_initialization(0.0, 1.0)
        s.exit_initialization()
        s.do_step(0.0, 0.1)
        s.do_step(0.1 + 1e-10, 0.1)  # the time the master computes, not the FMU's sum: the same time
        with pytest.raises(fmi.FMIError) as e:
            s.do_step(0.3, 0.1)
        assert f"{step_call} returned error at t = 0.3 s" in str(e.value), str(e.value)
        at = (0.1 + 1e-10) + 0.1  # where the FMU is: the step before's start plus its size
        assert f"currentCommunicationPoint = {0.3:.17g}, but the FMU is at t = {at:.17g}" in str(e.value), str(e.value)
    finally:
        close(s)


@pytest.mark.parametrize("model, name, call, words", [
    ("Dahlquist", "k", "fmi2SetReal", "value reference 2 (R) may not be set in stepComplete"),
    ("Feedthrough", "real_param", "fmi2SetReal", "value reference 2 (R) may not be set in stepComplete"),
    ("Feedthrough", "enum_out", "fmi2SetInteger", "may not be set in stepComplete"),  # an Enumeration: fmi2SetInteger
    ("Feedthrough", "int_param", "fmi2SetInteger", "value reference 4 (I) may not be set in stepComplete"),
    ("Feedthrough", "string_param", "fmi2SetString", "value reference 2 (S) may not be set in stepComplete"),
    ("Feedthrough", "bool_param", "fmi2SetBoolean", "value reference 2 (B) may not be set in stepComplete"),
    ("Feedthrough3", "stop_at", "fmi3SetFloat64", "may not be set in Step Mode"),
    ("Dahlquist1", "k", "fmiSetReal", "value reference 2 (R) is not an input"),
])
def test_a_parameter_set_after_initialization_is_refused(c_fmus, model, name, call, words):
    """FMI 2.0.4 section 4.2.4, FMI 3.0 section 4.2: in Step Mode only inputs and tunable
    parameters may be set; FMI 1.0 likewise after fmiInitializeSlave. The failure names the
    call (an Enumeration's is the Integer one, FMI 2.0.4 section 2.1.7)."""
    s = fmi.load(c_fmus[model], "s")
    try:
        s.instantiate()
        s.enter_initialization(0.0, 1.0)
        s.exit_initialization()
        with pytest.raises(fmi.FMIError) as e:
            s.set_values({name: 2.0})
        assert f"{call} returned error at t = 0 s; the FMU logged: " in str(e.value) and words in str(e.value), \
            str(e.value)
    finally:
        close(s)


def test_inputs_may_be_set_in_step_mode(c_fmus):
    s = fmi.load(c_fmus["Feedthrough"], "s")
    try:
        s.instantiate()
        s.enter_initialization(0.0, 1.0)
        s.exit_initialization()
        s.set_values({"real_in": 2.0, "int_in": 3, "bool_in": True, "string_in": "x"})
        assert s.fmu.getReal([1]) == [2.0]
    finally:
        s.close()


@pytest.mark.parametrize("model, update, terminate", [
    ("BouncingBall", "newDiscreteStates", "fmi2Terminate is not allowed in the error state"),
    ("BouncingBall3", "updateDiscreteStates", "fmi3Terminate is not allowed in Terminated"),
])
def test_an_event_update_without_enter_event_mode_is_refused_and_leaves_the_error_state(c_fmus, model, update,
                                                                                      terminate):
    """A master that skips EnterEventMode: in Continuous-Time Mode the discrete states may
    not be updated. After that error terminating is refused too (FMI 2.0: only getting,
    reset and freeing; FMI 3.0: Terminated)."""
    s = fmi.load(c_fmus[model], "s", interface="model-exchange")
    try:
        s.instantiate()
        s.enter_initialization(0.0, 1.0)
        s.exit_initialization()  # the event iteration, then Continuous-Time Mode
        with pytest.raises(fmi.FMIError) as e:
            s._call(update, getattr(s.fmu, update))
        assert "is not allowed in Continuous-Time Mode" in str(e.value), str(e.value)
        with pytest.raises(fmi.FMIError) as e:
            s._call("terminate", s.fmu.terminate)
        assert terminate in str(e.value), str(e.value)
    finally:
        close(s)


@pytest.mark.parametrize("model, call, words", [
    ("BouncingBall", "fmi2DoStep", "fmi2DoStep is not a function of model exchange"),
    ("Dahlquist", "fmi2EnterEventMode", "fmi2EnterEventMode is not a function of co-simulation"),
])
def test_a_function_of_the_other_interface_is_refused(c_fmus, model, call, words):
    interface = "model-exchange" if model == "BouncingBall" else "co-simulation"
    s = fmi.load(c_fmus[model], "s", interface=interface)
    try:
        s.instantiate()
        s.enter_initialization(0.0, 1.0)
        s.exit_initialization()
        fn = getattr(s.fmu.dll, call)
        args = (ctypes.c_double(0.0), ctypes.c_double(0.1), ctypes.c_int(1)) if call == "fmi2DoStep" else ()
        assert fmi.raw(fn)(ctypes.c_void_p(s.fmu.component), *args) == 3
        assert words in s.log[-1][1], list(s.log)
    finally:
        close(s)


def test_an_fmi1_slave_is_instantiated_with_the_stand_alone_mime_type_and_its_guid(c_fmus):
    """FMI for Co-Simulation 1.0, section 3.3: "application/x-fmu-sharedlibrary" for a
    stand-alone slave; and the GUID of its model description. Otherwise no instance."""
    s = fmi.load(c_fmus["Dahlquist1"], "s")
    try:
        s.fmu.instantiate(mimeType="application/x-other", functions=s._callbacks)
        assert not s.fmu.component and "MIME type" in s.log[-1][1]
        s.fmu.guid = "{another}"
        with pytest.raises(fmi.FMIError, match="fmiInstantiateSlave returned error.*the GUID is not this FMU's"):
            s.instantiate()
        s.fmu.guid = s.md.guid
        s.instantiate()
        assert s.fmu.component
    finally:
        s.close()


SHUTDOWN = [("Dahlquist1", ""), ("BouncingBall1", ""), ("Dahlquist", ""), ("Dahlquist", "model-exchange"),
            ("Feedthrough3", ""), ("BouncingBall3", "")]


def _traced(tmp_path, monkeypatch, text, code):
    from test_fmi_world import run
    trace = tmp_path / "trace.txt"
    monkeypatch.setenv("TEST_FMU_TRACE", str(trace))  # tests/fmus/shells.h
    run(tmp_path, text, code=code)
    return trace.read_text().splitlines()


# the run's end as the master computes its ticks, t_k = t_0 + k h (docs/scenarios.md): 3 x 0.1 s
STOP = f"{0.0 + 3 * 0.1:.17g}"


@pytest.mark.parametrize("model, interface", SHUTDOWN)
def test_an_instance_that_ran_is_terminated_then_freed(c_fmus, tmp_path, monkeypatch, model, interface):
    """FMI 1.0 (fmiTerminateSlave / fmiTerminate), 2.0 and 3.0, co-simulation and model
    exchange: the instance is told the run's start and stop time (FMI 1.0 model exchange has
    no stop time, but the integrator's tolerance: the solver's default, 1e-6); after the
    last step the master terminates it, then frees it (a Simulink FMU writes its To File
    data at the termination)."""
    entry = f"    interface: {interface}\n" if interface else ""
    lines = _traced(tmp_path, monkeypatch, f"step: 0.1\nstop_time: 0.3\ncomponents:\n  c:\n    fmu: {c_fmus[model]}\n"
                                           f"{entry}", 0)
    start = f"c initialize from 0, tolerance {1e-6:.17g}" if model == "BouncingBall1" else f"c initialize from 0 to {STOP}"
    assert lines == ["c instantiate", start, "c terminate", "c free"]


@pytest.mark.parametrize("model, parameter", [("Dahlquist1", "fail_at: 0.15"), ("Dahlquist", "fail_at: 0.15"),
                                              ("FailInit", "")])
def test_an_instance_that_failed_is_freed_without_terminating(c_fmus, tmp_path, monkeypatch, model, parameter):
    """After an error only freeing (FMI 2.0.4 section 2.1.3: Terminate is not allowed in the
    error state; FMI 1.0 likewise after a failed step), in a step or in initialization."""
    lines = _traced(tmp_path, monkeypatch, f"step: 0.1\nstop_time: 0.3\ncomponents:\n  c:\n    fmu: {c_fmus[model]}\n"
                                           f"    parameters: {{{parameter}}}\n", 1)
    assert lines == ["c instantiate", f"c initialize from 0 to {STOP}", "c free"]


def test_a_kept_instance_is_terminated_and_reset_between_runs_and_freed_once(c_fmus, tmp_path, monkeypatch):
    trace = tmp_path / "trace.txt"
    monkeypatch.setenv("TEST_FMU_TRACE", str(trace))
    keep = fmi.Reuse()
    try:
        for _ in range(2):
            s = keep.load(c_fmus["Dahlquist1"], "d")
            s.instantiate()
            s.enter_initialization(0.0, 1.0)
            s.exit_initialization()
            s.do_step(0.0, 0.1)
            s.close()
    finally:
        keep.close()
    assert trace.read_text().splitlines() == ["d instantiate", "d initialize from 0 to 1", "d terminate", "d reset",
                                              "d initialize from 0 to 1", "d terminate", "d free"]


@pytest.mark.parametrize("model, interface, call, what", [
    ("Dahlquist", "co-simulation", "fmi2Instantiate", "GUID"),
    ("BouncingBall", "model-exchange", "fmi2Instantiate", "GUID"),
    ("Feedthrough3", "co-simulation", "fmi3InstantiateCoSimulation", "instantiation token"),
    ("InputEvent3", "model-exchange", "fmi3InstantiateModelExchange", "instantiation token")])
def test_a_description_of_another_guid_is_refused_at_instantiation_and_named(c_fmus, tmp_path, model, interface, call,
                                                                            what):
    """FMI 2.0.4 section 2.1.5 (fmi2Instantiate: the GUID "is used to check that the
    modelDescription.xml file is compatible with the C code of the FMU"), FMI 3.0 section
    2.3.1 (the instantiation token alike): the strict shells return NULL and log why; the
    failure names the call and carries the FMU's words, before any time was set."""
    guid = read_model_description(str(c_fmus[model])).guid
    fmu = _rewritten(c_fmus[model], tmp_path / f"{model}.fmu",
                     lambda xml: re.sub(rb'(guid|instantiationToken)="\{([^"]*)\}"', rb'\1="{\2-edited}"', xml))
    edited = guid[:-1] + "-edited}"
    s = fmi.load(fmu, "s", interface=interface)
    with pytest.raises(fmi.FMIError) as e:
        s.instantiate()
    assert str(e.value) == (f"component 's' ({fmu}): {call} returned error; the FMU logged: {call}: {what} {edited} "
                            f"is not this binary's {guid}")
    s.close()


@pytest.mark.parametrize("model", ["Dahlquist", "Feedthrough3"])
def test_the_fmus_log_reaches_on_log_with_its_status_and_category(c_fmus, model):
    """fmi2CallbackLogger (FMI 2.0.4 section 2.1.5) and fmi3LogMessageCallback (FMI 3.0
    section 2.3.1) give the status and the category of each message: on_log receives them
    as the FMU gave them, and the errors are counted."""
    seen = []
    s = initialized(c_fmus[model], on_log=lambda slave, *rest: seen.append(rest))
    try:
        with pytest.raises(fmi.FMIError):
            s.do_step(0.5, 0.1)
        assert seen == [(3, "logStatusError", "currentCommunicationPoint = 0.5, but the FMU is at t = 0")]
        assert s.errors_logged == 1
    finally:
        close(s)


def test_fmi3_strings_are_set_and_read_back_and_a_structural_parameter_only_in_configuration_mode(c_fmus):
    """FMI 3.0 section 2.2.7.2: fmi3SetString takes C strings (UTF-8); section 2.3.2: a
    structural parameter is set in Configuration Mode only, which the master enters for it
    (configure) and leaves before initialization: set_values does not set it again."""
    s = fmi.load(c_fmus["Feedthrough3"], "s")
    try:
        s.instantiate()
        s.enter_initialization(0.0, 1.0)
        s.set_values({"string_in": "Hélène ∂"})
        s.exit_initialization()
        assert s.fmu.getString([11001]) == ["Hélène ∂"]
    finally:
        s.close()
    md = read_model_description(str(c_fmus["StateSpace3"]))
    s = fmi.load(c_fmus["StateSpace3"], "s", shapes=arrays.shapes(md, {"n": 2}))
    try:
        s.instantiate()
        values = {"n": 2, "x0[1]": 1.5, "x0[2]": -0.5, "A[1,1]": 0.0, "A[2,2]": 0.0}
        s.configure(values)
        s.enter_initialization(0.0, 1.0)
        s.set_values(values)
        s.exit_initialization()
        assert s.fmu.getUInt64([9000]) == [2] and s.fmu.getFloat64([144], 2) == [1.5, -0.5]  # x0
    finally:
        s.close()
    s = fmi.load(c_fmus["StateSpace3"], "s")
    try:
        s.instantiate()
        s.enter_initialization(0.25, 1.0)
        with pytest.raises(fmi.FMIError) as e:
            s._set({"n": 2})  # what set_values leaves to configure
        assert str(e.value).endswith("fmi3SetUInt64 returned error at t = 0.25 s; the FMU logged: value reference 9000 "
                                     "is a structural parameter, set in Configuration Mode only, not in Initialization "
                                     "Mode"), str(e.value)
    finally:
        close(s)


@pytest.mark.parametrize("model, name, call", [("Dahlquist", "k", "fmi2SetReal"),
                                               ("Feedthrough3", "stop_at", "fmi3SetFloat64")])
def test_a_refused_write_of_a_port_names_its_call_and_the_time(c_fmus, model, name, call):
    """A port written in Step Mode (the master's inputs at a communication point) that the
    FMU refuses: the failure says which call, and the time the instance is at (the end of
    the step before, 0.25 s, not its start)."""
    s = initialized(c_fmus[model])
    try:
        s.do_step(0.0, 0.25)
        ports = s.ports([name])
        port, i = ports.where[name]
        port.values[i] = 2.0
        with pytest.raises(fmi.FMIError) as e:
            ports.write()
        assert f"): {call} returned error at t = 0.25 s; the FMU logged: " in str(e.value), str(e.value)
    finally:
        close(s)


def test_the_work_folders_of_processes_that_are_gone_are_removed(tmp_path, monkeypatch):
    """orchestration.fmi.work_folder: this process's folder for unpacked FMUs is made,
    named by its PID namespace (the inode of /proc/self/ns/pid) and pid, and those of
    processes of this namespace no longer alive (killed before they cleaned up) are
    removed; a living process's, and ours, are kept, and so are another namespace's and
    the old names' (a pid alone), which this process cannot judge. In a temporary folder of
    the test's."""
    import os
    import tempfile
    monkeypatch.setattr(tempfile, "gettempdir", lambda: str(tmp_path))
    ns = os.stat("/proc/self/ns/pid").st_ino
    never = int(open("/proc/sys/kernel/pid_max").read()) + 1  # a pid no process can have
    gone, alive = tmp_path / f"tdc-cosim-{ns}-{never}", tmp_path / f"tdc-cosim-{ns}-{os.getppid()}"
    elsewhere, old = tmp_path / f"tdc-cosim-{ns + 1}-{never}", tmp_path / f"tdc-cosim-{never}"
    for d in (gone, alive, elsewhere, old):
        (d / "x").mkdir(parents=True)
    mine = fmi.work_folder()
    assert mine == tmp_path / f"tdc-cosim-{ns}-{os.getpid()}" and mine.is_dir()
    assert not gone.exists() and alive.is_dir() and elsewhere.is_dir() and old.is_dir()
    assert fmi.work_folder() == mine


def test_a_process_in_another_pid_namespace_leaves_this_ones_work_folder_alone(tmp_path):
    """The mutation run's PID namespace (docs/testing.md) shares /tmp with the host: there
    this process's pid is nobody's, so a process there that judged owners by pid alone
    removed this one's unpacked FMUs under it (seen: "Cannot find shared library" in a test
    beside the run). Its own folder it makes and removes; ours stays."""
    import os
    import subprocess
    import sys
    mine = fmi.work_folder()
    (mine / "kept").mkdir(exist_ok=True)
    code = "from orchestration import fmi; print(fmi.work_folder())"
    out = subprocess.run(["unshare", "--pid", "--fork", "--mount-proc", sys.executable, "-c", code],
                         capture_output=True, text=True, cwd=Path(__file__).resolve().parent.parent,
                         env={**os.environ, "TMPDIR": str(mine.parent)}, timeout=60)
    assert out.returncode == 0, out.stderr
    theirs = Path(out.stdout.strip())
    assert theirs.parent == mine.parent and theirs != mine and not theirs.exists()  # removed at its exit
    assert (mine / "kept").is_dir()


def test_an_instances_folder_carries_no_text_of_the_user_as_is(c_fmus):
    """The folder an FMU is unpacked into is named from the instance's name with everything but
    ASCII letters, digits, '_' and '-' made '_', at most 40 characters: no '/', '..' or
    spaces of a scenario's component name reach a path."""
    from pathlib import Path
    s = fmi.load(c_fmus["Dahlquist"], "a b/../ü-" + "x" * 50)
    try:
        name = Path(s._dir).name
        assert name.startswith("fmu_a_b_____-" + "x" * 31 + "_") and Path(s._dir).parent == fmi.work_folder()
    finally:
        s.close()


def test_initialization_entered_twice_is_refused_and_named(c_fmus):
    """FMI 3.0 section 2.3.2: fmi3EnterInitializationMode from Instantiated only."""
    s = fmi.load(c_fmus["Feedthrough3"], "s")
    try:
        s.instantiate()
        s.enter_initialization(0.0, 1.0)
        with pytest.raises(fmi.FMIError) as e:
            s.enter_initialization(0.0, 1.0)
        assert str(e.value).endswith("fmi3EnterInitializationMode returned error at t = 0 s; the FMU logged: "
                                     "fmi3EnterInitializationMode is not allowed in Initialization Mode"), str(e.value)
    finally:
        close(s)


def test_a_fatal_status_of_a_wrapped_call_is_said_fatal(tmp_path):
    """A native FMU ends an instance whose setup fails with fmi2Fatal (as pythonfmu does): the
    failure of fmi2ExitInitializationMode says fatal, and after it the slave calls nothing
    (FMI 2.0.4 section 2.1.3: after fmi2Fatal no function may be called)."""
    from fmus.native import build as native
    path = native.build(["TDCController"])["TDCController"]
    s = fmi.load(path, "s")
    s.instantiate()
    s.enter_initialization(0.0, 1.0)
    s.set_values({"delay_samples": 0})
    with pytest.raises(fmi.FMIError) as e:
        s.exit_initialization()
    assert e.value.status == 4 and " fmi2ExitInitializationMode returned fatal at t = 0 s; " in str(e.value), str(e.value)
    assert s.worst == 4
    s.close()


def test_a_state_saved_and_restored_brings_the_instance_back(c_fmus):
    """save_state and restore_state (FMI 2.0.4 section 2.1.8: get, serialize, free;
    deserialize, set, free): two steps after a restore give what the two steps after the
    save gave; a blob that is not a state of the FMU is refused with the call named."""
    s = initialized(c_fmus["Counter"])
    try:
        s.do_step(0.0, 1.0)  # the counter counts whole seconds
        saved = s.save_state()
        ports = s.ports(["counter"])

        def two_steps(t):
            out = []
            for k in range(2):
                s.do_step(t + k, 1.0)
                ports.read()
                out.append(ports.where["counter"][0].values[ports.where["counter"][1]])
            return out
        first = two_steps(1.0)
        assert first == [2, 3]
        s.restore_state(saved)  # back at 1 s
        assert two_steps(1.0) == first
        with pytest.raises(fmi.FMIError) as e:
            s.restore_state(b"not a state")
        assert "DeSerializeFMUstate returned error" in str(e.value), str(e.value)
    finally:
        close(s)


@pytest.mark.parametrize("model, interface", [("Dahlquist", "co-simulation"), ("BouncingBall", "model-exchange")])
def test_an_fmi2_instance_is_made_in_batch_mode_with_its_logging_on(c_fmus, tmp_path, monkeypatch, model, interface):
    """FMI 2.0.4 section 2.1.5, fmi2Instantiate: visible = fmi2False runs the FMU "in batch
    mode", without user interaction (a campaign has nobody to click); loggingOn = fmi2True
    lets it log what it has to say. The shell's trace says otherwise when it is asked otherwise."""
    trace = tmp_path / "trace.txt"
    monkeypatch.setenv("TEST_FMU_TRACE", str(trace))
    s = fmi.load(c_fmus[model], "s", interface=interface)
    try:
        s.instantiate()
    finally:
        s.close()
    assert trace.read_text().splitlines() == ["s instantiate", "s free"]


def test_the_log_of_a_slave_kept_by_reuse_reaches_its_on_log(c_fmus):
    """Reuse.load hands on_log to the slave it loads, and to the one it gives back."""
    keep = fmi.Reuse()
    try:
        for run in range(2):
            seen = []
            s = keep.load(c_fmus["Dahlquist"], "d", lambda slave, *rest: seen.append(rest))
            assert s.kept_instance == (run == 1)  # the second is the first's instance, to be reset
            s.instantiate()
            s.set_values({"stop_at": 0.1})
            s.enter_initialization(0.0, 1.0)
            s.exit_initialization()
            assert s.do_step(0.0, 0.1) == fmi.STOP
            assert seen == [(0, "logStatusError", "the model asks to terminate at t = 0.1 s")], run
            s.close()
    finally:
        keep.close()


@pytest.mark.parametrize("model, call, words, act", [
    ("Dahlquist", "fmi2SetupExperiment", "fmi2SetupExperiment is not allowed in Initialization Mode",
     lambda s: s.enter_initialization(0.0, 1.0)),
    ("StateSpace3", "fmi3EnterConfigurationMode", "fmi3EnterConfigurationMode is not allowed in Initialization Mode",
     lambda s: s.configure({"n": 2})),
    ("Feedthrough3", "fmi3ExitInitializationMode", "fmi3ExitInitializationMode is not allowed in Step Mode",
     lambda s: (s.exit_initialization(), s.exit_initialization())),
])
def test_a_call_the_mode_does_not_allow_is_named(c_fmus, model, call, words, act):
    """FMI 2.0.4 section 4.2.4 (fmi2SetupExperiment before fmi2EnterInitializationMode only),
    FMI 3.0 section 2.3.2 (fmi3EnterConfigurationMode from Instantiated), section 4.2
    (fmi3ExitInitializationMode from Initialization Mode): the failure names the call the
    FMU refused."""
    s = fmi.load(c_fmus[model], "s")
    try:
        s.instantiate()
        s.enter_initialization(0.0, 1.0)
        with pytest.raises(fmi.FMIError) as e:
            act(s)
        assert str(e.value).endswith(f"{call} returned error at t = 0 s; the FMU logged: {words}"), str(e.value)
    finally:
        close(s)


def _injected(c_fmus, number, **parameters):
    """An initialized Dahlquist whose call ``number`` fails on demand (tests/fmus/hooks.h)."""
    return initialized(c_fmus["Dahlquist"], {"fail_call": float(number), **parameters})


@pytest.mark.parametrize("number, status, word", [(10, 3, "error"), (-10, 2, "discard")])
def test_a_failed_free_of_a_saved_or_restored_state_is_named_with_its_status(c_fmus, number, status, word):
    """FMI 2.0.4 section 2.1.8: fmi2FreeFMUstate after fmi2GetFMUstate (save) and after
    fmi2SetFMUstate (restore); a failed one is the save's or the restore's failure, named,
    with the status the FMU returned (fmpy raises for both; a discard stays a discard,
    FMI 2.0.4 section 2.1.3)."""
    clean = initialized(c_fmus["Dahlquist"])
    try:
        blob = clean.save_state()
    finally:
        clean.close()
    s = _injected(c_fmus, number)
    try:
        for act in (s.save_state, lambda: s.restore_state(blob)):
            with pytest.raises(fmi.FMIError) as e:
                act()
            assert e.value.status == status, str(e.value)
            assert str(e.value).endswith(f"FreeFMUstate returned {word} at t = 0 s; the FMU logged: "
                                         f"injected {'failure' if status == 3 else 'discard'} in fmi2FreeFMUstate"), \
                str(e.value)
            s.log.clear()
    finally:
        close(s)


def test_a_failed_reset_of_a_kept_instance_is_named(c_fmus):
    """fmi2Reset (FMI 2.0.4 section 2.1.6) gives a slave kept by Reuse its next instance;
    when it fails, the failure names it."""
    keep = fmi.Reuse()
    try:
        s = keep.load(c_fmus["Dahlquist"], "d")
        s.instantiate()
        s.set_values({"fail_call": 9.0})
        s.enter_initialization(0.0, 1.0)
        s.exit_initialization()
        s.do_step(0.0, 0.1)
        s.close()  # kept: terminated, not freed
        s = keep.load(c_fmus["Dahlquist"], "d")
        with pytest.raises(fmi.FMIError) as e:
            s.instantiate()
        assert str(e.value).endswith("Reset returned error; the FMU logged: injected failure in fmi2Reset"), \
            str(e.value)
        # the instance the reset failed on is still there: freed, not kept
        s.worst = 3
        s.keeper = None
        s.state = "instantiated"
        s.close()
    finally:
        keep.close()


def test_a_failed_read_of_a_port_is_the_runs_failure_named(c_fmus):
    """A port's fmi2GetReal that fails (after initialization, FMI 2.0.4 section 2.1.7): the
    read raises, naming the call and the time; nothing is read as if it had worked."""
    s = _injected(c_fmus, 11)
    try:
        with pytest.raises(fmi.FMIError) as e:
            s.ports(["x"]).read()
        assert e.value.status == 3 and str(e.value).endswith(
            "fmi2GetReal returned error at t = 0 s; the FMU logged: injected failure in fmi2GetReal"), str(e.value)
    finally:
        close(s)


@pytest.mark.parametrize("number, stop_time", [(0, 0.2), (12, None)])
def test_a_requested_stop_whose_time_the_fmu_cannot_tell_has_none(c_fmus, number, stop_time):
    """FMI 2.0.4 section 4.2.3: after a step that returned fmi2Discard with fmi2Terminated
    true, fmi2GetRealStatus(fmi2LastSuccessfulTime) says when the FMU stopped; the step to
    0.2 s reaches stop_at = 0.15 s and that is the time. When the status call fails, its
    value is nothing to go by: the stop's time is unknown (None), not 0."""
    s = _injected(c_fmus, number, stop_at=0.15)
    try:
        assert s.do_step(0.0, 0.1) is None
        assert s.do_step(0.1, 0.1) == fmi.STOP
        assert s.stop_time == stop_time
    finally:
        s.close()


def test_model_descriptions_are_kept_for_at_most_256_versions_of_files(c_fmus, tmp_path):
    """fmi.model_description reads a file once per version (path, size, modification time)
    and keeps at most 256 (a campaign's worker lives long): the 257th version read empties
    what was kept first."""
    import os
    import shutil
    fmi._DESCRIPTIONS.clear()
    path = tmp_path / "d.fmu"
    shutil.copy(c_fmus["Dahlquist"], path)
    for k in range(257):
        os.utime(path, ns=(k, k))
        md = fmi.model_description(path)
        assert md is fmi.model_description(path) and len(fmi._DESCRIPTIONS) <= 256
    assert len(fmi._DESCRIPTIONS) == 1
    fmi._DESCRIPTIONS.clear()


@pytest.mark.parametrize("args, exit_status", [((), 0), ((0,), 0), ((3,), 3), (("a message",), 1), ((None,), 0)])
def test_leave_now_exits_with_the_code_as_sys_exit_would(monkeypatch, args, exit_status):
    """fmi.leave_now ends the process as sys.exit(code) would, but without atexit (the
    Python documentation of sys.exit: no argument or None is zero, an integer is the exit
    status, any other object 1)."""
    import os

    class Left(Exception):
        pass

    def _exit(status):
        raise Left(status)
    monkeypatch.setattr(os, "_exit", _exit)
    with pytest.raises(Left) as e:
        fmi.leave_now(*args)
    assert e.value.args == (exit_status,)


def test_an_fmu_that_cannot_be_unpacked_says_why_even_when_its_folder_is_gone(c_fmus, monkeypatch):
    """The unpacking's own error reaches the user, whatever becomes of the folder it was
    unpacking into (here: removed under it, as another process's clean-up once did)."""
    import shutil

    from orchestration import archive
    from orchestration.errors import BadInput

    def unpack(path, into, *rest):
        shutil.rmtree(into)
        raise BadInput(f"{path}: not a zip file")
    monkeypatch.setattr(archive, "unpack", unpack)
    with pytest.raises(BadInput, match="not a zip file"):
        fmi.load(c_fmus["Dahlquist"], "s")


def test_an_fmi3_float32_value_is_set_as_a_float(c_fmus):
    """FMI 3.0 section 2.2.7.2, fmi3SetFloat32: a Float32 start value keeps its fraction
    (0.5 is exact in binary32), not an integer's."""
    s = initialized(c_fmus["Feedthrough3"], {"float32_in": 0.5})
    try:
        assert s.fmu.getFloat32([1001]) == [0.5]  # float32_out = float32_in
    finally:
        s.close()


def test_a_step_that_ends_early_though_not_allowed_is_a_failure_named_with_its_time(c_fmus):
    """FMI 3.0 section 4.2.1 (fmi3DoStep): "earlyReturn = fmi3True is only allowed if
    earlyReturnAllowed = fmi3True in fmi3InstantiateCoSimulation". The master makes its
    instances without, so a step that ends early anyway (Feedthrough3's return_early_at, a
    buggy FMU's) is the step's error, at its start time, with the time it ended at in the log."""
    s = initialized(c_fmus["Feedthrough3"], {"return_early_at": 0.15})
    try:
        assert s.do_step(0.0, 0.1) is None
        with pytest.raises(fmi.FMIError) as e:
            s.do_step(0.1, 0.1)
        assert e.value.status == 3 and str(e.value).endswith(
            "fmi3DoStep returned error at t = 0.1 s; the FMU logged: fmi3DoStep returned early at t = 0.15 s, "
            "which the master did not allow"), str(e.value)
    finally:
        close(s)


def test_an_fmi2_model_exchange_slave_hands_the_fmus_log_to_on_log(c_fmus):
    """The model-exchange slave's log reaches on_log as the co-simulation one's does: here the
    error of an fmi2GetDerivatives made to fail (tests/fmus/hooks.h, call 6)."""
    seen = []
    s = fmi.load(c_fmus["BouncingBall"], "s", lambda slave, *rest: seen.append(rest), "model-exchange")
    try:
        s.instantiate()
        s.set_values({"fail_call": 6.0})
        s.enter_initialization(0.0, 1.0)
        s.exit_initialization()
        with pytest.raises(fmi.FMIError):
            s.do_step(0.0, 0.1)
        assert (3, "logStatusError", "injected failure in fmi2GetDerivatives") in seen, seen
    finally:
        close(s)


def test_the_masters_notes_are_logged_as_the_fmus_and_the_log_keeps_the_last_200(c_fmus):
    """BaseSlave.note: a line of the master's about an instance, logged with status error
    under the category 'master' (on_log sees it, as a remote client does); a slave's log is
    its last 200 messages, the older ones dropped."""
    seen = []
    s = fmi.load(c_fmus["Dahlquist"], "s", lambda slave, *rest: seen.append(rest))
    try:
        for k in range(250):
            s.note(f"note {k}")
        assert seen[0] == (3, "master", "note 0") and len(seen) == 250
        assert len(s.log) == 200 and s.log[0] == (3, "note 50") and s.log[-1] == (3, "note 249")
    finally:
        s.close()


def test_an_fmus_sources_are_not_unpacked_where_its_binary_runs():
    """fmi._needed_here: of an FMU with both (our native TDC), the slave unpacks its model
    description and this platform's binary, not its sources/ (what a Simulink FMU ships
    there can be large, and nothing reads it when the binary runs)."""
    from pathlib import Path

    from fmus.native import build as native
    s = fmi.load(native.build(["TDCController"])["TDCController"], "s")
    try:
        unpacked = {p.name for p in Path(s.unzipdir).iterdir()}
        assert "modelDescription.xml" in unpacked and "binaries" in unpacked and "sources" not in unpacked, unpacked
    finally:
        s.close()
