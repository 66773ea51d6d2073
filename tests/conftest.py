import atexit
import os
import shutil
import sys
import tempfile
from pathlib import Path

import pytest

import study  # noqa: F401  (the tracking analysis, registered as orchestrate.py registers it)
from fmus import build
from orchestration.fmi import leave_now

# The quick tier, `python -m pytest -m quick` (README): every test but these, each of which
# took more than about 2.7 s on the 2-core machine (`--durations=0` of a full run and of the
# tier itself: a test that pays for a fixture it shares with a slow one is slow here). Each
# module keeps its core in the tier through its faster tests; `.ci/run` runs everything.
SLOW = (
    "test_api.py::test_a_campaign_and_a_validation_through_the_api",
    "test_blind_spots.py::test_a_controller_that_never_repeats_a_run_fails_the_determinism_check",
    "test_blind_spots.py::test_a_unit_factor_the_wrong_way_round_fails_the_vendor_controller",
    "test_campaign.py::test_a_bad_scenario_in_a_campaign_is_reported_and_the_others_run",
    "test_campaign.py::test_an_unreachable_scheduler_is_one_clear_line",
    "test_campaign_files.py::test_a_full_disk_while_recording_is_one_line_and_keeps_the_recorded_rows",
    "test_campaign_files.py::test_a_lost_scheduler_keeps_the_finished_rows_and_resume_completes",
    "test_campaign_files.py::test_a_short_campaign_is_the_same_on_one_worker",
    "test_campaign_files.py::test_each_run_equals_the_independent_loop_with_its_draws",
    "test_campaign_files.py::test_an_interrupted_campaign_resumed_has_every_row_once",
    "test_campaign_files.py::test_an_unreachable_scheduler_is_one_clear_line",
    "test_campaign_files.py::test_failing_runs_are_reported_while_the_others_complete",
    "test_campaign_files.py::test_resume_refuses_a_changed_campaign_and_a_second_start",
    "test_campaign_files.py::test_the_campaign_on_dask_without_a_shared_disk_gives_identical_rows",
    "test_campaign_files.py::test_the_draws_are_the_documented_ones",
    "test_case_process.py::test_a_smoke_case_that_times_out_leaves_every_case_not_run_unless_told_to_keep_going",
    "test_case_process.py::test_a_case_that_times_out_leaves_the_cases_not_started_not_run_in_the_sandbox",
    "test_case_process.py::test_a_controller_that_hangs_is_stopped_at_the_cases_budget",
    "test_case_process.py::test_every_case_runs_twice_after_the_smoke_case_and_the_report_says_where",
    "test_case_process.py::test_a_controller_told_the_vehicles_inertia",
    "test_case_process.py::test_a_smoke_case_the_harness_cannot_run_is_not_judged",
    "test_faults.py::test_sigint_at_random_points_of_a_campaign_keeps_what_finished",
    "test_faults.py::test_signals_at_random_points_of_a_run_never_split_its_folder",
    "test_fmi_fuzz.py::test_random_call_sequences_always_get_a_status[UnderwaterVehicle]",
    "test_fmi_world.py::test_a_controller_that_fails_in_initialization_is_reported_with_its_log",
    "test_fmi_world.py::test_the_test_fmus_are_clean_under_address_and_undefined_behaviour_sanitizers",
    "test_fuzz.py::test_mutated_ssp_archives",
    "test_hostile_input.py::test_a_second_run_into_a_folder_in_use_is_refused",
    "test_hostile_input.py::test_a_signal_stops_the_run_cleanly",
    "test_hostile_input.py::test_ctrl_c_on_a_campaign_keeps_what_finished_and_marks_the_rest",
    "test_interop.py::test_a_c_host_runs_plant_and_tdc_like_the_python_master",
    "test_interop.py::test_the_default_export_is_right_in_a_jacobi_master_and_says_what_it_set",
    "test_native.py::test_a_windows_host_under_wine_runs_the_paper_loop_on_the_win64_dlls",
    "test_native.py::test_the_native_fmus_describe_their_twins_and_pass_fmpy_validate",
    "test_native.py::test_the_sources_alone_compile_into_the_same_fmu",
    "test_native.py::test_validate_native_runs_the_reference_plants_native",
    "test_paper.py::test_an_initial_error_never_grows_much_beyond_where_it_started",
    "test_paper.py::test_every_paper_scenario_runs_to_32_s_with_finite_errors",
    "test_paper.py::test_report_is_deterministic",
    "test_paper.py::test_tdc_position_error_barely_depends_on_the_hydrodynamics",
    "test_paper.py::test_the_lambda_ratio_of_the_errors_is_the_independent_loops",
    # the robustness runs (a session fixture of 12 s) and the vehicle study's runs (16 s)
    "test_paper.py::test_tdc_beats_computed_torque_tenfold_on_mismatched_plants_at_lambda_0_01",
    "test_paper.py::test_computed_torque_with_the_true_model_beats_tdc",
    "test_paper.py::test_pd_without_the_estimate_does_far_worse",
    "test_plant_physics.py::test_full_model_matches_an_independent_matrix_model_under_solve_ivp",
    "test_reference_loop.py::test_the_paper_scenarios_agree_with_the_independent_loop",
    "test_reference_loop.py::test_the_robustness_runs_agree_with_the_independent_loop[tdc_hydro0.5_lambda0.01]",
    "test_reference_loop.py::test_the_robustness_runs_agree_with_the_independent_loop[tdc_hydro1.5_lambda0.01]",
    "test_reference_loop.py::test_with_table_1_noise_the_error_statistics_agree_with_the_independent_loop",
    "test_remote.py::test_a_server_that_breaks_the_protocol_ends_its_run_in_one_line[a ",
    "test_wine.py::test_validate_runs_a_windows_only_controller_under_wine_in_its_sandbox",
    "test_wine.py::test_windows_only_fmus_under_wine_give_the_linux_run_bit_for_bit[every FMI 2.0 type]",
    "test_campaign.py::test_the_same_campaign_on_a_dask_cluster_gives_the_same_results",
    # a compile under the sanitizers each (the full tier runs them)
    "test_fmu_state.py::test_a_c_host_continues_from_a_serialized_state_clean_under_asan_and_ubsan",
    "test_model_exchange.py::test_a_c_hosts_rk4_over_the_derivatives_is_the_fmus_own_rk4_bit_for_bit[asan",
    # 2-4 s each (the full tier runs them)
    "test_remote.py::test_a_server_that_breaks_the_protocol_ends_its_run_in_one_line[an unknown message]",
    "test_remote.py::test_a_server_that_breaks_the_protocol_ends_its_run_in_one_line[not JSON]",
    "test_wine.py::test_windows_only_fmus_under_wine_give_the_linux_run_bit_for_bit[integers",
    "test_binaries.py::test_the_native_tdc_compiled_from_its_sources_runs_the_paper_loop_bit_for_bit[3]",
    "test_faults.py::test_two_runs_into_one_folder_never_mix",
    "test_validation.py::test_a_misbehaving_controller_fails_with_the_reason_and_the_suite_completes[1",
    "test_blind_spots.py::test_the_pd_integral_removes_a_constant_disturbance_in_closed_loop",
    "test_native.py::test_the_fmi3_variants_have_the_same_ports_and_pass_fmpy_validate",
    "test_wine.py::test_a_campaign_runs_a_windows_only_controller_locally_and_on_dask",
    "test_remote.py::test_a_server_that_breaks_the_protocol_ends_its_run_in_one_line[values",
    "test_remote.py::test_remote_slaves_give_the_in_process_run_bit_for_bit[model",
    "test_sandbox.py::test_an_isolated_run_writes_only_its_run_folder",
    "test_validation.py::test_a_hostile_controller_is_contained_and_reported",
    "test_validation.py::test_a_misbehaving_controller_fails_with_the_reason_and_the_suite_completes[2",
    "test_validation.py::test_a_misbehaving_controller_fails_with_the_reason_and_the_suite_completes[4",
    "test_validation.py::test_a_relative_out_folder_works",
    "test_validation.py::test_our_tdc_passes_the_shipped_suite",
    "test_validation.py::test_pd_fails_the_cases_its_errors_break",
    "test_validation.py::test_step_response_is_the_critically_damped_one",
    "test_validation.py::test_vendor_controller_with_its_own_names_and_units_passes_with_a_map",
    "test_validation_hostile.py::test_a_callers_memory_limit_is_followed_and_said",
    "test_validation_hostile.py::test_a_controller_cannot_turn_the_harness_logs_into_links",
    "test_validation_hostile.py::test_a_controller_that_burns_the_cpu_is_stopped_at_its_cpu_budget",
    "test_validation_hostile.py::test_a_fifo_where_the_results_go_does_not_hang_the_harness",
    "test_validation_hostile.py::test_a_hanging_controller_is_reported_in_seconds_with_the_reason",
    "test_validation_hostile.py::test_a_host_unix_socket_is_out_of_reach",
    "test_validation_hostile.py::test_a_new_validation_into_an_old_folder_leaves_nothing_of_the_old_verdict",
    "test_validation_hostile.py::test_dev_shm_is_bounded",
    "test_validation_hostile.py::test_kill_minus_one_reaches_only_the_sandbox",
    "test_validation_hostile.py::test_one_ctrl_c_ends_the_validation_at_once_with_its_report",
    "test_validation_hostile.py::test_the_plain_law_passes_so_that_each_attack_below_is_what_fails",
    "test_validation_hostile.py::test_verdicts_do_not_depend_on_the_machines_load",
    "test_validation_hostile.py::test_with_keep_going_a_case_that_hangs_does_not_stop_the_others",
    "test_vehicle_study.py::test_every_error_in_the_page_is_the_runs",
    "test_vehicle_study.py::test_the_lambda_ratio_is_the_ratio_of_the_maxima",
    "test_vehicle_study.py::test_the_spheroid_runs_are_the_papers_own_scenario",
    "test_vehicle_study.py::test_each_controller_is_told_its_vehicles_inertia_or_built_on_its_model",
    "test_vehicle_study.py::test_with_its_exact_model_the_computed_torque_baseline_beats_the_tdc_on_every_vehicle",
    "test_vehicle_study.py::test_the_saturation_share_is_what_an_allocation_built_here_says",
    "test_vehicle_study.py::test_unsaturated_feeding_back_tau_limited_changes_nothing",
    "test_vehicle_study.py::test_a_clipped_thruster_costs_the_own_command_tdc_little_because_the_force_is_feasible",
    "test_vehicle_study.py::test_the_surge_speed_at_full_thrust_is_the_closed_form",
    "test_vehicle_study.py::test_the_page_is_the_same_bytes_from_the_same_runs",
    "test_vehicles.py::test_each_vehicle_builds_a_clean_plant_fmu_with_its_coefficients",
    "test_vehicles.py::test_our_tdc_passes_on_every_vehicle_with_and_without_thrusters",
    "test_vehicles.py::test_the_pd_baseline_fails_the_helix_on_every_vehicle",
)


def pytest_collection_modifyitems(config, items):
    for item in items:
        if not item.nodeid.rpartition("/")[2].startswith(SLOW):
            item.add_marker(pytest.mark.quick)


_EXIT: dict = {}


def pytest_sessionfinish(session, exitstatus):
    _EXIT["code"] = int(exitstatus)


def _leave() -> None:
    """The test process ends as orchestrate.py does (orchestration.fmi.exit_process): its
    status is the session's, and the C libraries' exit handlers do not run. pythonfmu's
    binaries, loaded by many tests, finalize at exit reading memory already freed (seen
    here: 'corrupted double-linked list', exit 134, after every test had passed; then a C
    mutant's test run counts as a crash, and CI fails). Not under mutmut, which runs pytest
    in its own process and ends that itself."""
    if "code" in _EXIT and "mutmut" not in sys.modules:
        leave_now(_EXIT["code"])


atexit.register(_leave)  # at import: atexit runs it last, after pytest's own handlers


def pytest_sessionstart(session):
    """No test runs where the sandbox's layers are missing: many tests measure them, and
    none may run hostile code with less (a sandbox refuses then, and those tests would fail
    one by one, late). TDC_TESTS_WITHOUT_SANDBOX=1 runs the suite anyway, for the tests
    that need no sandbox; the others fail with the sandbox's refusal."""
    from orchestration.sandbox import SandboxUnavailable, layer
    try:
        layer("bwrap"), layer("unshare")
    except SandboxUnavailable as e:
        if os.environ.get("TDC_TESTS_WITHOUT_SANDBOX") != "1":
            pytest.exit(f"{e}; scripts/setup.sh --dev installs it (or set TDC_TESTS_WITHOUT_SANDBOX=1 to run the "
                        f"tests that need no sandbox)", returncode=3)


@pytest.fixture(scope="session")
def fmus():
    """Every FMU, built (or found up to date) once per test session: name -> path."""
    return build.build()


@pytest.fixture
def unzipped(tmp_path_factory):
    """extract(fmu) -> folder, removed afterwards (fmpy's extract() leaves them)."""
    made = []

    def _extract(path):
        from fmpy import extract
        d = tempfile.mkdtemp(prefix="fmu_")
        made.append(d)
        return extract(str(path), unzipdir=d)

    yield _extract
    for d in made:
        shutil.rmtree(d, ignore_errors=True)


@pytest.fixture(scope="session")
def third_party(tmp_path_factory):
    """The FMUs of tests/third_party/, built with pythonfmu as their 'vendor' would."""
    import subprocess
    import sys
    out = tmp_path_factory.mktemp("third_party")
    built = {}
    for src in sorted((Path(__file__).parent / "third_party").glob("*.py")):
        tool = "pythonfmu3" if "pythonfmu3" in src.read_text() else "pythonfmu"  # FMI 3.0 or 2.0
        r = subprocess.run([sys.executable, "-m", tool, "build", "-f", str(src), "-d", str(out)],
                           capture_output=True, text=True, cwd=out)
        assert r.returncode == 0, r.stderr
        built[src.stem] = out / f"{src.stem}.fmu"
    return built


@pytest.fixture(scope="session")
def c_fmu_builder():
    """tests/fmus/build.py: builds the C test FMUs (build(name, folder, extra_flags), models())."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("c_fmu_build", Path(__file__).parent / "fmus" / "build.py")
    builder = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(builder)
    return builder


@pytest.fixture(scope="session")
def c_fmus(c_fmu_builder, tmp_path_factory):
    """The FMUs of tests/fmus/, written in C as another tool would export them, built with gcc."""
    return c_fmu_builder.build_all(tmp_path_factory.mktemp("c_fmus"))
