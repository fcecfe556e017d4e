"""Kinematic consistency (eq 24/25), the consistency solvers, and strain."""

import math

from hypothesis import assume, given
from hypothesis import strategies as st

from fourarc.geometry import cam as C
from fourarc.geometry import kinematics as K
from strategies import cam_inputs


def test_table1_eq24_does_not_hold():
    cam = C.four_arc_cam(100.0, 74, 72, 0.99)
    zt, _ = C.equivalent_teeth(72, cam)
    mt = C.equivalent_module(cam, zt, 1.0)
    assert K.eq24_eccentricity(mt, 74, zt) - cam.E > 0.5   # ~0.587 mm off
    assert K.h_consistent(cam, 74, zt) < 0                  # lambda < 1: impossible h


@given(cam_inputs())
def test_pitch_radii_roll_without_slip(args):
    df, zc, zf, lam = args
    cam = C.four_arc_cam(df, zc, zf, lam)
    zt, _ = C.equivalent_teeth(zf, cam)
    kp = K.kinematic_pitch(cam, zc, zt)
    assert math.isclose(kp.r_c - kp.r_t, cam.E, rel_tol=1e-12)
    # speed ratio of arc AB about (E,0) to the circular spline: (R/R0)(Zc/Zf) = Zc/Zt
    assert math.isclose(kp.r_c / kp.r_t, (cam.R / cam.R0) * zc / zf, rel_tol=1e-12)


@given(cam_inputs())
def test_h_consistent_makes_eq24_hold(args):
    df, zc, zf, lam = args
    cam = C.four_arc_cam(df, zc, zf, lam)
    zt, _ = C.equivalent_teeth(zf, cam)
    h = K.h_consistent(cam, zc, zt)
    mt = C.equivalent_module(cam, zt, h)
    assert abs(K.eq24_eccentricity(mt, zc, zt) - cam.E) < 1e-9 * df
    assert math.isclose(h, cam.R0 * zc * (lam - 1) / (zc - zt), rel_tol=1e-9, abs_tol=1e-12)
    assert (h < 0) == (lam < 1) or abs(lam - 1) < 1e-12


@given(st.integers(40, 200), st.sampled_from([2, 4]), st.floats(30.0, 200.0), st.floats(0.0, 5.0))
def test_lambda_consistent_makes_eq24_hold(zf, diff, df, h):
    zc = zf + diff
    lam = K.lambda_consistent(df, zc, zf, h)
    assume(not math.isnan(lam))
    cam = C.four_arc_cam(df, zc, zf, lam)
    zt, _ = C.equivalent_teeth(zf, cam)
    mt = C.equivalent_module(cam, zt, h)
    assert abs(K.eq24_eccentricity(mt, zc, zt) - cam.E) < 1e-7 * df
    assert lam >= 1.0 - 1e-12  # h >= 0 needs lambda >= 1
    assert math.isclose(K.lambda_consistent(df, zc, zf, 0.0), 1.0, abs_tol=1e-12)


def test_strain_and_ratio():
    cam = C.four_arc_cam(100.0, 74, 72, 0.99)
    s = K.bending_strain(cam, 1.0, "petg")
    assert math.isclose(s.arc_AB, 0.5 * (1 / cam.R0 - 1 / 50.0))
    assert s.max == s.arc_AB and s.limit == K.STRAIN_LIMITS["petg"]
    assert K.reduction_ratio(74, 72) == 36.0
