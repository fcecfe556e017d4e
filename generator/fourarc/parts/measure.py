"""What a part's CSG description predicts: its cross-section, volume and bounding box.

Evaluated with shapely using OpenSCAD's own discretisation (circles of $fn
vertices at 360 i/n degrees, round offsets with $fn segments per turn), so a
rendered STL must agree closely; tests compare the two.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.affinity import rotate, translate
from shapely.geometry import LineString
from shapely.geometry import Polygon as ShapelyPolygon

from ..params.schema import Shaft
from . import csg
from .mesh import LazyMesh, StackedMesh, mesh_volume

SET_SCREW_SEGMENTS = 16


@dataclass(frozen=True)
class Prediction:
    """Predicted volume (mm^3) and bounding box ((xmin, ymin, zmin), (xmax, ymax, zmax)) of a part."""

    volume: float
    bbox_min: tuple[float, float, float]
    bbox_max: tuple[float, float, float]


def shape2d(shape: csg.Shape, fn: int):
    """The shapely geometry of a 2-D CSG shape."""
    if isinstance(shape, csg.Circle):
        return ShapelyPolygon(csg.circle_points(csg.value(shape.d), fn, shape.centre))
    if isinstance(shape, csg.Polygon):
        return ShapelyPolygon(shape.outline.points)
    if isinstance(shape, csg.Offset):
        r = shape.sign * csg.value(shape.r)
        child = shape2d(shape.child, fn)
        return child if r == 0 else child.buffer(r, quad_segs=max(1, fn // 4))
    if isinstance(shape, csg.RingOf):
        child = shape2d(shape.child, fn)
        n, d = int(csg.value(shape.count)), csg.value(shape.d)
        copies = [rotate(translate(child, 0.5 * d, 0.0), shape.start_deg + 360.0 * i / n, origin=(0, 0))
                  for i in range(n)]
        return shapely.union_all(copies)
    if isinstance(shape, csg.Shaft):
        return shaft_bore(shape, fn)
    if isinstance(shape, csg.Difference):
        first = shape2d(shape.first, fn)
        return first.difference(shapely.union_all([shape2d(s, fn) for s in shape.rest]))
    raise TypeError(f"unknown shape {type(shape).__name__}")


def bounds2d(shape: csg.Shape, fn: int) -> tuple[float, float, float, float]:
    """``shape2d(shape, fn).bounds`` (x0, y0, x1, y1), mm: a difference whose cut-outs all lie strictly
    inside its first shape's box keeps that box's extreme vertices, so it is that box, with no overlay."""
    if isinstance(shape, csg.Difference):
        x0, y0, x1, y1 = box = bounds2d(shape.first, fn)
        if all(x0 < a and y0 < b and c < x1 and d < y1 for a, b, c, d in (_box_around(s, fn) for s in shape.rest)):
            return box
    return shape2d(shape, fn).bounds


#: Slack on a box that holds a shape (mm): a buffer's arc vertices are r from the outline, to rounding.
_BOX_SLACK = 1e-6


def _box_around(shape: csg.Shape, fn: int) -> tuple[float, float, float, float]:
    """A box holding ``shape`` (its bounds, or larger): an offset by r stays within its child's box
    grown by r (the buffer's vertices lie on the arcs, its edges inside them), and a difference within
    its first shape's, so the bore's offsets are not buffered just to be tested."""
    if isinstance(shape, csg.Offset):
        grow = max(0.0, shape.sign * csg.value(shape.r)) + _BOX_SLACK
        x0, y0, x1, y1 = _box_around(shape.child, fn)
        return x0 - grow, y0 - grow, x1 + grow, y1 + grow
    if isinstance(shape, csg.Difference):
        return _box_around(shape.first, fn)
    return shape2d(shape, fn).bounds


def shaft_bore(shaft: csg.Shaft, fn: int):
    """The bore for a motor shaft, as the emitted OpenSCAD module draws it."""
    r = 0.5 * csg.value(shaft.d) + csg.value(shaft.fit)
    bore = ShapelyPolygon(csg.circle_points(2.0 * r, fn))
    if shaft.kind == Shaft.D_FLAT:
        flat = csg.value(shaft.flat)
        return bore.intersection(shapely.box(-r, -r, r, r - flat))
    if shaft.kind == Shaft.KEYED:
        half = 0.5 * csg.value(shaft.key) + csg.value(shaft.fit)
        return bore.union(shapely.box(-half, 0.0, half, 0.5 * csg.value(shaft.d) + half))
    return bore


def predict(part: csg.Part, fn: int) -> Prediction:
    """Volume and bounding box the part's description implies."""
    body = part.body
    if isinstance(body, csg.Mesh):
        v = body.vertices
        return Prediction(mesh_volume(v, body.faces), tuple(v.min(axis=0)), tuple(v.max(axis=0)))
    section = shape2d(body.shape, fn)
    h = csg.value(body.height)
    volume = section.area * h
    for hole in part.holes:
        volume -= _radial_hole_volume(section, hole)
    x0, y0, x1, y1 = section.bounds
    return Prediction(volume, (x0, y0, 0.0), (x1, y1, h))


def size(part: csg.Part, fn: int) -> tuple[float, float, float]:
    """The part's bounding-box extent (x, y, z), mm: :func:`predict`'s box, without meshing a stacked
    or lazy mesh of prisms (its vertices are its layers' ring points) or measuring a volume."""
    body = part.body
    if isinstance(body, (StackedMesh, LazyMesh)) and not body.cuts:
        rings = np.vstack([r for q in body.layers for r in (q.outline, *q.holes, *(() if q.top is None else (q.top,)))])
        z = [v for q in body.layers for v in (q.z0, q.z1)]
        return (*(rings.max(axis=0) - rings.min(axis=0)), max(z) - min(z))
    if isinstance(body, csg.Mesh):
        v = body.vertices
        return tuple(v.max(axis=0) - v.min(axis=0))
    x0, y0, x1, y1 = bounds2d(body.shape, fn)  # predict's box, without its volume and radial holes
    return (x1 - x0, y1 - y0, csg.value(body.height))


def _radial_hole_volume(section, hole: csg.RadialHole, strips: int = 400) -> float:
    """Volume the radial hole (a 16-gon prism along +y from the axis, as emitted) takes from an
    extruded part of cross-section ``section``: its chord height times the material's length
    along +y, summed over thin strips across the hole."""
    r = 0.5 * csg.value(hole.d)
    a = 2.0 * math.pi * np.arange(SET_SCREW_SEGMENTS + 1) / SET_SCREW_SEGMENTS
    gon_x, gon_z = r * np.cos(a), r * np.sin(a)
    edges = (np.arange(strips) + 0.5) / strips * 2.0 * r - r
    upper = np.interp(edges, gon_x[SET_SCREW_SEGMENTS // 2::-1], gon_z[SET_SCREW_SEGMENTS // 2::-1])
    lines = shapely.linestrings(np.stack([np.stack([edges, np.zeros_like(edges)], -1),
                                          np.stack([edges, np.full_like(edges, hole.length)], -1)], axis=1))
    inside = shapely.length(shapely.intersection(lines, section))
    return float(np.sum(2.0 * upper * inside) * (2.0 * r / strips))


def section_area(part: csg.Part, fn: int) -> float:
    """Area of an extruded part's cross-section, mm^2 (NaN for meshes)."""
    if isinstance(part.body, csg.Mesh):
        return float(np.nan)
    return shape2d(part.body.shape, fn).area
