"""The rating's finite elements against closed forms: a ring under two opposed radial loads
(plane-stress P2 band elements) and a tube in torsion (the axisymmetric cup model), within 2 %."""

import math

import pytest

from fourarc.params.materials import MATERIALS
from fourarc.rating import springs


@pytest.mark.parametrize("radius, thickness", [(45.0, 1.5), (30.0, 2.0), (20.0, 2.5)])
def test_ring_under_two_opposed_loads(radius, thickness):
    petg = MATERIALS["petg"]
    load = 10.0
    fe = springs.ring_across_fe(radius, thickness, 10.0, petg.E_MPa, petg.poisson, load, thickness / 3.0)
    closed = springs.RING_ACROSS * load * radius ** 3 / (petg.E_MPa * 10.0 * thickness ** 3 / 12.0)
    assert fe == pytest.approx(closed, rel=0.02)
    # and the FE is not trivially the formula: a thicker ring moves far less
    assert springs.ring_across_fe(radius, 2 * thickness, 10.0, petg.E_MPa, petg.poisson, load,
                                  thickness / 3.0) < 0.2 * fe


@pytest.mark.parametrize("radius, wall, length", [(45.0, 1.0, 72.0), (20.0, 0.8, 30.0)])
def test_tube_in_torsion(radius, wall, length):
    import numpy as np

    G = MATERIALS["petg"].G_MPa
    ri, ro = radius - wall / 2, radius + wall / 2
    loop = np.array([[ri, 0.0], [ro, 0.0], [ro, length], [ri, length]])
    fe = springs.axisymmetric_torsion_stiffness([loop], G, held=lambda r, z: z >= length - 1e-9,
                                                turned=lambda r, z: z <= 1e-9, max_edge_mm=wall / 2)
    thin = G * 2.0 * math.pi * radius ** 3 * wall / length
    assert fe == pytest.approx(springs.tube_torsion_closed_form(radius, wall, length, G), rel=0.02)
    assert fe == pytest.approx(thin, rel=0.02)


def test_the_cup_is_softer_than_its_bare_wall():
    """The diaphragm adds compliance between the band and the output clamp."""
    G = MATERIALS["petg"].G_MPa
    cup = springs.cup_torsion_stiffness(45.0, 1.0, 72.0, 3.0, 10.0, 28.0, 10.0, G, 1.0)
    bare = springs.tube_torsion_closed_form(45.0, 1.0, 72.0 - 5.0, G)
    assert 0.3 * bare < cup < bare


def test_torsional_buckling_follows_batdorf():
    """tau_cr = 0.85 (gamma Z)^(3/4) pi^2 D / (L^2 t): a wall twice as thick buckles at about 2^(9/4) x."""
    petg = MATERIALS["petg"]
    one = springs.torsional_buckling_torque(45.0, 1.0, 72.0, petg.E_MPa, petg.poisson)
    two = springs.torsional_buckling_torque(45.0, 2.0, 72.0, petg.E_MPa, petg.poisson)
    assert two / one == pytest.approx(2.0 * 2.0 ** 1.25, rel=1e-9)
