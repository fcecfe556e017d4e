"""Plane-stress finite elements for the rating: gmsh meshes, scikit-fem P2 elasticity, scipy solves.

Units: mm, N, MPa (N/mm^2). A model is a 2-D body of out-of-plane thickness
``thickness`` (the face width); forces are in N on the whole thickness.
Quadratic (P2) triangles, because the flex rim is one or two elements thick and
bends: linear triangles lock in bending.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from numpy.typing import NDArray
from skfem import Basis, ElementTriP2, ElementVector, MeshTri


@dataclass(frozen=True)
class Grading:
    """Element sizes graded by distance (gmsh Distance and Threshold fields, combined by Min): each of the
    ``spots`` (points (k, 2), size mm, reach mm) asks for its size within its reach of its points, growing by
    ``growth`` mm per mm of distance beyond, up to ``coarse_mm`` (say a thick housing wall far from the teeth)."""

    spots: tuple[tuple[NDArray, float, float], ...]
    coarse_mm: float
    growth: float = 0.3


def mesh_polygons(loops: list[NDArray], holes: list[tuple[float, float]], max_edge_mm: float,
                  grading: Grading | None = None) -> MeshTri:
    """Triangle mesh (gmsh, Frontal-Delaunay) of the region bounded by closed ``loops`` (mm).

    The first loop is the outer boundary, the others holes (``holes``, one point
    inside each, is kept for the callers' symmetry with other meshers; gmsh needs
    only the loops). Boundary edges longer than ``max_edge_mm`` are split first, so
    the boundary is resolved like the interior; no element edge exceeds ``max_edge_mm``,
    unless ``grading`` lets it grow to its ``coarse_mm`` far from its spots (and split boundary edges
    at that size).
    """
    import gmsh

    gmsh.initialize(["-noenv"], readConfigFiles=False, interruptible=False)  # no SIGINT handler: any thread
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.model.add("fourarc")
        geo = gmsh.model.geo
        curve_loops = []
        largest = max_edge_mm if grading is None else max(max_edge_mm, grading.coarse_mm)
        for loop in loops:
            loop = _resample(np.asarray(loop, float), largest)
            pts = [geo.addPoint(float(x), float(y), 0.0) for x, y in loop]
            lines = [geo.addLine(pts[i], pts[(i + 1) % len(pts)]) for i in range(len(pts))]
            curve_loops.append(geo.addCurveLoop(lines))
        geo.addPlaneSurface(curve_loops)
        free = [] if grading is None else [[geo.addPoint(float(x), float(y), 0.0) for x, y in np.asarray(pts, float)]
                                           for pts, _, _ in grading.spots]
        geo.synchronize()
        if grading is not None:
            _size_field(gmsh.model.mesh.field, grading, free)
        gmsh.option.setNumber("Mesh.MeshSizeMax", largest)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
        gmsh.option.setNumber("Mesh.Algorithm", 6)  # Frontal-Delaunay
        gmsh.model.mesh.generate(2)
        tags, coords, _ = gmsh.model.mesh.getNodes()
        types, _, nodes = gmsh.model.mesh.getElements(2)
        triangles = np.asarray(nodes[list(types).index(2)], int).reshape(-1, 3)
    finally:
        gmsh.finalize()
    index = np.zeros(int(tags.max()) + 1, int)
    index[np.asarray(tags, int)] = np.arange(len(tags))
    points = coords.reshape(-1, 3)[:, :2]
    t = index[triangles]
    used = np.unique(t)  # drop the points gmsh keeps that no triangle uses
    renumber = np.full(len(points), -1)
    renumber[used] = np.arange(len(used))
    return MeshTri(points[used].T.copy(), renumber[t].T.copy())


def _size_field(field, grading: Grading, tags: list[list[int]]) -> None:  # noqa: ANN001
    """The background size of :class:`Grading`: the smallest of its spots' sizes, each growing with the distance."""
    g = grading
    parts = []
    for points, (_, size, reach) in zip(tags, g.spots):
        if not points or g.coarse_mm <= size:
            continue
        dist = field.add("Distance")
        field.setNumbers(dist, "PointsList", points)
        thr = field.add("Threshold")
        field.setNumber(thr, "InField", dist)
        field.setNumber(thr, "SizeMin", size)
        field.setNumber(thr, "SizeMax", g.coarse_mm)
        field.setNumber(thr, "DistMin", reach)
        field.setNumber(thr, "DistMax", reach + (g.coarse_mm - size) / g.growth)
        parts.append(thr)
    if not parts:
        return
    both = field.add("Min")
    field.setNumbers(both, "FieldsList", parts)
    field.setAsBackgroundMesh(both)


def _resample(loop: NDArray, max_edge: float) -> NDArray:
    """Split every edge of a closed loop longer than ``max_edge``; drops repeated points."""
    nxt = np.roll(loop, -1, axis=0)
    length = np.linalg.norm(nxt - loop, axis=1)
    keep = length > 1e-9
    loop, nxt, length = loop[keep], nxt[keep], length[keep]
    parts = [loop[i] + (nxt[i] - loop[i]) * (np.arange(k) / k)[:, None]
             for i, k in enumerate(np.maximum(1, np.ceil(length / max_edge).astype(int)))]
    return np.concatenate(parts)


@dataclass(frozen=True)
class Elastic:
    """A plane-stress P2 model: mesh, basis and stiffness matrix (N/mm)."""

    mesh: MeshTri
    E_MPa: float
    poisson: float
    thickness_mm: float

    @cached_property
    def basis(self) -> Basis:
        return Basis(self.mesh, ElementVector(ElementTriP2()), intorder=4)

    @property
    def lame(self) -> tuple[float, float]:
        """Plane-stress Lame constants (lambda*, mu), MPa."""
        E, nu = self.E_MPa, self.poisson
        return E * nu / (1.0 - nu ** 2), E / (2.0 * (1.0 + nu))

    @cached_property
    def K(self) -> sp.csr_matrix:
        """Stiffness (N/mm): skfem's ``linear_elasticity`` form, sum over quadrature points of
        lambda tr(e_i) tr(e_j) + 2 mu e_i : e_j times the weights (dx), as one batched product per
        element on the strain operators (a third of ``asm``'s CPU; the same matrix to round-off)."""
        lam, mu = self.lame
        exx, eyy, exy = self._strain_operators  # (elements, points, Nbfun)
        dx = self.basis.dx[:, :, None]
        tr = exx + eyy
        local = (lam * np.swapaxes(tr * dx, 1, 2) @ tr
                 + 2.0 * mu * (np.swapaxes(exx * dx, 1, 2) @ exx + np.swapaxes(eyy * dx, 1, 2) @ eyy
                               + 2.0 * np.swapaxes(exy * dx, 1, 2) @ exy))  # (elements, Nbfun, Nbfun)
        dofs = self.basis.element_dofs.T  # (elements, Nbfun)
        rows = np.repeat(dofs, dofs.shape[1], axis=1).ravel()
        cols = np.tile(dofs, (1, dofs.shape[1])).ravel()
        n = self.ndofs
        return sp.coo_matrix((self.thickness_mm * local.ravel(), (rows, cols)), shape=(n, n)).tocsr()

    @property
    def ndofs(self) -> int:
        return self.basis.N

    @cached_property
    def dof_points(self) -> NDArray:
        """(N/2, 2) position of each displacement node; dofs 2i, 2i+1 are its x, y."""
        return self.basis.doflocs[:, ::2].T.copy()

    @cached_property
    def boundary_nodes(self) -> NDArray:
        """Indices (into :attr:`dof_points`) of the nodes on the boundary."""
        dofs = self.basis.get_dofs().flatten()
        return np.unique(dofs // 2)

    def nodes_near(self, point: NDArray, radius: float, boundary: bool = True) -> NDArray:
        """Nodes within ``radius`` of ``point`` (at least the nearest one)."""
        pool = self.boundary_nodes if boundary else np.arange(len(self.dof_points))
        d = np.linalg.norm(self.dof_points[pool] - point, axis=1)
        near = pool[d <= radius]
        return near if near.size else pool[[np.argmin(d)]]

    @cached_property
    def _strain_operators(self) -> tuple[NDArray, NDArray, NDArray]:
        """exx, eyy, exy at each element's quadrature points per local dof: three (elements, points, Nbfun)."""
        g = np.stack([self.basis.basis[i][0].grad for i in range(self.basis.Nbfun)], -1)  # (2, 2, el, pt, fun)
        return (np.ascontiguousarray(g[0, 0]), np.ascontiguousarray(g[1, 1]),
                np.ascontiguousarray(0.5 * (g[0, 1] + g[1, 0])))

    @cached_property
    def centroids(self) -> NDArray:
        return self.mesh.p[:, self.mesh.t].mean(axis=1).T

    def stresses(self, u: NDArray, chunk: int = 16) -> tuple[NDArray, NDArray, NDArray]:
        """Per-element maxima over its quadrature points: von Mises, max principal; and centroids.

        Stress in MPa from displacement u (mm, length :attr:`ndofs`), or from each column of an
        (:attr:`ndofs`, k) ``u`` (then (elements, k) maxima), ``chunk`` columns at a time: the strains
        are each element's local dofs times its shape functions' gradients (one batched product).
        """
        if u.ndim == 1:
            vm, principal, cen = self.stresses(u[:, None])
            return vm[:, 0], principal[:, 0], cen
        parts = [self._stress_columns(u[:, j:j + chunk]) for j in range(0, u.shape[1], chunk)]
        return np.concatenate([p[0] for p in parts], 1), np.concatenate([p[1] for p in parts], 1), self.centroids

    def _stress_columns(self, u: NDArray) -> tuple[NDArray, NDArray]:
        lam, mu = self.lame
        local = np.ascontiguousarray(np.moveaxis(u[self.basis.element_dofs], 0, 1))  # (elements, Nbfun, k)
        exx, eyy, exy = (op @ local for op in self._strain_operators)  # (elements, points, k)
        tr_e = exx + eyy
        sxx, syy, sxy = lam * tr_e + 2 * mu * exx, lam * tr_e + 2 * mu * eyy, 2 * mu * exy
        vm = np.sqrt(sxx ** 2 - sxx * syy + syy ** 2 + 3 * sxy ** 2)
        centre, radius = 0.5 * (sxx + syy), np.sqrt((0.5 * (sxx - syy)) ** 2 + sxy ** 2)
        return vm.max(axis=1), (centre + radius).max(axis=1)


    @cached_property
    def _node_strain_operators(self) -> tuple[NDArray, NDArray, NDArray]:
        """exx, eyy, exy at each element's six P2 nodes per local dof: three (elements, 6, Nbfun)."""
        at = Basis(self.mesh, ElementVector(ElementTriP2()), quadrature=(ElementTriP2().doflocs.T.copy(),
                                                                          np.full(6, 1.0 / 6.0)))
        g = np.stack([at.basis[i][0].grad for i in range(at.Nbfun)], -1)  # (2, 2, el, 6, fun)
        return (np.ascontiguousarray(g[0, 0]), np.ascontiguousarray(g[1, 1]),
                np.ascontiguousarray(0.5 * (g[0, 1] + g[1, 0])))

    @cached_property
    def _element_nodes(self) -> NDArray:
        """(elements, 6) node of each element's P2 nodes (the order of ElementTriP2's doflocs)."""
        return (self.basis.element_dofs[::2] // 2).T.copy()

    def nodal_stresses(self, u: NDArray, at: NDArray | None = None) -> tuple[NDArray, NDArray]:
        """Recovered stress at every node (:attr:`dof_points`): von Mises and largest principal, MPa.

        Each element's stress at its own six nodes, averaged over the elements that share the node
        (nodal averaging, Zienkiewicz & Zhu, IJNME 24, 1987): at a free surface this is the surface
        stress, where an element's quadrature points sit inside by a fraction of its size (a peak
        taken there falls with the element size). ``u`` (ndofs,) or (ndofs, k): then (nodes, k) each.
        ``at`` (node indices): only the elements touching them are evaluated; those nodes get the same
        floats as without it (the same terms, summed in the same order), every other node NaN.
        """
        if u.ndim == 1:
            vm, principal = self.nodal_stresses(u[:, None], at)
            return vm[:, 0], principal[:, 0]
        lam, mu = self.lame
        element_nodes, element_dofs, ops = self._element_nodes, self.basis.element_dofs, self._node_strain_operators
        if at is not None:
            wanted = np.zeros(len(self.dof_points), bool)
            wanted[at] = True
            touch = wanted[element_nodes].any(axis=1)
            element_nodes, element_dofs, ops = element_nodes[touch], element_dofs[:, touch], [op[touch] for op in ops]
        local = np.ascontiguousarray(np.moveaxis(u[element_dofs], 0, 1))  # (elements, Nbfun, k)
        exx, eyy, exy = (op @ local for op in ops)  # (elements, 6, k)
        tr_e = exx + eyy
        nodes = element_nodes.ravel()
        count = np.maximum(np.bincount(nodes, minlength=len(self.dof_points)), 1)[:, None]  # 1: nodes left out

        def mean(x: NDArray) -> NDArray:  # bincount adds in the same order as np.add.at, at a tenth of its CPU
            flat = x.reshape(-1, x.shape[-1])
            return np.stack([np.bincount(nodes, weights=flat[:, j], minlength=len(self.dof_points))
                             for j in range(flat.shape[1])], -1) / count

        sxx, syy, sxy = mean(lam * tr_e + 2 * mu * exx), mean(lam * tr_e + 2 * mu * eyy), mean(2 * mu * exy)
        vm = np.sqrt(sxx ** 2 - sxx * syy + syy ** 2 + 3 * sxy ** 2)
        principal = 0.5 * (sxx + syy) + np.sqrt((0.5 * (sxx - syy)) ** 2 + sxy ** 2)
        if at is not None:
            vm[~wanted], principal[~wanted] = np.nan, np.nan
        return vm, principal


def find_elements(mesh: MeshTri, x: NDArray) -> NDArray:
    """The element holding each point of ``x`` (2, n): of the elements whose bounding boxes hold the point
    (found on a grid of cells about the median element's size), the one whose reference coordinates are
    inside (skfem's test, to the same eps); the nearest centroid first, as skfem's ``element_finder`` takes
    them. It needs no k-d tree (scipy.spatial, a tenth of a second to import). ValueError for a point
    outside the mesh, as skfem's."""
    corners = mesh.p[:, mesh.t]  # (2, 3, elements)
    low, high = corners.min(axis=1), corners.max(axis=1)
    size = float(np.median((high - low).max(axis=0)))
    origin = low.min(axis=1)
    c0, c1 = np.floor((low - origin[:, None]) / size).astype(int), np.floor((high - origin[:, None]) / size).astype(int)
    span = c1 - c0 + 1
    rows = int(c1[1].max()) + 2
    # every (cell, element) pair of an element's bounding box, sorted by cell
    element = np.repeat(np.arange(mesh.t.shape[1]), span[0] * span[1])
    k = np.arange(element.size) - np.repeat(np.cumsum(span[0] * span[1]) - span[0] * span[1], span[0] * span[1])
    cell = (c0[0, element] + k // span[1, element]) * rows + c0[1, element] + k % span[1, element]
    order = np.argsort(cell, kind="stable")
    cell, element = cell[order], element[order]
    g = np.floor((x - origin[:, None]) / size).astype(int)
    at = g[0] * rows + g[1]
    lo, hi = np.searchsorted(cell, at, side="left"), np.searchsorted(cell, at, side="right")
    lo = np.where((g >= 0).all(axis=0) & (g[1] < rows), lo, hi)  # off the grid: no candidates
    counts = hi - lo
    point = np.repeat(np.arange(x.shape[1]), counts)
    element = element[np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts - lo, counts)]
    mapping = mesh._mapping()
    X = np.einsum("ijk,jk->ik", mapping.invA[:, :, element], x[:, point] - mapping.b[:, element])
    eps = np.finfo(X.dtype).eps
    inside = (X[0] >= -eps) & (X[1] >= -eps) & (1 - X[0] - X[1] >= -2 * eps)
    point, element = point[inside], element[inside]
    centre = corners.mean(axis=1)
    gap = np.hypot(x[0, point] - centre[0, element], x[1, point] - centre[1, element])
    first = np.lexsort((gap, point))  # per point, the nearest centroid among the elements that hold it
    point, element = point[first], element[first]
    keep = np.concatenate([[True], point[1:] != point[:-1]]) if point.size else np.zeros(0, bool)
    if int(keep.sum()) != x.shape[1]:
        raise ValueError("Point is outside of the mesh.")
    return element[keep]


def probes(basis: Basis, x: NDArray) -> sp.coo_matrix:
    """skfem's :meth:`Basis.probes` (the matrix that interpolates a field of ``basis`` at the points
    ``x`` (2, n)) on the elements :func:`find_elements` finds: the same rows, term for term."""
    cells = find_elements(basis.mesh, x)
    pts = basis.mapping.invF(x[:, :, np.newaxis], tind=cells)
    phis = np.array([basis.elem.gbasis(basis.mapping, pts, k, tind=cells)[0]
                     for k in range(basis.Nbfun)]).flatten()
    comp = int(np.prod(basis._base_tensor_order))
    rows = np.tile(np.arange(comp * x.shape[1], dtype=np.int32), basis.Nbfun)
    cols = basis.element_dofs[:, np.tile(cells, comp)].flatten()
    return sp.coo_matrix((phis, (rows, cols)), shape=(comp * x.shape[1], basis.N))


def splu(K: sp.spmatrix) -> spla.SuperLU:
    """LU of a symmetric FE stiffness matrix with a symmetric fill-reducing order (minimum degree
    on K^T + K: half the fill and a fifth of the solve time of the default column order)."""
    return spla.splu(sp.csc_matrix(K), permc_spec="MMD_AT_PLUS_A", options={"SymmetricMode": True})


def solve_columns(lu: spla.SuperLU, rhs: NDArray, chunk: int = 4) -> NDArray:
    """K^-1 rhs for a dense (n, k) ``rhs``, a few columns per SuperLU call.

    SuperLU's many-column solve is memory-bound: on the default band (72 k dofs)
    90 columns in one call took 5.3 s of CPU, in calls of 8 columns 0.49 s; 133 columns in calls of 4
    took 1.7 s against 2.1 s in calls of 8 (and 0.42 s against 0.73 s on a 29 k dof ring sector, 43 columns).
    """
    if rhs.ndim == 1 or rhs.shape[1] <= chunk:
        return lu.solve(np.ascontiguousarray(rhs))
    return np.concatenate([lu.solve(np.ascontiguousarray(rhs[:, j:j + chunk]))
                           for j in range(0, rhs.shape[1], chunk)], axis=1)


def patch_operator(model: Elastic, nodes: NDArray, direction: NDArray) -> sp.csr_matrix:
    """Row vector spreading a unit force along ``direction`` equally over ``nodes``.

    Its transpose is the load; the same row applied to u gives the patch's mean
    displacement along ``direction`` (so the pair is energy-consistent and does
    not depend on the mesh the way a point load does).
    """
    w = 1.0 / len(nodes)
    cols = np.concatenate([2 * nodes, 2 * nodes + 1])
    vals = np.concatenate([np.full(len(nodes), w * direction[0]), np.full(len(nodes), w * direction[1])])
    return sp.csr_matrix((vals, (np.zeros_like(cols), cols)), shape=(1, model.ndofs))


def normal_penalty(model: Elastic, nodes: NDArray, normals: NDArray, stiffness: float) -> sp.csr_matrix:
    """Penalty springs holding each node's displacement along its normal (frictionless support)."""
    n = model.ndofs
    ix, iy = 2 * nodes, 2 * nodes + 1
    nx, ny = normals[:, 0], normals[:, 1]
    rows = np.concatenate([ix, ix, iy, iy])
    cols = np.concatenate([ix, iy, ix, iy])
    vals = stiffness * np.concatenate([nx * nx, nx * ny, ny * nx, ny * ny])
    return sp.csr_matrix((vals, (rows, cols)), shape=(n, n))
