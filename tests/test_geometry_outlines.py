"""Whole-design outlines: valid polygons, right tooth counts, clearance offsets."""

import math

import numpy as np
import pytest
import shapely

from conftest import EXAMPLES
from fourarc.geometry import outlines as O
from fourarc.geometry import teeth as T
from fourarc.geometry.design import Design
from fourarc.params.config import resolve
from fourarc.params.schema import ParamError


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_outlines_are_valid_and_toothed(path):
    d = Design(resolve(path))
    flex, ring = shapely.Polygon(O.flex_outline(d)), shapely.Polygon(O.circular_outline(d))
    assert flex.is_valid and ring.is_valid
    assert shapely.is_ccw(flex.exterior) and shapely.is_ccw(ring.exterior)
    # count teeth: crossings of the mid-height circle, two per tooth
    r_mid_flex = d.cam.R + 0.5 * (d.flex_root_offset + d.results()["flex_tip_offset"])
    assert _crossings(O.flex_outline(d), r_mid_flex) == 2 * d.inputs["zf"]
    space = d.circular_space
    assert _crossings(O.circular_outline(d), 0.5 * (space.low_radius + space.high_radius)) == 2 * d.inputs["zc"]
    # the flex band's root circle lies where the design says
    r = np.hypot(*O.flex_outline(d).T)
    assert r.min() == pytest.approx(d.cam.R + d.flex_root_offset, abs=0.01)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_printed_root_half_angle_is_where_the_outline_puts_the_root(path):
    d = Design(resolve(path))
    first = O.flex_outline(d)[0]  # tooth 0 (on +x), the foot of its -angle flank
    half = T.printed_root_half_angle(d.flex_tooth, d.cam.R0, d.cam.R)
    assert math.atan2(first[1], first[0]) == pytest.approx(-half, abs=1e-12)
    assert half < math.pi / d.inputs["zf"]


#: the sweep's seed 96 (the slow tier's seed-96 raised in the loft: its outline crossed itself): a
#: 0.003 mm root land on the equivalent gear, none on the round print (its root 0.8 mm above the line)
CLOSED_ON_THE_PRINT = {"zc": 114, "zf": 110, "df": 101.5, "h": 1.449, "tooth": "cycloid", "addendum": 0.428,
                       "dedendum": 0.647, "rolling_radius": 0.343}


def test_a_root_land_closed_on_the_print_is_refused_naming_the_dedendum():
    d = Design(resolve(None, CLOSED_ON_THE_PRINT))
    assert 0.0 < d.flex_cell_spec.form.low_land_half_angle  # the gear alone would accept it
    with pytest.raises(ParamError, match="printed") as err:
        O.flex_outline(d)
    assert err.value.param == "dedendum_flex"
    # a hair more rolling radius opens the land again: the outline is one simple polygon
    ok = Design(resolve(None, {**CLOSED_ON_THE_PRINT, "rolling_radius": 0.345}))
    assert shapely.Polygon(O.flex_outline(ok)).is_valid


def _crossings(points, radius):
    r = np.hypot(*points.T) - radius
    return int(np.sum(np.sign(r) != np.sign(np.roll(r, 1))))


def test_clearance_offset_moves_flanks_by_the_distance():
    d = Design(resolve(EXAMPLES[0]))
    flex = O.flex_outline(d)
    thin = O.offset_outline(flex, -0.075)
    dist = shapely.distance(shapely.points(thin), shapely.Polygon(flex).exterior)
    assert np.allclose(dist, 0.075, atol=1e-6)
    assert shapely.Polygon(thin).area < shapely.Polygon(flex).area


def test_teeth_on_cam_follow_the_neutral_line():
    d = Design(resolve(EXAMPLES[0]))
    teeth = O.flex_teeth_on_cam(d, 0.0)
    assert teeth.shape[0] == d.inputs["zf"]
    # tooth 0 at phi = 0 sits on the long axis, pointing along +x
    tips = teeth[:, teeth.shape[1] // 2, :]
    assert abs(tips[0, 1]) < 1e-9
    assert tips[0, 0] == pytest.approx(d.cam.long_radius + d.results()["flex_tip_offset"], abs=1e-6)
    # one wave-generator turn in steps: teeth stay on their arc-length slots
    phi = 2 * math.pi / d.inputs["zc"]
    shifted = O.flex_teeth_on_cam(d, phi)
    # after one circular pitch of the wave generator, tooth k+... takes tooth k's place exactly
    assert np.allclose(np.sort(np.hypot(*shifted[:, 0, :].T)), np.sort(np.hypot(*teeth[:, 0, :].T)), atol=1e-9)
