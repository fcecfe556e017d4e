"""A circular spline conjugate to the flex teeth: each tooth space is the envelope of a flex tooth's motion.

In the circular spline's frame the wave generator turns by phi and the flex
spline by phi + psi, psi = -phi Zc/Zf (:func:`fourarc.geometry.cam.flex_rotation`).
The space a flex tooth cell sweeps there is what a gear shaper would cut, so
a ring with exactly those spaces cannot interfere (up to the sweep's sampling,
bounded below). The construction follows the method notes:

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
- Clearance: the printed ring is this nominal bore opened by the whole
  clearance (:func:`fourarc.geometry.outlines.printed_circular_outline`, the
  parts' convention); ``bore_outline(design, c)`` can instead grow the swept
  space by c/2 before folding, which the tests use to check the two agree.
- Simplified to :data:`SIMPLIFY_MM` (Douglas-Peucker).

Lengths in mm, angles in radians; pure functions (results are cached by inputs).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import shapely
import shapely.ops
from numpy.typing import NDArray

from . import cam as cam_mod
from . import outlines
from . import teeth as teeth_mod
from .design import Design

#: Largest vertex displacement between consecutive sweep poses, mm.
STEP_MM = 0.01
#: Douglas-Peucker tolerance of the generated outline, mm (the notes' ~1 um).
SIMPLIFY_MM = 0.001
#: Radial gap between the circular spline's tip circle and the flex tips at the short axis, in modules.
TIP_MARGIN_MODULES = 0.1
#: Dense pose samples per lobe from which the sweep poses are picked.
_DENSE_POSES = 6001
#: Depth of the cell's cut bottom below the root, in modules.
_CELL_BASE_MODULES = 1.0


@dataclass(frozen=True)
class Body:
    """A rigid outline: closed polygon (n, 2) and its material surface, an open polyline (m, 2).

    The polygon's other edges are cuts (cell sides, bottoms), not material boundary.
    """

    polygon: NDArray
    surface: NDArray


def flex_cell(design: Design, clearance: float = 0.0) -> Body:
    """One flex tooth cell in the local (tangent u, normal v) frame, eroded by ``clearance / 2``.

    The tooth (:func:`fourarc.geometry.outlines.flex_tooth_local`) with the root
    land to half a pitch each side (angle pi/Zt on the equivalent gear = L/(2 Zf)
    on the neutral line), as cut from the flex equivalent gear (Zt teeth, pitch
    radius R0 + h, eq 19) about its centre R0 below the neutral line. On arc AB
    that is the flex spline exactly; on arc BC the true land bends about R1,
    which moves the cell's ends by a few um where no tooth engages. Erosion
    keeps the cuts at +-p/2 and rounds the concave root corners.
    """
    R0 = design.cam.R0
    form = design.flex_tooth
    half = math.pi / design.Zt
    low = float(form.rho[0])
    ext = half + 4.0 * clearance / R0  # erode a wider cell, then cut: the cut sides stay put
    tooth = outlines.flex_tooth_local(design)  # u from negative to positive

    def land(a: NDArray) -> NDArray:
        return np.stack([low * np.sin(a), low * np.cos(a) - R0], axis=-1)

    left = land(np.linspace(-ext, -float(form.ang[0]), 8, endpoint=False))
    right = land(np.linspace(float(form.ang[0]), ext, 8)[1:])
    surface = np.concatenate([left, tooth, right])
    base = form.low_radius - R0 - _CELL_BASE_MODULES * design.mt
    if clearance <= 0.0:
        polygon = np.concatenate([surface, [[surface[-1, 0], base], [surface[0, 0], base]]])
        return Body(polygon=teeth_mod.drop_repeats(polygon), surface=surface)
    u_cut = low * math.sin(half)
    wide = shapely.Polygon(np.concatenate([surface, [[surface[-1, 0], base - 1.0], [surface[0, 0], base - 1.0]]]))
    cell = wide.buffer(-0.5 * clearance, quad_segs=4, join_style="round")
    cell = shapely.geometry.polygon.orient(cell.intersection(shapely.box(-u_cut, base, u_cut, 1e3)), 1.0)
    ring = np.asarray(cell.exterior.coords)[:-1]
    on_surface = (np.abs(ring[:, 0]) < u_cut - 1e-9) & (ring[:, 1] > base + 1e-9)
    return Body(polygon=ring, surface=open_run(ring, on_surface, left_to_right=True))


def open_run(ring: NDArray, keep: NDArray, left_to_right: bool = False) -> NDArray:
    """The run of a closed ring's points where ``keep`` holds, plus the cut point at each end.

    Assumes one contiguous run (cyclically).
    """
    if keep.all():
        return ring
    start = int(np.argmax(~keep & np.roll(keep, -1)))  # last cut point before the run
    rolled, kept = np.roll(ring, -start, axis=0), np.roll(keep, -start)
    end = 1 + int(np.argmin(kept[1:]))  # first cut point after the run
    run = rolled[: end + 1]
    if left_to_right and run[0, 0] > run[-1, 0]:
        run = run[::-1]
    return run


def _cap(design: Design, local: NDArray) -> NDArray:
    """The tooth's points above the pitch circle of its equivalent gear: convex for both forms."""
    r = np.hypot(local[:, 0], local[:, 1] + design.cam.R0)
    return local[r >= design.flex_tooth.pitch_radius]


def tip_radius(design: Design) -> float:
    """The circular spline's tip circle (mm): the flex tips' lowest path, at the short axis, plus a margin.

    The flex tooth's outermost point is innermost at the short axis; the
    margin is :data:`TIP_MARGIN_MODULES` modules.
    """
    tooth = outlines.flex_tooth_local(design)
    quarter = 0.25 * design.cam.perimeter
    s = quarter + np.linspace(-0.5, 0.5, 201) * design.cam.perimeter / design.inputs["zf"]
    placed = teeth_mod.place(tooth, *cam_mod.neutral_frame(design.cam, s)[:2])
    return float(np.hypot(placed[..., 0], placed[..., 1]).max(axis=1).min()) + TIP_MARGIN_MODULES * design.mt


def lobe_poses(design: Design, wg_angles: NDArray, local: NDArray) -> NDArray:
    """A local outline of flex tooth 0 in the circular spline's frame at wave-generator angles phi.

    Shape (len(phi), n, 2): placed on the four-arc line at s = R psi, psi = -phi Zc/Zf,
    then turned by phi (the wave generator's frame turns by phi against the circular spline).
    """
    p = design.inputs
    psi = cam_mod.flex_rotation(wg_angles, p["zc"], p["zf"])
    points, normals, _ = cam_mod.neutral_frame(design.cam, design.cam.R * psi)
    placed = teeth_mod.place(local, points, normals)
    c, s = np.cos(wg_angles)[:, None], np.sin(wg_angles)[:, None]
    return np.stack([c * placed[..., 0] - s * placed[..., 1], s * placed[..., 0] + c * placed[..., 1]], -1)


def swept_space(design: Design, clearance: float = 0.0, wg_angles: NDArray | None = None, hulls: bool = True
                ) -> shapely.Polygon | shapely.MultiPolygon:
    """The region tooth cell 0 sweeps over one lobe in the circular spline's frame, grown by clearance/2.

    ``wg_angles`` overrides the pose selection (for tests); by default poses are
    picked from a dense lobe so that no vertex moves more than :data:`STEP_MM`,
    among the poses reaching the tip circle minus the clearance. ``hulls``
    joins consecutive poses by their caps' convex hull (see the module docstring).
    """
    p = design.inputs
    cell = flex_cell(design).polygon
    cap = _cap(design, outlines.flex_tooth_local(design))
    if wg_angles is None:
        lobe = 0.5 * math.pi * p["zf"] / p["zc"]
        dense = np.linspace(-lobe, lobe, _DENSE_POSES)
        xy = lobe_poses(design, dense, cell)
        radius = np.hypot(xy[..., 0], xy[..., 1]).max(axis=1)
        reach = radius >= tip_radius(design) - clearance - 0.05 * design.mt
        move = np.linalg.norm(np.diff(xy, axis=0), axis=-1).max(axis=1)
        travelled = np.concatenate([[0.0], np.cumsum(np.where(reach[1:] | reach[:-1], move, 0.0))])
        pick = np.flatnonzero(np.diff(np.floor(travelled / STEP_MM), prepend=-1.0) > 0)
        # the deepest poses (the long axis, phi = 0, and any local maximum of reach) bound the space's
        # bottom, where the tip's path turns: a chord between poses either side would cut it short
        peaks = 1 + np.flatnonzero((radius[1:-1] >= radius[:-2]) & (radius[1:-1] >= radius[2:]))
        pick = np.union1d(pick, np.concatenate([[0, dense.size // 2, dense.size - 1], peaks]))
        pick = pick[reach[pick] | np.roll(reach, 1)[pick] | np.roll(reach, -1)[pick]]
        wg_angles = dense[pick]
    pieces = shapely.polygons(lobe_poses(design, wg_angles, cell))
    if hulls and len(wg_angles) > 1:
        caps = lobe_poses(design, wg_angles, cap)
        joins = shapely.convex_hull(shapely.multipoints(np.concatenate([caps[:-1], caps[1:]], axis=1)))
        pieces = np.concatenate([pieces, joins])
    swept = shapely.union_all(pieces)
    swept = shapely.union(swept, shapely.transform(swept, lambda xy: xy * [1.0, -1.0]))  # exact mirror symmetry
    if clearance > 0.0:
        swept = swept.buffer(0.5 * clearance, quad_segs=16, join_style="round")
    return swept


def fold(design: Design, space: shapely.Geometry, r_tip: float) -> shapely.Polygon:
    """The whole bore from one swept space: the tip disk and the space turned by every pitch 2 pi k/Zc."""
    zc = design.inputs["zc"]
    disk = shapely.Point(0.0, 0.0).buffer(r_tip, quad_segs=max(64, 4 * zc))
    copies = [shapely.transform(space, _turn(2.0 * math.pi * k / zc)) for k in range(zc)]
    return shapely.union_all([disk, *copies])


def _profile(design: Design, clearance: float) -> NDArray:
    """The bore's profile across one pitch, angle -pi/Zc to pi/Zc about space 0 (on +x), CCW.

    The same as :func:`fold` cut to one pitch, from the copies that reach it.
    """
    zc = design.inputs["zc"]
    pitch = 2.0 * math.pi / zc
    space = swept_space(design, clearance)
    r_tip = tip_radius(design) + 0.5 * clearance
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
    c, s = math.cos(angle), math.sin(angle)
    return lambda xy: xy @ np.array([[c, s], [-s, c]])


def _key(design: Design) -> tuple:
    return tuple(sorted(design.inputs.as_dict().items()))


@lru_cache(maxsize=32)
def _bore_cached(key: tuple, clearance: float) -> NDArray:
    from ..params.schema import validate

    design = Design(validate(dict(key)))
    profile = _profile(design, clearance)
    zc = design.inputs["zc"]
    cell = profile[:-1]  # the last point is the next pitch's first
    turns = 2.0 * math.pi * np.arange(zc) / zc
    c, s = np.cos(turns)[:, None], np.sin(turns)[:, None]
    out = np.stack([c * cell[:, 0] - s * cell[:, 1], s * cell[:, 0] + c * cell[:, 1]], -1).reshape(-1, 2)
    out = teeth_mod.drop_repeats(out)
    out.setflags(write=False)
    return out


def bore_outline(design: Design, clearance: float = 0.0) -> NDArray:
    """Closed CCW bore outline of the conjugate circular spline (no repeated end point), mm.

    ``clearance = 0`` is the nominal bore (the bare envelope; what
    :func:`fourarc.geometry.outlines.circular_outline` returns); the printed
    bore is ``bore_outline(design, inputs['clearance'])``: every space opened
    by clearance/2 with a round offset before folding, and the tip circle by
    the same. Space 0 is centred on +x; the ring's material lies outside.
    """
    return _bore_cached(_key(design), float(clearance))


def conjugate_space(design: Design) -> teeth_mod.ToothForm:
    """The nominal conjugate space as a :class:`~fourarc.geometry.teeth.ToothForm` (internal-gear bump).

    Its +angle flank from the tooth centre (angle pi/Zc, the tip circle) to the
    space centre (angle 0, the root), in polar form, so that
    :func:`fourarc.geometry.teeth.gear_outline` gives back :func:`bore_outline`.
    """
    zc = design.inputs["zc"]
    half = math.pi / zc
    bore = bore_outline(design)
    ang = np.arctan2(bore[:, 1], bore[:, 0])
    side = bore[(ang >= 0.0) & (ang <= half + 1e-12)]
    side = side[np.argsort(-np.arctan2(side[:, 1], side[:, 0]))]  # tooth centre -> space centre
    rho = np.hypot(side[:, 0], side[:, 1])
    return teeth_mod.ToothForm(rho=rho, ang=np.arctan2(side[:, 1], side[:, 0]), pitch_radius=design.Rc,
                               low_radius=float(rho.min()), high_radius=float(rho.max()), z=float(zc))


def tip_thickness(design: Design, fraction: float = 0.25) -> float:
    """Arc width (mm) of a printed circular-spline tooth at ``fraction`` of its height above its tip.

    Short flex teeth make thin, almost pointed circular-spline tips once the
    clearance opens the spaces (method notes); this measures it on the
    printed bore, at r_tip + fraction (r_root - r_tip).
    """
    bore = outlines.printed_circular_outline(design)
    r = np.hypot(bore[:, 0], bore[:, 1])
    radius = float(r.min() + fraction * (r.max() - r.min()))
    pitch = 2.0 * math.pi / design.inputs["zc"]
    a = np.linspace(0.0, pitch, 257)
    arc = shapely.LineString(radius * np.stack([np.cos(a), np.sin(a)], -1))
    return float(arc.difference(shapely.Polygon(bore)).length)
