"""The rolling wave generator's ball path (geometry/balls.py): offsets of the four-arc, rolling
kinematics, the cage's speed ratio and the pocket play that keeps the cage from pinching a ball."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fourarc.geometry import balls as B
from fourarc.geometry import cam as C
from strategies import cam_inputs

BALL_D = st.sampled_from([3.0, 4.0, 5.0, 5.95, 6.0])


def _race(args, d, wall=1.0, fit=0.0, extra=0):
    cam = C.four_arc_cam(*args)
    race = B.ball_race(cam, wall, d, fit, 1)
    return B.ball_race(cam, wall, d, fit, B.least_count(race) + extra)


@given(cam_inputs(), BALL_D, st.floats(0.3, 3.0))
def test_offset_is_four_arcs_about_the_same_centres(args, d, wall):
    """Every sampled point of the ball-centre path and the groove lies at R_seg + t from its
    segment's centre (eqs 5-11), and the polyline length tends to pi (df + 2 t)."""
    cam = C.four_arc_cam(*args)
    race = B.ball_race(cam, wall, d, 0.0, 10)
    centres = np.array([[cam.E, 0.0], [0.0, -cam.E], [-cam.E, 0.0], [0.0, cam.E]])
    radii = np.array([cam.R0, cam.R1, cam.R0, cam.R1])
    for path, t in ((race.centre_path, race.centre_offset), (race.groove_path, race.groove_offset)):
        s = np.linspace(-path.a, path.perimeter - path.a, 4001, endpoint=False)
        pts, _, seg = C.neutral_frame(path, s)
        dist = np.hypot(*(pts - centres[seg]).T)
        assert np.max(np.abs(dist - (radii[seg] + t))) < 1e-9
        assert abs(path.perimeter - math.pi * (args[0] + 2.0 * t)) < 1e-9
        poly = np.vstack([pts, pts[:1]])
        length = float(np.hypot(*np.diff(poly, axis=0).T).sum())
        assert abs(length - path.perimeter) < 1e-4 * path.perimeter
    # each ball touches both races: d/2 from the groove and from the flex bore along the same normal
    s = np.linspace(0.0, 10.0, 7)
    c, n, _ = C.neutral_frame(cam, s, race.centre_offset)
    g, _, _ = C.neutral_frame(cam, s, race.groove_offset)
    o, _, _ = C.neutral_frame(cam, s, race.outer_offset)
    assert np.allclose(np.hypot(*(c - g).T), 0.5 * d) and np.allclose(np.hypot(*(o - c).T), 0.5 * d)


@given(cam_inputs(), BALL_D)
def test_centre_speed_is_half_the_bore_speed_measured(args, d):
    """The bore's surface speed measured from the curve (distance between bore points at neutral arc
    lengths s and s + ds), halved, is the ball-centre speed on each segment."""
    race = _race(args, d)
    cam = race.neutral
    ds = 1e-4
    mids = np.array([0.0, cam.a + 0.5 * cam.b, 2 * cam.a + cam.b, 3 * cam.a + 1.5 * cam.b])
    p0, _, _ = C.neutral_frame(cam, mids, race.outer_offset)
    p1, _, _ = C.neutral_frame(cam, mids + ds, race.outer_offset)
    measured = 0.5 * np.hypot(*(p1 - p0).T) / ds
    assert np.allclose(measured, B.centre_speeds(race), rtol=1e-6)


@settings(max_examples=25, deadline=None)
@given(cam_inputs(), BALL_D, st.floats(0.0, 1.0))
def test_positions_match_a_stepped_simulation(args, d, phase):
    """The exact piecewise inverse agrees with small explicit steps of dS = speed(segment of S) dt."""
    race = _race(args, d)
    path = race.centre_path
    speeds = B.centre_speeds(race)
    steps, dt = 2000, 0.05
    s = np.array([phase * path.perimeter])
    for _ in range(steps):
        _, _, seg = C.neutral_frame(path, s)
        s = s + speeds[seg] * dt
    exact = B.positions(race, [phase * path.perimeter], [steps * dt])[0]
    # each boundary crossed costs the stepping at most one step at the other segment's speed
    crossings = math.ceil(steps * dt * float(speeds.max()) / path.b) * 4 + 4
    assert abs(exact[0] - s[0]) < crossings * dt * float(np.ptp(speeds)) + 1e-9


@settings(max_examples=40, deadline=None)
@given(cam_inputs(), BALL_D, st.floats(0.0, 1.0), st.integers(0, 6))
def test_no_pinch_at_any_step(args, d, phase, extra):
    """Balls put in the middle of their pockets, at any phase, stay within the computed play at every
    one of 720 steps of a full wave-generator turn; and neighbours never touch."""
    race = _race(args, d, extra=extra)
    path = race.centre_path
    _, zc, zf, _ = args
    travel = B.input_turn_travel(race, zc, zf, 720)
    err = B.pocket_errors(race, phase * path.perimeter, travel)
    play = B.pocket_half_play(race, 0.0)
    assert np.abs(err).max() <= play + 1e-9
    assert play > 0.0  # the balls do bunch and spread between arcs AB and BC
    s = B.positions(race, phase * path.perimeter + np.arange(race.count) * path.perimeter / race.count, travel)
    gaps = np.diff(np.hstack([s, s[:, :1] + path.perimeter]), axis=1)
    assert gaps.min() >= path.perimeter / race.count - 2.0 * play - 1e-9


def test_the_bound_is_reached():
    """The pocket play is not a loose bound: some phase brings a ball within 1 % of it."""
    race = _race((90.0, 82, 80, 1.0), 5.0)
    travel = B.input_turn_travel(race, 82, 80, 4000) * 3.0
    worst = max(np.abs(B.pocket_errors(race, ph, travel)).max()
                for ph in np.linspace(0.0, race.centre_path.perimeter, 64, endpoint=False))
    assert worst > 0.99 * B.spacing_variation(race)


@given(st.floats(20.0, 200.0), st.floats(0.3, 3.0), BALL_D)
def test_cage_ratio_circular_limit(df, wall, d):
    """delta -> 0: the cage turns at r_out / (r_in + r_out) of the flex's rotation relative to the cam;
    the four-arc value converges to it linearly in delta."""
    ratios = []
    for delta in (1e-3, 1e-4):
        race = B.ball_race(C.four_arc_cam_of_delta(df, delta), wall, d, 0.0, 10)
        ratios.append(B.cage_ratio(race))
    closed = B.cage_ratio_circular(0.5 * df, -0.5 * wall, d)
    assert abs(ratios[1] - closed) < 0.2 * abs(ratios[0] - closed) + 1e-12
    assert abs(ratios[1] - closed) < 1e-6
    # in the fixed frame: 1 - rho i (about half the input speed, the textbook cage of an inner-driven bearing)
    race = B.ball_race(C.four_arc_cam_of_delta(df, 1e-6), wall, d, 0.0, 10)
    assert abs(B.cage_turns_per_input_turn(race, 82, 80) - (1.0 - closed * 82 / 80)) < 1e-6


def test_default_design_figures():
    """The default drive (df 90, 82/80, lambda 1, wall 1) with 5 mm balls: figures the README states."""
    race = B.ball_race(C.four_arc_cam(90.0, 82, 80, 1.0), 1.0, 5.0, 0.0, 12)
    assert B.least_count(race) == math.ceil(race.centre_path.perimeter / race.centre_path.a)
    assert 0.52 < B.cage_ratio(race) < 0.54
    assert 0.01 < B.spacing_variation(race) < 0.1


@given(st.floats(0.0, 6.0), st.floats(0.5, 2.0))
def test_groove_profile(z, d):
    """The race: bottom at the groove offset, never past the lip, conformity arc then a 40 deg flank."""
    r = 0.54 * d
    t = B.surface_offset(np.array([z, 3.0]), 3.0, -2.0, r, 40.0, 0.25 * d)
    assert t[1] == -2.0
    assert -2.0 <= t[0] <= -2.0 + 0.25 * d + 1e-12
    dz = 1e-6
    slope = (B.surface_offset(z + dz, 3.0, -2.0, r, 40.0, 0.25 * d) - B.surface_offset(z, 3.0, -2.0, r, 40.0,
                                                                                       0.25 * d)) / dz
    assert abs(slope) <= math.tan(math.radians(40.0)) + 1e-4
