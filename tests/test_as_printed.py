"""As printed: the STLs that `make print` writes, sliced and measured (cam fit, tooth corners).

Each example's wave generator, flex spline and circular spline are rendered
by OpenSCAD 2021.01 and cut at mid-band; the flex ring model
(geometry/ring.py) then puts the printed flex bore on the printed cam, and a
morphological opening / closing of each printed outline measures its corners.
"""

import math

import numpy as np
import pytest
import shapely

from conftest import EXAMPLES
from fourarc.build import generate_files
from fourarc.geometry import fits
from fourarc.geometry.design import ASSEMBLED_TOLERANCE, Design
from fourarc.params.config import resolve
from fourarc.params.schema import validate
from stl import render_stl, slice_polygons

PARTS = ("wave_generator", "flex_spline", "circular_spline")
#: The acceptance bound: a corner of at least the set radius changes under a 0.9 x radius morphology by
#: under this fraction of a tooth's area (a sharp corner of the default design, about ten times that).
CORNER_FRACTION = 2e-4


def _cases():
    for path in EXAMPLES:
        yield path.stem, {**resolve(path).as_dict()}
    yield "sharp", {"tip_radius": 0.0, "root_fillet": 0.0}  # the former design: must fail the corner check
    yield "loose_cam", {"cam_fit": 0.15}  # the former cam: must fail the cam-fit check


CASES = dict(_cases())


@pytest.fixture(scope="module")
def printed(tmp_path_factory):
    """name -> (design, {part: mesh}), rendered once for the module."""
    out = {}
    for name, values in CASES.items():
        design = Design(validate(values))
        folder = tmp_path_factory.mktemp(name)
        for fname, text in generate_files(design, name).items():
            (folder / fname).write_text(text)
        out[name] = (design, {part: render_stl(folder / f"{part}.scad", folder) for part in PARTS})
    return out


def _band_slice(mesh, design, from_top: bool):
    bw = design.inputs["band_width"]
    z = mesh.bounds[1, 2] - 0.5 * bw if from_top else mesh.bounds[1, 2] - 0.5 * bw
    return slice_polygons(mesh, z)[0]


def _assembled(design, meshes):
    cam = meshes["wave_generator"]
    cam_cut = slice_polygons(cam, 0.25 * cam.bounds[1, 2])[0]  # clear of the mid-height set-screw hole
    flex = _band_slice(meshes["flex_spline"], design, True)
    bore = np.asarray(flex.interiors[0].coords)[:-1]
    return fits.sliced_ring(np.asarray(cam_cut.exterior.coords)[:-1], bore, design.inputs["wall"], design.cam.R)


@pytest.mark.parametrize("name", [p.stem for p in EXAMPLES])
def test_the_printed_cam_puts_the_long_axis_where_the_design_does(printed, name):
    design, meshes = printed[name]
    shape = _assembled(design, meshes)
    assert abs(shape.long_axis_radius - design.wave_cam.long_radius) < ASSEMBLED_TOLERANCE
    assert abs(shape.long_axis_radius - design.wave_cam.long_radius) < 0.005  # in fact within a few um


def test_the_former_sliding_clearance_fails_the_cam_check(printed):
    design, meshes = printed["loose_cam"]
    shape = _assembled(design, meshes)
    assert shape.long_axis_radius - design.cam.long_radius == pytest.approx(-0.15, abs=0.01)


def _corner_change(polygon: shapely.Polygon, radius: float, kind: str) -> float:
    if kind == "open":
        changed = polygon.buffer(-radius, quad_segs=16).buffer(radius, quad_segs=16)
    else:
        changed = polygon.buffer(radius, quad_segs=16).buffer(-radius, quad_segs=16)
    return polygon.symmetric_difference(changed).area


def _corner_fractions(design, meshes):
    """Per tooth, the change under opening / closing over one tooth's area: flex (tip, root), ring (tip, root)."""
    p = design.inputs
    flex = _band_slice(meshes["flex_spline"], design, True)
    root = design.cam.R + design.flex_root_offset
    flex_tooth = (shapely.Polygon(flex.exterior).area - math.pi * root ** 2) / p["zf"]
    ring = _band_slice(meshes["circular_spline"], design, True)
    bore = shapely.Polygon(ring.interiors[0])
    r_bore = np.hypot(*np.asarray(bore.exterior.coords).T)
    ring_tooth = (math.pi * r_bore.max() ** 2 - bore.area) / p["zc"]
    # the ring's roots are cut by the flex tips (at least tip_radius) or filleted by root_fillet
    ring_root = p["tip_radius"] if p["tooth"] == "conjugate" else p["root_fillet"]
    return (_corner_change(flex, 0.9 * p["tip_radius"], "open") / p["zf"] / flex_tooth,
            _corner_change(flex, 0.9 * p["root_fillet"], "close") / p["zf"] / flex_tooth,
            _corner_change(ring, 0.9 * p["tip_radius"], "open") / p["zc"] / ring_tooth,
            _corner_change(ring, 0.9 * ring_root, "close") / p["zc"] / ring_tooth)


@pytest.mark.parametrize("name", [p.stem for p in EXAMPLES])
def test_printed_tooth_corners_have_their_radii(printed, name):
    design, meshes = printed[name]
    assert design.inputs["tip_radius"] > 0 and design.inputs["root_fillet"] > 0
    flex_tip, flex_root, ring_tip, ring_root = _corner_fractions(design, meshes)
    assert flex_tip < CORNER_FRACTION and flex_root < CORNER_FRACTION
    assert ring_tip < CORNER_FRACTION and ring_root < CORNER_FRACTION


def test_sharp_corners_fail_the_same_check(printed):
    design, meshes = printed["sharp"]
    p = dict(design.inputs.as_dict(), tip_radius=0.2, root_fillet=0.2)  # measure at the default radii
    flex_tip, flex_root, ring_tip, _ = _corner_fractions(Design(validate(p)), meshes)
    assert flex_tip > 5 * CORNER_FRACTION and flex_root > 5 * CORNER_FRACTION and ring_tip > 5 * CORNER_FRACTION
