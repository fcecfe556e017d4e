"""Rendering helpers for tests: headless OpenSCAD to STL, loaded with trimesh."""

from __future__ import annotations

from pathlib import Path

import trimesh

from fourarc.render import export


def render_stl(scad: Path, out_dir: Path) -> trimesh.Trimesh:
    """Render with --hardwarnings to binary STL and load it."""
    res = export(scad, out_dir / f"{scad.stem}.stl")
    return trimesh.load(res.path, force="mesh")


def slice_polygons(mesh: trimesh.Trimesh, z: float) -> list:
    """The mesh's cross-section at height z (mm) as shapely polygons with holes, largest first.

    trimesh's plane cut gives one segment per face, whose shared ends agree to
    rounding only: snapped to 1 nm, joined into loops, combined even-odd (a loop
    inside another is a hole).
    """
    from functools import reduce

    import numpy as np
    import shapely
    from trimesh.intersections import mesh_plane

    segments = np.round(mesh_plane(mesh, plane_normal=[0, 0, 1], plane_origin=[0, 0, z])[:, :, :2], 6)
    merged = shapely.line_merge(shapely.union_all(shapely.linestrings(segments)))
    loops = [shapely.Polygon(line.coords) for line in shapely.get_parts(merged) if line.is_ring]
    region = reduce(shapely.symmetric_difference, loops) if loops else shapely.Polygon()
    return sorted(shapely.get_parts(region), key=lambda g: -g.area)


def overhang_regions(mesh: trimesh.Trimesh, max_angle: float = 45.0, bridge: float = 8.0) -> list[dict]:
    """Downward-facing regions a slicer cannot print without support.

    A face overhangs when its outward normal points more than ``max_angle``
    (degrees) below the horizontal, i.e. the surface leans further than that
    from vertical; faces on the bed (lowest z) do not count. Overhanging faces
    that share an edge form one region; a region is a defect when its
    projection's minimum rotated rectangle has both sides over ``bridge`` (mm):
    narrower ones (hole roofs, short spans) print as bridges. Returns one dict
    per defect: ``width`` and ``length`` (mm, rectangle sides), ``z`` (mm,
    lowest point), ``area`` (mm², projected).
    """
    import numpy as np
    import shapely
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    z0 = mesh.bounds[0, 2]
    tri = mesh.triangles
    down = mesh.face_normals[:, 2] < -np.sin(np.radians(max_angle))
    on_bed = np.all(np.abs(tri[:, :, 2] - z0) < 1e-4, axis=1)
    faces = np.flatnonzero(down & ~on_bed)
    if faces.size == 0:
        return []
    index = np.full(len(mesh.faces), -1)
    index[faces] = np.arange(faces.size)
    pairs = index[mesh.face_adjacency]
    pairs = pairs[np.all(pairs >= 0, axis=1)]
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(faces.size,) * 2)
    _, label = connected_components(graph, directed=False)
    defects = []
    for k in np.unique(label):
        members = faces[label == k]
        region = shapely.union_all(shapely.polygons(tri[members][:, :, :2]))
        rect = region.minimum_rotated_rectangle
        xy = np.asarray(rect.exterior.coords) if rect.geom_type == "Polygon" else np.zeros((3, 2))
        sides = np.hypot(*np.diff(xy[:3], axis=0).T)
        width, length = float(sides.min()), float(sides.max())
        if width > bridge:
            defects.append({"width": width, "length": length, "z": float(tri[members][:, :, 2].min()),
                            "area": float(region.area)})
    return defects
