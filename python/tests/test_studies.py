"""Every study on the shipped presets: to_json() is byte for byte the CLI's --json for the same
inputs (the same library call and the same io formatter), the result fields are numpy arrays
where the JSON has numbers, and bad input raises ValueError with the library's message."""
import json

import numpy as np
import pytest

import ftmr
from conftest import preset, run_cli, same_output

HEX, QUAD, X500 = preset("hexacopter_paper"), preset("quadrotor_paper"), preset("x500_gz")


def test_hover_after_failure_pair_equals_the_cli():
    calls = []
    r = ftmr.hover_after_failure(ftmr.Airframe.load(HEX), failed=[2, 5], progress=lambda d, n: calls.append((d, n)))
    assert calls == [(0, 1), (1, 1)]  # before and after the one failure set
    assert same_output(r.to_json(), run_cli("hover-after-failure", "--airframe", HEX, "--failed", "2,5", "--json"))
    (case,) = r.cases
    np.testing.assert_array_equal(case.failed, [2, 5])  # 1-based, as given
    assert case.verdict in ("controllable", "still", "spinning", "none")
    assert r.verdicts == {(2, 5): case.verdict}


def test_hover_after_failure_every_single_failure_of_an_imported_vehicle_equals_the_cli():
    a = ftmr.Airframe.load(X500)
    r = ftmr.hover_after_failure(a)
    assert same_output(r.to_json(), run_cli("hover-after-failure", "--airframe", X500, "--json"))
    assert [tuple(c["failed"]) for c in r.to_dict()["cases"]] == [(1,), (2,), (3,), (4,)]
    sp = r.cases[0].spinning_hover
    assert isinstance(sp.thrusts_N, np.ndarray) and sp.thrusts_N.shape == (4,)
    assert sp.thrusts_N[0] == 0.0  # the failed rotor carries nothing (hover_after_failure_io.hpp)
    assert sp.body_rate_rad_s.shape == (3,)
    # body rate = Omega n with |n| = 1 (hover_after_failure.hpp SpinningHover::body_rate)
    assert np.linalg.norm(sp.body_rate_rad_s) == pytest.approx(abs(sp.yaw_rate_rad_s), rel=1e-12)


def test_hover_after_failure_options_reach_the_library():
    a = ftmr.Airframe.load(HEX)
    r = ftmr.hover_after_failure(a, failed=[1], max_rate=20.0, max_orbit_radius=0.5, yaw_damping_points=0)
    assert same_output(r.to_json(), run_cli("hover-after-failure", "--airframe", HEX, "--failed", "1", "--max-rate", "20",
                                  "--max-orbit-radius", "0.5", "--yaw-damping-points", "0", "--json"))


def test_hover_after_failure_bad_input():
    a = ftmr.Airframe.load(QUAD)
    with pytest.raises(ValueError, match=r"failed: .*1\.\.4"):
        ftmr.hover_after_failure(a, failed=[5])
    with pytest.raises(ValueError, match="failed: at least one rotor must stay healthy"):
        ftmr.hover_after_failure(a, failed=[1, 2, 3, 4])
    with pytest.raises(ValueError, match="max_rate: expected a finite number > 0 rad/s, got -1"):
        ftmr.hover_after_failure(a, max_rate=-1)
    with pytest.raises(ValueError, match="max_failures: expected 1..3 for 4 rotors, got 4"):
        ftmr.hover_after_failure(a, max_failures=4)
    with pytest.raises(ValueError, match="airframe: expected an ftmr.Airframe or a file path"):
        ftmr.hover_after_failure(42)


def test_design_tilt_equals_the_cli():
    r = ftmr.design_tilt(ftmr.Airframe.load(HEX), qmax=0.01, step_deg=1.0)
    assert same_output(r.to_json(), run_cli("design-tilt-angle", "--airframe", HEX, "--qmax", "0.01", "--step", "1", "--json"))
    lines = []
    ftmr.design_tilt(HEX, qmax=0.01, step_deg=1.0, failed=3, progress=lines.append)
    assert lines and all(isinstance(s, str) for s in lines)
    with pytest.raises(ValueError, match="step_deg: expected a step > 0 deg, got 0"):
        ftmr.design_tilt(HEX, step_deg=0)
    with pytest.raises(ValueError, match=r"failed: .*1\.\.6"):
        ftmr.design_tilt(HEX, failed=7)


def test_optimise_phi_pe_equals_the_cli():
    r = ftmr.optimise_phi_pe(ftmr.Airframe.load(QUAD), failed_rotor=4)
    assert same_output(r.to_json(), run_cli("optimise-phiPE", "--airframe", QUAD, "--failed-rotor", "4", "--json"))
    r2 = ftmr.optimise_phi_pe(QUAD, 4, phi_pe=40, solver="nlopt", margin="0.5N")
    assert same_output(r2.to_json(), run_cli("optimise-phiPE", "--airframe", QUAD, "--failed-rotor", "4", "--phi-pe", "40",
                                   "--solver", "nlopt", "--margin", "0.5N", "--json"))
    with pytest.raises(ValueError, match="phi_pe: expected degrees, 'paper' .* got 'steep'"):
        ftmr.optimise_phi_pe(QUAD, 4, phi_pe="steep")
    with pytest.raises(ValueError, match="solver"):
        ftmr.optimise_phi_pe(QUAD, 4, solver="gradient")


ENVELOPE = dict(phi0_range_deg=(-40, 40), theta0_range_deg=(-40, 40), step_deg=20, controller="PD", setup="paper")
ENVELOPE_CLI = ["--failed-rotor", "4", "--phi0-range", "-40", "40", "--theta0-range", "-40", "40", "--step", "20",
                "--controller", "PD", "--setup", "paper", "--json"]


def test_verify_envelope_equals_the_cli_and_grids_are_numpy():
    calls = []
    r = ftmr.verify_envelope(ftmr.Airframe.load(QUAD), 4, progress=lambda d, n: calls.append((d, n)), **ENVELOPE)
    assert r.to_json() == run_cli("verify-envelope", "--airframe", QUAD, *ENVELOPE_CLI)
    np.testing.assert_array_equal(r.phi0_deg, [-40, -20, 0, 20, 40])
    g = r.grid("simulated_recovered", "PD")
    assert g.shape == (5, 5)
    cells = [c for c in r.to_dict()["cells"] if c["controller"] == "PD"]
    assert len(cells) == 25
    for c in cells:  # each grid entry is its cell's field (EnvelopeResult.grid)
        i, j = [-40, -20, 0, 20, 40].index(c["phi0_deg"]), [-40, -20, 0, 20, 40].index(c["theta0_deg"])
        assert g[i, j] == float(c["simulated_recovered"])
    assert calls[-1] == (25, 25) and all(n == 25 for _, n in calls)  # progress(done, total) per case


def test_verify_envelope_threads_do_not_change_the_result():
    a = ftmr.Airframe.load(QUAD)
    assert ftmr.verify_envelope(a, 4, threads=2, **ENVELOPE).to_json() == \
        ftmr.verify_envelope(a, 4, threads=1, **ENVELOPE).to_json()


def test_verify_envelope_bad_input():
    with pytest.raises(ValueError, match="--step"):
        ftmr.verify_envelope(QUAD, 4, step_deg=0)
    with pytest.raises(ValueError, match="--failed-rotor"):
        ftmr.verify_envelope(QUAD, 9)
    with pytest.raises(ValueError, match="controller"):
        ftmr.verify_envelope(QUAD, 4, controller="LQR")


def test_an_exception_in_the_progress_callback_stops_the_study():
    class Stop(Exception):
        pass

    def stop(done, total):
        if done >= 2:
            raise Stop(f"stopped at {done}/{total}")

    for threads in (1, 2):
        with pytest.raises(Stop, match="stopped at"):
            ftmr.verify_envelope(QUAD, 4, threads=threads, progress=stop, **ENVELOPE)


SCENARIO = dict(controller="PD", grid_step=20, grid_range=40)
SCENARIO_CLI = ["--scenario", "I-2", "--controller", "PD", "--grid-step", "20", "--grid-range", "40", "--json"]


def test_run_scenario_equals_the_cli():
    lines = []
    r = ftmr.run_scenario("I-2", progress=lines.append, **SCENARIO)
    assert r.to_json() == run_cli("simulate-scenario", *SCENARIO_CLI)
    assert lines


def test_run_scenario_bad_input():
    with pytest.raises(ValueError, match="--scenario"):
        ftmr.run_scenario("no-such-scenario")
    with pytest.raises(ValueError, match="json: not an option"):
        ftmr.run_scenario("II", json=True)


def test_result_objects():
    r = ftmr.optimise_phi_pe(QUAD, 4)
    d = r.to_dict()
    assert d == json.loads(r.to_json())
    assert sorted(dir(r)) == sorted(d)
    with pytest.raises(AttributeError, match="no field 'nope'"):
        r.nope


def test_a_study_repeated_in_one_process_gives_the_same_bytes():
    # A session calls the library many times; nothing may depend on earlier calls or on heap
    # addresses. (The attainable-set planes followed CGAL's face order: repeated tilt designs
    # differed in the last bit of the attainable radius; analysis/attainable_set.cpp.)
    a = ftmr.Airframe.load(HEX)
    first = ftmr.design_tilt(a, qmax=0.01, step_deg=2.0).to_json()
    for _ in range(3):
        assert ftmr.design_tilt(a, qmax=0.01, step_deg=2.0).to_json() == first


def test_the_gil_is_released_during_a_study():
    import threading
    import time

    ticks, stop = [0], threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        t0 = time.monotonic()
        before = ticks[0]
        ftmr.verify_envelope(QUAD, 4, phi0_range_deg=(-40, 40), theta0_range_deg=(-40, 40), step_deg=5,
                             controller="PD", setup="paper")
        elapsed, during = time.monotonic() - t0, ticks[0] - before
    finally:
        stop.set()
        t.join()
    # The other thread ran while the sweep (289 cells) held no GIL: sleeping 1 ms per tick it
    # ticks up to ~1000 times a second; with the GIL held through the call it could not run at all
    # (the progress hook re-takes a GIL it would already hold, so no switch happens there).
    assert during >= max(5, 100 * elapsed), (elapsed, during)
