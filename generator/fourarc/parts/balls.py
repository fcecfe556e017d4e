"""The rolling wave generator's printed parts: the grooved four-arc cam's sections and the ball cage.

``bearing = "balls"``: ``ball_count`` loose balls (``ball_size``, params/bearings.py) run in a
circular-race groove round the four-arc cam (its path the four-arc offset inward by wall/2 + d +
ball_fit/2, :mod:`fourarc.geometry.balls`) and roll on the flex bore, which is the outer race.

Choices, stated:

- Groove: a circular race of conformity :data:`CONFORMITY` (race radius 0.54 d; steel bearings
  use 0.515-0.53: a printed race's 0.1-0.2 mm layer steps and shrink would pinch a ball in a
  closer race), up to :data:`~fourarc.parts.frame.CHAMFER_DEG` from its bottom, then tangent
  flanks at that angle to a lip :data:`GROOVE_DEPTH` d deep: the upper flank overhangs 40 deg, so
  the cam prints standing without supports.
- Cage: a thin ring (:data:`CAGE_THICKNESS` d, at least :data:`CAGE_MIN_THICKNESS`) printed round
  on the ball-centre path's perimeter, so it is inextensible along the path and bends onto the
  four-arc like the flex spline. One window per ball through the ring: a flat floor, upright
  sides and a 40-deg gable roof (no overhang past 45 deg, no bridge), wide enough for the ball's
  drift along the path (:func:`fourarc.geometry.balls.spacing_variation`) plus
  :data:`POCKET_MARGIN`. Axial retention: the groove holds the balls (the flex bore holds them in
  the groove), and the balls hold the cage through the windows' floors and roofs.
- Assembly: slide the cage over the cam (it bends onto the lips' four-arc), drop the balls into
  the windows from outside (they rest in the groove), then push the flex spline on over them.

Lengths in mm.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Polygon as ShapelyPolygon

from ..geometry import balls as balls_mod
from ..geometry import cam as cam_mod
from ..geometry.design import Design
from ..geometry.plane import sorted_union
from ..params.bearings import BALLS
from ..params.schema import ParamError
from . import csg
from .mesh import stack_mesh, subtract

#: Race radius over ball diameter (groove conformity), for a printed plastic race.
CONFORMITY = 0.54
#: Lip height over the groove bottom, in ball diameters.
GROOVE_DEPTH = 0.25
#: The groove's flanks and the windows' roofs lean at most this from vertical, degrees.
FLANK_DEG = 40.0
#: Play of a ball in its window beyond its drift along the path, each side, and axially (mm).
POCKET_MARGIN = 0.25
#: Least web of cage between neighbouring windows and above and below them (mm).
CAGE_WEB = 1.0
#: Cage ring radial thickness in ball diameters, and its least thickness (two 0.4 mm perimeters), mm.
CAGE_THICKNESS = 0.24
CAGE_MIN_THICKNESS = 0.8
#: Layers of the groove's loft.
GROOVE_LAYERS = 24


@dataclass(frozen=True)
class Cage:
    """The ball cage as printed (round), mm; ``z_ball`` is the ball centres' height in its frame."""

    mid_radius: float
    thickness: float
    height: float
    z_ball: float
    window_width: float     # along the path (tangential)
    window_floor: float     # window floor below the ball centre
    window_apex: float      # roof apex above the ball centre
    roof_start: float       # height of the sides' top above the ball centre
    count: int

    @property
    def web(self) -> float:
        """Cage left between neighbouring windows along the mid-circle, mm."""
        return 2.0 * math.pi * self.mid_radius / self.count - self.window_width


def race_of(design: Design) -> balls_mod.BallRace:
    """The design's ball set on its wave-generator four-arc."""
    p = design.params
    return balls_mod.ball_race(design.wave_cam, p.wall, BALLS[p.ball_size].diameter, p.ball_fit, p.ball_count)


def cage_of(design: Design) -> Cage:
    """The cage's sizes (see the module's choices)."""
    race = race_of(design)
    d = race.ball_d
    r = 0.5 * d
    half = 0.5 * d + balls_mod.pocket_half_play(race, POCKET_MARGIN)
    floor = r + POCKET_MARGIN
    a = math.radians(FLANK_DEG)
    # roof lines leave the sides at roof_start, rising at (90 - FLANK_DEG) deg: the ball + margin clears them
    roof_start = max(0.0, (r + POCKET_MARGIN - half * math.cos(a)) / math.sin(a))
    apex = roof_start + half / math.tan(a)
    height = floor + apex + 2.0 * CAGE_WEB
    return Cage(mid_radius=design.cam.R + race.centre_offset, thickness=max(CAGE_MIN_THICKNESS, CAGE_THICKNESS * d),
                height=height, z_ball=CAGE_WEB + floor, window_width=2.0 * half, window_floor=floor,
                window_apex=apex, roof_start=roof_start, count=race.count)


def check(design: Design, hub_d: float) -> None:
    """ParamError (naming the parameter) when the balls cannot run: too big for the cam (and its
    set-screw hub of diameter ``hub_d``, mm), too few, too many for the path, or a band too narrow
    to hold them and their cage."""
    p = design.params
    race = race_of(design)
    inner = race.groove_path.short_radius
    bore = 0.5 * p.shaft_diameter + p.shaft_fit
    if inner - bore < 3.0 or 0.5 * hub_d > inner - 1.0:
        raise ParamError("ball_size", f"{race.ball_d:g} mm balls put the groove bottom at {inner:.1f} mm on the "
                         f"short axis, leaving under 3 mm of cam round the {2 * bore:.1f} mm bore (or the set-screw "
                         "hub); use smaller balls or a larger df")
    least = balls_mod.least_count(race)
    if p.ball_count < least:
        raise ParamError("ball_count", f"{p.ball_count} balls leave an arc AB with fewer than two; use at least "
                         f"{least} (spacing at most pi R0'/4 = {race.centre_path.a:.1f} mm on the ball path)")
    cage = cage_of(design)
    if cage.web < CAGE_WEB:
        most = math.floor(2.0 * math.pi * cage.mid_radius / (cage.window_width + CAGE_WEB))
        raise ParamError("ball_count", f"{p.ball_count} balls of {race.ball_d:g} mm in {cage.window_width:.2f} mm "
                         f"windows do not fit the {race.centre_path.perimeter:.1f} mm ball path with "
                         f"{CAGE_WEB:g} mm of cage between them (at most {most})")
    if cage.height > p.band_width:
        raise ParamError("band_width", f"{p.band_width:g} mm does not hold the {race.ball_d:g} mm balls' "
                         f"{cage.height:.1f} mm cage under the flex band (needs >= {cage.height:.1f} mm)")


def groove_z(design: Design) -> float:
    """Height of the ball centres above the cam's lower face (mm): the band's middle."""
    return 0.5 * design.params.band_width


def cam_sections(design: Design, bore: ShapelyPolygon, segments: int) -> list[tuple]:
    """The grooved cam as :func:`~fourarc.parts.mesh.stack_mesh` layers from z = 0 to band_width: the
    lips' prisms and the race's lofts, each an outline at the groove profile's offset
    (:func:`fourarc.geometry.balls.surface_offset`) sampled on the same normals, less ``bore``."""
    p = design.params
    race = race_of(design)
    cam = design.wave_cam
    d = race.ball_d
    zc, depth = groove_z(design), GROOVE_DEPTH * d
    radius = CONFORMITY * d
    a = math.radians(FLANK_DEG)
    half = radius * math.sin(a) + (depth - radius * (1.0 - math.cos(a))) / math.tan(a)  # groove half-width
    L = cam.perimeter
    s = sorted_union(np.linspace(-cam.a, L - cam.a, segments, endpoint=False),
                   [cam.a, cam.a + cam.b, 3 * cam.a + cam.b])  # the fourth, 3a + 2b, is the start -a
    s = s[np.concatenate([[True], np.diff(s) > 1e-3])]  # a junction next to a sample would be a sliver edge
    z = np.linspace(zc - half, zc + half, GROOVE_LAYERS + 1)
    t = balls_mod.surface_offset(z, zc, race.groove_offset, radius, FLANK_DEG, depth)
    hole = [np.asarray(bore.exterior.coords)[:-1]]

    def poly(offset: float) -> ShapelyPolygon:
        return ShapelyPolygon(cam_mod.neutral_frame(cam, s, offset)[0], hole)

    lip = poly(race.groove_offset + depth)
    shapes = [poly(float(x)) for x in t]
    layers: list[tuple] = [(0.0, float(z[0]), lip)]
    layers += [(float(z0), float(z1), lo, up) for z0, z1, lo, up in zip(z[:-1], z[1:], shapes[:-1], shapes[1:])]
    layers.append((float(z[-1]), p.band_width, lip))
    return layers


def _window(cage: Cage, angle: float, r0: float, r1: float) -> csg.Window:
    """One window: the pentagon (floor, sides, gable roof) in the plane tangent at ``angle``, swept
    from radius r0 to r1."""
    w = 0.5 * cage.window_width
    zb = cage.z_ball
    uz = np.array([(-w, zb - cage.window_floor), (w, zb - cage.window_floor), (w, zb + cage.roof_start),
                   (0.0, zb + cage.window_apex), (-w, zb + cage.roof_start)])
    return csg.Window(uz, angle, r0, r1)


def window_mesh(window: csg.Window) -> tuple[np.ndarray, np.ndarray]:
    """The window's prism as a closed mesh (outward winding)."""
    v = np.vstack([window.points(window.r0), window.points(window.r1)])
    n = len(window.profile)
    i = np.arange(n)
    j = (i + 1) % n
    sides = np.vstack([np.column_stack([i, j + n, j]), np.column_stack([i, i + n, j + n])])
    k = np.arange(1, n - 1)
    near = np.column_stack([np.zeros(n - 2, int), k, k + 1])
    far = near[:, ::-1] + n
    faces = np.vstack([sides, near, far])
    # orient outward: flip everything if the signed volume came out negative
    a3, b3, c3 = (v[faces[:, q]] for q in range(3))
    if np.einsum("ij,ij->i", a3, np.cross(b3, c3)).sum() < 0.0:
        faces = faces[:, ::-1]
    return v, faces.astype(np.int64)


def ball_cage(design: Design, lay) -> csg.Part:  # noqa: ANN001 - drive.Layout (drive imports this module)
    """The ball cage, printed standing: a round ring with one window per ball (one polyhedron)."""
    p = design.params
    cage = cage_of(design)
    fn = max(p.fn, 4 * cage.count)
    r_in, r_out = cage.mid_radius - 0.5 * cage.thickness, cage.mid_radius + 0.5 * cage.thickness
    ring = (csg.circle_points(2.0 * r_out, fn), (csg.circle_points(2.0 * r_in, fn),))
    vertices, faces = stack_mesh([(0.0, cage.height, ShapelyPolygon(ring[0], ring[1]))])
    cuts = tuple(_window(cage, 2.0 * math.pi * (k + 0.5) / cage.count, r_in - 1.0, r_out + 1.0)
                 for k in range(cage.count))
    windows = [window_mesh(w) for w in cuts]
    offsets = np.cumsum([0] + [len(v) for v, _ in windows[:-1]])
    cut = (np.vstack([v for v, _ in windows]), np.vstack([f + o for (_, f), o in zip(windows, offsets)]))
    vertices, faces = subtract((vertices, faces), cut)
    layers = (csg.Prism(0.0, cage.height, ring[0], ring[1]),)
    ball = BALLS[p.ball_size]
    return csg.Part("ball_cage", f"ball cage ({cage.count} x {ball.what})",
                    csg.Mesh("ball_cage", vertices, faces, layers, cuts),
                    notes=(f"Printed round; it bends onto the ball path (cage turns {cage_speed(design):.4f} per "
                           "input turn).",), color="khaki")


def cage_speed(design: Design) -> float:
    """Cage turns per wave-generator turn, circular spline fixed (:func:`fourarc.geometry.balls.cage_turns_per_input_turn`)."""
    p = design.params
    return balls_mod.cage_turns_per_input_turn(race_of(design), p.zc, p.zf)


def cage_z(design: Design) -> float:
    """Height of the cage's lower face above the cam's lower face (mm): its ball centres on the groove's."""
    return groove_z(design) - cage_of(design).z_ball
