"""The rolling wave generator: loose balls between a grooved four-arc cam and the flex bore.

Frame: the wave generator's (long axis on x), as :mod:`fourarc.geometry.cam`.
Offsets t are normal to the design four-arc (the flex neutral line), outward
positive; an offset of the four arcs is four arcs about the same centres with
radii R0 + t, R1 + t and perimeter pi (df + 2 t) (eqs 5-11), so every path
here stays closed-form.

Radial stack at every normal (the same rule as the perimeter-matched printed
cam, :mod:`fourarc.geometry.fits`): the flex bore (outer race) at
t_o = -(wall/2 + ball_fit/2), the ball centres at t_o - d/2, the groove bottom
(inner race contact) at t_o - d. At ``ball_fit = 0`` the flex neutral line
is the design four-arc.

Kinematics (rigid balls, rolling without slip). In the wave-generator frame
the cam is still and the flex material moves along its neutral line at speed
v; on a segment of neutral radius R_s it turns about that segment's centre at
v / R_s, so the bore surface (radius R_s + t_o) moves at v (R_s + t_o) / R_s.
A ball rolling between a still and a moving surface has its centre at half
the moving surface's speed: dS/dt = v (R_s + t_o) / (2 R_s), S the arc length
along the ball-centre path. That speed differs between arcs AB (R0) and BC
(R1), so the balls bunch and spread along the path while the cage -- a thin
inextensible ring on the same path -- moves at one speed.

Circular limit (delta -> 0, R0 = R1 = R): the cage turns, relative to the
cam, at rho = r_out / (r_in + r_out) of the flex's relative rotation, with
r_out = R + t_o (outer race) and r_in = r_out - d (inner race): the textbook
cage ratio of a ball bearing with its inner ring held.

Lengths in mm, angles in radians, time in mm of flex neutral-line travel
(v = 1). Pure functions, vectorised over numpy arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .cam import FourArcCam, neutral_frame

#: Radii of the four segments (0: about (E, 0), 1: about (0, -E), 2: about (-E, 0), 3: about (0, E)).
_SEGMENT_RADIUS = ("R0", "R1", "R0", "R1")


@dataclass(frozen=True)
class BallRace:
    """The ball set of a rolling wave generator (mm)."""

    neutral: FourArcCam   # the design four-arc, the flex neutral line
    wall: float           # flex wall thickness
    ball_d: float         # ball diameter
    fit: float            # diametral clearance of the balls between groove and flex bore
    count: int            # number of balls

    @property
    def outer_offset(self) -> float:
        """Offset of the outer race (the flex bore): -(wall/2 + fit/2)."""
        return -(0.5 * self.wall + 0.5 * self.fit)

    @property
    def centre_offset(self) -> float:
        """Offset of the ball centres: the outer race less the ball radius."""
        return self.outer_offset - 0.5 * self.ball_d

    @property
    def groove_offset(self) -> float:
        """Offset of the groove bottom (inner race contact): the outer race less the ball diameter."""
        return self.outer_offset - self.ball_d

    @property
    def centre_path(self) -> FourArcCam:
        """The ball-centre path: the four-arc offset by :attr:`centre_offset` (eqs 5-11)."""
        return self.neutral.offset(self.centre_offset)

    @property
    def groove_path(self) -> FourArcCam:
        """The groove bottom: the four-arc offset by :attr:`groove_offset` (eqs 5-11)."""
        return self.neutral.offset(self.groove_offset)


def ball_race(neutral: FourArcCam, wall: float, ball_d: float, fit: float, count: int) -> BallRace:
    """The ball set on a design four-arc (see :class:`BallRace`)."""
    return BallRace(neutral, wall, ball_d, fit, count)


def segment_lengths(path: FourArcCam) -> NDArray:
    """Lengths of the four segments of a four-arc path, from A's segment on: (2a, b, 2a, b) (eq 10)."""
    return np.array([2.0 * path.a, path.b, 2.0 * path.a, path.b])


def centre_speeds(race: BallRace) -> NDArray:
    """Ball-centre speed along the centre path on each segment, per unit flex neutral speed.

    Half the bore surface's speed (rolling between a still cam and the moving bore):
    (R_s + t_o) / (2 R_s) for segment radius R_s = R0 or R1.
    """
    radii = np.array([getattr(race.neutral, n) for n in _SEGMENT_RADIUS])
    return 0.5 * (radii + race.outer_offset) / radii


def _knots(race: BallRace) -> tuple[NDArray, NDArray]:
    """Arc length u along the centre path (0 at the start of segment 0) and the time a ball
    started at u = 0 takes to reach it, at the five segment boundaries (tau is piecewise linear)."""
    lengths = segment_lengths(race.centre_path)
    u = np.concatenate([[0.0], np.cumsum(lengths)])
    tau = np.concatenate([[0.0], np.cumsum(lengths / centre_speeds(race))])
    return u, tau


def ball_period(race: BallRace) -> float:
    """Time (mm of neutral travel) for a ball to go once round the cam."""
    return float(_knots(race)[1][-1])


def cage_ratio(race: BallRace) -> float:
    """Cage rotation relative to the cam per flex rotation relative to the cam (both in the cam frame).

    The flex goes round in pi df of travel, a ball (and the cage) in :func:`ball_period`.
    """
    return race.neutral.perimeter / ball_period(race)


def cage_ratio_circular(R: float, outer_offset: float, ball_d: float) -> float:
    """The delta -> 0 limit of :func:`cage_ratio`: r_out / (r_in + r_out), r_out = R + t_o, r_in = r_out - d."""
    r_out = R + outer_offset
    return r_out / (2.0 * r_out - ball_d)


def cage_turns_per_input_turn(race: BallRace, zc: int, zf: int) -> float:
    """Cage turns per wave-generator turn in the fixed frame (circular spline fixed).

    The flex turns by psi = -phi Zc / Zf relative to the cam, the cage by rho psi,
    so in the fixed frame by phi (1 - rho Zc / Zf).
    """
    return 1.0 - cage_ratio(race) * zc / zf


def _u_of_s(path: FourArcCam, s: NDArray) -> NDArray:
    """Arc length from the start of segment 0 (at -a) for cam arc length s (0 at A)."""
    return np.mod(np.asarray(s, float) + path.a, path.perimeter)


def positions(race: BallRace, start_s: ArrayLike, travel: ArrayLike) -> NDArray:
    """Arc length (0 at A, unwrapped) of each ball along the centre path after each flex travel.

    ``start_s`` (k,) the balls' starting arc lengths, ``travel`` (n,) the flex neutral-line travel
    (mm, v t). Returns (n, k): the inverse of the piecewise-linear travel time, exact.
    """
    path = race.centre_path
    u_k, tau_k = _knots(race)
    L, T = path.perimeter, tau_k[-1]
    s0 = np.asarray(start_s, float)
    u0 = _u_of_s(path, s0)
    t0 = np.interp(u0, u_k, tau_k)
    t = t0[None, :] + np.asarray(travel, float)[:, None]
    laps = np.floor(t / T)
    u = laps * L + np.interp(t - laps * T, tau_k, u_k)
    return u - u0[None, :] + s0[None, :]


def deviation(race: BallRace, u: ArrayLike) -> NDArray:
    """D(u) = u - w tau(u): how far a ball that started at the start of segment 0 is ahead of cage
    material that started with it (w = L / T the cage speed), at centre-path arc length u (mm)."""
    u_k, tau_k = _knots(race)
    L, T = u_k[-1], tau_k[-1]
    u = np.mod(np.asarray(u, float), L)
    return u - (L / T) * np.interp(u, u_k, tau_k)


def spacing_variation(race: BallRace) -> float:
    """Peak-to-peak of :func:`deviation` (mm): D is piecewise linear, so its extrema are at the knots.

    A ball started in the middle of its pocket never gets further than this from it, whatever the
    phase it was put in at: |D(u) - D(u0)| <= max D - min D.
    """
    u_k, _ = _knots(race)
    d = deviation(race, u_k[:-1])
    return float(d.max() - d.min())


def pocket_half_play(race: BallRace, margin: float) -> float:
    """Tangential play each side of a ball in its cage pocket (mm): the spacing variation plus ``margin``."""
    return spacing_variation(race) + margin


def cage_positions(race: BallRace, start_s: ArrayLike, travel: ArrayLike) -> NDArray:
    """Pocket centres (arc length along the centre path) after each travel: the cage moves at L / T."""
    path = race.centre_path
    speed = path.perimeter / ball_period(race)
    return np.asarray(start_s, float)[None, :] + speed * np.asarray(travel, float)[:, None]


def pocket_errors(race: BallRace, phase: float, travel: ArrayLike) -> NDArray:
    """Ball minus pocket centre (mm along the path), (n, count), balls put in the middle of equally
    spaced pockets with the first at arc length ``phase`` (mm from A)."""
    path = race.centre_path
    start = phase + np.arange(race.count) * path.perimeter / race.count
    return positions(race, start, travel) - cage_positions(race, start, travel)


def input_turn_travel(race: BallRace, zc: int, zf: int, steps: int) -> NDArray:
    """Flex neutral-line travel at ``steps + 1`` equal steps of one wave-generator turn (mm):
    R |psi| with psi = 2 pi Zc / Zf per turn."""
    return np.linspace(0.0, race.neutral.R * 2.0 * math.pi * zc / zf, steps + 1)


def ball_points(race: BallRace, s: ArrayLike) -> NDArray:
    """Ball centres (n, 2) at centre-path arc lengths s (mm from A)."""
    points, _, _ = neutral_frame(race.centre_path, np.asarray(s, float))
    return points


def ball_polar_angles(race: BallRace, s: ArrayLike) -> NDArray:
    """Polar angles (rad) of the ball centres at centre-path arc lengths s."""
    p = ball_points(race, np.ravel(s))
    return np.arctan2(p[:, 1], p[:, 0]).reshape(np.shape(s))


def least_count(race: BallRace) -> int:
    """The fewest balls that keep two on each half arc AB at every phase: spacing at most a (= pi R0' / 4)
    on the centre path, so each lobe's loaded arc (the long axis +-45 deg) always carries two balls."""
    path = race.centre_path
    return math.ceil(path.perimeter / path.a - 1e-9)


def surface_offset(z: ArrayLike, z_centre: float, groove_offset: float, radius: float, flank_deg: float,
                   depth: float) -> NDArray:
    """The grooved cam's surface offset from the neutral line at height z (mm): a circular race.

    The race is an arc of ``radius`` (the ball's conformity times its diameter) whose bottom is at
    ``groove_offset`` and height ``z_centre``, up to ``flank_deg`` from its bottom either way, then a
    tangent flank at that angle from vertical out to the lip ``depth`` above the bottom: the upper
    flank faces down at no more than ``flank_deg``, so the cam prints standing without supports.
    """
    dz = np.abs(np.asarray(z, float) - z_centre)
    a = math.radians(flank_deg)
    z_tan = radius * math.sin(a)
    arc = groove_offset + radius - np.sqrt(np.maximum(radius ** 2 - np.minimum(dz, z_tan) ** 2, 0.0))
    flank = groove_offset + radius * (1.0 - math.cos(a)) + (dz - z_tan) * math.tan(a)
    return np.minimum(np.where(dz <= z_tan, arc, flank), groove_offset + depth)
