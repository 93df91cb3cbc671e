"""simulate and RunFile: the CLI's outcome, its run file read back equal, arrays with the
documented shapes, dtypes and units."""

from __future__ import annotations

import numpy as np
import pytest

import wipinch
from conftest import without

# A cheap trial: the elastic strip at 2 mm segments (about 0.1 s).
FAST = {"model": "ideal", "segment_length": "2mm"}
FAST_FLAGS = ["--model", "ideal", "--segment-length", "2mm"]
# Keys the CLI's `--json` adds around the outcome.
CLI_ONLY = ["wall_time_ms", "model", "energy_budget"]


@pytest.fixture(scope="module")
def run():
    return wipinch.simulate(**FAST)


@pytest.mark.parametrize(
    "py_kwargs, flags",
    [
        (FAST, FAST_FLAGS),
        (
            {"model": "hysteretic", "segment_length": "2mm", "strip_length": "15cm"},
            ["--model", "hysteretic", "--segment-length", "2mm", "--strip-length", "15cm"],
        ),
        (
            {**FAST, "fabric": wipinch.Fabric("polyester", mu2=0.5), "finger_gap": "3.5cm"},
            [*FAST_FLAGS, "--fabric", "polyester", "--mu2", "0.5", "--finger-gap", "3.5cm"],
        ),
    ],
)
def test_outcome_matches_the_cli(cli, py_kwargs, flags):
    ours = wipinch.simulate(**py_kwargs)
    theirs = cli.json("simulate", *flags)
    assert ours.outcome.to_dict() == without(theirs, CLI_ONLY)
    assert ours.model == theirs["model"]


def test_a_cli_run_file_reads_back_equal_to_the_run_in_memory(cli, run, tmp_path):
    path = tmp_path / "r.json"
    cli.run("simulate", *FAST_FLAGS, "--out", str(path))
    read = wipinch.RunFile.read(path)
    assert read == run
    assert read.outcome == run.outcome
    for states in ("frames", "steps"):
        a, b = getattr(read, states), getattr(run, states)
        for name in ("t_s", "nodes_m", "contacts", "pad_center_m", "pad_normal_force_n"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
        assert a.phase == b.phase
    # And what Python writes, the CLI's reader takes (and reads back equal).
    ours = tmp_path / "ours.json"
    run.write(ours)
    assert wipinch.RunFile.read(ours) == run
    cli.run("classify", str(ours))


def test_frames_have_the_documented_shapes_and_dtypes(run):
    f = run.frames
    t, n = f.nodes_m.shape[:2]
    p = len(run.pad_names)
    assert run.pad_names == ["i", "j"]
    assert len(f) == t == len(f.phase) > 10
    assert f.t_s.shape == (t,) and f.t_s.dtype == np.float64
    assert f.nodes_m.shape == (t, n, 2) and f.nodes_m.dtype == np.float64
    assert f.contacts.shape == (t, n) and f.contacts.dtype == np.uint8
    assert f.contacts.max() < len(wipinch.CONTACT_STATES)
    assert f.pad_center_m.shape == (t, p, 2) and f.pad_center_m.dtype == np.float64
    assert f.pad_normal_force_n.shape == (t, p) == f.pad_tangential_force_n.shape
    assert f.pad_in_contact.shape == (t, p) and f.pad_in_contact.dtype == np.bool_
    assert f.floor_forces_n is None and f.step_s is None
    assert f.phase[0] == "press" and f.phase[-1] == "settle"
    assert set(f.phase) <= {"press", "wipe", "open", "release", "settle"}
    assert np.all(np.diff(f.t_s) > 0)
    s = run.steps
    assert s.floor_forces_n.shape == (len(s), n, 2) == s.pad_forces_n.shape
    assert s.step_s.shape == (len(s),)
    assert len(s) == run.outcome.steps


def test_arrays_are_in_si_units(run):
    sc = run.scenario
    f = run.frames
    # Metres: the strip's length (its segments' chords at the start) is the scenario's, in cm.
    first = f.nodes_m[0]
    length_m = np.linalg.norm(np.diff(first, axis=0), axis=1).sum()
    assert length_m == pytest.approx(sc["strip"]["length_cm"] / 100, rel=1e-3)
    # The wrinkle's peak after settling [mm] is the last state's highest node [m].
    assert 1e3 * run.steps.nodes_m[-1, :, 1].max() == pytest.approx(
        run.outcome.peak_height_after_mm, rel=0.05
    )
    # Newtons: at rest after the settle the floor carries the strip's whole weight.
    fab = sc["fabric"]
    weight_n = (
        fab["areal_weight_g_per_cm2"] * 10  # kg/m²
        * fab["width_cm"] / 100
        * sc["strip"]["length_cm"] / 100
        * 9.80665
    )
    assert run.steps.floor_forces_n[-1, :, 0].sum() == pytest.approx(weight_n, rel=0.01)
    # Seconds: the last state is the end of the simulated time.
    assert f.t_s[-1] == pytest.approx(run.outcome.sim_time_s)


def test_arrays_are_built_once(run):
    assert run.frames is run.frames
    assert run.frames.nodes_m is run.frames.nodes_m


def test_the_gil_is_released_during_a_simulation():
    import threading
    import time

    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(time.monotonic())
            time.sleep(0.005)

    t = threading.Thread(target=tick)
    t.start()
    try:
        start = time.monotonic()
        wipinch.simulate(model="ideal", segment_length="1mm")
        took = time.monotonic() - start
    finally:
        stop.set()
        t.join()
    during = [x for x in ticks if start < x < start + took]
    # A thread that needs the GIL kept ticking while the trial ran.
    assert len(during) > took / 0.05, (len(during), took)


def test_ctrl_c_stops_a_simulation(sigint_raises):
    import os
    import signal
    import threading
    import time

    def interrupt():
        time.sleep(0.2)
        os.kill(os.getpid(), signal.SIGINT)

    thread = threading.Thread(target=interrupt)
    thread.start()
    start = time.monotonic()
    # A fine, long strip: about 2 s of solver steps on one core (a run that ended first would
    # raise nothing).
    with pytest.raises(KeyboardInterrupt):
        wipinch.simulate(model="hysteretic", segment_length="0.1mm", strip_length="30cm")
    thread.join()
    assert time.monotonic() - start < 10


def test_a_trial_that_pinches_matches_the_cli(cli, tmp_path):
    scenario = tmp_path / "pinch.toml"
    scenario.write_text('model = "hysteretic"\n\n[strip]\nsegment_length_mm = 2.0\n\n[pinch]\n')
    ours = wipinch.simulate(scenario)
    theirs = cli.json("simulate", str(scenario))
    assert ours.outcome.to_dict() == without(theirs, CLI_ONLY)
    assert ours.outcome.pinch == theirs["pinch"]
    assert {"insert", "close", "lift"} <= set(ours.frames.phase)
