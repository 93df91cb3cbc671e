"""analyze and Fabric: the same numbers as `wipinch analyze --json`, bit for bit."""

from __future__ import annotations

import pytest

import wipinch

COTTON_TOML = "crates/wipinch-mech/examples-data/cotton.toml"


@pytest.mark.parametrize(
    "py_kwargs, flags",
    [
        ({}, []),
        ({"strip_length": "20cm"}, ["--strip-length", "20cm"]),
        (
            {"fabric": "polyester", "pinch_length": "4cm", "strip_length": "15cm"},
            ["--fabric", "polyester", "--pinch-length", "4cm", "--strip-length", "15cm"],
        ),
        (
            {"finger_mass": "80g", "press_force": "20gf", "hold_force": "0gf"},
            ["--finger-mass", "80g", "--press-force", "20gf", "--hold-force", "0gf"],
        ),
    ],
)
def test_analyze_matches_the_cli(cli, py_kwargs, flags):
    assert wipinch.analyze(**py_kwargs).to_dict() == cli.json("analyze", *flags)


def test_overrides_and_fabric_files_match_the_cli(cli, repo):
    fabric = wipinch.Fabric(
        "cotton-a", mu2=0.8, bending_rigidity="0.06gf*cm2/cm", width="2cm"
    )
    flags = ["--fabric", "cotton-a", "--mu2", "0.8", "--bending-rigidity", "0.06gf*cm2/cm"]
    assert wipinch.analyze(fabric).to_dict() == cli.json("analyze", *flags, "--width", "2cm")
    assert fabric.name == "cotton-a (modified: --mu2 0.8, --bending-rigidity 0.06gf*cm2/cm)"
    from_file = wipinch.Fabric(file=repo / COTTON_TOML)
    assert wipinch.analyze(from_file, strip_length="12cm").to_dict() == cli.json(
        "analyze", "--fabric-file", COTTON_TOML, "--strip-length", "12cm"
    )


def test_si_floats_are_the_strings_with_si_units():
    by_text = wipinch.Fabric(
        areal_weight="0.15kg/m2", bending_rigidity="5.8e-6N*m2/m", width="20mm"
    )
    by_float = wipinch.Fabric(areal_weight=0.15, bending_rigidity=5.8e-6, width=0.02)
    assert by_text == by_float
    assert by_float.width_cm == 2.0
    assert wipinch.analyze(pinch_length=0.06).to_dict() == wipinch.analyze().to_dict()


def test_margins_are_the_checks_margins():
    a = wipinch.analyze("handkerchief", strip_length="20cm")
    assert a.feasible
    assert set(a.margins) == {c["name"] for c in a.checks}
    for c in a.checks:
        assert a.margins[c["name"]] == c["margin"] == c["value"] - c["bound"]
    # The paper's Table 1 number: L = 6 cm needs L_e ≈ 14.8 cm (Eq. 15).
    assert a.required_strip_length_cm == pytest.approx(14.8, abs=0.05)


def test_a_fabric_reads_back_from_its_toml(tmp_path):
    fabric = wipinch.Fabric("cotton-b", mu1=1.5)
    path = tmp_path / "f.toml"
    path.write_text(fabric.to_toml())
    assert wipinch.Fabric(file=path) == fabric
    assert "cotton-b" in wipinch.fabrics()
