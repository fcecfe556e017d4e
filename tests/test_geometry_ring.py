"""The flex ring on its wave generator (geometry/ring.py): closed forms and the fit decision."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from fourarc.geometry import cam as cam_mod
from fourarc.geometry import ring

DEFAULT = cam_mod.four_arc_cam(90.0, 82, 80, 1.0)


def _on(cam_line, gap=0.0):
    support = cam_line.offset(-gap)
    return ring.ring_on_obstacle(lambda t: cam_mod.polar_radius(support, t), support.perimeter,
                                 cam_line.perimeter, cam_line.R)


def _length(shape):
    closed = shape.closed()
    return float(np.linalg.norm(np.diff(closed, axis=0, append=closed[:1]), axis=1).sum())


def test_a_matched_support_is_the_ring_itself():
    shape = _on(DEFAULT)
    assert not shape.solved and shape.slack == pytest.approx(0.0, abs=1e-9)
    assert shape.long_axis_radius == pytest.approx(DEFAULT.long_radius, abs=1e-12)
    assert shape.deviation(lambda t: cam_mod.polar_radius(DEFAULT, t)) < 1e-12


def test_a_ring_round_inside_a_small_circle_stays_round():
    # an obstacle the unstressed ring already clears: the ring keeps its circle (no bending energy)
    R = 45.0
    shape = ring.ring_on_obstacle(lambda t: np.full(np.shape(t), R - 0.2), 2 * math.pi * (R - 0.2), 2 * math.pi * R, R)
    assert shape.solved
    assert np.abs(shape.radius - R).max() < 2e-4
    assert shape.gap.min() > 0.19


@pytest.mark.parametrize("gap", [0.05, 0.15])
def test_a_loose_cam_costs_the_long_axis_the_gap_and_delta_twice_it(gap):
    shape = _on(DEFAULT, gap)
    assert shape.solved
    assert _length(shape) == pytest.approx(DEFAULT.perimeter, rel=2e-5)  # inextensible
    assert shape.gap.min() >= -1e-6  # the inner face stays outside the cam
    assert shape.long_axis_radius - DEFAULT.long_radius == pytest.approx(-gap, abs=2e-4)
    delta = shape.long_axis_radius - shape.short_axis_radius
    design_delta = DEFAULT.long_radius - DEFAULT.short_radius
    # the audit's 0.3 mm of delta for a 0.15 mm clearance: about twice the gap once the ring lifts off
    assert 1.4 * gap < design_delta - delta < 2.4 * gap
    lo, hi = shape.contact_deg
    assert lo == 0.0 and hi < 40.0  # it touches only about the long axis


@settings(max_examples=15, deadline=None)
@given(df=st.floats(30.0, 200.0), lam=st.floats(0.985, 1.015), gap=st.floats(0.01, 0.3))
def test_any_loose_fit_keeps_length_contact_and_long_axis(df, lam, gap):
    c = cam_mod.four_arc_cam(df, 82, 80, lam)
    assume(gap < 0.4 * (c.long_radius - c.R))  # a larger gap lets the round ring clear the cam altogether
    shape = _on(c, gap)
    assert _length(shape) == pytest.approx(c.perimeter, rel=5e-5)
    assert shape.gap.min() >= -1e-5
    assert shape.gap[0] < 1e-5  # contact at the long axis
    assert shape.long_axis_radius == pytest.approx(c.long_radius - gap, abs=5e-4)


def _relieved(c, relief):
    """The rejected alternative: arcs AB kept to parameter angle t > 45 deg, BC arcs tangent, relief at C."""
    from scipy.optimize import brentq

    t = brentq(lambda t: c.E * (math.sqrt(2) - 1) - c.E * (1 - math.sin(t)) / math.cos(t) - relief,
               math.pi / 4, math.pi / 2 - 1e-9)
    R1, cy = c.R0 + c.E / math.cos(t), c.E * math.tan(t)
    qb = math.atan2(c.R0 * math.sin(t), c.E + c.R0 * math.cos(t))
    perimeter = 4 * c.R0 * t + 2 * R1 * (math.pi - 2 * t)

    def polar(th):
        q = np.abs(np.mod(np.asarray(th) + math.pi / 2, math.pi) - math.pi / 2)
        r_ab = c.E * np.cos(q) + np.sqrt(c.R0 ** 2 - (c.E * np.sin(q)) ** 2)
        r_bc = -cy * np.sin(q) + np.sqrt(R1 ** 2 - (cy * np.cos(q)) ** 2)
        return np.where(q <= qb, r_ab, r_bc)

    return polar, perimeter


def test_relief_out_of_mesh_moves_the_teeth_near_B_the_matched_cam_does_not():
    """Why the printed cam is perimeter-matched (geometry/fits.py): relief gives the ring slack near B."""
    polar, perimeter = _relieved(DEFAULT, 0.15)
    shape = ring.ring_on_obstacle(polar, perimeter, DEFAULT.perimeter, DEFAULT.R)
    assert shape.long_axis_radius == pytest.approx(DEFAULT.long_radius, abs=1e-6)  # the long axis is kept...
    b_deg = math.degrees(math.atan2(DEFAULT.R0, math.sqrt(2) * DEFAULT.E + DEFAULT.R0))
    dev = shape.deviation(lambda t: cam_mod.polar_radius(DEFAULT, t), b_deg)
    assert dev > 0.02  # ...but the ring leaves the four-arc by over 20 um on arc AB
    assert _on(DEFAULT).deviation(lambda t: cam_mod.polar_radius(DEFAULT, t), b_deg) < 1e-9


def test_polygon_polar_hits_the_edges_exactly():
    square = np.array([[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]])
    r = ring.polygon_polar(square)
    th = np.linspace(-math.pi, math.pi, 97)
    expected = 1.0 / (np.abs(np.cos(th)) + np.abs(np.sin(th)))
    assert np.allclose(r(th), expected, atol=1e-12)
