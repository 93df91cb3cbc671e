"""Bad input raises ValueError with the CLI's message (the part after the flag's name)."""

from __future__ import annotations

import pytest

import wipinch
from conftest import tail


@pytest.mark.parametrize(
    "call, flags",
    [
        (lambda: wipinch.Fabric(mu2=-1), ["analyze", "--mu2", "-1"]),
        (lambda: wipinch.Fabric(mu1="abc"), ["analyze", "--mu1", "abc"]),
        (lambda: wipinch.Fabric("cotton"), ["analyze", "--fabric", "cotton"]),
        (lambda: wipinch.analyze(pinch_length="6"), ["analyze", "--pinch-length", "6"]),
        (lambda: wipinch.analyze(pinch_length="6kg"), ["analyze", "--pinch-length", "6kg"]),
        (lambda: wipinch.analyze(pinch_length="-6cm"), ["analyze", "--pinch-length", "-6cm"]),
        (lambda: wipinch.analyze(strip_length="2km"), ["analyze", "--strip-length", "2km"]),
        (lambda: wipinch.analyze(strip_length="1e9cm"), ["analyze", "--strip-length", "1e9cm"]),
        (
            lambda: wipinch.Fabric(bending_rigidity="0.06gf"),
            ["analyze", "--bending-rigidity", "0.06gf"],
        ),
        (lambda: wipinch.simulate(model="stiff"), ["simulate", "--model", "stiff"]),
        (
            lambda: wipinch.sweep(strip_lengths="30cm..10cm/2cm"),
            ["sweep", "--strip-length", "30cm..10cm/2cm"],
        ),
        (
            lambda: wipinch.sweep(strip_lengths="10cm..30cm"),
            ["sweep", "--strip-length", "10cm..30cm"],
        ),
        (
            lambda: wipinch.sweep(strip_lengths=["20cm"], cv_mu2="40%"),
            ["sweep", "--strip-length", "20cm", "--cv-mu2", "40%"],
        ),
        (
            lambda: wipinch.simulate(finger_gap="7cm"),
            ["simulate", "--finger-gap", "7cm"],
        ),
        (
            lambda: wipinch.sweep(strip_lengths="20cm", jobs=0),
            ["sweep", "--strip-length", "20cm", "--jobs", "0"],
        ),
    ],
)
def test_value_error_with_the_cli_message(cli, call, flags):
    with pytest.raises(ValueError) as raised:
        call()
    expected = tail(cli.error(*flags))
    message = str(raised.value)
    # The parameter's name, then what the CLI says after its flag's.
    assert message.split(":")[0].isidentifier(), message
    assert expected in message, (message, expected)


def test_a_negative_si_float_is_refused():
    with pytest.raises(ValueError, match=r"width: `-0.02m` must be a finite number greater than zero"):
        wipinch.Fabric(width=-0.02)


def test_a_wrong_type_is_a_value_error_naming_the_parameter():
    with pytest.raises(ValueError, match="^pinch_length: expected a string with a unit"):
        wipinch.analyze(pinch_length=[6])


def test_a_bad_run_file_names_what_is_wrong(tmp_path):
    path = tmp_path / "r.json"
    path.write_text('{"format": "wipinch-tracks", "version": 1}')
    with pytest.raises(ValueError, match='"format" must be "wipinch-run"'):
        wipinch.RunFile.read(path)


def test_a_wipe_that_cannot_work_warns_as_the_cli_does(cli):
    fabric = wipinch.Fabric(mu1=0.5, mu2=0.9)
    with pytest.warns(UserWarning, match="Eq. 9 cannot hold") as caught:
        wipinch.simulate(fabric=fabric, model="ideal", segment_length="2mm")
    done = cli.run(
        "simulate", "--mu1", "0.5", "--mu2", "0.9", "--model", "ideal", "--segment-length", "2mm"
    )
    assert str(caught[0].message) in done.stderr
