"""Part layout rules: bearings, bolt patterns, shafts; predictions of the descriptions."""

import math

import pytest

from conftest import EXAMPLES
from fourarc.geometry import fits
from fourarc.geometry.design import Design
from fourarc.params.config import resolve
from fourarc.params.schema import ParamError, validate
from fourarc.parts import csg, drive, measure
from fourarc.params.bearings import BEARINGS_618


def build(**kw):
    return drive.build_parts(Design(validate(kw)))


def test_every_example_builds_all_parts():
    for path in EXAMPLES:
        lay, parts = drive.build_parts(Design(resolve(path)))
        assert tuple(p.name for p in parts) == drive.PART_NAMES
        assert lay.wall_out <= Design(resolve(path)).cam.R + 0.5 * Design(resolve(path)).inputs["wall"]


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
    d = Design(validate({}))
    lay, parts = drive.build_parts(d)
    flex = parts[1]
    import shapely
    from fourarc.geometry.outlines import flex_outline
    teeth = shapely.Polygon(flex_outline(d)).area
    fn = d.inputs["fn"]
    circ = lambda dia, n=fn: shapely.Polygon(csg.circle_points(dia, n)).area  # noqa: E731
    bore, wall = circ(2 * fits.perimeter_true_radius(lay.wall_in, fn)), circ(2 * lay.wall_out)
    holes = circ(10.0, fn // 2) + 6 * circ(3.4, 24)
    t, L, bw = 3.0, lay.cup_length, 10.0
    expected = t * (wall - holes) + (L - bw - t) * (wall - bore) + bw * (teeth - bore)
    assert measure.predict(flex, fn).volume == pytest.approx(expected, rel=1e-9)
