"""Part layout rules: bearings, bolt patterns, shafts; predictions of the descriptions."""

import math

import numpy as np
import pytest

from conftest import EXAMPLES
from fourarc.geometry import fits
from fourarc.geometry.design import Design
from fourarc.params.config import resolve
from fourarc.params.schema import ParamError, validate
from fourarc.parts import csg, drive, frame, measure
from fourarc.params.bearings import BEARINGS_618


def build(**kw):
    return drive.build_parts(Design(validate(kw)))


def test_every_example_builds_all_parts():
    for path in EXAMPLES:
        lay, parts = drive.build_parts(Design(resolve(path)))
        assert tuple(p.name for p in parts) == drive.PART_NAMES
        assert lay.wall_out <= Design(resolve(path)).cam.R + 0.5 * Design(resolve(path)).inputs["wall"]


def test_size_is_the_predicted_box_with_or_without_the_overlay():
    """measure.size skips the overlay when every cut-out lies inside the first shape's box (the
    default's circular spline) and runs it when one reaches out (robot_joint_40_tight's bore): the
    same floats as predict's box either way."""
    skipped = 0
    for path in EXAMPLES:
        design = Design(resolve(path))
        for part in drive.build_parts(design)[1]:
            box = measure.predict(part, design.params.fn)
            assert measure.size(part, design.params.fn) == tuple(hi - lo for lo, hi in zip(box.bbox_min, box.bbox_max))
            if isinstance(part.body, csg.Extrude) and isinstance(part.body.shape, csg.Difference):
                whole = measure.shape2d(part.body.shape.first, design.params.fn).bounds
                skipped += measure.bounds2d(part.body.shape, design.params.fn) == whole
    assert skipped >= len(EXAMPLES)  # the shortcut is taken (circular splines, motor mounts), not only the overlay


def test_bearing_needs_matching_df_and_then_its_ring_fits_the_cam():
    with pytest.raises(ParamError, match=r"^df: bearing 61814 .* needs df = OD \+ wall = 91.00 mm"):
        build(bearing="61814")
    b = BEARINGS_618["61814"]
    lay, parts = build(bearing="61814", df=b.od + 1.0)
    d = Design(validate({"bearing": "61814", "df": 91.0}))
    # inner-ring length equals the cam perimeter (four arcs offset keep pi (df + 2t))
    assert d.cam.offset(lay.cam_offset).perimeter == pytest.approx(math.pi * b.bore, abs=1e-9)
    assert lay.bearing_width == b.width


@pytest.mark.parametrize("cam_fit", [0.0, 0.05])
def test_printed_cam_is_the_flex_bore_less_the_cam_fit(cam_fit):
    d = Design(validate({"cam_fit": cam_fit}))
    lay, parts = drive.build_parts(d)
    wg = parts[0]
    cam_surface = d.cam.offset(lay.cam_offset)
    assert cam_surface.long_radius == pytest.approx(d.cam.long_radius - 0.5 - cam_fit)
    # perimeter-matched to the flex bore (pi (df - wall)) at cam_fit = 0
    assert cam_surface.perimeter == pytest.approx(math.pi * (d.inputs["df"] - 1.0 - 2 * cam_fit))
    pred = measure.predict(wg, 96)
    assert pred.bbox_max[0] == pytest.approx(cam_surface.long_radius, abs=1e-3)


@pytest.mark.parametrize("kw,name", [
    (dict(output_bolt_circle=100.0), "output_bolt_circle"),
    (dict(output_bolts=24, output_bolt_hole=12.0), "output_bolts"),
    (dict(centre_hole=95.0), "centre_hole"),
    (dict(cup_length=12.0), "cup_length"),
    (dict(shaft_diameter=30.0, df=36.0), "shaft_diameter"),
    (dict(shaft="keyed", key_width=6.0), "key_width"),
    (dict(housing_bolt_hole=9.0), "housing_bolt_hole"),
    (dict(bearing="61808", band_width=5.0, df=53.0), "band_width"),
    (dict(h=0.5), "h"),
    (dict(head_clearance=2.0), "head_clearance"),
])
def test_unbuildable_designs_name_the_parameter(kw, name):
    with pytest.raises(ParamError) as err:
        build(**kw)
    assert err.value.param == name


@pytest.mark.parametrize("kind", ["round", "d_flat", "keyed"])
def test_shaft_bores(kind):
    shaft = csg.Shaft(kind, 5.0, 0.1, 0.5, 2.0)
    bore = measure.shaft_bore(shaft, 96)
    r = 2.6
    disc = math.pi * r * r
    if kind == "round":
        assert bore.area == pytest.approx(disc, rel=2e-3)
    elif kind == "d_flat":
        assert bore.area < disc and bore.bounds[3] == pytest.approx(r - 0.5)
    else:
        assert bore.area > disc and bore.bounds[3] == pytest.approx(2.5 + 1.0 + 0.1)


def test_flex_mesh_volume_is_the_sum_of_its_layers():
    """Prisms by area times height; the band's lofted underside by Simpson's rule, exact for a ruled
    surface of triangles (its section area is quadratic in z), with the mid-section sliced from the mesh."""
    d = Design(validate({}))
    lay, parts = drive.build_parts(d)
    flex = parts[1]
    import shapely
    import trimesh
    from fourarc.geometry.outlines import flex_outline
    from stl import slice_polygons
    teeth = shapely.Polygon(flex_outline(d)).area
    fn = d.inputs["fn"]
    circ = lambda dia, n=fn: shapely.Polygon(csg.circle_points(dia, n)).area  # noqa: E731
    bore, wall = circ(2 * fits.perimeter_true_radius(lay.wall_in, fn)), circ(2 * lay.wall_out)
    holes = circ(10.0, fn // 2) + 6 * circ(3.4, 24)
    t, L, bw = 3.0, lay.cup_length, 10.0
    c = frame.band_chamfer(d, lay.wall_out)
    mesh = trimesh.Trimesh(flex.body.vertices, flex.body.faces, process=False)
    mid = slice_polygons(mesh, L - bw - 0.5 * c)[0].area  # the section, less the bore
    expected = (t * (wall - holes) + (L - bw - c - t) * (wall - bore) + bw * (teeth - bore)
                + c / 6.0 * ((wall - bore) + 4.0 * mid + (teeth - bore)))
    assert measure.predict(flex, fn).volume == pytest.approx(expected, rel=1e-7)


@pytest.mark.parametrize("kw", [{}, {"tooth": "cycloid", "fn": 48},
                                {"df": 30.0, "zc": 44, "zf": 40, "h": 1.1, "wall": 0.8, "output_bearing": "bb6",
                                 "centre_hole": 1.8, "output_bolt_circle": 17.5}])
def test_flex_spline_prints_without_supports(kw):
    """Standing on its diaphragm, no face but the bed leans over 45 degrees: the band's underside is a
    chamfer at CHAMFER_DEG (it was a flat 1.7 mm ledge, which tests/stl.py overhang_regions flagged)."""
    import numpy as np
    import trimesh
    from stl import overhang_regions
    d = Design(validate(kw))
    lay, parts = drive.build_parts(d)
    body = parts[1].body
    mesh = trimesh.Trimesh(body.vertices, body.faces, process=False)
    assert mesh.is_watertight and mesh.is_winding_consistent and mesh.body_count == 1
    assert overhang_regions(mesh) == []
    on_bed = np.all(np.abs(mesh.triangles[:, :, 2]) < 1e-9, axis=1)
    steepest = np.degrees(np.arcsin(-mesh.face_normals[~on_bed, 2].min()))
    assert steepest == pytest.approx(frame.CHAMFER_DEG, abs=0.05)  # the chamfer, and nothing steeper
    # the toothed length stays band_width; the chamfer sits below it, as tall as the largest radial step needs
    teeth_z = mesh.vertices[np.hypot(*mesh.vertices[:, :2].T) > lay.wall_out + 1e-6, 2]
    c = frame.band_chamfer(d, lay.wall_out)
    assert teeth_z.max() == pytest.approx(lay.cup_length)
    assert teeth_z.min() == pytest.approx(lay.cup_length - d.inputs["band_width"])
    tips = np.hypot(*mesh.vertices[:, :2].T).max()
    assert c * math.tan(math.radians(frame.CHAMFER_DEG)) >= tips - lay.wall_out


def test_small_printed_race_refuses_load_holes_that_cut_the_centre_hole():
    """It raised shapely's GEOSException (the output flange's face could not be triangulated)."""
    small = {"df": 30.0, "zc": 44, "zf": 40, "h": 1.1, "wall": 0.8, "output_bearing": "bb6"}
    with pytest.raises(ParamError) as err:
        build(**small, centre_hole=4.0)
    assert err.value.param == "centre_hole" and "cut into" in str(err.value)
    with pytest.raises(ParamError) as err:
        build(**small, centre_hole=0.0)
    assert err.value.param == "output_bolt_circle"
    lay, parts = build(**small, centre_hole=4.0, output_bolt_circle=19.0)  # a wider hub takes them
    out = lay.output
    assert 0.5 * (out.load_bolt_circle - 2.9 - 4.0) > 0.0


@pytest.mark.parametrize("kw", [{}, {"bearing": "61814", "df": 91.0}])
def test_wave_generator_mesh_has_no_unbridged_overhang(kw):
    """Lying on its face, only the set-screw hole's roof faces down, and it is a bridge (2.9 mm wide)."""
    import trimesh
    from stl import overhang_regions
    _, parts = drive.build_parts(Design(validate(kw)))
    body = parts[0].body
    mesh = trimesh.Trimesh(body.vertices, body.faces, process=False)
    assert mesh.is_watertight and overhang_regions(mesh) == []
    down = mesh.face_normals[:, 2] < -math.sin(math.radians(45.0))
    roof = mesh.triangles[down & (mesh.triangles[:, :, 2].min(axis=1) > 1e-6)]
    assert len(roof) > 0 and np.ptp(roof[:, :, 0]) <= 2.9 + 1e-6  # the hole's roof: narrower than a bridge
