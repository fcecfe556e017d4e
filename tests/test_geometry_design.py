"""A whole design: the paper's Table 1 and the report's derived values."""

import math
import tomllib

import pytest

from conftest import EXAMPLES, ROOT
from fourarc.geometry.design import Design
from fourarc.params.config import resolve
from fourarc.params.schema import ParamError, defaults, validate

TABLE1 = dict(zc=74, zf=72, **{"lambda": 0.99}, df=100.0, h=1.0)


def test_table1():
    r = Design(validate(TABLE1)).results()
    assert round(r["R0"], 4) == 47.8876
    assert round(r["R1"], 4) == 52.1124
    assert round(r["E"], 4) == 2.9874
    assert round(r["mt"], 4) == 1.4179
    assert r["ratio"] == 36.0
    assert abs(r["perimeter"] - math.pi * 100) < 1e-12
    assert r["eq24_mismatch"] == pytest.approx(0.5870, abs=1e-4)


def test_table1_inputs_warn_about_the_root_and_h():
    d = Design(validate(TABLE1))
    w = d.warnings()
    assert any(x.startswith("h: the flex tooth root") for x in w)
    assert any("h_consistent" in x for x in w)
    with pytest.raises(ParamError, match="^h: .*h >= 1.576 mm"):
        d.check_buildable()


def test_lambda_out_of_paper_range_is_a_warning():
    w = Design(validate({"lambda": 1.05})).warnings()
    assert any(x.startswith("lambda:") for x in w)


def test_involute_eq21_eq22_round_trip():
    d = Design(validate({}))
    r = d.results()
    # with the shift difference eq (21) asks for, eq (22) gives back the cam's E
    x = r["shift_difference_for_E"]
    r2 = Design(validate({"shift_circular": x})).results()
    assert r2["eq22_E"] == pytest.approx(r["E"], rel=1e-9)
    assert r2["engagement_pressure_angle_deg"] == pytest.approx(r["pressure_angle_for_E_deg"], rel=1e-9)
    # equal shifts keep the engagement angle at the tool angle (the paper's remark)
    r3 = Design(validate({"shift_circular": 0.2, "shift_flex": 0.2})).results()
    assert r3["engagement_pressure_angle_deg"] == pytest.approx(20.0, abs=1e-9)


def test_default_example_is_the_schema_defaults():
    data = tomllib.loads((ROOT / "examples" / "robot_joint_40.toml").read_text())
    expected = defaults()
    for key, value in data.items():
        if key != "title":
            assert expected[key] == value, key
    assert resolve(ROOT / "examples" / "robot_joint_40.toml").as_dict() == validate({}).as_dict() | {
        "title": data["title"]}


def test_paper_example_has_table1_inputs_and_fits():
    data = tomllib.loads((ROOT / "examples" / "paper_table1.toml").read_text())
    assert {k: data[k] for k in TABLE1} == TABLE1
    assert data["flex_tooth"] == "cycloid" and data["tooth"] == "conjugate"  # cycloid flex teeth, as the paper
    Design(resolve(ROOT / "examples" / "paper_table1.toml")).check_buildable()


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_every_example_is_buildable(path):
    d = Design(resolve(path))
    d.check_buildable()
    assert d.results()["strain_max"] < d.results()["strain_limit"]


def test_an_example_has_ratio_at_least_50():
    assert max(Design(resolve(p)).results()["ratio"] for p in EXAMPLES) >= 50


def test_the_suggested_h_really_clears_the_wall():
    for kw in ({"df": 150.0, "zc": 152, "zf": 150}, {"zc": 20, "zf": 18, "df": 40.0}, TABLE1):
        d = Design(validate(dict(kw, h=0.2)))
        message = d._root_message()
        h_min = float(message.split("h >= ")[1].split(" mm")[0])
        fixed = Design(validate(dict(kw, h=h_min + 0.0005)))
        assert fixed.root_margin >= 0.0, (kw, message)
        assert Design(validate(dict(kw, h=h_min - 0.002))).root_margin < 0.0
    assert "dedendum <=" not in Design(validate({"h": 0.0})).warnings()[-1]


def test_strain_counts_the_rim_under_the_teeth():
    thin, thick = Design(validate({})), Design(validate({"h": 8.0}))
    assert thick.rim_thickness > 5 * thin.rim_thickness / 2
    assert thick.results()["strain_max"] / thin.results()["strain_max"] == pytest.approx(
        thick.rim_thickness / thin.rim_thickness, rel=1e-9)
    assert any(w.startswith("wall: bending strain") for w in Design(validate({"h": 20.0})).warnings())
