"""The flex spline's toothed band as a plane-stress body on the cam, loaded through its teeth.

Incremental, linear model about the deformed state, written in the band's own
(undeformed, printed) frame: the outline of :func:`fourarc.geometry.outlines.flex_outline`
(whatever tooth form, tip radius or root fillet the teeth have) and the wall's inner
circle, thickness ``band_width``. In that frame the cam is a frictionless,
bilateral normal support of the inner face (penalty springs along the radius);
the cup is tangential springs from the inner face to the output rotation theta
whose sum is the cup's torsional stiffness (:func:`fourarc.rating.springs.cup_torsion_stiffness`).
Each flex tooth that reaches the ring meets it at the contact of
:mod:`fourarc.rating.contact` through the ring tooth's compliance. Contact is
unilateral: a linear complementarity problem in the tooth forces, solved
exactly (scipy NNLS on the Cholesky factor) for each output rotation.

:class:`Flexibility` is the condensed operator the solver uses; the reduced
("fast") form builds the same operator from one tooth sector (tooth-pair
stiffness, no rim coupling), so both go through :func:`solve_contacts`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.optimize as so
import scipy.sparse as sp
import scipy.sparse.linalg as spla
import shapely
from numpy.typing import NDArray

from ..geometry import outlines
from ..geometry.design import Design
from .contact import Contacts
from .fe import Elastic, mesh_polygons, normal_penalty, patch_operator

#: Penalty stiffness of the cam support, per node, as a multiple of E * thickness (N/mm).
PENALTY = 1e3


def patch_radius(design: Design) -> float:
    """Half-width over which a tooth contact force is spread, mm (a tenth of a module, a line contact's order)."""
    return 0.1 * design.mt


@dataclass(frozen=True)
class Flexibility:
    """The band condensed onto its contacts: d = a theta + C lam (normal displacements, mm),
    T = t_theta theta + t_lam . lam (torque in the cup, N mm). ``state`` rebuilds the displacement."""

    a: NDArray
    C: NDArray
    t_theta: float
    t_lam: NDArray
    radial: NDArray          # inward radial displacement at each contact per contact force (mm/N)
    radial_theta: NDArray    # the same per unit output rotation (mm/rad)
    basis_theta: NDArray | None = None   # FE displacement per unit theta (full model only)
    basis_lam: NDArray | None = None     # FE displacement per unit contact force (columns)


@dataclass(frozen=True)
class LoadState:
    """The drive at one output rotation: contact forces (N) along each contact normal, torque (N mm)."""

    theta: float
    forces: NDArray
    torque: float
    radial_mm: NDArray


def solve_contacts(flex: Flexibility, gaps: NDArray, ring_compliance: float, theta: float) -> LoadState:
    """Unilateral tooth contact at output rotation theta (rad): forces lam >= 0 with
    gap + a theta + (C + ring) lam >= 0, complementary. Exact, by NNLS on the Cholesky factor."""
    M = flex.C + ring_compliance * np.eye(len(gaps))
    q = gaps + flex.a * theta
    if not len(q) or np.all(q >= 0.0):
        lam = np.zeros(len(q))
    else:
        L = sla.cholesky(0.5 * (M + M.T), lower=True)
        rhs = -sla.solve_triangular(L, q, lower=True)
        lam, _ = so.nnls(L.T, rhs, maxiter=50 * len(q))
    torque = flex.t_theta * theta + float(flex.t_lam @ lam)
    radial = flex.radial_theta * theta + flex.radial @ lam
    return LoadState(theta=theta, forces=lam, torque=torque, radial_mm=radial)


@dataclass(frozen=True)
class BandModel:
    """The meshed band with its supports (see the module docstring)."""

    model: Elastic
    inner_nodes: NDArray
    inner_radius: float
    cup_stiffness: float   # N mm / rad

    @property
    def spring_per_node(self) -> float:
        return self.cup_stiffness / (len(self.inner_nodes) * self.inner_radius ** 2)

    def stiffness(self) -> sp.csr_matrix:
        m = self.model
        pts = m.dof_points[self.inner_nodes]
        er = pts / np.linalg.norm(pts, axis=1)[:, None]
        et = np.stack([-er[:, 1], er[:, 0]], -1)
        cam = normal_penalty(m, self.inner_nodes, er, PENALTY * m.E_MPa * m.thickness_mm)
        cup = normal_penalty(m, self.inner_nodes, et, self.spring_per_node)
        return (m.K + cam + cup).tocsc()

    def theta_load(self) -> NDArray:
        """Loads (N) of a unit output rotation through the cup springs."""
        m = self.model
        pts = m.dof_points[self.inner_nodes]
        et = np.stack([-pts[:, 1], pts[:, 0]], -1) / np.linalg.norm(pts, axis=1)[:, None]
        f = np.zeros(m.ndofs)
        k = self.spring_per_node * self.inner_radius
        f[2 * self.inner_nodes] = k * et[:, 0]
        f[2 * self.inner_nodes + 1] = k * et[:, 1]
        return f


def band_model(design: Design, E_MPa: float, poisson: float, cup_stiffness: float, max_edge_mm: float
               ) -> BandModel:
    """Mesh the printed band (teeth from :func:`~fourarc.geometry.outlines.flex_outline`) and its supports."""
    p = design.inputs
    r_in = design.cam.R - 0.5 * p["wall"]
    outer = outlines.flex_outline(design)
    n = max(64, int(math.ceil(2.0 * math.pi * r_in / max_edge_mm)))
    a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    inner = r_in * np.stack([np.cos(a), -np.sin(a)], -1)  # clockwise: a hole boundary
    mesh = mesh_polygons([outer, inner], [(0.0, 0.0)], max_edge_mm)
    model = Elastic(mesh, E_MPa, poisson, p["band_width"])
    r = np.linalg.norm(model.dof_points[model.boundary_nodes], axis=1)
    inner_nodes = model.boundary_nodes[np.abs(r - r_in) < 1e-3 * max_edge_mm + 1e-6 * r_in]
    return BandModel(model=model, inner_nodes=inner_nodes, inner_radius=r_in, cup_stiffness=cup_stiffness)


def band_flexibility(band: BandModel, contacts: Contacts, radius: float) -> Flexibility:
    """Condense the full band FE onto the contacts (one LU, one solve per contact)."""
    m = band.model
    K = band.stiffness()
    rows = [patch_operator(m, m.nodes_near(contacts.point[i], radius), contacts.normal[i])
            for i in range(len(contacts.tooth))]
    er = contacts.point / np.linalg.norm(contacts.point, axis=1)[:, None]
    radial_rows = [patch_operator(m, m.nodes_near(contacts.point[i], radius), -er[i])  # inward positive
                   for i in range(len(contacts.tooth))]
    B = sp.vstack(rows).tocsr() if rows else sp.csr_matrix((0, m.ndofs))
    Br = sp.vstack(radial_rows).tocsr() if radial_rows else sp.csr_matrix((0, m.ndofs))
    rhs = np.column_stack([band.theta_load(), B.T.toarray()])
    X = spla.splu(K).solve(rhs)
    X_theta, X_lam = X[:, 0], X[:, 1:]
    # torque carried by the cup springs: sum k r (theta r - e_t . u)
    f_theta = band.theta_load()
    t_row = f_theta  # k r e_t at the inner nodes
    t_theta = band.cup_stiffness - float(t_row @ X_theta)
    t_lam = -(t_row @ X_lam)
    return Flexibility(a=B @ X_theta, C=B @ X_lam, t_theta=t_theta, t_lam=np.asarray(t_lam),
                       radial=Br @ X_lam, radial_theta=Br @ X_theta, basis_theta=X_theta, basis_lam=X_lam)


# -- one tooth sector: the reduced tooth stiffness and the root stress ---------------

@dataclass(frozen=True)
class SectorResult:
    """One loaded tooth in a three-tooth sector: normal stiffness (N/mm) and stresses per N (MPa/N)."""

    stiffness: float
    radial_compliance: float   # inward radial travel of the patch per N of contact force (mm/N)
    root_stress_per_N: float   # largest principal stress in the tooth region, away from the patch
    rim_stress_per_N: float    # largest von Mises stress in the rim under the tooth
    model: Elastic
    displacement: NDArray


def flex_sector(design: Design, E_MPa: float, poisson: float, point: NDArray, normal: NDArray,
                max_edge_mm: float) -> SectorResult:
    """Flex tooth (the printed band outline) with a pitch each side, on the cam, loaded at ``point``.

    Undeformed band frame; the sector is cut from the band around the tooth at
    ``point``. The inner face rests on the cam (normal support), the radial cuts
    are held (the rest of the rim). The teeth are the printed ones (tip radius, root fillet).
    """
    p = design.inputs
    zf, R, wall = p["zf"], design.cam.R, p["wall"]
    r_in = R - 0.5 * wall
    centre = math.atan2(point[1], point[0])
    k = round(centre / (2 * math.pi / zf))
    band = shapely.Polygon(outlines.flex_outline(design), holes=[
        r_in * np.stack([np.cos(a), np.sin(a)], -1) for a in [np.linspace(0, 2 * math.pi, 2048, endpoint=False)]])
    half = 1.5 * 2.0 * math.pi / zf
    mid = 2.0 * math.pi * k / zf
    a = np.linspace(mid - half, mid + half, 64)
    wedge = shapely.Polygon(np.concatenate([[[0.0, 0.0]], 2.0 * R * np.stack([np.cos(a), np.sin(a)], -1)]))
    model = _sector_model(band.intersection(wedge), E_MPa, poisson, p["band_width"], max_edge_mm)
    pts = model.dof_points[model.boundary_nodes]
    r = np.linalg.norm(pts, axis=1)
    ang = np.arctan2(pts[:, 1], pts[:, 0])
    dang = np.angle(np.exp(1j * (ang - mid)))
    inner = model.boundary_nodes[np.abs(r - r_in) < 1e-6 * r_in + 1e-3 * max_edge_mm]
    cut = model.boundary_nodes[np.abs(np.abs(dang) - half) * r < 1e-3 * max_edge_mm + 1e-6]
    er_in = model.dof_points[inner] / np.linalg.norm(model.dof_points[inner], axis=1)[:, None]
    K = model.K + normal_penalty(model, inner, er_in, PENALTY * E_MPa * p["band_width"])
    K = K + normal_penalty(model, cut, np.tile([1.0, 0.0], (len(cut), 1)), PENALTY * E_MPa * p["band_width"])
    K = K + normal_penalty(model, cut, np.tile([0.0, 1.0], (len(cut), 1)), PENALTY * E_MPa * p["band_width"])
    root = design.flex_tooth.low_radius - design.cam.R0 + R  # tooth root in the band's frame
    return _load_patch(design, model, K.tocsc(), point, normal, r_in + wall, root, teeth_outside=True)


def ring_sector(design: Design, E_MPa: float, poisson: float, point: NDArray, normal: NDArray,
                max_edge_mm: float) -> SectorResult:
    """Circular-spline tooth (the printed bore) with a pitch each side, in its housing wall.

    Wave-generator frame at angle 0; loaded at ``point`` along ``normal`` (the
    force on the ring tooth); the outer face (root + housing_wall) is held.
    """
    p = design.inputs
    bore = outlines.printed_circular_outline(design)
    r_root = float(np.hypot(bore[:, 0], bore[:, 1]).max())
    r_out = r_root + p["housing_wall"]
    zc = p["zc"]
    mid = math.atan2(point[1], point[0])
    half = 1.5 * 2.0 * math.pi / zc
    a = np.linspace(mid - half, mid + half, 96)
    outer = shapely.Polygon(np.concatenate([[[0.0, 0.0]], r_out * np.stack([np.cos(a), np.sin(a)], -1)]))
    model = _sector_model(outer.difference(shapely.Polygon(bore)), E_MPa, poisson, p["band_width"], max_edge_mm)
    pts = model.dof_points[model.boundary_nodes]
    held = model.boundary_nodes[np.linalg.norm(pts, axis=1) > r_out - 1e-3 * max_edge_mm - 1e-6 * r_out]
    K = model.K
    for d in ([1.0, 0.0], [0.0, 1.0]):
        K = K + normal_penalty(model, held, np.tile(d, (len(held), 1)), PENALTY * E_MPa * p["band_width"])
    return _load_patch(design, model, K.tocsc(), point, normal, r_root, r_root, teeth_outside=False)


def _sector_model(sector: shapely.Geometry, E_MPa: float, poisson: float, thickness: float, max_edge_mm: float
                  ) -> Elastic:
    """Mesh a sector cut from a spline (its largest piece, should the cut leave slivers)."""
    if sector.geom_type != "Polygon":
        sector = max(sector.geoms, key=lambda g: g.area)
    outline = np.asarray(shapely.geometry.polygon.orient(sector, 1.0).exterior.coords)[:-1]
    return Elastic(mesh_polygons([outline], [], max_edge_mm), E_MPa, poisson, thickness)


def _load_patch(design: Design, model: Elastic, K: sp.spmatrix, point: NDArray, normal: NDArray,
                zone_radius: float, root_radius: float, teeth_outside: bool) -> SectorResult:
    """Unit patch load at ``point``; stiffness, radial travel and peak stresses away from the patch.

    Teeth lie beyond ``zone_radius`` (flex: the rim's outer face) or inside it
    (ring: the root circle); the rest is the rim. Root stress is the largest
    principal stress within 0.1 module outside / 0.3 module inside the tooth of
    ``root_radius`` (the fillets), so the contact's own stress is not taken for it.
    """
    radius = patch_radius(design)
    nodes = model.nodes_near(point, radius)
    row = patch_operator(model, nodes, normal)
    u = spla.splu(K).solve(row.T.toarray()[:, 0])
    er = point / np.linalg.norm(point)
    disp = float((row @ u)[0])
    radial = float((patch_operator(model, nodes, -er) @ u)[0])
    vm, principal, cen = model.stresses(u)
    away = np.linalg.norm(cen - point, axis=1) > 3.0 * radius + 0.25 * design.mt
    rc = np.linalg.norm(cen, axis=1)
    tooth_zone = rc > zone_radius if teeth_outside else rc < zone_radius
    m = design.mt
    into_tooth = (rc - root_radius) if teeth_outside else (root_radius - rc)
    root_zone = away & (into_tooth >= -0.1 * m) & (into_tooth <= 0.3 * m)
    root = float(principal[root_zone].max()) if np.any(root_zone) else float(principal[away & tooth_zone].max())
    rim = float(vm[away & ~tooth_zone].max()) if np.any(away & ~tooth_zone) else 0.0
    return SectorResult(stiffness=1.0 / disp, radial_compliance=radial, root_stress_per_N=root,
                        rim_stress_per_N=rim, model=model, displacement=u)
