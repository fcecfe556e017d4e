"""Pancake layout, geometry: the dynamic spline (Zf teeth) cut as the flex teeth's envelope, and the reduction."""

import math

import numpy as np
import shapely

from fourarc.geometry import cam as cam_mod
from fourarc.geometry import conjugate as C
from fourarc.geometry import kinematics as kin
from fourarc.geometry import outlines as O
from fourarc.geometry import teeth as T
from fourarc.geometry.design import Design
from fourarc.params.schema import validate

SMALL = {"zc": 32, "zf": 30, "df": 40.0, "h": 1.0, "wall": 0.8, "tooth": "conjugate", "flex_tooth": "involute",
         "layout": "pancake"}


def _design(delta: float | None = None, **more) -> Design:
    values = {**SMALL, **more}
    if delta is not None:  # delta = df (lambda Zc/Zf - 1), eq 3
        values["lambda"] = (1.0 + delta / values["df"]) * values["zf"] / values["zc"]
    return Design(validate(values))


def _swept_vs_still(spec: C.SweepSpec, design: Design) -> float:
    """Hausdorff distance (mm) between cell 0 swept over a whole lobe and the undeformed cell on +x."""
    lobe = 0.5 * math.pi * spec.zf / spec.zc
    swept = C.swept_space(spec, wg_angles=np.linspace(-lobe, lobe, 721), hulls=False)
    cell = C.flex_cell(spec.cell).polygon
    still = shapely.Polygon(T.place(cell, np.array([[design.cam.R, 0.0]]), np.array([[1.0, 0.0]]))[0])
    return float(shapely.hausdorff_distance(swept, still))


def test_as_delta_goes_to_zero_the_dynamic_space_is_the_flex_tooth_itself():
    # the relative motion against a Zf ring is the wave alone: its envelope shrinks onto the tooth with delta
    far, near = (_swept_vs_still(C.dynamic_spec(d.sweep_spec), d) for d in (_design(0.4), _design(0.1)))
    assert near < 0.75 * 0.1 and far < 0.75 * 0.4  # within the wave's radial reach (delta/2 each way, + slide)
    assert near < 0.4 * far
    # against the Zc ring the same tooth rolls through the mesh: no such limit
    d = _design(0.1)
    assert _swept_vs_still(d.sweep_spec, d) > 20 * near


def test_printed_dynamic_space_is_the_envelope_opened_by_the_clearance():
    d = _design(clearance=0.1)
    nominal, printed = shapely.Polygon(O.dynamic_outline(d)), shapely.Polygon(O.printed_dynamic_outline(d))
    grown = nominal.buffer(0.1, quad_segs=24)
    # the printed bore is the nominal one grown by the clearance, up to the tip rounding (tip_radius 0.2)
    assert printed.symmetric_difference(grown).area < 0.02 * (grown.area - nominal.area)
    assert printed.contains(nominal.buffer(0.099))


def test_dynamic_bore_has_zf_equal_spaces_and_the_circular_splines_tip_and_root_circles():
    d = _design()
    bore, ring = O.dynamic_outline(d), O.circular_outline(d)
    r = np.hypot(*bore.T)
    assert abs(r.max() - np.hypot(*ring.T).max()) < 0.002  # both roots: the flex tips' deepest reach
    deep = r > r.max() - 0.01 * (r.max() - r.min())
    assert np.count_nonzero(deep & ~np.roll(deep, 1)) == 30  # one space bottom per flex tooth
    a = 2 * math.pi / 30  # turned by one pitch it is itself
    turned = bore @ np.array([[math.cos(a), math.sin(a)], [-math.sin(a), math.cos(a)]])
    assert shapely.hausdorff_distance(shapely.Polygon(bore), shapely.Polygon(turned)) < 0.002


def test_reduction_is_zf_over_zc_minus_zf_with_the_output_turning_against_the_input():
    d = _design()
    zc, zf = 32, 30
    phi = np.linspace(0.0, 2 * math.pi / zc * 5, 11)
    # the flex teeth's mean polar angle in the circular spline's frame: what the dynamic spline turns with
    mean = []
    for a in phi:
        teeth = O.flex_teeth_on_cam(d, float(a)).mean(axis=1)
        turned = np.arctan2(teeth[:, 1], teeth[:, 0]) + a
        mean.append(float(np.mean(np.unwrap(turned - turned[0]) + turned[0])))
    slope = np.polyfit(phi, np.unwrap(mean), 1)[0]
    assert abs(slope - kin.output_rotation(1.0, zc, zf)) < 1e-3 * abs(slope)
    assert slope < 0  # against the input
    assert abs(-1.0 / slope - kin.reduction_ratio(zc, zf)) < 0.01  # 15:1
    # against the Zf ring (the dynamic spline's frame) the teeth have no net rotation: phi = pi is phi = 0
    spec = C.dynamic_spec(d.sweep_spec)
    cell = C.flex_cell(spec.cell).polygon
    a, b = C.lobe_poses(spec, np.array([0.0, math.pi]), cell)
    assert np.abs(a - b).max() < 1e-9
    psi = cam_mod.flex_rotation(1.0, zf, zf)
    assert psi == -1.0
