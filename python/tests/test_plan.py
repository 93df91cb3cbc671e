"""plan: the CLI's plan, its trajectory as arrays."""

from __future__ import annotations

import json

import numpy as np
import pytest

import wipinch
from conftest import without


@pytest.mark.parametrize(
    "py_kwargs, flags",
    [
        ({"trials": 0}, ["--trials", "0"]),
        (
            {
                "fabric": wipinch.Fabric("cotton-a"),
                "at": "30cm,5cm,10deg",
                "available_length": "25cm",
                "trials": 2,
                "model": "ideal",
                "segment_length": "2mm",
                "jobs": 2,
            },
            [
                "--fabric", "cotton-a", "--at", "30cm,5cm,10deg", "--available-length", "25cm",
                "--trials", "2", "--model", "ideal", "--segment-length", "2mm", "--jobs", "2",
            ],
        ),
    ],
)
def test_the_plan_matches_the_cli(cli, py_kwargs, flags):
    ours = wipinch.plan(**py_kwargs)
    # A plan the simulator refuses (the ideal model's arch rolls away from the blade) exits 1
    # with its file on stdout all the same.
    done = cli.run("plan", *flags, "--json", check=False)
    assert done.returncode == (0 if ours.feasible else 1), done.stderr
    assert ours.to_dict() == json.loads(done.stdout)


def test_the_pose_as_si_floats_is_the_pose_as_text():
    a = wipinch.plan(at="30cm,-5cm,10deg", trials=0).to_dict()
    b = wipinch.plan(at=(0.30, -0.05, np.deg2rad(10.0)), trials=0).to_dict()
    pa, pb = a["request"]["pose"], b["request"]["pose"]
    assert pa["edge_m"] == pytest.approx(pb["edge_m"]) and pa["yaw_rad"] == pytest.approx(pb["yaw_rad"])


def test_the_trajectory_has_a_column_per_joint(cli, tmp_path):
    p = wipinch.plan(trials=0)
    assert p.feasible
    t = p.trajectory
    assert t.joint_names == p.joint_names
    n, j = t.positions.shape
    assert j == len(p.joint_names) and n > 10
    assert t.time_s.shape == (n,) and np.all(np.diff(t.time_s) > 0)
    assert t.velocities.shape == t.accelerations.shape == (n, j)
    assert len(p.stages) > 0
    assert all(s["end_s"] >= s["start_s"] for s in p.stages)


def test_a_plan_simulates_as_the_cli_simulates_its_file(cli, tmp_path):
    p = wipinch.plan(trials=0, model="ideal", segment_length="2mm")
    path = tmp_path / "plan.json"
    p.write(path)
    theirs = cli.json("simulate", "--plan", str(path))
    for ours in (wipinch.simulate(plan=p), wipinch.simulate(plan=path)):
        assert ours.outcome.to_dict() == without(theirs, ["wall_time_ms", "model", "energy_budget"])
    with pytest.raises(ValueError, match="^plan: the plan's trial is the plan's"):
        wipinch.simulate(plan=p, strip_length="20cm")
