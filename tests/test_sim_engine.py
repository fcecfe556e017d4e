"""The simulation: measured ratio, interference vs conjugate, slivers, lobe symmetry, periodicity,
backlash against clearance, and every example meshing."""

import math

import numpy as np
import pytest
import shapely

from conftest import EXAMPLES
from fourarc.geometry.design import Design
from fourarc.params.config import resolve
from fourarc.params.schema import validate
from fourarc.sim import INTERFERENCE_MM, check_mesh, simulate
from fourarc.sim.engine import measure_pairs

STEPS = 48
# sharp teeth, as the measured 47 um was found with (rounded tips cut 25 um)
COLLIDE = {"tooth": "involute", "addendum_flex": 1.0, "dedendum_circular": 1.2, "tip_radius": 0.0, "root_fillet": 0.0}


@pytest.fixture(scope="module")
def default_sim():
    return simulate(Design(validate({})), steps=STEPS)


@pytest.mark.parametrize("values,cam", [({}, "fourarc"), ({"zc": 84, "zf": 80, "tooth": "involute"}, "fourarc"),
                                        ({}, "sinusoid")], ids=["default", "zc-zf=4", "sinusoid"])
def test_the_output_turns_back_one_pitch_difference_per_period(values, cam):
    # (the ratio read back from this prescribed motion is Zf/(Zc - Zf) by construction, so it is
    # not reported as a measurement; first_contact's transmission error is what the motion shows)
    d = Design(validate(values))
    sim = simulate(d, steps=24, cam=cam, backlash=False)
    zc, zf = d.inputs["zc"], d.inputs["zf"]
    # the output turns against the input, one flex pitch less one circular pitch per mesh period
    assert sim.output_angle[-1] - sim.output_angle[0] == pytest.approx(2 * math.pi / zc - 2 * math.pi / zf, rel=1e-9)


def test_a_design_made_to_collide_interferes_and_its_conjugate_does_not():
    bad = simulate(Design(validate(COLLIDE)), steps=STEPS, backlash=False)
    assert bad.interferes and bad.max_penetration > 0.04  # 47 um measured
    assert bad.overlap.max() > 1e-3
    good = simulate(Design(validate({**COLLIDE, "tooth": "conjugate"})), steps=STEPS, backlash=False)
    assert not good.interferes and good.max_penetration <= INTERFERENCE_MM
    assert good.teeth_in_contact.min() >= 1
    assert check_mesh(Design(validate(COLLIDE)), steps=STEPS).interferes


def test_exactly_touching_flanks_are_contact_not_interference():
    # one curved flank y = 0.1 sin(x), sampled differently on each side: the polygons overlap in slivers
    x_a, x_b = np.linspace(0, 1, 51), np.linspace(0, 1, 38)
    flank_a = np.stack([x_a, 0.1 * np.sin(x_a)], -1)
    flank_b = np.stack([x_b, 0.1 * np.sin(x_b)], -1)
    below = np.concatenate([flank_a, [[1, -1], [0, -1]]])    # material under the flank
    above = np.concatenate([flank_b[::-1], [[0, 1], [1, 1]]])  # material over it
    depth, area, dist = measure_pairs(below[None], flank_a[None], above[None], flank_b[None])
    assert area[0] > 0.0 and dist[0] == 0.0                     # a sliver: positive area, touching
    sagitta = (1 / 37) ** 2 / 8 * 0.1                            # chord sag of the coarser sampling
    assert depth[0] <= 1.01 * sagitta < 1e-5 < INTERFERENCE_MM  # but no depth
    # pushed 10 um into each other, the same pair has that depth
    depth, _, _ = measure_pairs(below[None], flank_a[None], (above - [0, 0.01])[None], (flank_b - [0, 0.01])[None])
    assert depth[0] == pytest.approx(0.01, rel=0.02)


def test_conjugate_contact_has_slivers_but_no_interference(default_sim):
    assert default_sim.overlap.max() > 0.0  # touching sampled flanks overlap by slivers...
    assert default_sim.max_penetration <= INTERFERENCE_MM  # ...which do not count
    assert default_sim.teeth_in_contact.min() >= 10


def test_the_two_lobes_give_the_same_figures(default_sim):
    # tooth k and tooth k + Zf/2 sit half the neutral line apart: on the other lobe, turned by pi
    zf = default_sim.zf
    partner = (np.arange(zf) + zf // 2) % zf
    for figure in (default_sim.depth, default_sim.overlap, default_sim.clearance):
        assert np.allclose(figure, figure[:, partner], atol=1e-9)
    lobe = default_sim.lobe()
    assert np.array_equal((lobe == 0).sum(axis=1), (lobe == 1).sum(axis=1))
    for figure in (default_sim.depth, default_sim.overlap, default_sim.in_contact):
        a = np.where(lobe == 0, figure, 0).max(axis=1)
        b = np.where(lobe == 1, figure, 0).max(axis=1)
        assert np.allclose(a, b, atol=1e-9)
    assert np.array_equal((default_sim.in_contact & (lobe == 0)).sum(axis=1),
                          (default_sim.in_contact & (lobe == 1)).sum(axis=1))


def test_one_mesh_period_shows_every_configuration():
    d = Design(validate({"tooth": "involute", "shift_circular": -0.1}))  # an interfering design: figures vary
    one = simulate(d, steps=20, backlash=False)
    two = simulate(d, steps=40, periods=2, start=0.0, backlash=False)
    for a, b in ((one.depth, two.depth[20:]), (one.clearance, two.clearance[20:])):
        # the second period repeats the first with the flex teeth relabelled
        assert np.allclose(np.sort(a, axis=1), np.sort(b, axis=1), atol=1e-9)
    assert one.max_penetration > 0.0


def test_backlash_grows_with_clearance_and_vanishes_without_it():
    values = {"tooth": "conjugate"}
    figures = {}
    for c in (0.0, 0.1, 0.2):
        sim = simulate(Design(validate({**values, "clearance": c})), steps=12)
        figures[c] = sim.backlash_arcmin
        assert np.all(sim.backlash_ccw_arcmin > -1e-9) and np.all(sim.backlash_cw_arcmin > -1e-9)
    assert figures[0.0].max() < 0.5  # conjugate: nominal teeth touch both ways
    assert figures[0.2].min() == pytest.approx(2 * figures[0.1].min(), rel=0.1)  # about linear
    R = 45.0
    assert figures[0.1].min() == pytest.approx(math.degrees(2 * 0.1 / R) * 60, rel=0.15)  # 2c/R


def test_backlash_search_matches_a_direct_scan():
    # turn the printed flex by small steps until some tooth touches: the same angle as the solver's
    from fourarc.sim.bodies import bodies
    from fourarc.sim.engine import _place, _tooth_geoms

    d = Design(validate({}))
    sim = simulate(d, steps=1)
    b = bodies(d)
    zc, zf = d.inputs["zc"], d.inputs["zf"]
    phi = np.array([0.0])
    want = math.radians(sim.backlash_ccw_arcmin[0] / 60)
    teeth = np.arange(zc)
    ring = shapely.polygons(_tooth_geoms(b, b.tooth_printed.polygon, teeth, np.zeros(zc)))
    ring = shapely.union_all(ring)

    def touches(beta):
        s = np.arange(zf) * b.line.perimeter / zf + b.line.R * beta
        cells, _, _, _ = _place(b, b.cell.polygon, s[None, :], phi)
        return bool(np.any(shapely.distance(shapely.polygons(cells[0]), ring) <= 1e-6))

    assert not touches(0.999 * want)
    assert touches(1.001 * want)


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_every_printable_example_meshes_with_backlash_from_its_clearance(path):
    d = Design(resolve(path))
    sim = simulate(d, steps=STEPS)
    assert sim.max_penetration <= INTERFERENCE_MM
    assert sim.teeth_in_contact.min() >= 1
    c = d.params.flank_clearance
    reference = math.degrees(2 * c / d.cam.R) * 60  # the flank gap c each way, over the radius (design cam)
    # less the nominal mesh's own accepted penetration (up to INTERFERENCE_MM a flank): visible at small c
    slack = math.degrees(2 * INTERFERENCE_MM / d.cam.R) * 60
    assert reference - slack <= sim.backlash_arcmin.min() and sim.backlash_arcmin.max() <= 1.3 * reference


def test_the_sinusoid_cam_on_the_same_teeth_differs(default_sim):
    sin = simulate(Design(validate({})), steps=STEPS, cam="sinusoid", backlash=False)
    assert sin.max_penetration > 10 * default_sim.max_penetration


@pytest.mark.slow
@pytest.mark.parametrize("zf,diff,df,lam,form", [
    (60, 2, 60.0, 1.0, "involute"), (100, 2, 120.0, 0.995, "cycloid"), (120, 4, 150.0, 1.01, "involute"),
    (72, 2, 100.0, 0.99, "cycloid"), (160, 2, 160.0, 1.0, "involute")])
def test_conjugate_designs_mesh_across_sizes(zf, diff, df, lam, form):
    d = Design(validate({"zf": zf, "zc": zf + diff, "df": df, "lambda": lam, "tooth": "conjugate",
                         "flex_tooth": form, "dedendum": 0.6 if form == "cycloid" else 0.75,
                         "addendum": 0.5 if form == "cycloid" else 0.6}))
    sim = simulate(d, steps=360)
    assert sim.max_penetration <= INTERFERENCE_MM
    assert sim.teeth_in_contact.min() >= 1
    reference = math.degrees(2 * d.inputs["clearance"] / d.cam.R) * 60
    assert reference <= sim.backlash_arcmin.min() and sim.backlash_arcmin.max() <= 1.3 * reference


@pytest.mark.parametrize("overrides", [{}, {"tooth": "involute", "addendum_flex": 1.2}])
def test_overlap_depths_measured_on_short_runs_are_the_whole_surfaces_floats(overrides, monkeypatch):
    """_depth measures each overlap vertex against the run of the other surface near its pair
    (engine._surface_distance): on the default design's slivers (all near) and on an interfering
    involute design (vertices 0.39 mm deep, measured again on the whole surface) every pair's depth is
    the float the whole-surface distances give."""
    from fourarc.sim import engine

    def whole(inter, surf_a, surf_b):
        coords, index = shapely.get_coordinates(inter, return_index=True)
        pts = shapely.points(coords)
        da = shapely.distance(pts, shapely.linestrings(surf_a)[index])
        db = shapely.distance(pts, shapely.linestrings(surf_b)[index])
        out = np.zeros(inter.size)
        value = np.maximum(np.where(da < engine._ON_SURFACE, db, 0.0), np.where(db < engine._ON_SURFACE, da, 0.0))
        np.maximum.at(out, index, value)
        return out

    seen = []
    short = engine._depth

    def both(inter, surf_a, surf_b):
        got = short(inter, surf_a, surf_b)
        assert np.array_equal(got, whole(inter, surf_a, surf_b))
        seen.append(got)
        return got

    monkeypatch.setattr(engine, "_depth", both)
    check = engine.nominal_check(Design(validate(overrides)), 120)
    deepest = max(float(s.max()) for s in seen)
    assert deepest == check.max_penetration
    assert (deepest > engine._NEAR_MM) == bool(overrides)  # the whole-surface branch is taken where it is deep
