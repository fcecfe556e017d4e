"""Tooth forms: involute and cycloid flanks measured against their definitions."""

import math

import numpy as np
import pytest
import shapely

from fourarc.geometry import teeth as T
from fourarc.params.schema import ParamError


def spec(tooth="involute", z=30.0, m=2.0, **kw):
    base = dict(tooth=tooth, z=z, module=m, pitch_radius=m * z / 2, addendum=1.0, dedendum=1.25,
                shift=0.0, pressure_angle_deg=20.0, rolling_radius=0.7)
    base.update(kw)
    return T.SplineTeeth(**base)


def test_involute_flank_is_an_involute():
    s = spec()
    form = T.external_tooth(s, samples=40)
    rb = s.pitch_radius * math.cos(math.radians(20))
    keep = form.rho >= rb
    # every point is the involute of the base circle: its polar angle follows inv()
    a_rho = np.arccos(rb / form.rho[keep])
    expected = math.pi / (2 * s.z) + T.involute_function(math.radians(20)) - T.involute_function(a_rho)
    assert np.allclose(form.ang[keep], expected, atol=1e-12)
    # tooth thickness at the pitch circle is half the pitch: pi m / 2
    fine = T.external_tooth(s, samples=2000)
    ang_p = np.interp(s.pitch_radius, fine.rho, fine.ang)
    assert abs(2 * ang_p * s.pitch_radius - math.pi * s.module / 2) < 1e-4
    assert math.isclose(form.high_radius, 32.0) and math.isclose(form.low_radius, 27.5)


def test_profile_shift_thickens_external_and_widens_internal():
    plain, shifted = T.external_tooth(spec(), samples=2000), T.external_tooth(spec(shift=0.3), samples=2000)
    assert shifted.high_radius == pytest.approx(plain.high_radius + 0.6)
    assert shifted.low_radius == pytest.approx(plain.low_radius + 0.6)
    thick = lambda f, r: 2 * np.interp(r, f.rho, f.ang) * r  # noqa: E731
    gain = thick(shifted, 30.0) - thick(plain, 30.0)
    assert gain == pytest.approx(2 * 0.3 * 2.0 * math.tan(math.radians(20)), abs=1e-5)
    ring, ring_shift = T.internal_space(spec(z=60.0)), T.internal_space(spec(z=60.0, shift=0.3))
    assert ring_shift.high_radius == pytest.approx(ring.high_radius + 0.6)  # root moves outward
    assert ring_shift.low_radius == pytest.approx(ring.low_radius + 0.6)    # and so does the tip
    # the ring's space at its pitch circle widens by the same 2 x m tan(alpha)
    wide = T.internal_space(spec(z=60.0, shift=0.3), samples=2000)
    base = T.internal_space(spec(z=60.0), samples=2000)
    assert thick(wide, 60.0) - thick(base, 60.0) == pytest.approx(gain, abs=1e-5)


def test_cycloid_flank_satisfies_willis():
    """The normal at every flank point passes through the rolling circle's contact
    point Q on the pitch circle, and the rolling centre C (on the line OQ, rr beyond
    or inside the pitch circle) is rr from the point: the flank is traced by rolling."""
    s = spec("cycloid", addendum=0.7, dedendum=0.8, rolling_radius=0.5)
    form = T.external_tooth(s, samples=400)
    r, rr = s.pitch_radius, s.rolling_radius * s.module
    assert form.rho.min() == pytest.approx(form.low_radius)
    assert form.rho.max() == pytest.approx(form.high_radius)
    pts = np.stack([form.rho * np.cos(form.ang), form.rho * np.sin(form.ang)], -1)
    tangent = np.gradient(pts, axis=0)
    normal = np.stack([-tangent[:, 1], tangent[:, 0]], -1)
    normal /= np.linalg.norm(normal, axis=1)[:, None]
    for k in range(5, len(pts) - 5, 7):
        p, n = pts[k], normal[k]
        if abs(np.linalg.norm(p) - r) < 0.05:
            continue  # the cusp at the pitch point has no normal to speak of
        # intersect p + t n with the pitch circle, nearest root
        b, c = 2 * p @ n, p @ p - r * r
        roots = np.roots([1.0, b, c]).real
        q = p + roots[np.argmin(np.abs(roots))] * n
        outside = np.linalg.norm(p) > r
        centre = q * (r + rr) / r if outside else q * (r - rr) / r
        assert abs(np.linalg.norm(p - centre) - rr) < 2e-3 * rr


def test_rolling_circle_too_small_is_an_error():
    with pytest.raises(ParamError, match="rolling_radius"):
        T.external_tooth(spec("cycloid", rolling_radius=0.3))


def test_pointed_and_crossing_teeth_are_errors():
    with pytest.raises(ParamError, match="addendum_flex"):
        T.external_tooth(spec(z=8.0, addendum=1.5, pressure_angle_deg=30.0))
    with pytest.raises(ParamError, match="addendum_circular"):
        T.internal_space(spec("cycloid", z=60.0, addendum=1.4, dedendum=0.5, rolling_radius=0.7))


@pytest.mark.parametrize("tooth", ["involute", "cycloid"])
def test_gear_outline_is_a_simple_polygon_with_the_right_area(tooth):
    s = spec(tooth, z=40.0, addendum=0.7, dedendum=0.8, rolling_radius=0.5)
    form = T.external_tooth(s)
    ring = T.gear_outline(form.rho, form.ang, 40)
    poly = shapely.Polygon(ring)
    assert poly.is_valid
    assert len(T.drop_repeats(ring)) == len(ring)
    # area lies between the root and tip discs; teeth take roughly half the annulus
    root, tip = math.pi * form.low_radius ** 2, math.pi * form.high_radius ** 2
    assert root < poly.area < tip
    assert 0.35 < (poly.area - root) / (tip - root) < 0.65


def test_place_and_join_on_a_circle_gives_a_valid_gear():
    s = spec(z=50.0, m=1.0)
    form = T.external_tooth(s)
    local = T.to_local(form, arc_radius=24.0)
    theta = 2 * math.pi * np.arange(50) / 50
    normals = np.stack([np.cos(theta), np.sin(theta)], -1)
    teeth = T.place(local, 24.0 * normals, normals)
    ring = T.join_teeth(teeth)
    poly = shapely.Polygon(ring)
    assert poly.is_valid
    # placing at the equivalent gear's own pitch reproduces gear_outline's area
    ref = shapely.Polygon(T.gear_outline(form.rho, form.ang, 50))
    assert abs(poly.area - ref.area) / ref.area < 1e-3


def test_drop_repeats():
    pts = np.array([[0, 0], [1, 0], [1, 0], [1, 1], [0, 0]], float)
    assert len(T.drop_repeats(pts)) == 3


def test_undercut_limit():
    assert T.undercut_min_teeth(1.0, 0.0, 20.0) == pytest.approx(17.097, abs=1e-3)


def _circle_radius(p, q, r):
    a, b, c = np.linalg.norm(q - r), np.linalg.norm(p - r), np.linalg.norm(p - q)
    area = abs((q - p)[0] * (r - p)[1] - (q - p)[1] * (r - p)[0]) / 2
    return a * b * c / (4 * area)


def test_trochoid_fillet_starts_on_the_root_and_ends_on_the_involute():
    r, m, alpha, x, hf, rho = 30.0, 2.0, math.radians(20), 0.1, 1.25, 0.4
    f_rho, f_ang = T.trochoid_fillet(r, m, alpha, x, hf, rho, samples=400)
    assert f_rho[0] == pytest.approx(r - (hf - x) * m, abs=1e-12)  # tangent to the root circle
    assert np.all(np.diff(f_rho) > 0)
    # the junction is the point the rack's straight flank generates: on the involute of the shifted tooth
    rb = r * math.cos(alpha)
    half = m * (math.pi / 2 + 2 * x * math.tan(alpha)) / (2 * r) + T.involute_function(alpha)
    assert f_ang[-1] == pytest.approx(half - T.involute_function(math.acos(rb / f_rho[-1])), abs=1e-12)
    # a generated fillet is never sharper than the rack's tip radius
    xy = np.stack([f_rho * np.cos(f_ang), f_rho * np.sin(f_ang)], -1)
    radii = [_circle_radius(xy[i - 5], xy[i], xy[i + 5]) for i in range(5, len(xy) - 5, 10)]
    assert min(radii) >= rho * (1 - 1e-3)


def test_an_involute_flex_tooth_has_the_generated_root_and_a_round_tip():
    s = spec(z=60.0, m=1.5, addendum=0.7, dedendum=0.8, tip_radius=0.25, root_fillet=0.3)
    form = T.external_tooth(s)
    f_rho, _ = T.trochoid_fillet(s.pitch_radius, s.module, math.radians(20), 0.0, 0.8, 0.3)
    assert np.allclose(form.rho[: f_rho.size - 1], f_rho[:-1])
    assert form.rho[-1] == pytest.approx(form.high_radius) and form.rho[0] == pytest.approx(form.low_radius)


def test_round_corner_is_a_tangent_arc_of_the_radius():
    rho, ang = T.involute_flank(30.0, math.radians(20), math.pi, 27.5, 32.0, 40)
    r = 0.3
    new_rho, new_ang = T.round_corner(rho, ang, r, "high", samples=20)
    xy = np.stack([new_rho * np.cos(new_ang), new_rho * np.sin(new_ang)], -1)
    arc = xy[-22:]  # the tangent point, 20 interior points, the point on the tip circle
    centre = arc[-1] * (32.0 - r) / 32.0  # tangent to the tip circle from inside
    assert np.allclose(np.linalg.norm(arc - centre, axis=1), r, atol=1e-9)
    old = shapely.LineString(np.stack([rho * np.cos(ang), rho * np.sin(ang)], -1))
    assert old.distance(shapely.Point(centre)) == pytest.approx(r, abs=1e-9)  # tangent to the flank
    assert new_rho[-1] == 32.0 and np.all(np.diff(new_rho) > 0)


def test_corner_radii_that_cannot_fit_name_their_parameter():
    with pytest.raises(ParamError, match="tip_radius"):
        T.external_tooth(spec(z=60.0, m=1.0, addendum=0.6, dedendum=0.75, tip_radius=1.0))
    with pytest.raises(ParamError, match="root_fillet"):
        T.external_tooth(spec(z=60.0, m=1.0, addendum=0.6, dedendum=0.75, root_fillet=1.0))
