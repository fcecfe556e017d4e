"""Four-arc cam (eqs 1-11) and tooth layout (eqs 12-20): closed-form identities."""

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from fourarc.geometry import cam as C
from strategies import cam_inputs


def test_table1_closed_forms():
    cam = C.four_arc_cam(100.0, 74, 72, 0.99)
    assert round(cam.R0, 4) == 47.8876
    assert round(cam.R1, 4) == 52.1124
    assert round(cam.E, 4) == 2.9874
    zt, z1 = C.equivalent_teeth(72, cam)
    assert round(C.equivalent_module(cam, zt, 1.0), 4) == 1.4179
    # eq (18) as printed (3.414, 2.414) differs from the exact form by ~3e-4 teeth
    assert 1e-4 < abs(C.equivalent_teeth_eq18_rounded(72, 74, 0.99) - zt) < 1e-3
    assert zt + z1 == 2 * 72 or math.isclose(zt + z1, 144.0, rel_tol=1e-14)


@given(cam_inputs())
def test_perimeter_is_pi_df(args):
    df, zc, zf, lam = args
    cam = C.four_arc_cam(df, zc, zf, lam)
    assert abs(cam.perimeter - math.pi * df) < 1e-9
    assert abs(cam.R - df / 2) < 1e-9
    delta = C.deformation(df, zc, zf, lam)
    assert abs(cam.long_radius - (df / 2 + delta / 2)) < 1e-9   # eq 6
    assert abs(cam.short_radius - (df / 2 - delta / 2)) < 1e-9  # eq 7
    assert abs(C.lambda_from_delta(df, zc, zf, delta) - lam) < 1e-12  # eq 4


@given(cam_inputs(), st.floats(-3.0, 3.0))
def test_offset_curves_keep_the_perimeter_law(args, t):
    cam = C.four_arc_cam(*args).offset(t)
    assert abs(cam.perimeter - math.pi * (args[0] + 2 * t)) < 1e-9
    # numerically, too: the polygon's length converges to it
    pts = C.cam_outline(C.four_arc_cam(*args), offset=t, segments=20000)
    length = np.sum(np.linalg.norm(np.diff(pts, axis=0, append=pts[:1]), axis=1))
    assert abs(length - cam.perimeter) < 1e-4


@given(cam_inputs())
def test_tangent_and_continuous_at_B(args):
    cam = C.four_arc_cam(*args)
    eps = 1e-9
    for s_b in (cam.a, cam.a + cam.b, 3 * cam.a + cam.b, 3 * cam.a + 2 * cam.b):
        (p0, p1), (n0, n1), (g0, g1) = C.neutral_frame(cam, [s_b - eps, s_b + eps])
        assert g0 != g1                                   # a real junction
        assert np.linalg.norm(p1 - p0) < 1e-8            # continuous
        assert np.linalg.norm(n1 - n0) < 1e-8            # tangent (same normal)
    # B, the centre of arc AB and the centre of arc BC are collinear
    b = C.neutral_frame(cam, [cam.a])[0][0]
    c_ab, c_bc = np.array([cam.E, 0.0]), np.array([0.0, -cam.E])
    u, v = b - c_ab, c_bc - c_ab
    cross = u[0] * v[1] - u[1] * v[0]
    assert abs(cross) < 1e-9 * cam.R ** 2


@given(cam_inputs(), st.floats(-10.0, 10.0))
def test_equal_arc_spacing_across_B(args, psi):
    df, zc, zf, lam = args
    cam = C.four_arc_cam(df, zc, zf, lam)
    s = np.sort(C.tooth_arc_lengths(cam, zf, psi))
    gaps = np.diff(np.append(s, s[0] + cam.perimeter))
    assert np.allclose(gaps, cam.perimeter / zf, atol=1e-9)
    # measured along the curve: a fine polyline between neighbours has that length
    k = int(np.argmin(np.abs(s - cam.a)))  # the tooth nearest B
    fine = np.linspace(s[k], s[k] + cam.perimeter / zf, 4001)
    pts = C.neutral_frame(cam, fine)[0]
    length = np.sum(np.linalg.norm(np.diff(pts, axis=0), axis=1))
    assert abs(length - cam.perimeter / zf) < 1e-6


@given(cam_inputs())
def test_eq20_is_equal_arc_length(args):
    """theta_1 = p1 (1 - theta_t / p_t) (eq 20) <=> R0 theta_t + R1 theta_1 = pi df / Zf."""
    df, zc, zf, lam = args
    cam = C.four_arc_cam(df, zc, zf, lam)
    zt, z1 = C.equivalent_teeth(zf, cam)
    pt, p1 = 2 * math.pi / zt, 2 * math.pi / z1
    for frac in (0.1, 0.5, 0.9):
        theta_t = frac * pt
        theta_1 = p1 * (1 - theta_t / pt)
        assert abs(cam.R0 * theta_t + cam.R1 * theta_1 - math.pi * df / zf) < 1e-9


def test_points_lie_on_their_arc_and_normals_are_unit():
    cam = C.four_arc_cam(100.0, 74, 72, 0.99)
    s = np.linspace(-cam.a, cam.perimeter - cam.a, 1000, endpoint=False)
    pts, normals, seg = C.neutral_frame(cam, s, offset=1.0)
    centres = np.array([[cam.E, 0], [0, -cam.E], [-cam.E, 0], [0, cam.E]])[seg]
    radii = np.array([cam.R0, cam.R1, cam.R0, cam.R1])[seg] + 1.0
    assert np.allclose(np.linalg.norm(pts - centres, axis=1), radii, atol=1e-12)
    assert np.allclose(np.linalg.norm(normals, axis=1), 1.0)
    # A is on the +x axis at the long-axis radius; C on the -y axis
    a_pt = C.neutral_frame(cam, [0.0])[0][0]
    assert np.allclose(a_pt, [cam.long_radius, 0.0], atol=1e-12)
    c_pt = C.neutral_frame(cam, [cam.a + cam.b / 2])[0][0]
    assert np.allclose(c_pt, [0.0, cam.short_radius], atol=1e-12)


def test_flex_rotation_passes_one_circular_tooth_per_flex_tooth():
    zc, zf = 74, 72
    phi = 2 * math.pi / zc  # the circular spline turns one pitch in the WG frame
    assert math.isclose(-C.flex_rotation(phi, zc, zf), 2 * math.pi / zf)


def test_sinusoid_perimeter_matches_paper_and_series():
    # df = 56 mm: the paper's 56.0126 mm corresponds to delta ~ 0.84 mm
    L = C.sinusoid_perimeter(56.0, 0.84)
    assert round(L / math.pi, 4) == 56.0126
    for df, delta in [(100.0, 1.75), (30.0, 0.5), (200.0, 4.0)]:
        eq_d = C.sinusoid_perimeter(df, delta) / math.pi
        assert abs(eq_d - (df + delta ** 2 / df)) < 0.01 * delta ** 2 / df


def test_polar_radius_agrees_with_the_parametric_curve():
    cam = C.four_arc_cam(100.0, 74, 72, 0.99)
    pts = C.cam_outline(cam, segments=5000)
    r_param = np.hypot(*pts.T)
    r_polar = C.polar_radius(cam, np.arctan2(pts[:, 1], pts[:, 0]))
    assert np.allclose(r_param, r_polar, atol=1e-9)
    diff, at = C.max_radial_difference(cam, 100.0, 1.75)
    assert 0.02 < diff < 0.1  # tens of microns (Figure 5)
    assert abs(C.polar_radius(cam, at) - C.sinusoid_radius(at, 100.0, 1.75) ) == diff or \
        math.isclose(abs(float(C.polar_radius(cam, at)) - float(C.sinusoid_radius(at, 100.0, 1.75))), diff)
