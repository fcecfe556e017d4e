"""The loaded-drive model: continuity with the simulation, the reduced band against the full FE,
mesh convergence, and the trends the physics requires."""

import math

import numpy as np
import pytest

from conftest import ROOT
from fourarc.geometry.design import Design
from fourarc.params.config import resolve
from fourarc.params.materials import MATERIALS
from fourarc.params.schema import validate
from fourarc.rating import band as band_mod
from fourarc.rating.contact import first_contacts
from fourarc.rating.model import rate
from fourarc.sim import simulate


@pytest.fixture(scope="module")
def default_full():
    """The default design's full rating with one mesh refinement (about 20 s)."""
    return rate(Design(validate({})), fast=False, convergence=True)


def _fast(**values):
    return rate(Design(validate(values)), fast=True, convergence=False)


@pytest.mark.parametrize("config", [None, "examples/reference/hdp30_like.toml"])
def test_backlash_at_zero_load_is_the_simulations(config):
    design = Design(resolve(str(ROOT / config) if config else None, {}))
    cam = "sinusoid" if design.inputs["cam_shape"] == "sinusoid" else "fourarc"
    sim = simulate(design, steps=1, cam=cam)
    ccw, cw = first_contacts(design, 1.0), first_contacts(design, -1.0)
    assert math.degrees(ccw.backlash_rad) * 60 == pytest.approx(sim.backlash_ccw_arcmin[0], abs=2e-3)
    assert math.degrees(cw.backlash_rad) * 60 == pytest.approx(sim.backlash_cw_arcmin[0], abs=2e-3)


def test_rating_reports_the_simulated_backlash_and_a_continuous_curve(default_full):
    sim = simulate(Design(validate({})), steps=1)
    total = float(sim.backlash_ccw_arcmin[0] + sim.backlash_cw_arcmin[0])
    assert default_full["backlash_arcmin"] == pytest.approx(total, abs=4e-3)
    curve = np.array(default_full["torque_twist"])
    assert curve[0].tolist() == [0.0, 0.0]
    assert np.all(np.diff(curve[:, 0]) > 0) and np.all(np.diff(curve[:, 1]) > 0)
    assert default_full["lost_motion_arcmin"] > default_full["backlash_arcmin"]


def test_reduced_band_agrees_with_the_full_fe(default_full):
    check = default_full["reduced_check"]
    assert check["K_T1_rel"] < 0.10 and check["K_T2_rel"] < 0.10
    assert check["ratcheting_rel"] < 0.10
    assert check["efficiency_T2_rel"] < 0.10


def test_mesh_convergence_under_three_percent(default_full):
    """Issue 24 item 7: every figure of the convergence block, tooth-root stresses per N included (the flex one
    moved 5.3 % before the sectors were graded at their fillets and read from the recovered surface stress)."""
    conv = default_full["mesh_convergence"]
    assert "tooth_root_stress_flex" in conv and "tooth_root_stress_circular" in conv
    for name, moved in conv.items():
        assert moved is not None and moved < 0.03, name


def test_rated_torque_is_the_smallest_criterion(default_full):
    rated = {k: v for k, v in default_full["criteria_Nm"]["rated"].items() if v is not None}
    assert default_full["rated_torque_Nm"] == pytest.approx(min(rated.values()), rel=1e-9)
    assert default_full["limited_by"] == min(rated, key=rated.get)
    assert 0 < default_full["rated_torque_Nm"] <= default_full["peak_torque_Nm"]
    assert default_full["ratcheting_torque_Nm"] > default_full["peak_torque_Nm"]
    assert 0 < default_full["efficiency"] < 1 and default_full["drag_torque_Nm"] > 0
    assert default_full["teeth_loaded"] >= 2 and default_full["max_tooth_force_N"] > 0


def test_stiffer_material_stiffer_drive():
    """PLA > PETG > nylon in E; at the same torques (K3 spans the loaded range) the drive follows."""
    k3 = {m: _fast(material=m)["stiffness_Nm_per_rad"]["K3"] for m in ("pla", "petg", "nylon")}
    assert MATERIALS["pla"].E_MPa > MATERIALS["petg"].E_MPa > MATERIALS["nylon"].E_MPa
    assert k3["pla"] > k3["petg"] > k3["nylon"]


@pytest.mark.slow  # six ratings; tests/test_rating_variants.py keeps cheap ratcheting laws (flank, friction) in the default tier
def test_ratcheting_rises_with_deeper_engagement():
    """lambda deepens the engagement of a standard ring (a conjugate ring is re-cut to every lambda,
    so there the addendum deepens it); both raise the ratcheting torque."""
    runs = [_fast(**{"lambda": lam, "tooth": "involute"}) for lam in (0.995, 1.0, 1.005)]
    depth = [r["engagement_depth_mm"] for r in runs]
    assert depth[0] < depth[1] < depth[2]
    by_lambda = [r["ratcheting_torque_Nm"] for r in runs]
    assert by_lambda[0] < by_lambda[1] < by_lambda[2]
    by_addendum = [_fast(addendum=a)["ratcheting_torque_Nm"] for a in (0.5, 0.6, 0.7)]
    assert by_addendum[0] < by_addendum[1] < by_addendum[2]


@pytest.mark.slow  # six ratings; tests/test_rating_variants.py keeps cheap ratcheting laws (flank, friction) in the default tier
def test_a_thicker_flex_wall_raises_ratcheting_only_where_the_flex_spans_between_balls():
    """The flex wall enters the skip through the flex's own radial give under the lobe load.

    On balls the flex spans between discrete supports and that give is most of the separation
    (measured at 200 N of lobe force: 2.90, 2.19, 1.67 mm for walls 0.8, 1.0, 1.2 mm), so a thicker
    wall raises the ratcheting torque. On the continuous printed cam the flex cannot go in between
    supports: its give is the local squeeze at the teeth, the printed circular spline's ring carries
    almost all of the separation, and the wall only re-shares the lobe's load among its teeth. There
    the skip torque may not rise; it must stay within the 3 % every reported figure converges to."""
    balls = [_fast(wall=w, bearing="balls")["ratcheting_torque_Nm"] for w in (0.8, 1.0, 1.2)]
    assert balls[0] < balls[1] < balls[2]
    cam = [_fast(wall=w)["ratcheting_torque_Nm"] for w in (0.8, 1.0, 1.2)]
    assert max(cam) / min(cam) - 1.0 < 0.03


def test_root_stress_falls_with_a_larger_root_fillet():
    """The same load (the default design's first contact) on teeth printed with root_fillet 0, 0.1, 0.2 mm.

    Beyond 0.2 mm the default's tooth space leaves no room for a larger fillet: the
    stress stays within 4 % of the 0.2 mm value (measured 0.099 and 0.096 MPa/N).
    """
    c = first_contacts(Design(validate({})), 1.0)
    i = int(np.argmin(c.beta))
    petg = MATERIALS["petg"]
    stress = [band_mod.flex_sector(Design(validate({"root_fillet": f})), petg.E_MPa, petg.poisson, c.point[i],
                                   c.normal[i], 0.1).root_stress_per_N for f in (0.0, 0.1, 0.2)]
    assert stress[0] > stress[1] > stress[2]


def test_sinusoid_cam_rates_on_the_sinusoid():
    four = _fast()
    sinus = _fast(cam_shape="sinusoid")
    assert sinus["backlash_arcmin"] != pytest.approx(four["backlash_arcmin"], rel=1e-3)


@pytest.mark.slow  # full FE of every example
@pytest.mark.parametrize("config", sorted(p.name for p in (ROOT / "examples").glob("*.toml")))
def test_every_example_converges(config):
    """Issue 24 item 7 on every example: each figure of the convergence block (the pancake's dynamic-spline root
    and the repeated peak torque among them) moves under 3 % on one refinement."""
    out = rate(Design(resolve(str(ROOT / "examples" / config), {})), fast=False, convergence=True)
    for name, moved in out["mesh_convergence"].items():
        assert moved is not None and moved < 0.03, name
    assert out["reduced_check"]["K_T2_rel"] < 0.10


def test_cam_contact_is_unilateral_and_its_active_set_settles(default_full):
    """At rated torque the band bears on part of the cam and lifts off the rest; every contact
    solve of the torque table settled (tiny complementarity residual)."""
    cam = default_full["cam_contact_at_rated"]
    assert 0 < cam["patches_in_contact"] < cam["patches"]
    assert cam["extent_deg"] == pytest.approx(cam["patches_in_contact"] * cam["patch_deg"], abs=0.05)
    assert sum(b - a if b > a else b - a + 360.0 for a, b in cam["arcs_deg"]) == pytest.approx(cam["extent_deg"],
                                                                                                 abs=0.5)
    assert cam["force_N"] > 0
    assert cam["active_set"]["solves"] > 100 and cam["active_set"]["max_residual"] < 1e-8


@pytest.mark.slow  # a full rating of its own; the default tier keeps the unilateral cam's active-set test
def test_cam_play_lets_the_band_lift_and_the_drive_soften(default_full):
    """With cam_fit the as-assembled gap opens between the lobes: the band bears on less of the cam
    and the drive is softer (the full FE closes the gap itself)."""
    loose = rate(Design(validate({"cam_fit": 0.15})), fast=False, convergence=False)
    cam, tight = loose["cam_contact_at_rated"], default_full["cam_contact_at_rated"]
    assert tight["as_assembled_gap_mm"]["max"] == 0.0 < cam["as_assembled_gap_mm"]["max"]
    assert cam["extent_deg"] < tight["extent_deg"]
    assert loose["stiffness_Nm_per_rad"]["K1"] < default_full["stiffness_Nm_per_rad"]["K1"]
    assert loose["ratcheting_torque_Nm"] < default_full["ratcheting_torque_Nm"]
