"""Issue 13: flank and tip clearance (one shorthand), the cam's preload, and the printer profile.

The identities are measured on the printed bore (geometry/outlines.py), the
preload on the printed cam (Design.wave_cam) and in the simulation; the
profile through every design command's own parser.
"""

import json
import math
import subprocess
import sys

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st

from conftest import EXAMPLES
from fourarc.cli import build_parser, inputs_from, value_sources
from fourarc.geometry import outlines as O
from fourarc.geometry.conjugate import SIMPLIFY_MM
from fourarc.geometry.design import Design
from fourarc.params.config import PRINTER_PARAMS, resolve
from fourarc.params.schema import ParamError, validate
from fourarc.sim import printed_contact, printed_penetration, simulate

TIGHT = EXAMPLES[0].parent / "robot_joint_40_tight.toml"


def _design(**values) -> Design:
    return Design(validate(values))


def _old_ring(design: Design, c: float) -> np.ndarray:
    """The bore as it was printed with one clearance c: offset(c), then the tip_radius closing."""
    quad = max(1, design.params.fn // 4)
    opened = O.offset_outline(O.circular_outline(design), c, quad)
    return O.offset_outline(O.offset_outline(opened, design.params.tip_radius, quad), -design.params.tip_radius, quad)


# -- the one rule ------------------------------------------------------------------

def test_clearance_is_the_shorthand_and_explicit_ones_win():
    p = _design(clearance=0.2).params
    assert (p.flank_clearance, p.tip_clearance) == (0.2, 0.2)
    p = _design(clearance=0.2, flank_clearance=0.05).params
    assert (p.flank_clearance, p.tip_clearance) == (0.05, 0.2)
    p = _design(clearance=0.1, tip_clearance=0.3).params
    assert (p.flank_clearance, p.tip_clearance) == (0.1, 0.3)


def test_tip_clearance_below_flank_clearance_is_refused():
    with pytest.raises(ParamError) as err:
        validate({"flank_clearance": 0.2, "tip_clearance": 0.1})
    assert err.value.param == "tip_clearance"


@settings(max_examples=6, deadline=None)
@given(c=st.floats(0.0, 0.3))
def test_equal_flank_and_tip_clearance_is_the_one_clearance_ring(c):
    d = _design(flank_clearance=c, tip_clearance=c)
    np.testing.assert_array_equal(O.printed_circular_outline(d), _old_ring(d, c))
    np.testing.assert_array_equal(O.printed_circular_outline(d), O.printed_circular_outline(_design(clearance=c)))


@settings(max_examples=5, deadline=None)
@given(flank=st.floats(0.0, 0.08), extra=st.floats(0.03, 0.2))
def test_flank_gap_is_flank_clearance_and_tip_root_gaps_are_tip_clearance(flank, extra):
    tip = flank + extra
    d = _design(flank_clearance=flank, tip_clearance=tip)
    nominal = O.circular_outline(d)
    printed = O.printed_circular_outline(d)
    r_tip, r_root = O.tip_and_root_radii(d)
    r = np.hypot(*printed.T)
    # working flanks: between the tip circle and the root zone, every printed point is flank_clearance off
    # (clear of the tip circle and the root zone by the radius of the rounding at each)
    band = (r > r_tip + tip + d.params.tip_radius) & (r < r_root - O.ROOT_ZONE_MODULES * d.mt - d.params.tip_radius)
    assert band.sum() > 4 * d.params.zc
    gap = shapely.distance(shapely.points(printed[band]), shapely.Polygon(nominal).exterior)
    assert gap.max() == pytest.approx(flank, abs=1e-3)
    assert gap.min() == pytest.approx(flank, abs=2e-3)  # chords of the round offset sag inward
    # radial gaps on the tooth axes (ring tips) and the space axes (roots)
    zc = d.params.zc
    for axis_deg, expect in ((180.0 / zc, r_tip + tip), (0.0, r_root + tip)):
        a = math.radians(axis_deg)
        ray = shapely.LineString([[0.0, 0.0], [2.0 * r_root * math.cos(a), 2.0 * r_root * math.sin(a)]])
        hit = shapely.Polygon(printed).exterior.intersection(ray)
        radius = np.hypot(*np.asarray(shapely.get_coordinates(hit)).T)
        assert radius.min() == pytest.approx(expect, abs=2.0 * SIMPLIFY_MM)  # the sweep's own tolerance


# -- preload -------------------------------------------------------------------------

def test_preload_is_the_four_arc_of_delta_plus_twice_preload():
    base, loaded = _design(), _design(preload=0.05)
    assert loaded.wave_cam.long_radius - base.cam.long_radius == pytest.approx(0.05, abs=1e-12)  # eq 6
    assert loaded.wave_cam.perimeter == pytest.approx(base.cam.perimeter, abs=1e-12)  # eq 10
    assert loaded.cam == base.cam  # the ring stays cut for delta
    assert loaded.results()["strain_max"] > base.results()["strain_max"]


def test_a_preload_past_the_tip_clearance_warns_that_the_tips_bottom():
    assert not [w for w in _design(tip_clearance=0.15, preload=0.1).warnings() if w.startswith("preload:")]
    assert [w for w in _design(tip_clearance=0.15, preload=0.15).warnings() if w.startswith("preload:")]


def _backlash_and_penetration(design: Design, steps: int = 24) -> tuple[float, float]:
    sim = simulate(design, steps=steps)
    contact, _ = printed_contact(design, sim)
    total = contact.backlash_arcmin["ccw"] + contact.backlash_arcmin["cw"]
    return float(total.max()), float(printed_penetration(design, steps=steps).max())


def test_preload_takes_out_backlash_until_the_flanks_interfere():
    free, _ = _backlash_and_penetration(_design(flank_clearance=0.03, tip_clearance=0.15))
    some, pen = _backlash_and_penetration(_design(flank_clearance=0.03, tip_clearance=0.15, preload=0.03))
    assert 0.0 < some < free and pen == 0.0
    none, pen = _backlash_and_penetration(_design(flank_clearance=0.0, tip_clearance=0.15, preload=0.05))
    assert none == 0.0 and pen > 0.002  # the preload is now taken elastically


def test_the_tight_example_reaches_two_arcmin_without_interference():
    design = Design(resolve(TIGHT))
    assert design.params.preload > 0.0 and design.params.flank_clearance < design.params.tip_clearance
    backlash, pen = _backlash_and_penetration(design, steps=60)
    assert 0.0 < backlash <= 2.0 and pen == 0.0


def test_build_with_preload_changes_only_the_wave_generator(tmp_path):
    written = {}
    for preload in (0.0, 0.05):
        folder = tmp_path / f"p{preload}"
        folder.mkdir()
        (folder / "joint.toml").write_text(f"preload = {preload}\n")
        out = tmp_path / f"out{preload}"
        subprocess.run([sys.executable, "-m", "fourarc.cli", "build", "--config", str(folder / "joint.toml"),
                        "--out", str(out)], check=True, capture_output=True)
        written[preload] = {p.name: p.read_bytes() for p in sorted(out.iterdir())}
    a, b = written[0.0], written[0.05]
    assert a.keys() == b.keys()
    changed = {name for name in a if a[name] != b[name]}
    assert changed == {"wave_generator.scad", "assembly.scad", "design.json"}  # the assembly holds the cam


# -- the printer profile ---------------------------------------------------------------

#: Each design command with the arguments it needs besides the design.
COMMANDS = {"design": [], "build": ["--out", "x"], "print": [], "simulate": [], "rate": [], "check": [], "bom": []}


@pytest.fixture()
def profile(tmp_path):
    path = tmp_path / "printer.toml"
    path.write_text("flank_clearance = 0.04\nshaft_fit = 0.12\n")
    return path


@pytest.mark.parametrize("command", COMMANDS)
def test_every_design_command_applies_the_profile(command, profile):
    args = build_parser().parse_args([command, *COMMANDS[command], "--printer", str(profile)])
    inputs, name = inputs_from(args)
    p = Design(inputs).params
    assert (p.flank_clearance, p.shaft_fit, p.tip_clearance) == (0.04, 0.12, 0.15)
    assert name != "robot_joint_40"  # a profiled design never takes the plain design's folder


def test_command_line_overrides_the_profile_and_the_profile_the_design(profile, tmp_path):
    design_file = tmp_path / "joint.toml"
    design_file.write_text("shaft_fit = 0.3\nzc = 82\n")
    args = build_parser().parse_args(["design", "--config", str(design_file), "--printer", str(profile),
                                      "--set", "flank_clearance=0.06"])
    inputs, _ = inputs_from(args)
    assert (inputs["flank_clearance"], inputs["shaft_fit"], inputs["tip_clearance"]) == (0.06, 0.12, None)
    sources = value_sources(args)
    assert (sources["flank_clearance"], sources["shaft_fit"], sources["zc"], sources["wall"]) == \
        ("command line", "printer", "design file", "default")


def test_split_clearances_name_the_source_of_the_clearance_they_take(tmp_path):
    design_file = tmp_path / "joint.toml"
    design_file.write_text("clearance = 0.1\n")
    args = build_parser().parse_args(["design", "--config", str(design_file), "--set", "tip_clearance=0.2"])
    sources = value_sources(args)
    assert (sources["clearance"], sources["flank_clearance"], sources["tip_clearance"]) == \
        ("design file", "design file (via clearance)", "command line")


def test_design_json_shows_each_source(profile):
    out = subprocess.run([sys.executable, "-m", "fourarc.cli", "design", "--json", "--printer", str(profile)],
                         check=True, capture_output=True, text=True).stdout
    sources = json.loads(out)["sources"]
    assert sources["shaft_fit"] == "printer" and sources["zc"] == "default"


def test_a_design_parameter_in_the_profile_is_refused(tmp_path):
    path = tmp_path / "printer.toml"
    path.write_text("flank_clearance = 0.04\nzc = 74\n")
    run = subprocess.run([sys.executable, "-m", "fourarc.cli", "design", "--printer", str(path)],
                         capture_output=True, text=True)
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr.startswith("fourarc: error: zc: not a print-calibration parameter")
    assert len(run.stderr.splitlines()) == 1
    assert "zc" not in PRINTER_PARAMS and "preload" not in PRINTER_PARAMS
