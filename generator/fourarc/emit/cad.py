"""Parts as build123d (OpenCascade B-rep) solids, and STEP files of them.

An independent construction of each part from its CSG description
(:mod:`fourarc.parts.csg`): the same point lists, assembled with build123d's
own operations (faces from polygons, 2-D offsets and booleans, extrusions,
solid booleans) rather than from the OpenSCAD mesh. Round features use the
same polygons OpenSCAD draws (circles of $fn vertices at 360 i/n degrees, the
set-screw hole a 16-gon), so the two solids agree up to round offsets, which
OpenCascade makes true arcs.

build123d takes seconds to import, so it is imported inside the functions
that need it; importing this module costs nothing.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from ..files import staged
from ..params.schema import Shaft
from ..parts import csg

if TYPE_CHECKING:  # pragma: no cover - types only
    import build123d

#: The set-screw hole's segments, as the OpenSCAD emitter writes ``cylinder(..., $fn = 16)``.
RADIAL_HOLE_SEGMENTS = 16
#: Consecutive points closer than this (mm) are one point; OpenSCAD writes 6 decimals.
DUPLICATE_TOLERANCE = 1e-7
INSTALL_HINT = "pip install 'fourarc[cad]' (or: .venv/bin/pip install 'build123d>=0.9,<0.14')"


class UnsupportedNode(TypeError):
    """A CSG node this translator does not know; never silently skipped."""


def clean_points(points: NDArray, tolerance: float = DUPLICATE_TOLERANCE) -> NDArray:
    """A closed outline without repeated consecutive points (nor a repeated closing point).

    build123d's polygon wires fail on zero-length edges, which OpenSCAD
    accepts silently. Raises ValueError if fewer than 3 distinct points remain.
    """
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"expected an (n, 2) point list, got shape {p.shape}")
    keep = [0]
    for i in range(1, len(p)):
        if np.hypot(*(p[i] - p[keep[-1]])) > tolerance:
            keep.append(i)
    while len(keep) > 1 and np.hypot(*(p[keep[-1]] - p[keep[0]])) <= tolerance:
        keep.pop()
    if len(keep) < 3:
        raise ValueError(f"an outline of {len(p)} points has only {len(keep)} distinct ones")
    return p[keep]


def require_build123d():
    """The build123d module, or ImportError with the install hint."""
    try:
        import build123d
    except ImportError as err:
        raise ImportError(f"build123d is not installed: {INSTALL_HINT}") from err
    return build123d


# -- 2-D ---------------------------------------------------------------------
def polygon_face(points: NDArray, z: float = 0.0) -> "build123d.Face":
    """A planar face bounded by a closed polygon (points cleaned first), at height z."""
    bd = require_build123d()
    p = clean_points(points)
    return bd.Face(bd.Wire.make_polygon([(x, y, z) for x, y in p], close=True))


def _faces(shape) -> list:
    """The faces of a 2-D boolean's result (a Face, a Compound or a Sketch)."""
    return list(shape.faces())


def _as_one(faces: list):
    bd = require_build123d()
    if not faces:
        raise ValueError("empty 2-D region")
    return faces[0] if len(faces) == 1 else bd.Compound(faces)


def shape_region(shape: csg.Shape, fn: int):
    """The 2-D region of a CSG shape as a build123d Face (or Compound of Faces) in z = 0."""
    bd = require_build123d()
    if isinstance(shape, csg.Circle):
        return polygon_face(csg.circle_points(csg.value(shape.d), fn, shape.centre))
    if isinstance(shape, csg.Polygon):
        return polygon_face(shape.outline.points)
    if isinstance(shape, csg.Offset):
        child = shape_region(shape.child, fn)
        r = shape.sign * csg.value(shape.r)
        if r == 0.0:
            return child
        return _as_one(_faces(bd.offset(child, amount=r, kind=bd.Kind.ARC)))
    if isinstance(shape, csg.RingOf):
        child = shape_region(shape.child, fn)
        n, d = int(round(csg.value(shape.count))), csg.value(shape.d)
        copies = [child.translate((0.5 * d, 0.0, 0.0)).rotate(bd.Axis.Z, shape.start_deg + 360.0 * i / n)
                  for i in range(n)]
        return _union(copies)
    if isinstance(shape, csg.Shaft):
        return shaft_region(shape, fn)
    if isinstance(shape, csg.Difference):
        first = shape_region(shape.first, fn)
        rest = [shape_region(s, fn) for s in shape.rest]
        return _as_one(_faces(first.cut(*rest))) if rest else first
    raise UnsupportedNode(f"cannot build a {type(shape).__name__} in build123d; add it to fourarc.emit.cad")


def _union(regions: list):
    if len(regions) == 1:
        return regions[0]
    return _as_one(_faces(regions[0].fuse(*regions[1:]).clean()))


def shaft_region(shaft: csg.Shaft, fn: int):
    """The motor-shaft bore as the emitted ``shaft_bore`` module draws it (r = d/2 + fit)."""
    r = 0.5 * csg.value(shaft.d) + csg.value(shaft.fit)
    bore = polygon_face(csg.circle_points(2.0 * r, fn))
    if shaft.kind == Shaft.D_FLAT:
        flat = csg.value(shaft.flat)
        box = polygon_face(np.array([(-r, -r), (r, -r), (r, r - flat), (-r, r - flat)]))
        return _as_one(_faces(bore.intersect(box)))
    if shaft.kind == Shaft.KEYED:
        half = 0.5 * csg.value(shaft.key) + csg.value(shaft.fit)
        top = 0.5 * csg.value(shaft.d) + half
        key = polygon_face(np.array([(-half, 0.0), (half, 0.0), (half, top), (-half, top)]))
        return _union([bore, key])
    if shaft.kind == Shaft.ROUND:
        return bore
    raise UnsupportedNode(f"unknown shaft kind {shaft.kind!r}")


# -- 3-D ---------------------------------------------------------------------
def _extrude(region, z0: float, height: float) -> list:
    """Solids of a region (Face or Compound of Faces) extruded from z0 by height along +z."""
    bd = require_build123d()
    return [bd.Solid.extrude(face.translate((0.0, 0.0, z0)), (0.0, 0.0, height)) for face in region.faces()]


def _fuse(solids: list, glue: bool = False):
    """The union of solids; ``glue``: they only touch face to face (stacked layers), which
    OpenCascade's glue option fuses without intersecting every face pair."""
    bd = require_build123d()
    if len(solids) == 1:
        return solids[0]
    fused = solids[0].fuse(*solids[1:], glue=glue).clean()
    found = fused.solids()
    return found[0] if len(found) == 1 else bd.Compound(list(found))


def prism_solid(prism: csg.Prism):
    """One layer of a stacked body: outline minus holes, extruded z0..z1 (a lofted layer: :func:`loft_solid`)."""
    bd = require_build123d()
    if prism.top is not None:
        return loft_solid(prism)
    outer = bd.Wire.make_polygon([(x, y, 0.0) for x, y in clean_points(prism.outline)], close=True)
    inner = [bd.Wire.make_polygon([(x, y, 0.0) for x, y in clean_points(h)], close=True) for h in prism.holes]
    face = bd.Face(outer, inner)
    return bd.Solid.extrude(face.translate((0.0, 0.0, prism.z0)), (0.0, 0.0, prism.z1 - prism.z0))


def _stack_solid(layers: tuple[csg.Prism, ...]):
    """A stack of prisms: the layers' outlines extruded and fused, then each hole cut once over the run
    of consecutive layers that has it. The same solid as fusing outline-minus-holes layer by layer, but a
    bore shared by fifty terraces (the pancake's toothed dynamic spline) is one cut, not fifty faces of
    thousands of edges to fuse."""
    bd = require_build123d()
    if len(layers) == 1:
        return prism_solid(layers[0])
    solid = _fuse([prism_solid(csg.Prism(q.z0, q.z1, q.outline)) for q in layers], glue=True)
    runs: dict[bytes, list[list]] = {}  # hole -> [[first layer, last layer, ring], ...]
    for i, q in enumerate(layers):
        for ring in q.holes:
            key = np.round(np.asarray(ring, float), 9).tobytes()
            spans = runs.setdefault(key, [])
            if spans and spans[-1][1] == i - 1:
                spans[-1][1] = i
            else:
                spans.append([i, i, ring])
    for spans in runs.values():
        for first, last, ring in spans:
            z0, z1 = layers[first].z0, layers[last].z1
            face = bd.Face(bd.Wire.make_polygon([(x, y, 0.0) for x, y in clean_points(ring)], close=True))
            # a hair past the run's ends, so the cut leaves no skin where the hole meets the next layer's
            tool = bd.Solid.extrude(face.translate((0.0, 0.0, z0 - 1e-4 * (first == 0))),
                                    (0.0, 0.0, z1 - z0 + 1e-4 * ((first == 0) + (last == len(layers) - 1))))
            found = solid.cut(tool).solids()
            solid = found[0] if len(found) == 1 else bd.Compound(list(found))
    return solid


def loft_solid(prism: csg.Prism):
    """A lofted layer (the flex band's underside) as a solid of planar triangles with shared edges:
    the ruled side as :func:`fourarc.parts.mesh.loft_walls` pairs it (by polar angle), caps and hole
    walls triangulated by :func:`fourarc.parts.mesh.stack_mesh`.

    OpenCascade's own ruled loft through two polygons of thousands of edges takes over ten minutes,
    and sewing twenty thousand faces minutes more, so the faces are built on shared vertices and
    edges directly. This layer is not independent of the mesh; every other layer is.
    """
    bd = require_build123d()
    from OCP.BRep import BRep_Builder
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeEdge, BRepBuilderAPI_MakeFace, BRepBuilderAPI_MakeVertex
    from OCP.BRepBuilderAPI import BRepBuilderAPI_MakeWire
    from OCP.gp import gp_Pnt
    from OCP.TopoDS import TopoDS, TopoDS_Shell, TopoDS_Solid
    from shapely.geometry import Polygon as ShapelyPolygon

    from ..parts.mesh import stack_mesh

    vertices, faces = stack_mesh([(prism.z0, prism.z1, ShapelyPolygon(prism.outline, prism.holes),
                                   ShapelyPolygon(prism.top, prism.holes))])
    verts = [BRepBuilderAPI_MakeVertex(gp_Pnt(*map(float, p))).Vertex() for p in vertices]
    edges: dict[tuple[int, int], object] = {}

    def edge(a: int, b: int):
        key = (min(a, b), max(a, b))
        if key not in edges:
            edges[key] = BRepBuilderAPI_MakeEdge(verts[key[0]], verts[key[1]]).Edge()
        e = edges[key]
        return e if key[0] == a else TopoDS.Edge(e.Reversed())

    builder = BRep_Builder()
    shell = TopoDS_Shell()
    builder.MakeShell(shell)
    for a, b, c in faces:
        wire = BRepBuilderAPI_MakeWire(edge(a, b), edge(b, c), edge(c, a)).Wire()
        builder.Add(shell, BRepBuilderAPI_MakeFace(wire, True).Face())
    solid = TopoDS_Solid()
    builder.MakeSolid(solid)
    builder.Add(solid, shell)
    result = bd.Solid(solid)
    return result if result.volume > 0 else bd.Solid(solid.Reversed())


def radial_hole_solid(hole: csg.RadialHole):
    """The set-screw cylinder: a 16-gon along +y from y = 0 to ``length`` at height z.

    As OpenSCAD's ``translate([0, 0, z]) rotate([-90, 0, 0]) cylinder(d, h, $fn = 16)``:
    vertex i at (r cos a_i, z - r sin a_i) in the xz-plane.
    """
    bd = require_build123d()
    r = 0.5 * csg.value(hole.d)
    a = 2.0 * math.pi * np.arange(RADIAL_HOLE_SEGMENTS) / RADIAL_HOLE_SEGMENTS
    ring = [(r * math.cos(t), 0.0, hole.z - r * math.sin(t)) for t in a]
    face = bd.Face(bd.Wire.make_polygon(ring, close=True))
    return bd.Solid.extrude(face, (0.0, hole.length, 0.0))


def window_solid(window: csg.Window):
    """A cage window: its profile at radius r0 extruded radially to r1."""
    bd = require_build123d()
    face = bd.Face(bd.Wire.make_polygon([tuple(p) for p in window.points(window.r0)], close=True))
    reach = window.r1 - window.r0
    return bd.Solid.extrude(face, (reach * math.cos(window.angle), reach * math.sin(window.angle), 0.0))


def part_solid(part: csg.Part, fn: int):
    """The part as a build123d Solid (a Compound if it falls apart into several bodies)."""
    body = part.body
    if isinstance(body, csg.Extrude):
        solid = _fuse(_extrude(shape_region(body.shape, fn), 0.0, csg.value(body.height)))
    elif isinstance(body, csg.Mesh):
        if not body.layers:
            raise UnsupportedNode(f"{part.name}: a Mesh without its prism layers cannot be rebuilt in build123d")
        lofted = any(q.top is not None for q in body.layers)
        solid = (_fuse([prism_solid(q) for q in body.layers], glue=True) if lofted
                 else _stack_solid(body.layers))
    else:
        raise UnsupportedNode(f"{part.name}: cannot build a {type(body).__name__} body in build123d")
    cuts = body.cuts if isinstance(body, csg.Mesh) else ()  # holes the mesh already has, cut again here
    makers = {csg.RadialHole: radial_hole_solid, csg.Window: window_solid}
    for hole in (*part.holes, *cuts):
        if type(hole) not in makers:
            raise UnsupportedNode(f"{part.name}: cannot build a {type(hole).__name__} hole in build123d")
        found = solid.cut(makers[type(hole)](hole)).solids()
        solid = found[0] if len(found) == 1 else require_build123d().Compound(list(found))
    return solid


def write_step(solid, path: Path) -> int:
    """Write ``solid`` as a STEP file (AP214, mm) atomically; returns its size in bytes.

    Without p-curves: a third of the size (10 MB instead of 29 MB for the
    default circular spline); CAD programs rebuild them on import.
    """
    bd = require_build123d()
    return _write_atomic(path, lambda tmp: bd.export_step(solid, tmp, unit=bd.Unit.MM, write_pcurves=False,
                                                          timestamp="2000-01-01T00:00:00"))


def write_stl(solid, path: Path, tolerance_mm: float = 1e-3) -> int:
    """Write ``solid`` tessellated by build123d as a binary STL atomically; returns its size in bytes."""
    bd = require_build123d()
    return _write_atomic(path, lambda tmp: bd.export_stl(solid, tmp, tolerance=tolerance_mm, ascii_format=False))


def _write_atomic(path: Path, write) -> int:
    """Run ``write(tmp)`` on a staged sibling of ``path`` (:func:`fourarc.files.staged`), refuse a
    failed or empty result, then rename it into place; returns the file's size in bytes."""
    with staged(path) as tmp:
        if write(str(tmp)) is False:
            raise OSError(f"build123d could not write {path}")
        if tmp.stat().st_size == 0:
            raise OSError(f"build123d wrote an empty {path}")
    return path.stat().st_size
