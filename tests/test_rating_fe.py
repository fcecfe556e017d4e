"""The rating's plane-stress FE kernels against scikit-fem's own: the batched stiffness and stresses, the
batched sector solves against one solve per contact, and the contact search against the whole ring."""

import math

import numpy as np
import pytest
import scipy.sparse as sp
import shapely
from skfem import asm
from skfem.models.elasticity import linear_elasticity

from fourarc.geometry.design import Design
from fourarc.params.materials import MATERIALS
from fourarc.params.schema import validate
from fourarc.rating import band as band_mod
from fourarc.rating import contact
from fourarc.rating.fe import Elastic, mesh_polygons, solve_columns, splu


@pytest.fixture(scope="module")
def plate():
    """A 4 x 2 mm PETG plate with a hole, 3 mm thick (a few hundred P2 elements)."""
    a = np.linspace(0.0, 2.0 * math.pi, 24, endpoint=False)
    hole = np.stack([1.0 + 0.4 * np.cos(a), 1.0 - 0.4 * np.sin(a)], -1)
    outer = np.array([[0.0, 0.0], [4.0, 0.0], [4.0, 2.0], [0.0, 2.0]])
    return Elastic(mesh_polygons([outer, hole], [(1.0, 1.0)], 0.3), 2000.0, 0.38, 3.0)


def test_stiffness_is_scikit_fems_linear_elasticity(plate):
    K0 = plate.thickness_mm * asm(linear_elasticity(*plate.lame), plate.basis)
    assert abs(plate.K - K0).max() <= 1e-12 * abs(K0).max()


def test_batched_stresses_are_skfems_interpolation_column_by_column(plate):
    u = np.random.default_rng(1).standard_normal((plate.ndofs, 11)) * 1e-3
    vm, principal, centroids = plate.stresses(u, chunk=4)
    lam, mu = plate.lame
    for j in (0, 5, 10):
        g = plate.basis.interpolate(u[:, j]).grad
        exx, eyy, exy = g[0, 0], g[1, 1], 0.5 * (g[0, 1] + g[1, 0])
        sxx, syy, sxy = lam * (exx + eyy) + 2 * mu * exx, lam * (exx + eyy) + 2 * mu * eyy, 2 * mu * exy
        np.testing.assert_allclose(vm[:, j], np.sqrt(sxx ** 2 - sxx * syy + syy ** 2 + 3 * sxy ** 2).max(1),
                                   rtol=1e-12)
        top = (0.5 * (sxx + syy) + np.sqrt((0.5 * (sxx - syy)) ** 2 + sxy ** 2)).max(1)
        np.testing.assert_allclose(principal[:, j], top, rtol=1e-12)
    one = plate.stresses(u[:, 3])
    np.testing.assert_allclose(one[0], vm[:, 3], rtol=1e-14)
    np.testing.assert_allclose(centroids, plate.mesh.p[:, plate.mesh.t].mean(axis=1).T)


def test_column_blocks_solve_as_one_column_at_a_time(plate):
    K = plate.K + 1e-3 * abs(plate.K).max() * sp.identity(plate.ndofs)  # a free plate: held by a small spring
    lu = splu(K)
    rhs = np.random.default_rng(2).standard_normal((plate.ndofs, 9))
    X = solve_columns(lu, rhs, chunk=4)
    for j in range(9):
        np.testing.assert_allclose(X[:, j], lu.solve(rhs[:, j].copy()), rtol=1e-10, atol=1e-14 * abs(X).max())


@pytest.fixture(scope="module")
def design():
    return Design(validate({}))


def test_sector_stresses_per_contact_are_single_solves(design):
    """Every loaded contact's root and rim stress per N (one factorization, the contacts as columns) is what
    a sector loaded at that contact first gives."""
    c = contact.first_contacts(design, 1.0)
    petg = MATERIALS["petg"]
    pick = [0, 5]  # not len // 2: the other lobe mirrors the first contact
    fs = band_mod.flex_sector(design, petg.E_MPa, petg.poisson, c.point[0], c.normal[0], 0.3,
                              others=(c.point[pick], c.normal[pick]))
    at, normal = band_mod.to_tooth(c.point[pick[1]:pick[1] + 1], c.normal[pick[1]:pick[1] + 1], c.point[0],
                                   design.params.zf)  # the same sector (tooth 0's), loaded there alone
    # loaded there first, the same contacts (so the same mesh: it is graded at every loaded contact)
    alone = band_mod.flex_sector(design, petg.E_MPa, petg.poisson, at[0], normal[0], 0.3,
                                 others=(c.point[pick], c.normal[pick]))
    assert fs.root_at[0] == pytest.approx(fs.root_stress_per_N, rel=1e-9)
    assert fs.rim_at[0] == pytest.approx(fs.rim_stress_per_N, rel=1e-9)
    assert fs.root_at[1] == pytest.approx(alone.root_stress_per_N, rel=1e-9)
    assert fs.rim_at[1] == pytest.approx(alone.rim_stress_per_N, rel=1e-9)
    assert fs.root_at[1] != pytest.approx(fs.root_at[0], rel=1e-3)  # a different contact: a different stress


def test_ring_pieces_meet_a_cell_exactly_where_the_whole_ring_does(design):
    """The contact search's per-tooth ring pieces against the whole printed ring, on cells swept from clear
    to jammed (the same predicate, so the same contacts to the bit)."""
    bore = contact.ring_bore(design, printed=True)
    r_out = float(np.hypot(bore[:, 0], bore[:, 1]).max()) + 2.0 * design.mt
    a = np.linspace(0.0, 2.0 * math.pi, 720, endpoint=False)
    whole = shapely.Polygon(r_out * np.stack([np.cos(a), np.sin(a)], -1), holes=[bore])
    b = contact.bodies(design, contact.sim_cam(design))
    zf = b.zf
    teeth = np.arange(zf)
    s0 = teeth * (b.line.perimeter / zf)
    pts0, _, _ = b.line.frame(s0)
    pieces = contact._ring_pieces(design, "circular", np.arctan2(pts0[:, 1], pts0[:, 0]), 3.0 * math.pi / zf)
    hits = 0
    for beta in np.linspace(0.0, 0.25 * 2.0 * math.pi / zf, 9):
        pts, nrm, _ = b.line.frame(s0 + b.line.R * beta)
        tan = np.stack([-nrm[:, 1], nrm[:, 0]], -1)
        cell = b.cell.polygon
        xy = pts[:, None, :] + cell[None, :, 1:2] * nrm[:, None, :] + cell[None, :, 0:1] * tan[:, None, :]
        cells = shapely.polygons(xy)
        got = shapely.intersects(cells, pieces)
        np.testing.assert_array_equal(got, shapely.intersects(cells, whole))
        hits += int(got.sum())
    assert 0 < hits < 9 * zf


def test_graded_mesh_recovers_the_stress_concentration_of_a_hole():
    """A plate of width W with a central hole of diameter d = W/10 under tension: the recovered surface stress
    at the hole (graded mesh, nodal averaging) against Howland's Kt = 3.03 on the gross section (Phil. Trans.
    R. Soc. A 229, 1930; Peterson's Stress Concentration Factors, chart 4.1; Heywood's 2 + (1 - d/W)^3 on the
    net section gives 3.032). A quarter plate, 3 W long, on symmetry supports."""
    from skfem import ElementTriP2, ElementVector, FacetBasis, LinearForm, asm

    from fourarc.rating.fe import Grading, normal_penalty

    d, W = 2.0, 20.0
    half = 1.5 * W
    a = np.linspace(0.5 * math.pi, 0.0, 64)
    arc = 0.5 * d * np.stack([np.cos(a), np.sin(a)], -1)
    outline = np.concatenate([[[half, 0.0], [half, 0.5 * W], [0.0, 0.5 * W]], arc])

    @LinearForm
    def tension(v, w):
        return 1.0 * v[0]  # 1 MPa on the end face

    kt = []
    for base in (1.0, 1.0 / math.sqrt(2.0)):
        mesh = mesh_polygons([outline], [], base, Grading(spots=((arc, 0.1 * base, 0.0),), coarse_mm=base))
        m = Elastic(mesh, 1000.0, 0.3, 1.0)
        pts = m.dof_points[m.boundary_nodes]
        K = m.K
        for axis in (0, 1):
            on = m.boundary_nodes[pts[:, axis] < 1e-9]
            K = K + normal_penalty(m, on, np.tile(np.eye(2)[axis], (len(on), 1)), 1e6)
        end = FacetBasis(mesh, ElementVector(ElementTriP2()), facets=mesh.facets_satisfying(lambda x: x[0] > half - 1e-9))
        u = splu(K).solve(asm(tension, end))
        _, principal = m.nodal_stresses(u)
        hole = m.boundary_nodes[np.abs(np.linalg.norm(pts, axis=1) - 0.5 * d) < 1e-6]
        kt.append(float(principal[hole].max()))
        _, at_points, _ = m.stresses(u)
        assert at_points.max() < kt[-1]  # the quadrature points sit inside the surface: lower
    assert kt[0] == pytest.approx(3.03, rel=0.01) and kt[1] == pytest.approx(3.03, rel=0.01)
    assert abs(kt[1] / kt[0] - 1.0) < 0.005


def test_nodal_stresses_of_a_uniform_strain_are_exact(plate):
    """A linear displacement field: every element gives the same stress at its nodes, so the average is it."""
    x, y = plate.dof_points[:, 0], plate.dof_points[:, 1]
    u = np.zeros(plate.ndofs)
    u[0::2], u[1::2] = 1e-3 * x, -0.38e-3 * y  # uniaxial stress of E * 1e-3 along x (plane stress)
    vm, principal = plate.nodal_stresses(u)
    np.testing.assert_allclose(principal, 2.0, rtol=1e-9)
    np.testing.assert_allclose(vm, 2.0, rtol=1e-9)


def test_smoothing_keeps_the_vertices_and_rounds_only_the_zone():
    """The four-point scheme keeps every vertex, halves the turn at each, and leaves corners and points
    outside the radii zone alone; thinning keeps corners."""
    a = np.linspace(0.0, 2.0 * math.pi, 24, endpoint=False)
    circle = 10.0 * np.stack([np.cos(a), np.sin(a)], -1)
    square = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])
    smoothed = band_mod.smooth_polygon(circle, (9.0, 11.0), levels=2)
    assert len(smoothed) == 4 * len(circle)
    assert all(np.min(np.linalg.norm(smoothed - p, axis=1)) < 1e-12 for p in circle)
    assert band_mod._turns(smoothed).max() < 0.3 * band_mod._turns(circle).max()
    assert np.allclose(np.linalg.norm(smoothed, axis=1), 10.0, rtol=2e-4)  # on the circle, nearly
    np.testing.assert_array_equal(band_mod.smooth_polygon(circle, (20.0, 30.0)), circle)
    np.testing.assert_array_equal(band_mod.smooth_polygon(square, (0.0, 5.0)), square)  # 90 deg corners
    dense = np.concatenate([np.stack([np.linspace(-1, 1, 201)[:-1], np.full(200, -1.0)], -1),
                            np.stack([np.full(200, 1.0), np.linspace(-1, 1, 201)[:-1]], -1),
                            np.stack([np.linspace(1, -1, 201)[:-1], np.full(200, 1.0)], -1),
                            np.stack([np.full(200, -1.0), np.linspace(1, -1, 201)[:-1]], -1)])
    thin = band_mod.thin_polygon(dense, np.full(len(dense), 0.1))
    assert all(np.min(np.linalg.norm(thin - c, axis=1)) < 1e-12 for c in square)
    assert np.linalg.norm(np.roll(thin, -1, axis=0) - thin, axis=1).min() > 0.099 - 1e-9
    assert 4 * 18 <= len(thin) <= 4 * 20  # 0.1 mm apart (0.11 where the 0.01 mm steps round)


def test_sector_stresses_converge_on_one_refinement(design):
    """Issue 24 item 7: the flex sector's root and rim stress per N at every contact, and the circular one's root
    stress at the contacts that can set the rating, move by under 3 % from the full model's sector size to one
    refinement (the convergence block's)."""
    from fourarc.rating.model import FULL

    c = contact.first_contacts(design, 1.0)
    first = int(np.argmin(c.beta))
    petg = MATERIALS["petg"]
    runs = []
    for h in (FULL.sector, FULL.refined().sector):
        fs = band_mod.flex_sector(design, petg.E_MPa, petg.poisson, c.point[first], c.normal[first], h,
                                  others=(c.point, c.normal))
        rs = band_mod.ring_sector(design, petg.E_MPa, petg.poisson, c.ring_point[first], c.ring_normal[first], h,
                                  others=(c.ring_point, c.ring_normal))
        runs.append((np.concatenate([fs.root_at, fs.rim_at]), rs.root_at))
    (flex, ring), (flex_fine, ring_fine) = runs
    assert np.all(flex > 0) and np.all(ring > 0)
    assert np.max(np.abs(flex_fine / flex - 1.0)) < 0.03
    # the ring teeth that can set the rating (at least half the largest stress per N); measured: one contact at
    # 0.38 of it moves 4.7 %, every other under 1.2 %
    big = ring >= 0.5 * ring.max()
    assert np.max(np.abs(ring_fine[big] / ring[big] - 1.0)) < 0.03
    assert abs(ring_fine.max() / ring.max() - 1.0) < 0.03


def test_thinning_keeps_a_round_outside_the_zone():
    """A chord of a thinned outline never cuts across a round: on a 0.2 mm fillet (a printed corner) spaced at
    0.1 mm the kept vertices turn by at most the limit, where the spacing alone would cut about 29 deg at once."""
    a = np.linspace(0.0, 0.5 * math.pi, 2001)
    arc = 0.2 * np.stack([np.cos(a), np.sin(a)], -1)
    loop = np.concatenate([arc, [[-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]]])  # closed by corners far off
    spacing = np.full(len(loop), 0.1)

    def widest(thin):  # the largest angle a kept chord of the arc subtends (deg)
        on = thin[np.abs(np.linalg.norm(thin, axis=1) - 0.2) < 1e-9]
        return math.degrees(np.diff(np.arctan2(on[:, 1], on[:, 0])).max())

    assert widest(band_mod.thin_polygon(loop, spacing)) > 25.0
    limit = math.radians(band_mod.THIN_TURN_DEG)
    assert widest(band_mod.thin_polygon(loop, spacing, np.full(len(loop), limit))) <= band_mod.THIN_TURN_DEG + 0.05
    # a straight run is still thinned to the spacing
    line = np.stack([np.linspace(0.0, 1.0, 101), np.zeros(101)], -1)
    square = np.concatenate([line, [[1.0, 1.0], [0.0, 1.0]]])
    assert len(band_mod.thin_polygon(square, np.full(len(square), 0.1), np.full(len(square), limit))) <= 13


@pytest.mark.slow  # two dynamic-spline sectors of the pancake, about 20 s
def test_dynamic_spline_sector_converges_on_one_refinement():
    """Issue 24 item 7 on the pancake's dynamic spline (pancake_30): its root stress per N at every loaded contact
    moves under 3 % on one refinement. Its fillet runs past the root zone, where the outline is thinned at half
    the mesh size: before thin_polygon kept the rounds there, a chord across the fillet made a kink whose
    stress jumped 6.5 % at the refined size (and pancake_30's momentary torque 6.9 %)."""
    from pathlib import Path

    from fourarc.params.config import resolve
    from fourarc.rating.model import FULL, layout_meshes

    d = Design(resolve(Path(__file__).parents[1] / "examples" / "pancake_30.toml", {}, None))
    mesh = layout_meshes(d)[1]
    assert mesh.name == "dynamic"
    c = contact.first_contacts(d, 1.0, mesh.name, mesh.motion)
    first = int(np.argmin(c.beta))
    mat = MATERIALS[str(d.params.structure_material)]
    bore = contact.ring_bore(d, mesh.name, printed=True)
    runs = [band_mod.ring_sector(d, mat.E_MPa, mat.poisson, c.ring_point[first], c.ring_normal[first], h,
                                 face=mesh.face, bore=bore, teeth=d.params.zf,
                                 others=(c.ring_point, c.ring_normal)).root_at
            for h in (FULL.sector, FULL.refined().sector)]
    assert np.all(runs[0] > 0)
    assert np.max(np.abs(runs[1] / runs[0] - 1.0)) < 0.03


def test_find_elements_and_probes_are_skfems(plate):
    """fe.find_elements picks the element skfem's k-d tree finder picks, and fe.probes is Basis.probes entry
    for entry; both refuse a point outside the mesh."""
    from skfem import Basis, ElementTriP2

    from fourarc.rating.fe import find_elements, probes

    rng = np.random.default_rng(3)
    x = np.stack([rng.uniform(0.0, 4.0, 500), rng.uniform(0.0, 2.0, 500)])
    x = x[:, np.hypot(x[0] - 1.0, x[1] - 1.0) > 0.45]  # clear of the hole (its polygon lies inside the circle)
    finder = plate.mesh.element_finder()
    np.testing.assert_array_equal(find_elements(plate.mesh, x), finder(*x))
    basis = Basis(plate.mesh, ElementTriP2())
    mine, theirs = probes(basis, x).tocsr(), basis.probes(x).tocsr()
    assert (mine != theirs).nnz == 0 and mine.nnz == theirs.nnz
    with pytest.raises(ValueError):
        find_elements(plate.mesh, np.array([[5.0], [1.0]]))


def test_nodal_stresses_at_some_nodes_are_the_same_floats(plate):
    """Evaluating only the elements touching the asked nodes gives exactly the whole recovery's values there."""
    u = np.random.default_rng(2).standard_normal((plate.ndofs, 5)) * 1e-3
    vm, principal = plate.nodal_stresses(u)
    at = plate.boundary_nodes[::3]
    vm_at, principal_at = plate.nodal_stresses(u, at)
    np.testing.assert_array_equal(vm_at[at], vm[at])
    np.testing.assert_array_equal(principal_at[at], principal[at])
    rest = np.setdiff1d(np.arange(len(plate.dof_points)), at)
    assert np.isnan(vm_at[rest]).all() and np.isnan(principal_at[rest]).all()


def test_surface_peaks_are_the_k_d_tree_neighbourhood_means():
    """band._surface_peaks (one neighbour table, a sparse product, exact means only near the top) equals, float
    for float, the largest mean over cKDTree ball neighbourhoods of each column's picked points."""
    from scipy.spatial import cKDTree

    rng = np.random.default_rng(4)
    t = np.sort(rng.uniform(0.0, 2.0 * math.pi, 900))
    points = np.stack([np.cos(t), np.sin(t)], -1) * (5.0 + 0.3 * np.sin(7.0 * t))[:, None]
    values = rng.standard_normal((900, 6)) + 3.0 * np.cos(3.0 * t)[:, None]
    picks = rng.uniform(size=(900, 6)) > 0.3
    picks[:, 0] = True
    span = 0.08
    peaks = band_mod._surface_peaks(points, values, picks, span)
    for j in range(6):
        p, v = points[picks[:, j]], values[picks[:, j], j]
        near = cKDTree(p).query_ball_point(p, span)
        assert peaks[j] == max(v[k].mean() for k in near)
