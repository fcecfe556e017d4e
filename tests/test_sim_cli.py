"""`fourarc simulate` and the design check from the command line: JSON schema, pictures, --strict."""

import json

import pytest
from PIL import Image

from conftest import ROOT
from fourarc.cli import main
from fourarc.geometry.design import Design
from fourarc.params.schema import validate
from fourarc.sim import simulate, summary

TOP = {"steps", "max_penetration_mm", "max_overlap_mm2", "worst", "teeth_in_contact", "backlash_arcmin",
       "per_step", "first_contact", "printed_penetration_mm"}
CONTACT = {"teeth_within_5um", "teeth_within_10um", "loaded_overlap_ratio", "loaded_polar_deg", "backlash_arcmin",
           "transmission_error_arcmin"}
STEP = {"wg_angle_deg", "max_penetration_mm", "max_overlap_mm2", "min_clearance_mm", "teeth_in_contact",
        "backlash_ccw_arcmin", "backlash_cw_arcmin"}


def test_json_has_the_issue_schema(capsys):
    assert main(["simulate", "--steps", "24", "--json"]) == 0
    obj = json.loads(capsys.readouterr().out)
    assert set(obj) == TOP
    assert obj["steps"] == 24 and len(obj["per_step"]) == 24
    assert set(obj["worst"]) == {"wg_angle_deg", "tooth", "segment"}
    assert obj["worst"]["segment"] in ("AB", "BC") and 0 <= obj["worst"]["tooth"] < 80
    assert set(obj["teeth_in_contact"]) == {"min", "max"} and set(obj["backlash_arcmin"]) == {"min", "max"}
    assert all(set(s) == STEP for s in obj["per_step"])
    for key in ("max_penetration_mm", "max_overlap_mm2"):
        assert isinstance(obj[key], float)
    fc = obj["first_contact"]
    assert set(fc) == {"line", "backlash_arcmin", "cw", "ccw"} and "four-arc" in fc["line"]
    assert obj["printed_penetration_mm"] == 0.0  # no preload: the printed pair is clear
    for d in ("cw", "ccw"):
        assert set(fc[d]) == CONTACT
        assert isinstance(fc[d]["teeth_within_10um"]["min"], int)
        # the printed pair's first contact is the backlash of that direction, step by step
        per = [s[f"backlash_{d}_arcmin"] for s in obj["per_step"]]
        assert fc[d]["backlash_arcmin"] == {"min": pytest.approx(min(per), abs=1e-3),
                                            "max": pytest.approx(max(per), abs=1e-3)}
    assert obj["max_penetration_mm"] <= 0.002
    assert obj["teeth_in_contact"]["min"] == min(s["teeth_in_contact"] for s in obj["per_step"])
    assert obj["backlash_arcmin"]["max"] == pytest.approx(
        max(s["backlash_ccw_arcmin"] + s["backlash_cw_arcmin"] for s in obj["per_step"]), abs=1e-3)
    angles = [s["wg_angle_deg"] for s in obj["per_step"]]
    assert angles == sorted(angles) and angles[-1] < 360 / 82


def test_summary_matches_the_simulation():
    d = Design(validate({"tooth": "involute", "addendum_flex": 1.0, "dedendum_circular": 1.2}))
    sim = simulate(d, steps=12, backlash=False)
    obj = summary(sim)
    assert obj["max_penetration_mm"] == pytest.approx(sim.max_penetration, abs=1e-7)
    step, tooth = sim.worst
    assert obj["worst"]["tooth"] == tooth and sim.depth[step, tooth] == sim.max_penetration
    assert obj["backlash_arcmin"] == {"min": None, "max": None}  # not computed, not invented
    json.dumps(obj, allow_nan=False)


def test_text_output_and_the_sinusoid_cam(capsys):
    assert main(["simulate", "--steps", "12", "--cam", "sinusoid"]) == 0
    out = capsys.readouterr().out
    assert "sinusoid cam" in out and "INTERFERES" in out and "first contact" in out


def test_plots_and_animation_are_valid_images(tmp_path, capsys):
    png, gif = tmp_path / "fig8.png", tmp_path / "period.gif"
    cfg = str(ROOT / "examples" / "ratio50_d100.toml")
    assert main(["simulate", "--config", cfg, "--steps", "12", "--plot", str(png), "--animate", str(gif)]) == 0
    angle = tmp_path / "fig8_angle.png"
    for path, fmt in ((png, "PNG"), (angle, "PNG"), (gif, "GIF")):
        with Image.open(path) as img:
            img.verify()
        with Image.open(path) as img:
            assert img.format == fmt and img.width >= 400 and img.height >= 400
    with Image.open(gif) as img:
        assert img.n_frames == 12
        frames = []
        for i in range(img.n_frames):
            img.seek(i)
            frames.append(img.convert("RGB").tobytes())
    assert len(set(frames)) > 1  # the teeth move
    # the picture is not blank: ring grey, flex blue
    with Image.open(png) as img:
        colours = img.convert("RGB").getcolors(1 << 20)
    assert len(colours) > 20


@pytest.mark.parametrize("args,name", [
    (["--steps", "0"], "steps"), (["--steps", "x"], "steps"), (["--plot", "a.jpg"], "plot"),
    (["--animate", "a.png"], "animate"), (["--zc", "81"], "zc")])
def test_bad_input_exits_2_with_one_line(args, name, capsys):
    assert main(["simulate", *args]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and name in err[0]


def test_design_warns_and_strict_fails_on_interference(capsys):
    collide = ["--tooth", "involute", "--set", "addendum_flex=1.0", "--set", "dedendum_circular=1.2"]
    assert main(["design", *collide, "--json"]) == 0
    warnings = json.loads(capsys.readouterr().out)["warnings"]
    assert any("interferes" in w for w in warnings)
    assert main(["design", *collide, "--strict"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("fourarc: error: tooth: interference")
    assert main(["design", "--strict"]) == 0  # the default design meshes
    assert "interferes" not in capsys.readouterr().out
