"""Wave-generator fits (geometry/fits.py) and the assembled line every design reports."""

import math

import pytest

from fourarc.geometry import fits
from fourarc.geometry.design import Design
from fourarc.params.schema import validate


def test_the_printed_cam_is_perimeter_matched_and_keeps_delta():
    d = Design(validate({}))
    line = d.assembled
    assert [f.parameter for f in line.fits] == ["cam_fit"]
    assert line.long_axis_error == pytest.approx(0.0, abs=1e-12)
    assert line.delta == pytest.approx(d.delta, abs=1e-12)
    assert line.max_deviation_AB < 1e-12
    r = d.results()
    assert r["assembled_long_axis_error"] == pytest.approx(0.0, abs=1e-12)


def test_a_sliding_clearance_is_reported_and_warned():
    d = Design(validate({"cam_fit": 0.15}))
    assert d.assembled.long_axis_error == pytest.approx(-0.15, abs=2e-4)
    assert d.delta - d.assembled.delta == pytest.approx(0.323, abs=0.01)
    assert any(w.startswith("cam_fit:") for w in d.warnings())


def test_an_interference_stretches_the_ring_and_is_reported():
    d = Design(validate({"cam_fit": -0.05}))
    assert d.assembled.ring.hoop_strain == pytest.approx(0.05 / d.cam.R, rel=1e-3)
    assert d.assembled.long_axis_error == pytest.approx(0.05, abs=1e-9)


def test_bearing_fits_follow_df():
    d = Design(validate({"bearing": "61814", "df": 91.0}))
    inner, outer = d.assembled.fits
    assert outer.gap == pytest.approx(0.5 * (91.0 - 1.0 - 90.0))
    assert inner.gap == pytest.approx(-outer.gap, abs=1e-12)  # both set by df = OD + wall
    loose = Design(validate({"bearing": "61814", "df": 91.01}))
    assert loose.assembled.slack == pytest.approx(0.005, abs=1e-9)  # the plastic cam takes the inner interference


def test_a_polygon_bore_keeps_the_circles_perimeter():
    for n in (24, 96, 360):
        r = fits.perimeter_true_radius(44.5, n)
        assert 2 * n * r * math.sin(math.pi / n) == pytest.approx(2 * math.pi * 44.5, rel=1e-12)
