"""A circular spline conjugate to the flex teeth: each tooth space is the envelope of a flex tooth's motion.

In the circular spline's frame the wave generator turns by phi and the flex
spline by phi + psi, psi = -phi Zc/Zf (:func:`fourarc.geometry.cam.flex_rotation`).
The space a flex tooth cell sweeps there is what a gear shaper would cut, so
a ring with exactly those spaces cannot interfere (up to the sweep's sampling,
bounded below). The construction:

- Sweep one cell (tooth 0) over one lobe, phi in [-pi Zf/(2 Zc), pi Zf/(2 Zc)]
  (the tooth runs from one short axis to the other, s in [-L/4, L/4]), keeping
  the poses that reach the circular spline's tip circle minus the clearance.
- Fold: tooth k at psi is tooth 0 at psi + 2 pi k/Zf turned by 2 pi k/Zc, and
  the other lobe is this one turned by (Zc - Zf)/2 whole pitches, so the whole
  ring is this one space repeated every 2 pi/Zc (checked against a brute-force
  union in the tests). The sweep is symmetric about the space's axis (the
  motion at -phi mirrors that at phi), which is enforced exactly.
- Scallops: consecutive poses are joined by the convex hull of the tooth's
  cap (the convex part above the pitch circle), so sharp tip corners leave
  scallops of order step^2 instead of order step; poses are chosen so that no
  vertex moves more than :data:`STEP_MM` between them.
- The bore is nominal: the printed ring is it opened by the clearance
  (:func:`fourarc.geometry.outlines.printed_circular_outline`).
- Simplified to :data:`SIMPLIFY_MM` (Douglas-Peucker).

Everything depends only on a :class:`SweepSpec` (the cam, the flex teeth and the
tooth counts), on which the bore is cached. Lengths in mm, angles in radians; pure.

The dynamic spline (pancake layout, :func:`dynamic_spec`) is the same sweep against
a ring of Zr = Zf teeth. Derivation: a ring of Zr teeth that the flex meshes with
turns, relative to the wave generator, by -phi (its frame), while the flex slides
along the neutral line by psi = -phi Zr/Zf (eqs 12-20: one ring tooth passes per
flex tooth). For the circular spline Zr = Zc. The dynamic spline turns with the
flex's net rotation, so in its frame psi = -phi: Zr = Zf, and the tooth's motion
there is only the wave's radial and tangential excursion (over phi = pi it comes
back onto itself). The fold still holds: the other lobe is this one turned by
(Zr - Zf)/2 = 0 pitches.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import shapely
import shapely.ops
from numpy.typing import NDArray

from .. import cache
from . import cam as cam_mod
from . import teeth as teeth_mod
from .flexcell import Body, FlexCellSpec, flex_cell, open_run
from .plane import rotate, sorted_union

__all__ = ["Body", "SweepSpec", "bore_outline", "conjugate_space", "dynamic_spec", "flex_cell", "open_run",
           "tip_radius"]

#: Largest vertex displacement between consecutive sweep poses, mm.
STEP_MM = 0.01
#: Douglas-Peucker tolerance of the generated outline, mm (about 1 um).
SIMPLIFY_MM = 0.001
#: Radial gap between the circular spline's tip circle and the flex tips at the short axis, in modules.
TIP_MARGIN_MODULES = 0.1
#: Dense pose samples per lobe from which the sweep poses are picked.
_DENSE_POSES = 6001


@dataclass(frozen=True)
class SweepSpec:
    """What the conjugate ring depends on: the flex cell (cam and flex teeth) and the tooth counts.

    ``zc`` is the teeth of the ring being cut: Zc for the circular spline, Zf for the
    dynamic spline (:func:`dynamic_spec`); the cam in ``cell`` is the design's either way.
    """

    cell: FlexCellSpec
    zc: int
    zf: int

    @property
    def cam(self) -> cam_mod.FourArcCam:
        return self.cell.cam

    @property
    def Rc(self) -> float:
        """Circular-spline pitch radius mt Zc / 2 (section 3.1)."""
        return 0.5 * self.cell.teeth.module * self.zc


def dynamic_spec(spec: SweepSpec) -> SweepSpec:
    """The dynamic spline's sweep (pancake layout): the same flex cell and cam against a ring of Zf teeth.

    In that ring's frame the flex has no net rotation: psi = -phi Zf/Zf = -phi
    (eqs 12-20 with Zr = Zf, module docstring), so the envelope is cut by the wave
    alone; everything else (pose picking, scallop hulls, fold, simplification) is
    the circular spline's construction.
    """
    return SweepSpec(spec.cell, spec.zf, spec.zf)


def _cap(spec: SweepSpec, local: NDArray) -> NDArray:
    """The tooth's points above the pitch circle of its equivalent gear: convex for both forms."""
    r = np.hypot(local[:, 0], local[:, 1] + spec.cam.R0)
    return local[r >= spec.cell.form.pitch_radius]


def tip_radius(spec: SweepSpec) -> float:
    """The circular spline's tip circle (mm): the flex tips' lowest path, at the short axis, plus a margin.

    The flex tooth's outermost point is innermost at the short axis; the
    margin is :data:`TIP_MARGIN_MODULES` modules.
    """
    quarter = 0.25 * spec.cam.perimeter
    s = quarter + np.linspace(-0.5, 0.5, 201) * spec.cam.perimeter / spec.zf
    placed = teeth_mod.place(spec.cell.local, *cam_mod.neutral_frame(spec.cam, s)[:2])
    return float(np.hypot(placed[..., 0], placed[..., 1]).max(axis=1).min()) + TIP_MARGIN_MODULES * spec.cell.teeth.module


def lobe_poses(spec: SweepSpec, wg_angles: NDArray, local: NDArray) -> NDArray:
    """A local outline of flex tooth 0 in the ring's frame at wave-generator angles phi.

    Shape (len(phi), n, 2): placed on the four-arc line at s = R psi, psi = -phi Zr/Zf
    (Zr = ``spec.zc``: Zc for the circular spline, Zf for the dynamic spline), then
    turned by phi (the wave generator's frame turns by phi against the ring).
    """
    psi = cam_mod.flex_rotation(wg_angles, spec.zc, spec.zf)
    points, normals, _ = cam_mod.neutral_frame(spec.cam, spec.cam.R * psi)
    return rotate(teeth_mod.place(local, points, normals), np.asarray(wg_angles)[:, None])


def swept_space(spec: SweepSpec, wg_angles: NDArray | None = None, hulls: bool = True
                ) -> shapely.Polygon | shapely.MultiPolygon:
    """The region tooth cell 0 sweeps over one lobe in the circular spline's frame.

    ``wg_angles`` overrides the pose selection (for tests); by default poses are
    picked from a dense lobe so that no vertex moves more than :data:`STEP_MM`,
    among the poses reaching the tip circle. ``hulls`` joins consecutive poses
    by their caps' convex hull (see the module docstring).
    """
    cell = flex_cell(spec.cell).polygon
    cap = _cap(spec, spec.cell.local)
    if wg_angles is None:
        lobe = 0.5 * math.pi * spec.zf / spec.zc
        dense = np.linspace(-lobe, lobe, _DENSE_POSES)
        xy = lobe_poses(spec, dense, cell)
        radius = np.hypot(xy[..., 0], xy[..., 1]).max(axis=1)
        reach = radius >= tip_radius(spec) - 0.05 * spec.cell.teeth.module
        step = np.diff(xy, axis=0)  # per coordinate: the same sums as np.linalg.norm, without its strided reduce
        move = np.sqrt(step[..., 0] * step[..., 0] + step[..., 1] * step[..., 1]).max(axis=1)
        travelled = np.concatenate([[0.0], np.cumsum(np.where(reach[1:] | reach[:-1], move, 0.0))])
        pick = np.flatnonzero(np.diff(np.floor(travelled / STEP_MM), prepend=-1.0) > 0)
        # the deepest poses (the long axis, phi = 0, and any local maximum of reach) bound the space's
        # bottom, where the tip's path turns: a chord between poses either side would cut it short
        peaks = 1 + np.flatnonzero((radius[1:-1] >= radius[:-2]) & (radius[1:-1] >= radius[2:]))
        pick = sorted_union(pick, np.concatenate([[0, dense.size // 2, dense.size - 1], peaks]))
        pick = pick[reach[pick] | np.roll(reach, 1)[pick] | np.roll(reach, -1)[pick]]
        wg_angles = dense[pick]
    pieces = shapely.polygons(lobe_poses(spec, wg_angles, cell))
    if hulls and len(wg_angles) > 1:
        caps = lobe_poses(spec, wg_angles, cap)
        # a hull is of its point set: a line through the points gives GEOS the same set, without a point object each
        joins = shapely.convex_hull(shapely.linestrings(np.concatenate([caps[:-1], caps[1:]], axis=1)))
        pieces = np.concatenate([pieces, joins])
    swept = shapely.union_all(pieces)
    return shapely.union(swept, shapely.transform(swept, lambda xy: xy * [1.0, -1.0]))  # exact mirror symmetry


def fold(zc: int, space: shapely.Geometry, r_tip: float) -> shapely.Polygon:
    """The whole bore from one swept space: the tip disk and the space turned by every pitch 2 pi k/Zc."""
    disk = shapely.Point(0.0, 0.0).buffer(r_tip, quad_segs=max(64, 4 * zc))
    copies = [shapely.transform(space, _turn(2.0 * math.pi * k / zc)) for k in range(zc)]
    return shapely.union_all([disk, *copies])


def _profile(spec: SweepSpec) -> NDArray:
    """The bore's profile across one pitch, angle -pi/Zc to pi/Zc about space 0 (on +x), CCW.

    The same as :func:`fold` cut to one pitch, from the copies that reach it.
    """
    zc = spec.zc
    pitch = 2.0 * math.pi / zc
    space = swept_space(spec)
    r_tip = tip_radius(spec)
    r_big = 2.0 * float(np.hypot(*np.asarray(shapely.get_coordinates(space)).T).max())
    a = np.linspace(-0.5 * pitch, 0.5 * pitch, 65)
    wedge = shapely.Polygon(np.concatenate([[[0.0, 0.0]], r_big * np.stack([np.cos(a), np.sin(a)], -1)]))
    extent = float(np.abs(np.arctan2(*np.asarray(shapely.get_coordinates(space))[:, ::-1].T)).max())
    reach = int(math.ceil(extent / pitch)) + 1
    copies = [shapely.transform(space, _turn(j * pitch)) for j in range(-reach, reach + 1)]
    disk = shapely.Point(0.0, 0.0).buffer(r_tip, quad_segs=max(64, 4 * zc))
    bore = shapely.union_all([disk, *copies]).intersection(wedge)
    if bore.geom_type != "Polygon":
        bore = max(bore.geoms, key=lambda g: g.area)
    ring = np.asarray(shapely.geometry.polygon.orient(bore, 1.0).exterior.coords)[:-1]
    ang = np.arctan2(ring[:, 1], ring[:, 0])
    off_edge = (np.hypot(ring[:, 0], ring[:, 1]) > 1e-6) & (np.abs(np.abs(ang) - 0.5 * pitch) > 1e-9)
    run = open_run(ring, off_edge)
    # simplify the +angle half (from the space axis, angle 0, to the tooth axis) and mirror it: exact symmetry
    axis = shapely.LineString([[0.0, 0.0], [r_big, 0.0]])
    line = shapely.LineString(run)
    start = line.project(line.intersection(axis) if not line.intersection(axis).is_empty else shapely.Point(run[0]))
    half = shapely.ops.substring(line, start, line.length)
    half = np.asarray(shapely.simplify(half, SIMPLIFY_MM, preserve_topology=False).coords)
    half[0, 1] = 0.0
    return np.concatenate([half[:0:-1] * [1.0, -1.0], half])


def _turn(angle: float):
    """A shapely transform turning by ``angle`` (rad)."""
    return lambda xy: rotate(xy, angle)


@lru_cache(maxsize=32)
def bore_outline(spec: SweepSpec) -> NDArray:
    """Closed CCW bore outline of the conjugate circular spline (no repeated end point), mm.

    The nominal bore, the bare envelope (what
    :func:`fourarc.geometry.outlines.circular_outline` returns for a conjugate
    design). Space 0 is centred on +x; the ring's material lies outside.
    Read-only and cached on ``spec``: a design differing only in what the
    sweep does not read (title, parts, clearances) reuses it, and a command line run keeps the
    profile on disk (:mod:`fourarc.cache`: keyed on ``spec`` and the code).
    """
    cell = cache.array("conjugate-profile", spec, lambda: _profile(spec))[:-1]  # the last point is the next pitch's first
    turns = 2.0 * math.pi * np.arange(spec.zc) / spec.zc
    out = teeth_mod.drop_repeats(rotate(cell[None, :, :], turns[:, None]).reshape(-1, 2))
    out.setflags(write=False)
    return out


def conjugate_space(spec: SweepSpec) -> teeth_mod.ToothForm:
    """The nominal conjugate space as a :class:`~fourarc.geometry.teeth.ToothForm` (internal-gear bump).

    Its +angle flank from the tooth centre (angle pi/Zc, the tip circle) to the
    space centre (angle 0, the root), in polar form, so that
    :func:`fourarc.geometry.teeth.gear_outline` gives back :func:`bore_outline`.
    """
    zc = spec.zc
    half = math.pi / zc
    bore = bore_outline(spec)
    ang = np.arctan2(bore[:, 1], bore[:, 0])
    side = bore[(ang >= 0.0) & (ang <= half + 1e-12)]
    side = side[np.argsort(-np.arctan2(side[:, 1], side[:, 0]))]  # tooth centre -> space centre
    rho = np.hypot(side[:, 0], side[:, 1])
    return teeth_mod.ToothForm(rho=rho, ang=np.arctan2(side[:, 1], side[:, 0]), pitch_radius=spec.Rc,
                               low_radius=float(rho.min()), high_radius=float(rho.max()), z=float(zc))
