"""sweep: the CLI's table, the same on any number of threads, stopped by Ctrl-C."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

import wipinch

FAST = {"model": "ideal", "segment_length": "2mm"}
FAST_FLAGS = ["--model", "ideal", "--segment-length", "2mm"]


def test_the_table_matches_the_cli(cli):
    ours = wipinch.sweep(
        strip_lengths="10cm,20cm",
        fabrics=["handkerchief", wipinch.Fabric("polyester", mu2=0.6)],
        trials=3,
        seed=7,
        jobs=2,
        **FAST,
    )
    theirs = cli.json(
        "sweep", "--strip-length", "10cm,20cm", "--fabric", "handkerchief",
        "--trials", "3", "--seed", "7", "--jobs", "2", *FAST_FLAGS,
    )
    # The CLI applies one set of overrides to every fabric: compare the rows one by one.
    poly = cli.json(
        "sweep", "--strip-length", "10cm,20cm", "--fabric", "polyester", "--mu2", "0.6",
        "--trials", "3", "--seed", "7", *FAST_FLAGS,
    )
    assert ours.model == theirs["model"] == "ideal"
    assert ours[0] == theirs["rows"][0]
    assert ours[1]["cells"] == poly["rows"][0]["cells"]
    assert ours[1]["fabric"] == poly["rows"][0]["fabric"]


def test_names_as_the_cli_lists_them(cli):
    ours = wipinch.sweep(
        strip_lengths="12cm,16cm", fabrics="handkerchief, cotton-a", trials=2, jobs=2, **FAST
    )
    theirs = cli.json(
        "sweep", "--strip-length", "12cm,16cm", "--fabric", "handkerchief, cotton-a",
        "--trials", "2", "--jobs", "2", *FAST_FLAGS,
    )
    assert list(ours) == theirs["rows"]


def test_a_range_a_list_and_si_floats_agree():
    one = dict(trials=1, deterministic=True, **FAST)
    a = wipinch.sweep(strip_lengths="10cm..14cm/2cm", **one)
    assert a == wipinch.sweep(strip_lengths=["10cm", "120mm", "14cm"], **one)
    assert [c["strip_length_cm"] for c in a[0]["cells"]] == [10.0, 12.0, 14.0]
    # A float is metres, read as the CLI reads "0.14m" (0.14 · 100 cm, rounded once).
    assert wipinch.sweep(strip_lengths=[0.14], **one) == wipinch.sweep(strip_lengths="0.14m", **one)


def test_the_table_does_not_depend_on_the_threads():
    kwargs = dict(strip_lengths="12cm,18cm", trials=4, seed=3, **FAST)
    assert wipinch.sweep(jobs=1, **kwargs) == wipinch.sweep(jobs=3, **kwargs)


def test_to_pandas_has_a_row_per_cell():
    pd = pytest.importorskip("pandas")
    table = wipinch.sweep(strip_lengths="10cm,20cm", trials=2, **FAST)
    df = table.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df["strip_length_cm"]) == [10.0, 20.0]
    assert list(df["success_rate"]) == [c["success_rate"] for c in table[0]["cells"]]


def test_ctrl_c_stops_a_long_sweep(sigint_raises):
    # About 2000 trials of 0.1 s: minutes of work. SIGINT after 1 s must stop it within
    # the trials in flight.
    def interrupt():
        time.sleep(1.0)
        os.kill(os.getpid(), signal.SIGINT)

    thread = threading.Thread(target=interrupt)
    thread.start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        wipinch.sweep(strip_lengths="10cm..30cm/2cm", trials=200, jobs=2, **FAST)
    took = time.monotonic() - start
    thread.join()
    assert took < 20, took
    # The module still works after an interrupted sweep.
    assert len(wipinch.sweep(strip_lengths="20cm", trials=1, **FAST)) == 1
