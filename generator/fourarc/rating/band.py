"""The flex spline's toothed band as a plane-stress body on the cam, loaded through its teeth.

Incremental, linear model about the deformed state, written in the band's own
(undeformed, printed) frame: the outline of :func:`fourarc.geometry.outlines.flex_outline`
(whatever tooth form, tip radius or root fillet the teeth have) and the wall's inner
circle, thickness ``band_width``. The cup is tangential springs from the inner face
to the output rotation theta whose sum is the cup's torsional stiffness
(:func:`fourarc.rating.springs.cup_torsion_stiffness`); they alone hold the band
(its rigid motions included). The cam is a rigid, frictionless, *unilateral*
support on patches of the inner face (``cam_rows``, 4 deg each), along the radius: it can push the band out, never
pull it in, and the band may lift off it where its as-assembled gap
(:attr:`fourarc.geometry.design.Design.assembled`: 0 on a perimeter-matched cam)
opens. Each flex tooth that reaches the ring meets it at the contact of
:mod:`fourarc.rating.contact` through the ring tooth's compliance. Tooth and cam
contacts together form one linear complementarity problem in the contact forces,
solved for each output rotation by block principal pivoting (:func:`lcp`), warm-started
from the previous rotation's active set; its convergence is checked (the
complementarity residual) and reported.

The contact forces start from zero at zero torque: the band's spreading preload
on the cam (a fraction of a newton per lobe on the default design) is left out,
so the band lifts as soon as the tooth loads pull it (a slightly soft bound).

:class:`Flexibility` is the condensed operator the solver uses; the reduced
("fast") form builds the same operator from one tooth sector (tooth-pair
stiffness, no rim coupling, no cam rows), so both go through :func:`solve_contacts`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import shapely
from numpy.typing import NDArray

from ..geometry import outlines
from ..geometry.design import Design
from ..geometry.plane import sorted_union
from .contact import Contacts
from .fe import Elastic, Grading, mesh_polygons, normal_penalty, patch_operator, probes, solve_columns, splu

#: Cam contact patches round the band's inner face (4 degrees each): each costs one FE solve.
CAM_PATCHES = 90
#: Block-pivoting rounds before the contact solve falls back to NNLS.
LCP_ROUNDS = 30
#: Penalty stiffness of the cam support, per node, as a multiple of E * thickness (N/mm).
PENALTY = 1e3
#: Sector meshes: element size at the tooth-root fillets, as a fraction of the sector's base size.
ROOT_FINE = 0.15
#: Sector meshes: element size along the flex rim's circle where its stress is read, as a fraction of the base size.
RIM_FINE = 0.3
#: Sector meshes: the largest element (a ring's housing wall, far from its teeth), as a multiple of the base size.
WALL_COARSE = 4.0
#: Root and rim stresses are not read within this many modules (arc) of a sector's cuts: a held cut
#: through the root land is a corner the real band does not have (its stress grows on refinement).
CUT_MARGIN = 0.3
#: Vertex spacing (modules) of a sector's outline over its tooth roots before it is smoothed, the same for
#: every mesh size (so the smoothed fillet is one curve, refined or not): the printed bores are offsets of
#: polygons, facets 0.03-0.05 mm long joined by round arcs of the clearance (each a local stress raiser that a
#: finer mesh would resolve more and more); at 0.025 module each arc and its facet become one smoothed vertex.
ROOT_SPACING = 0.025
#: The root stress is a surface node's averaged with its neighbours within this many modules (a fillet's
#: peak, not one node's: :func:`_surface_peaks`).
PEAK_SPAN = 0.05
#: Four-point subdivisions of a sector's outline over its tooth roots (:func:`smooth_polygon`): the
#: fillets' polygon corners then turn by a quarter of what they did.
SMOOTH_LEVELS = 2
#: A vertex of a sector's outline turning more than this (deg) is a corner, not a polygon of a round.
SHARP_DEG = 30.0
#: Outside the root zone a thinned sector outline turns at most this much (deg) between kept vertices.
THIN_TURN_DEG = 10.0
#: Surface points per block in :func:`_surface_peaks` (a block's distance table is this many rows by all points).
PEAK_ROWS = 32
#: Points on a rim circle inside a sector at which its stress is read (a few microns apart).
RIM_SAMPLES = 2001


def patch_radius(design: Design) -> float:
    """Half-width over which a tooth contact force is spread, mm (a tenth of a module, a line contact's order)."""
    return 0.1 * design.mt


@dataclass(frozen=True)
class Flexibility:
    """The band condensed onto its contacts: the first ``a.size - cam_gap.size`` unknowns are the
    tooth contacts, the rest the cam patches (full model only).

    d = a theta + C f (displacement along each contact force, mm; opening positive),
    T = t_theta theta + t_lam . f (torque in the cup, N mm). ``radial`` maps all
    forces to the inward radial displacement at each *tooth* contact. ``state``
    rebuilds the displacement from the bases."""

    a: NDArray
    C: NDArray
    t_theta: float
    t_lam: NDArray
    radial: NDArray          # (teeth, all): inward radial displacement at each tooth contact per force (mm/N)
    radial_theta: NDArray    # the same per unit output rotation (mm/rad)
    basis_theta: NDArray | None = None   # FE displacement per unit theta (full model only)
    basis_lam: NDArray | None = None     # FE displacement per unit contact force (columns)
    cam_gap: NDArray = field(default_factory=lambda: np.zeros(0))   # as-assembled gap at each cam node, mm
    cam_angle: NDArray = field(default_factory=lambda: np.zeros(0))  # each cam node's polar angle (band frame)

    @property
    def n_teeth(self) -> int:
        return self.a.size - self.cam_gap.size


@dataclass(frozen=True)
class LoadState:
    """The drive at one output rotation: contact forces (N) along each contact normal, torque (N mm).

    ``forces`` are the tooth contacts', ``cam_forces`` the cam's on each inner-face node (outward,
    N; empty for the reduced model); ``pivots`` the active-set iterations the solve took."""

    theta: float
    forces: NDArray
    torque: float
    radial_mm: NDArray
    cam_forces: NDArray = field(default_factory=lambda: np.zeros(0))
    pivots: int = 0
    residual: float = 0.0


def lcp(M: NDArray, q: NDArray, start: NDArray | None = None, rounds: int | None = None
        ) -> tuple[NDArray, int, float]:
    """Solve w = M z + q, z >= 0, w >= 0, z . w = 0 for a symmetric positive definite M (unique z).

    Block principal pivoting (Judice & Pires, Comput. Oper. Res. 21, 1994) from the
    active set ``start`` (bool mask): solve the active rows for z with the others at
    zero, swap every infeasible index. Should it not settle in ``rounds`` (it can
    cycle), the exact Lawson-Hanson NNLS on the Cholesky factor finishes
    (min |L^T z + L^-1 q| over z >= 0 is the same problem). Returns z, the rounds
    taken (``rounds + 1``: NNLS finished) and the complementarity residual
    max |min(z diag M, w)| relative to max |q| (the check that the active set converged).
    """
    rounds = LCP_ROUNDS if rounds is None else rounds
    n = len(q)
    if n == 0 or np.all(q >= 0.0):
        return np.zeros(n), 0, 0.0
    scale = float(np.max(np.abs(q)))
    tol = 1e-9 * scale
    active = (q < -tol) if start is None else start.copy()
    z = np.zeros(n)
    for it in range(1, rounds + 1):
        z = np.zeros(n)
        idx = np.flatnonzero(active)
        if idx.size:
            z[idx] = sla.cho_solve(sla.cho_factor(M[np.ix_(idx, idx)]), -q[idx])
        w = M @ z + q
        bad = (active & (z < -1e-9 * float(np.max(np.abs(z))))) | (~active & (w < -tol))
        if not bad.any():
            break
        active = active ^ bad
    else:
        import scipy.optimize as so  # only this fallback needs it: a quarter of the rating's import time

        L = sla.cholesky(M, lower=True)
        z, _ = so.nnls(L.T, -sla.solve_triangular(L, q, lower=True), maxiter=50 * n)
        it = rounds + 1
    z = np.maximum(z, 0.0)
    w = M @ z + q
    return z, it, float(np.max(np.abs(np.minimum(z * np.diag(M), w)))) / scale


def solve_contacts(flex: Flexibility, gaps: NDArray, ring_compliance: float, theta: float,
                   start: NDArray | None = None) -> LoadState:
    """Unilateral tooth and cam contact at output rotation theta (rad): forces f >= 0 with
    gap + a theta + (C + ring) f >= 0, complementary (:func:`lcp`, warm-started from ``start``)."""
    nt = flex.n_teeth
    M = flex.C + np.diag(np.concatenate([np.full(nt, ring_compliance), np.zeros(flex.cam_gap.size)]))
    q = np.concatenate([gaps, flex.cam_gap]) + flex.a * theta
    f, pivots, residual = lcp(0.5 * (M + M.T), q, start)
    torque = flex.t_theta * theta + float(flex.t_lam @ f)
    radial = flex.radial_theta * theta + flex.radial @ f
    return LoadState(theta=theta, forces=f[:nt], torque=torque, radial_mm=radial, cam_forces=f[nt:],
                     pivots=pivots, residual=residual)


@dataclass(frozen=True)
class BandModel:
    """The meshed band with its supports (see the module docstring)."""

    model: Elastic
    inner_nodes: NDArray
    inner_radius: float
    cup_stiffness: float   # N mm / rad
    cam_patches: int = 0   # number of cam contact patches (0: :data:`CAM_PATCHES`)

    @property
    def spring_per_node(self) -> float:
        return self.cup_stiffness / (len(self.inner_nodes) * self.inner_radius ** 2)

    def stiffness(self) -> sp.csr_matrix:
        """The band's stiffness with the cup springs (N/mm); the cam enters as contacts, not here."""
        m = self.model
        pts = m.dof_points[self.inner_nodes]
        er = pts / np.linalg.norm(pts, axis=1)[:, None]
        et = np.stack([-er[:, 1], er[:, 0]], -1)
        cup = normal_penalty(m, self.inner_nodes, et, self.spring_per_node)
        return (m.K + cup).tocsc()

    def cam_rows(self) -> sp.csr_matrix:
        """One row per cam patch (:attr:`patches` equal angular bins of the inner face): the
        mean outward radial displacement of its nodes, the direction of the cam's force on them.

        A patch, not a node, per contact (a mortar-like weak form): the count and so
        the cost do not grow with the mesh, and refining the mesh refines the band, not the contact."""
        m = self.model
        nodes = self.inner_nodes
        pts = m.dof_points[nodes]
        er = pts / np.linalg.norm(pts, axis=1)[:, None]
        bins = self.patch_of_node
        weight = 1.0 / np.bincount(bins, minlength=self.patches)[bins]
        rows = np.repeat(bins, 2)
        cols = np.stack([2 * nodes, 2 * nodes + 1], -1).ravel()
        return sp.csr_matrix(((er * weight[:, None]).ravel(), (rows, cols)), shape=(self.patches, m.ndofs))

    @property
    def patches(self) -> int:
        return self.cam_patches or CAM_PATCHES

    @property
    def patch_of_node(self) -> NDArray:
        """The cam patch of each inner-face node (the bin of width 2 pi / patches its angle is nearest)."""
        pts = self.model.dof_points[self.inner_nodes]
        a = np.mod(np.arctan2(pts[:, 1], pts[:, 0]), 2.0 * math.pi)
        return np.round(a / (2.0 * math.pi / self.patches)).astype(int) % self.patches

    @property
    def patch_angles(self) -> NDArray:
        """Centre polar angle (band frame, rad) of each cam patch."""
        return np.arange(self.patches) * (2.0 * math.pi / self.patches)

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


def band_model(design: Design, E_MPa: float, poisson: float, cup_stiffness: float, max_edge_mm: float,
               cam_patches: int = 0, face: float | None = None) -> BandModel:
    """Mesh the printed band (teeth from :func:`~fourarc.geometry.outlines.flex_outline`) and its supports;
    ``face``: the face width of the mesh it carries (unset: ``band_width``)."""
    p = design.params
    face = p.band_width if face is None else face
    r_in = design.cam.R - 0.5 * p.wall
    outer = outlines.flex_outline(design)
    n = max(64, int(math.ceil(2.0 * math.pi * r_in / max_edge_mm)))
    a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    inner = r_in * np.stack([np.cos(a), -np.sin(a)], -1)  # clockwise: a hole boundary
    mesh = mesh_polygons([outer, inner], [(0.0, 0.0)], max_edge_mm)
    model = Elastic(mesh, E_MPa, poisson, face)
    r = np.linalg.norm(model.dof_points[model.boundary_nodes], axis=1)
    inner_nodes = model.boundary_nodes[np.abs(r - r_in) < 1e-3 * max_edge_mm + 1e-6 * r_in]
    return BandModel(model=model, inner_nodes=inner_nodes, inner_radius=r_in, cup_stiffness=cup_stiffness,
                     cam_patches=cam_patches)


def assembled_gap(design: Design, angles: NDArray) -> NDArray:
    """Radial gap (mm) between the assembled band and the cam at band-frame polar ``angles`` (rad).

    From :attr:`~fourarc.geometry.design.Design.assembled`: its quadrant's nodes sit at equal
    arc length from the long axis (band angle 0) to the short axis (pi/2), so a band
    angle maps to a node by arc length; the other quadrants are mirrors.
    """
    ring = design.assembled.ring
    folded = np.mod(angles, math.pi)
    folded = np.minimum(folded, math.pi - folded)
    along = np.linspace(0.0, 0.5 * math.pi, len(ring.gap))
    return np.maximum(np.interp(folded, along, ring.gap), 0.0)


def band_flexibility(band: BandModel, contacts: Contacts, radius: float, cam_gap: NDArray) -> Flexibility:
    """Condense the full band FE onto the tooth contacts and the cam patches (one LU, one solve per contact).

    ``cam_gap`` is the as-assembled gap at each cam patch (``band.patch_angles``, mm)."""
    m = band.model
    K = band.stiffness()
    rows = [patch_operator(m, m.nodes_near(contacts.point[i], radius), contacts.normal[i])
            for i in range(len(contacts.tooth))]
    er = contacts.point / np.linalg.norm(contacts.point, axis=1)[:, None]
    radial_rows = [patch_operator(m, m.nodes_near(contacts.point[i], radius), -er[i])  # inward positive
                   for i in range(len(contacts.tooth))]
    B = sp.vstack(rows + [band.cam_rows()]).tocsr()
    Br = sp.vstack(radial_rows).tocsr() if radial_rows else sp.csr_matrix((0, m.ndofs))
    f_theta = band.theta_load()  # k r e_t at the inner nodes
    rhs = np.column_stack([f_theta, B.T.toarray()])
    X = solve_columns(splu(K), rhs)
    X_theta, X_lam = X[:, 0], X[:, 1:]
    # torque carried by the cup springs: sum k r (theta r - e_t . u)
    t_theta = band.cup_stiffness - float(f_theta @ X_theta)
    t_lam = -(f_theta @ X_lam)
    return Flexibility(a=B @ X_theta, C=B @ X_lam, t_theta=t_theta, t_lam=np.asarray(t_lam),
                       radial=Br @ X_lam, radial_theta=Br @ X_theta, basis_theta=X_theta, basis_lam=X_lam,
                       cam_gap=np.asarray(cam_gap, float), cam_angle=band.patch_angles)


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
    root_at: NDArray = field(default_factory=lambda: np.zeros(0))  # root stress per N at each of ``others``
    rim_at: NDArray = field(default_factory=lambda: np.zeros(0))   # rim stress per N at each of ``others``


def to_tooth(points: NDArray, normals: NDArray, target: NDArray, teeth: int) -> tuple[NDArray, NDArray]:
    """Contact points and normals turned by whole pitches of a ``teeth``-tooth spline onto the tooth of
    ``target`` (every tooth is the same: a sector's tooth stands for each)."""
    pitch = 2.0 * math.pi / teeth
    d = np.round((math.atan2(target[1], target[0]) - np.arctan2(points[:, 1], points[:, 0])) / pitch) * pitch
    c, s_ = np.cos(d)[:, None], np.sin(d)[:, None]

    def turn(v: NDArray) -> NDArray:
        return np.concatenate([c * v[:, :1] - s_ * v[:, 1:], s_ * v[:, :1] + c * v[:, 1:]], 1)

    return turn(points), turn(normals)


def flex_sector(design: Design, E_MPa: float, poisson: float, point: NDArray, normal: NDArray,
                max_edge_mm: float, face: float | None = None,
                others: tuple[NDArray, NDArray] | None = None) -> SectorResult:
    """Flex tooth (the printed band outline) with a pitch each side, on the cam, loaded at ``point``.

    Undeformed band frame; the sector is cut from the band around the tooth at
    ``point``. The inner face rests on the cam (normal support), the radial cuts
    are held (the rest of the rim). The teeth are the printed ones (tip radius, root fillet).
    """
    p = design.params
    face = p.band_width if face is None else face
    zf, R, wall = p.zf, design.cam.R, p.wall
    r_in = R - 0.5 * wall
    centre = math.atan2(point[1], point[0])
    k = round(centre / (2 * math.pi / zf))
    band = shapely.Polygon(outlines.flex_outline(design), holes=[
        r_in * np.stack([np.cos(a), np.sin(a)], -1) for a in [np.linspace(0, 2 * math.pi, 2048, endpoint=False)]])
    half = 1.5 * 2.0 * math.pi / zf
    mid = 2.0 * math.pi * k / zf
    a = np.linspace(mid - half, mid + half, 64)
    wedge = shapely.Polygon(np.concatenate([[[0.0, 0.0]], 2.0 * R * np.stack([np.cos(a), np.sin(a)], -1)]))
    root = design.flex_tooth.low_radius - design.cam.R0 + R  # tooth root in the band's frame
    zone = (root - 0.1 * design.mt, root + 0.3 * design.mt)  # the fillets and root lands (see _load_patch)
    others = None if others is None else to_tooth(*others, point, zf)
    loads = np.vstack([point] + ([] if others is None else [others[0]]))
    model = _sector_model(band.intersection(wedge), E_MPa, poisson, face, max_edge_mm, zone, r_in + wall, True,
                          design.mt, loads, patch_radius(design), rim=(r_in + wall, (mid - half, mid + half)))
    pts = model.dof_points[model.boundary_nodes]
    r = np.linalg.norm(pts, axis=1)
    ang = np.arctan2(pts[:, 1], pts[:, 0])
    dang = np.angle(np.exp(1j * (ang - mid)))
    inner = model.boundary_nodes[np.abs(r - r_in) < 1e-6 * r_in + 1e-3 * max_edge_mm]
    cut = model.boundary_nodes[np.abs(np.abs(dang) - half) * r < 1e-3 * max_edge_mm + 1e-6]
    er_in = model.dof_points[inner] / np.linalg.norm(model.dof_points[inner], axis=1)[:, None]
    K = model.K + normal_penalty(model, inner, er_in, PENALTY * E_MPa * face)
    K = K + normal_penalty(model, cut, np.tile([1.0, 0.0], (len(cut), 1)), PENALTY * E_MPa * face)
    K = K + normal_penalty(model, cut, np.tile([0.0, 1.0], (len(cut), 1)), PENALTY * E_MPa * face)
    return _load_patch(design, model, K.tocsc(), point, normal, r_in + wall, root, teeth_outside=True,
                       cuts=(mid - half, mid + half), rim_circles=(r_in, r_in + wall), others=others)


def ring_sector(design: Design, E_MPa: float, poisson: float, point: NDArray, normal: NDArray,
                max_edge_mm: float, face: float | None = None, bore: NDArray | None = None,
                teeth: int | None = None, others: tuple[NDArray, NDArray] | None = None) -> SectorResult:
    """Ring tooth (the printed bore: the circular spline's, or ``bore`` of ``teeth`` teeth, the pancake's
    dynamic spline) with a pitch each side, in its housing wall, ``face`` wide (unset: ``band_width``).

    Wave-generator frame at angle 0; loaded at ``point`` along ``normal`` (the
    force on the ring tooth); the outer face (root + housing_wall) is held.
    """
    p = design.params
    face = p.band_width if face is None else face
    bore = outlines.printed_circular_outline(design) if bore is None else bore
    r_root = float(np.hypot(bore[:, 0], bore[:, 1]).max())
    r_out = r_root + p.housing_wall
    zc = p.zc if teeth is None else teeth
    mid = math.atan2(point[1], point[0])
    half = 1.5 * 2.0 * math.pi / zc
    # the outer arc's chords about as long as the wall's coarse elements (more vertices would pin small ones)
    n = max(16, int(math.ceil(2.0 * half * r_out / (WALL_COARSE * max_edge_mm))) + 1)
    a = np.linspace(mid - half, mid + half, n)
    outer = shapely.Polygon(np.concatenate([[[0.0, 0.0]], r_out * np.stack([np.cos(a), np.sin(a)], -1)]))
    zone = (r_root - 0.3 * design.mt, r_root + 0.1 * design.mt)  # the fillets and root lands (see _load_patch)
    others = None if others is None else to_tooth(*others, point, zc)
    loads = np.vstack([point] + ([] if others is None else [others[0]]))
    model = _sector_model(outer.difference(shapely.Polygon(bore)), E_MPa, poisson, face, max_edge_mm, zone,
                          r_root, False, design.mt, loads, patch_radius(design))
    pts = model.dof_points[model.boundary_nodes]
    sagitta = r_out * (1.0 - math.cos(half / (n - 1)))  # the chords' midpoints lie this far inside r_out
    held = model.boundary_nodes[np.linalg.norm(pts, axis=1) > r_out - sagitta - 1e-3 * max_edge_mm - 1e-6 * r_out]
    K = model.K
    for d in ([1.0, 0.0], [0.0, 1.0]):
        K = K + normal_penalty(model, held, np.tile(d, (len(held), 1)), PENALTY * E_MPa * face)
    return _load_patch(design, model, K.tocsc(), point, normal, r_root, r_root, teeth_outside=False,
                       cuts=(mid - half, mid + half), rim_circles=(r_root + 0.25 * design.mt,), others=others)


def _sector_model(sector: shapely.Geometry, E_MPa: float, poisson: float, thickness: float, max_edge_mm: float,
                  zone: tuple[float, float], teeth_from: float, teeth_outside: bool, module: float,
                  loads: NDArray, patch: float, rim: tuple[float, tuple[float, float]] | None = None) -> Elastic:
    """Mesh a sector cut from a spline (its largest piece, should the cut leave slivers), graded: elements of
    :data:`ROOT_FINE` times ``max_edge_mm`` at the outline's points within the radii ``zone`` (the root fillets,
    where the root stress is read), ``max_edge_mm`` over the teeth (the outline's points beyond ``teeth_from``:
    outside it if ``teeth_outside``) and a module or more round them, growing to :data:`WALL_COARSE` times it
    in a thick wall (the ring's housing) far from them; the fine size also within ``patch`` of the ``loads``
    (the contacts: their patches then hold many nodes, so a patch's load sits where its contact is, whatever
    the mesh); :data:`RIM_FINE` times it along the ``rim`` circle
    (radius, (from, to) polar angles) if set, where the rim stress is read inside the body."""
    if sector.geom_type != "Polygon":
        sector = max(sector.geoms, key=lambda g: g.area)
    outline = np.asarray(shapely.geometry.polygon.orient(sector, 1.0).exterior.coords)[:-1]
    r = np.linalg.norm(outline, axis=1)
    fine = ROOT_FINE * max_edge_mm
    in_zone = (r >= zone[0]) & (r <= zone[1])
    spacing = np.where(in_zone, ROOT_SPACING * module, 0.5 * max_edge_mm)
    # outside the zone the outline is not smoothed: thinned, it keeps its rounds (THIN_TURN_DEG)
    turn = np.where(in_zone, np.inf, math.radians(THIN_TURN_DEG))
    outline = smooth_polygon(thin_polygon(outline, spacing, turn), zone)
    r = np.linalg.norm(outline, axis=1)
    teeth = outline[(r > teeth_from) if teeth_outside else (r < teeth_from)]
    focus = outline[(r >= zone[0]) & (r <= zone[1])]
    spots = [(focus, fine, 0.0), (teeth, max_edge_mm, module), (loads, fine, patch)]
    if rim is not None:  # the rim circle where the rim stress is read
        a = np.linspace(*rim[1], int(math.ceil((rim[1][1] - rim[1][0]) * rim[0] / fine)) + 1)
        spots.append((rim[0] * np.stack([np.cos(a), np.sin(a)], -1), RIM_FINE * max_edge_mm, 0.0))
    grading = Grading(spots=tuple(spots), coarse_mm=WALL_COARSE * max_edge_mm)
    return Elastic(mesh_polygons([outline], [], max_edge_mm, grading), E_MPa, poisson, thickness)


def _signed_turns(loop: NDArray) -> NDArray:
    """How far (rad, counter-clockwise positive) a closed polygon turns at each vertex."""
    d_in, d_out = loop - np.roll(loop, 1, axis=0), np.roll(loop, -1, axis=0) - loop
    return np.arctan2(d_in[:, 0] * d_out[:, 1] - d_in[:, 1] * d_out[:, 0], np.sum(d_in * d_out, axis=1))


def _turns(loop: NDArray) -> NDArray:
    """How far (rad) a closed polygon turns at each vertex."""
    return np.abs(_signed_turns(loop))


def thin_polygon(loop: NDArray, spacing: NDArray, turn: NDArray | None = None) -> NDArray:
    """A closed polygon without the vertices closer than ``spacing`` (mm, per vertex) along it to the last one
    kept; corners (turning more than :data:`SHARP_DEG`) are always kept. The printed bores come as offsets
    with vertices microns apart, each of which would pin a node (and tiny elements) on the mesh.

    ``turn`` (rad, per vertex; unset: no limit): a vertex is also kept where skipping it would let the
    outline's tangent turn by more than that between two kept vertices, so that a chord never cuts across
    a round (a fillet 0.2 mm in radius turns 30 deg in 0.1 mm: a chord over it is a kink whose size, and
    stress, would follow the mesh size the spacing comes from)."""
    signed = _signed_turns(loop)
    corner = np.abs(signed) >= math.radians(SHARP_DEG)
    limit = np.full(len(loop), np.inf) if turn is None else turn
    keep = np.zeros(len(loop), bool)
    keep[0] = True
    since = turned = 0.0
    step = np.linalg.norm(np.roll(loop, -1, axis=0) - loop, axis=1)
    for i in range(1, len(loop)):
        since += step[i - 1]
        if corner[i] or since >= spacing[i] or abs(turned + signed[i]) > limit[i]:
            keep[i] = True
            since = turned = 0.0
        else:
            turned += signed[i]
    return loop[keep]


def smooth_polygon(loop: NDArray, zone: tuple[float, float], levels: int = SMOOTH_LEVELS) -> NDArray:
    """A closed polygon with its edges inside the radii ``zone`` subdivided ``levels`` times by the
    four-point interpolatory scheme (Dyn, Levin & Gregory, CAGD 4, 1987, weight 1/16: each new point is
    (9 (p1 + p2) - (p0 + p3)) / 16), which keeps every vertex and tends to a C1 curve.

    The printed fillets are round but reach the FE as polygons whose vertices turn 10-20 deg: each such
    vertex is a re-entrant corner whose stress grows as the mesh is refined. Vertices turning more than
    :data:`SHARP_DEG` are corners (a fillet-free root, a sector's cut) and keep the edges beside them straight.
    """
    for _ in range(levels):
        p0, p2, p3 = np.roll(loop, 1, axis=0), np.roll(loop, -1, axis=0), np.roll(loop, -2, axis=0)
        turn = _turns(loop)
        r = np.linalg.norm(loop, axis=1)
        inside = (r >= zone[0]) & (r <= zone[1])
        smooth = turn < math.radians(SHARP_DEG)
        split = inside & np.roll(inside, -1) & smooth & np.roll(smooth, -1)
        if not split.any():
            break
        new = (9.0 * (loop + p2) - (p0 + p3)) / 16.0
        out = np.empty((len(loop) + int(split.sum()), 2))
        at = np.arange(len(loop)) + np.concatenate([[0], np.cumsum(split)[:-1]])
        out[at] = loop
        out[at[split] + 1] = new[split]
        loop = out
    return loop


def _load_patch(design: Design, model: Elastic, K: sp.spmatrix, point: NDArray, normal: NDArray,
                zone_radius: float, root_radius: float, teeth_outside: bool, cuts: tuple[float, float],
                rim_circles: tuple[float, ...], others: tuple[NDArray, NDArray] | None = None) -> SectorResult:
    """Unit patch load at ``point``; stiffness, radial travel and peak stresses away from the patch;
    the root and rim stresses per N also for a unit load at each of ``others`` (points, normals: every
    loaded tooth's contact, on this sector's tooth), on the same factorization.

    Stresses are the recovered nodal field (:meth:`~fourarc.rating.fe.Elastic.nodal_stresses`), read at
    fixed places so that they converge with the mesh: the root stress is the largest principal stress at
    the surface nodes (each averaged with its neighbours within :data:`PEAK_SPAN` modules) within 0.1 module outside / 0.3 module inside the tooth of ``root_radius`` (the
    fillets and root lands; teeth lie beyond ``zone_radius`` (flex) or inside it (ring)); the rim stress
    the largest von Mises stress on the ``rim_circles`` (a circle on the outline: its surface nodes; inside
    it: :data:`RIM_SAMPLES` points across the sector). Neither is read near the load (so the contact's own stress
    is not taken for it) nor within :data:`CUT_MARGIN` modules of the sector's ``cuts`` (polar angles).
    """
    radius = patch_radius(design)
    targets = [(point, normal)] + (list(zip(*others)) if others is not None else [])
    nodes = [model.nodes_near(at, radius) for at, _ in targets]
    rows = sp.vstack([patch_operator(model, n, d) for n, (_, d) in zip(nodes, targets)]).tocsr()
    U = solve_columns(splu(K), rows.T.toarray())  # one factorization, every loaded contact a column
    m = design.mt
    surface = model.dof_points[model.boundary_nodes]
    rs = np.linalg.norm(surface, axis=1)
    into_tooth = (rs - root_radius) if teeth_outside else (root_radius - rs)
    in_tooth = (rs > zone_radius) if teeth_outside else (rs < zone_radius)
    clear = _clear_of_cuts(surface, cuts, CUT_MARGIN * m)
    in_root = clear & (into_tooth >= -0.1 * m) & (into_tooth <= 0.3 * m)
    reach = 3.0 * radius + 0.25 * m
    picks = np.zeros((len(surface), len(targets)), bool)
    for j, (at, _) in enumerate(targets):
        away = np.linalg.norm(surface - at, axis=1) > reach
        picks[:, j] = away & in_root if np.any(away & in_root) else away & in_tooth & clear
    rim_points, readers = _rim_samples(model, rim_circles, cuts, CUT_MARGIN * m)
    # the stress only where it is read: the picked surface nodes and the rim's
    read = sorted_union(model.boundary_nodes[picks.any(axis=1)], _rim_nodes(readers))
    vm, principal = model.nodal_stresses(U, read)
    rim_values = _rim_values(vm, readers)
    rim = np.zeros(len(targets))
    for j, (at, _) in enumerate(targets):
        far = np.linalg.norm(rim_points - at, axis=1) > reach
        rim[j] = rim_values[far, j].max() if np.any(far) else 0.0
    root = _surface_peaks(surface, principal[model.boundary_nodes], picks, PEAK_SPAN * m)
    u = U[:, 0]
    er = point / np.linalg.norm(point)
    disp = float((rows[0] @ u)[0])
    radial = float((patch_operator(model, nodes[0], -er) @ u)[0])
    return SectorResult(stiffness=1.0 / disp, radial_compliance=radial, root_stress_per_N=float(root[0]),
                        rim_stress_per_N=float(rim[0]), model=model, displacement=u,
                        root_at=root[1:], rim_at=rim[1:])


def _surface_peaks(points: NDArray, values: NDArray, picks: NDArray, span: float) -> NDArray:
    """For each column j, the largest of the surface ``values[:, j]`` at the ``picks[:, j]`` points, each
    averaged over the picked points within ``span`` mm of it: a peak spread over a fillet, not one node's
    (a node where the smoothed outline still bends sharply would otherwise set it, and move as the mesh does).

    The neighbourhoods (distance squared <= span squared, the pairs a k-d tree's ball query keeps) are found
    once for every point any column picks, :data:`PEAK_ROWS` rows of the distance table at a time, and every
    column's sums are one sparse product; only the neighbourhoods whose mean comes within round-off of a
    column's largest are then averaged one by one (``mean``, in point order), so each peak is the same float
    as averaging every neighbourhood that way."""
    used = np.flatnonzero(picks.any(axis=1))
    x, y = np.ascontiguousarray(points[used, 0]), np.ascontiguousarray(points[used, 1])
    span2 = span * span
    blocks = []
    for start in range(0, len(used), PEAK_ROWS):
        dx, dy = x[start:start + PEAK_ROWS, None] - x, y[start:start + PEAK_ROWS, None] - y
        blocks.append(sp.csr_matrix(dx * dx + dy * dy <= span2))
    near = sp.vstack(blocks, format="csr")
    near.sort_indices()
    mask, vals = picks[used], values[used]
    with np.errstate(invalid="ignore", divide="ignore"):
        means = (near @ np.where(mask, vals, 0.0)) / (near @ mask.astype(float))
    means = np.where(mask, means, -np.inf)
    peaks = np.zeros(picks.shape[1])
    for j in range(picks.shape[1]):
        col = vals[:, j]
        slack = 1e-9 * float(np.abs(col[mask[:, j]]).max())  # far above the sums' round-off
        best = means[:, j].max()
        peaks[j] = max(float(col[k[mask[k, j]]].mean())
                       for k in (near.indices[near.indptr[i]:near.indptr[i + 1]]
                                 for i in np.flatnonzero(means[:, j] >= best - slack)))
    return peaks


def _clear_of_cuts(points: NDArray, cuts: tuple[float, float], margin: float) -> NDArray:
    """Which ``points`` lie more than ``margin`` (mm of arc) inside the sector between polar angles ``cuts``."""
    r = np.linalg.norm(points, axis=1)
    a = np.arctan2(points[:, 1], points[:, 0])
    mid, half = 0.5 * (cuts[0] + cuts[1]), 0.5 * (cuts[1] - cuts[0])
    return (half - np.abs(np.angle(np.exp(1j * (a - mid))))) * r > margin


def _rim_samples(model: Elastic, circles: tuple[float, ...], cuts: tuple[float, float], margin: float
                 ) -> tuple[NDArray, list[NDArray | sp.coo_matrix]]:
    """Places on the rim ``circles`` clear of the ``cuts`` (one row each) and how to read a nodal field there
    (:func:`_rim_values`): a circle on the outline gives its surface nodes, one inside the body points
    interpolated from the nodal field (P2 probes; the circle must lie inside the body between the cuts)."""
    from skfem import Basis, ElementTriP2

    surface = model.boundary_nodes
    rs = np.linalg.norm(model.dof_points[surface], axis=1)
    tol = 1e-4 * float(rs.max())
    points, readers = [np.zeros((0, 2))], []
    for rc in circles:
        on = surface[(np.abs(rs - rc) < tol) & _clear_of_cuts(model.dof_points[surface], cuts, margin)]
        if on.size:
            points.append(model.dof_points[on])
            readers.append(on)
            continue
        a = np.linspace(cuts[0], cuts[1], RIM_SAMPLES)
        at = rc * np.stack([np.cos(a), np.sin(a)], -1)
        at = at[_clear_of_cuts(at, cuts, margin)]
        points.append(at)
        readers.append(probes(Basis(model.mesh, ElementTriP2()), at.T))
    return np.concatenate(points), readers


def _rim_nodes(readers: list[NDArray | sp.coo_matrix]) -> NDArray:
    """The nodes whose field values the ``readers`` of :func:`_rim_samples` read (repeats left in)."""
    return np.concatenate([np.zeros(0, int)] + [r if isinstance(r, np.ndarray) else r.col for r in readers])


def _rim_values(field: NDArray, readers: list[NDArray | sp.coo_matrix]) -> NDArray:
    """The nodal ``field`` (nodes, k) at the places of :func:`_rim_samples`."""
    return np.concatenate([np.zeros((0, field.shape[1]))]
                          + [field[r] if isinstance(r, np.ndarray) else r @ field for r in readers])
