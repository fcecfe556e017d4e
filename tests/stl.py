"""Rendering helpers for tests: headless OpenSCAD to STL, loaded with trimesh."""

from __future__ import annotations

from pathlib import Path

import trimesh

from fourarc.render import export


def render_stl(scad: Path, out_dir: Path) -> trimesh.Trimesh:
    """Render with --hardwarnings to binary STL and load it."""
    res = export(scad, out_dir / f"{scad.stem}.stl")
    return trimesh.load(res.path, force="mesh")
