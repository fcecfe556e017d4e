"""A naive reference for the benchmark: the same flex spline and circular spline built
the way slow OpenSCAD gear code does it, one 3-D solid per tooth unioned with CGAL.

Benchmark-only; the product never emits this.
"""

from __future__ import annotations

import math

import numpy as np

from fourarc.emit.openscad import number, points_literal
from fourarc.geometry import outlines
from fourarc.geometry import teeth as teeth_mod
from fourarc.geometry.design import Design
from fourarc.parts.drive import Layout


def _tooth_polys(design: Design) -> list[np.ndarray]:
    zf, R = design.inputs["zf"], design.cam.R
    theta = 2.0 * math.pi * np.arange(zf) / zf
    normals = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    local = outlines.flex_tooth_local(design)
    # close each tooth down to just inside the root so the prisms overlap the band
    local = np.vstack([local, [[local[-1, 0], local[-1, 1] - 0.2], [local[0, 0], local[0, 1] - 0.2]]])
    return list(teeth_mod.place(local, R * normals, normals))


def naive_flex(design: Design, lay: Layout) -> str:
    p = design.inputs
    L, bw, t = lay.cup_length, p["band_width"], p["diaphragm"]
    root = design.cam.R + design.flex_root_offset
    teeth = "\n".join(f"  linear_extrude(height = {number(bw)}) polygon({points_literal(tp)});"
                      for tp in _tooth_polys(design))
    return f"""$fn = {p['fn']};
union() {{
  difference() {{
    cylinder(r = {number(lay.wall_out)}, h = {number(L)});
    translate([0, 0, {number(t)}]) cylinder(r = {number(lay.wall_in)}, h = {number(L)});
    cylinder(d = {number(p['centre_hole'])}, h = {number(3 * t)}, center = true);
    for (i = [0 : {p['output_bolts']} - 1]) rotate(i * 360 / {p['output_bolts']})
      translate([{number(lay.bolt_circle / 2)}, 0, 0]) cylinder(d = {number(p['output_bolt_hole'])}, h = {number(3 * t)}, center = true, $fn = 24);
  }}
  translate([0, 0, {number(L - bw)}]) {{
    difference() {{ cylinder(r = {number(root)}, h = {number(bw)}); translate([0, 0, -1]) cylinder(r = {number(lay.wall_in)}, h = {number(bw + 2)}); }}
{teeth}
  }}
}}
"""


def naive_circular(design: Design, lay: Layout) -> str:
    p = design.inputs
    space = design.circular_space
    zc = p["zc"]
    h = p["head_clearance"] + p["band_width"]
    tip = space.low_radius + p["clearance"]
    # one ring tooth: the cell between two spaces, from the root circle inward
    half = math.pi / zc
    bump = teeth_mod.bump_outline(space.rho, space.ang)
    r = np.hypot(*bump.T)
    a = np.arctan2(bump[:, 1], bump[:, 0])
    right = np.stack([r * np.cos(a), r * np.sin(a)], -1)[len(a) // 2:]
    left = np.stack([r * np.cos(a + 2 * half), r * np.sin(a + 2 * half)], -1)[: len(a) // 2]
    tooth = np.vstack([right, left, [[1.01 * space.high_radius * math.cos(2 * half), 1.01 * space.high_radius * math.sin(2 * half)],
                                     [1.01 * space.high_radius, 0.0]]])
    return f"""$fn = {p['fn']};
tooth = {points_literal(tooth)};
union() {{
  difference() {{
    cylinder(d = {number(lay.housing_d)}, h = {number(h)});
    translate([0, 0, -1]) cylinder(r = {number(space.high_radius)}, h = {number(h + 2)});
    for (i = [0 : {p['housing_bolts']} - 1]) rotate(30 + i * 360 / {p['housing_bolts']})
      translate([{number(lay.housing_bolt_circle / 2)}, 0, -1]) cylinder(d = {number(p['housing_bolt_hole'])}, h = {number(h + 2)});
  }}
  for (k = [0 : {zc} - 1]) rotate(k * 360 / {zc}) linear_extrude(height = {number(h)}) polygon(tooth);
}}
// tip radius {number(tip)} mm
"""
