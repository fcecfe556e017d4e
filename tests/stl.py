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
