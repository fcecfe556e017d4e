"""Tooth outlines of a design as point lists: the flex band, undeformed or on the cam,
and the circular spline's toothed bore. Pure functions of a :class:`Design`.

The printed flex spline is the undeformed circle of radius df/2 with Zf
teeth; each tooth carries, in its local frame on the neutral line, the shape
designed on the equivalent gear (Zt teeth, module mt, pitch R0 + h).
"""

from __future__ import annotations

import math

import numpy as np
import shapely
from numpy.typing import NDArray

from . import cam as cam_mod
from . import conjugate
from . import teeth as teeth_mod
from .design import Design
from .tooth_forms.registry import ring_form


def flex_tooth_local(design: Design) -> NDArray:
    """One flex tooth in its local (tangent u, normal v) frame, mm; v = 0 on the neutral line."""
    return design.flex_cell_spec.local


def flex_outline(design: Design) -> NDArray:
    """Closed outline of the printed (undeformed) flex band, counter-clockwise, mm.

    Tooth k sits at angle 2 pi k / Zf on the circle of radius df/2, tooth 0 on +x.
    """
    zf, R = design.params.zf, design.cam.R
    design.flex_tooth  # noqa: B018  (its refusals: the teeth must leave a root land on this circle)
    theta = 2.0 * math.pi * np.arange(zf) / zf
    normals = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    teeth = teeth_mod.place(flex_tooth_local(design), R * normals, normals)
    return teeth_mod.drop_repeats(teeth_mod.join_teeth(teeth))


def flex_teeth_on_cam(design: Design, wg_angle: float) -> NDArray:
    """Every flex tooth placed on the four-arc line at wave-generator angle phi (rad).

    Wave-generator frame; shape (Zf, n, 2). Tooth k at arc length s_k (eqs 12-20),
    aligned with the local normal; the flex spline turns by psi = -phi Zc/Zf.
    """
    p = design.params
    psi = cam_mod.flex_rotation(wg_angle, p.zc, p.zf)
    s = cam_mod.tooth_arc_lengths(design.cam, p.zf, psi)
    points, normals, _ = cam_mod.neutral_frame(design.cam, s)
    return teeth_mod.place(flex_tooth_local(design), points, normals)


def circular_outline(design: Design) -> NDArray:
    """Closed outline of the circular spline's toothed bore (nominal), counter-clockwise, mm.

    Space 0 is centred on +x; the ring's material lies outside this curve.
    With tooth = conjugate it is the generated envelope (:mod:`fourarc.geometry.conjugate`).
    """
    return ring_form(design.params.tooth).circular_outline(design)


#: Depth of the circular spline's root zone, in modules: beyond r_root - this the bore is opened by
#: tip_clearance instead of flank_clearance (ISO 53's bottom clearance c = 0.25 m, below the working depth).
ROOT_ZONE_MODULES = 0.25


def tip_and_root_radii(design: Design) -> tuple[float, float]:
    """The nominal radii (mm) of the circular spline's tips and roots that ``tip_clearance`` opens.

    Tip: the flex root land's radius at the long axis, R0 + E + (flex root above
    the neutral line) (eq 6), which for a conjugate ring is where it cuts the
    ring's tips; root: the flex tip's deepest reach, R0 + E + (flex tip above
    the neutral line). For a standard ring the space's own low and high radii.
    """
    return ring_form(design.params.tooth).tip_and_root_radii(design)


def zone_circle(radius: float, zc: int) -> NDArray:
    """A circle of ``radius`` mm as a CCW polygon with 4 Zc vertices (one on every tooth and space axis)."""
    a = 2.0 * math.pi * np.arange(4 * zc) / (4 * zc)
    return radius * np.stack([np.cos(a), np.sin(a)], axis=-1)


def printed_circular_outline(design: Design) -> NDArray:
    """The circular spline's bore as printed, mm: flanks opened by flank_clearance, tips and roots by tip_clearance.

    The one clearance convention, shared with the emitted parts: the flex band is
    printed nominal (:func:`printed_flex_outline`) and the circular spline's bore N is

    - opened by ``flank_clearance`` f with a round offset of $fn/4 segments a quarter
      turn (``offset(r = f)``), its concave corners (the ring's tips) then rounded by
      ``tip_radius`` r_t: a closing ``offset(r = -r_t) offset(r = r_t)``;
    - when ``tip_clearance`` t > f, before that closing: united with the tip disk of
      radius r_tip + t (the ring's tips cut flat, a radial gap t to the flex root land)
      and with N opened by t beyond r_root - :data:`ROOT_ZONE_MODULES` mt (the space
      bottoms t radially below the flex tips' deepest reach), both circles of
      :func:`zone_circle` (r_tip, r_root: :func:`tip_and_root_radii`), then opened by
      r_t (``offset(r = r_t) offset(r = -r_t)``: the zone's step gets the round the
      flex tips give the roots). So the whole bore is closing(opening(union)).

    With t = f it is exactly the bore opened by the one ``clearance`` of before. Every
    tooth form, conjugate included, goes through the same offsets.
    """
    return _printed_bore(design, circular_outline(design), design.params.zc, tip_and_root_radii(design))


def _printed_bore(design: Design, nominal: NDArray, z: int, radii: tuple[float, float]) -> NDArray:
    """A ring's nominal bore of ``z`` teeth and (tip, root) ``radii`` opened as :func:`printed_circular_outline` says, mm."""
    p = design.params
    quad = max(1, p.fn // 4)
    opened = offset_outline(nominal, p.flank_clearance, quad_segs=quad)
    if p.tip_clearance > p.flank_clearance:
        r_tip, r_root = radii
        tips = shapely.Polygon(zone_circle(r_tip + p.tip_clearance, z))
        root_zone = shapely.Polygon(offset_outline(nominal, p.tip_clearance, quad_segs=quad)).difference(
            shapely.Polygon(zone_circle(r_root - ROOT_ZONE_MODULES * design.mt, z)))
        united = shapely.union_all([shapely.Polygon(opened), tips, root_zone])
        if united.geom_type != "Polygon":
            united = max(united.geoms, key=lambda g: g.area)
        bore = teeth_mod.drop_repeats(np.asarray(shapely.geometry.polygon.orient(united, 1.0).exterior.coords)[:-1])
        # an opening rounds the root zone's step (the bore's convex corners) as the flex tips round the roots
        opened = offset_outline(offset_outline(bore, -p.tip_radius, quad_segs=quad), p.tip_radius, quad_segs=quad)
    grown = offset_outline(opened, p.tip_radius, quad_segs=quad)
    return offset_outline(grown, -p.tip_radius, quad_segs=quad)


# -- the pancake layout's dynamic spline (Zf teeth, the output) -------------------
def dynamic_outline(design: Design) -> NDArray:
    """Closed CCW bore (nominal) of the dynamic spline: the flex teeth's envelope against a Zf ring, mm.

    Always conjugate (:func:`fourarc.geometry.conjugate.dynamic_spec`), whatever ``tooth``;
    space 0 centred on +x. Its tips and roots are where the circular spline's conjugate
    ones are (the same flex tips and root land at the long axis, :func:`tip_and_root_radii`).
    """
    return conjugate.bore_outline(conjugate.dynamic_spec(design.sweep_spec))


def printed_dynamic_outline(design: Design) -> NDArray:
    """The dynamic spline's bore as printed: the circular spline's clearance convention
    (:func:`printed_circular_outline`, flank and tip clearance), on Zf teeth, mm."""
    long_axis = design.cam.long_radius - design.cam.R0  # conjugate tips and roots (tip_and_root_radii)
    radii = (long_axis + design.flex_tooth.low_radius, long_axis + design.flex_tooth.high_radius)
    return _printed_bore(design, dynamic_outline(design), design.params.zf, radii)


def printed_flex_outline(design: Design) -> NDArray:
    """The undeformed flex band as printed: nominal (the clearance is all in the bore), mm."""
    return flex_outline(design)


def offset_outline(points: NDArray, distance: float, quad_segs: int = 4) -> NDArray:
    """The closed outline grown (distance > 0) or shrunk by ``distance`` mm, round joins.

    Used for print clearance: the circular bore grows by ``clearance`` (see
    :func:`printed_circular_outline`).
    """
    if distance == 0.0:
        return points
    grown = shapely.Polygon(points).buffer(distance, quad_segs=quad_segs, join_style="round")
    if grown.geom_type != "Polygon":
        grown = max(grown.geoms, key=lambda g: g.area)
    coords = np.asarray(shapely.geometry.polygon.orient(grown, 1.0).exterior.coords)[:-1]
    return teeth_mod.drop_repeats(coords)


def tip_thickness(design: Design, fraction: float = 0.25) -> float:
    """Arc width (mm) of a printed circular-spline tooth at ``fraction`` of its height above its tip.

    Short flex teeth make thin, almost pointed circular-spline tips once the
    clearance opens the spaces; this measures it on the printed bore, at
    r_tip + fraction (r_root - r_tip).
    """
    bore = printed_circular_outline(design)
    r = np.hypot(bore[:, 0], bore[:, 1])
    radius = float(r.min() + fraction * (r.max() - r.min()))
    pitch = 2.0 * math.pi / design.params.zc
    a = np.linspace(0.0, pitch, 257)
    arc = shapely.LineString(radius * np.stack([np.cos(a), np.sin(a)], -1))
    return float(arc.difference(shapely.Polygon(bore)).length)
