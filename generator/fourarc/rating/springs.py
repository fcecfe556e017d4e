"""The drive's compliances outside the toothed band, as springs in series, and their closed forms.

Units: mm, N, MPa; torsional stiffness in N mm/rad, radial compliance in mm/N.

- cup torsion: scikit-fem on the cup's meridian section (axisymmetric torsion,
  a scalar problem in the rotation psi(r, z) = u_theta / r, energy
  pi G int r^3 |grad psi|^2 dr dz); its closed form for a bare tube is
  K = G J / L, J = pi (ro^4 - ri^4) / 2, thin wall K = G 2 pi r^3 t / L
  (Timoshenko & Goodier, Theory of Elasticity, 3rd ed., sec. 112);
- a thin ring under two opposed radial loads P: the diameter along the loads
  changes by (pi/4 - 2/pi) P R^3 / (E I) and across them by (2/pi - 1/2) P R^3 / (E I)
  (Timoshenko, Strength of Materials I, 3rd ed., art. 83; Roark's Formulas,
  7th ed., table 9.2 case 1 without the shear and hoop terms);
- torsional buckling of the cup wall: Batdorf's moderate-length cylinder,
  tau_cr = k_s pi^2 D / (L^2 t), k_s = 0.85 (gamma Z)^(3/4), Z = L^2 sqrt(1 - nu^2) / (r t),
  D = E t^3 / (12 (1 - nu^2)), knock-down gamma = 0.67 (NASA SP-8007, 1968, sec. 4.3.1).
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from skfem import Basis, BilinearForm, ElementTriP2, condense, solve
from skfem.helpers import dot, grad

from .fe import mesh_polygons

RING_ALONG = math.pi / 4.0 - 2.0 / math.pi   # 0.1488: diameter change along two opposed loads
RING_ACROSS = 2.0 / math.pi - 0.5            # 0.1366: across them


@BilinearForm
def _torsion(u, v, w):  # noqa: ANN001, ANN202 - scikit-fem form signature
    return w.x[0] ** 3 * dot(grad(u), grad(v))


def axisymmetric_torsion_stiffness(loops: list[np.ndarray], G_MPa: float, held: Callable[..., np.ndarray],
                                   turned: Callable[..., np.ndarray], max_edge_mm: float) -> float:
    """Torsional stiffness (N mm/rad) of a solid of revolution given by its meridian section.

    ``loops`` bound the section in (r, z), mm; ``held(r, z)`` and ``turned(r, z)``
    select the nodes held at rotation 0 and turned by 1 rad.
    """
    mesh = mesh_polygons(loops, [], max_edge_mm)
    basis = Basis(mesh, ElementTriP2(), intorder=6)
    A = (2.0 * math.pi * G_MPa) * _assemble(basis)
    x = np.zeros(basis.N)
    r, z = basis.doflocs
    fixed0, fixed1 = np.flatnonzero(held(r, z)), np.flatnonzero(turned(r, z))
    x[fixed1] = 1.0
    D = np.union1d(fixed0, fixed1)
    x = solve(*condense(A, x=x, D=D))
    return float(x @ (A @ x))


def _assemble(basis: Basis):  # noqa: ANN202
    from skfem import asm

    return asm(_torsion, basis)


def cup_torsion_stiffness(radius: float, wall: float, length: float, diaphragm: float, band_width: float,
                          clamp_radius: float, centre_hole: float, G_MPa: float, max_edge_mm: float) -> float:
    """Cup (wall + diaphragm) torsion, band end to the output clamp, N mm/rad (FE, axisymmetric).

    Meridian section: the wall r in [radius - wall/2, radius + wall/2] from the
    band's middle (z = band_width/2, turned) to the diaphragm (z = length), and
    the diaphragm (thickness ``diaphragm``) down to the centre hole; the output
    flange holds its face at r <= ``clamp_radius``.
    """
    ri, ro = radius - 0.5 * wall, radius + 0.5 * wall
    z0, z1, z2 = 0.5 * band_width, length, length + diaphragm
    rh = max(0.5 * centre_hole, 0.05 * radius)
    loop = np.array([[ri, z0], [ro, z0], [ro, z2], [rh, z2], [rh, z1], [ri, z1]])
    eps = 1e-6
    return axisymmetric_torsion_stiffness(
        [loop], G_MPa, held=lambda r, z: (z >= z2 - eps) & (r <= clamp_radius + eps),
        turned=lambda r, z: z <= z0 + eps, max_edge_mm=max_edge_mm)


def tube_torsion_closed_form(radius: float, wall: float, length: float, G_MPa: float) -> float:
    """G J / L of a tube of mean radius ``radius`` and wall ``wall``, N mm/rad."""
    ri, ro = radius - 0.5 * wall, radius + 0.5 * wall
    return G_MPa * math.pi * (ro ** 4 - ri ** 4) / (2.0 * length)


def ring_radial_compliance(radius: float, thickness: float, width: float, E_MPa: float) -> float:
    """Radial travel per load (mm/N) of a thin ring under two opposed radial loads: half of
    the along-load diameter change (pi/4 - 2/pi) R^3 / (E I), I = width thickness^3 / 12."""
    inertia = width * thickness ** 3 / 12.0
    return 0.5 * RING_ALONG * radius ** 3 / (E_MPa * inertia)


def torsional_buckling_torque(radius: float, wall: float, length: float, E_MPa: float, poisson: float,
                              knockdown: float = 0.67) -> float:
    """Torque (N mm) at which the cup wall buckles in torsion (Batdorf, NASA SP-8007; module docstring)."""
    t, r, L = wall, radius, length
    Z = L ** 2 * math.sqrt(1.0 - poisson ** 2) / (r * t)
    k_s = max(0.85 * (knockdown * Z) ** 0.75, 5.35)  # 5.35: the long-plate limit for short cups
    D = E_MPa * t ** 3 / (12.0 * (1.0 - poisson ** 2))
    tau = k_s * math.pi ** 2 * D / (L ** 2 * t)
    return 2.0 * math.pi * r ** 2 * t * tau


def ring_across_fe(radius: float, thickness: float, width: float, E_MPa: float, poisson: float, load_N: float,
                   max_edge_mm: float) -> float:
    """FE check of the ring formula: increase (mm) of the diameter across two opposed radial loads.

    Plane-stress P2 ring of mean radius ``radius``, radial ``thickness`` and
    face ``width``; each load spread over a thickness-wide patch of the outer
    face at the top and bottom; symmetry held by the nodes on the axes. The
    diameter is measured between the mid-wall nodes on the x axis, far from the
    loads (Saint-Venant), so the local crushing under them does not enter.
    """
    from .fe import Elastic, normal_penalty, patch_operator
    import scipy.sparse.linalg as spla

    ri, ro = radius - 0.5 * thickness, radius + 0.5 * thickness
    n = max(128, int(2.0 * math.pi * ro / max_edge_mm))
    a = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    mesh = mesh_polygons([ro * np.stack([np.cos(a), np.sin(a)], -1), ri * np.stack([np.cos(a), -np.sin(a)], -1)],
                         [(0.0, 0.0)], max_edge_mm)
    model = Elastic(mesh, E_MPa, poisson, width)
    pts = model.dof_points
    on_x = np.flatnonzero(np.abs(pts[:, 1]) < 1e-9)
    on_y = np.flatnonzero(np.abs(pts[:, 0]) < 1e-9)
    big = 1e3 * E_MPa * width
    K = model.K + normal_penalty(model, on_x, np.tile([0.0, 1.0], (len(on_x), 1)), big) \
        + normal_penalty(model, on_y, np.tile([1.0, 0.0], (len(on_y), 1)), big)
    f = np.zeros(model.ndofs)
    for sign in (1.0, -1.0):
        nodes = model.nodes_near(np.array([0.0, sign * ro]), 0.5 * thickness)
        nodes = nodes[np.abs(np.linalg.norm(pts[nodes], axis=1) - ro) < 1e-6 * ro]
        f += load_N * patch_operator(model, nodes, np.array([0.0, -sign])).T.toarray()[:, 0]
    u = spla.splu(K.tocsc()).solve(f)
    mid = on_x[np.abs(np.abs(pts[on_x, 0]) - radius) < 1e-9]
    if mid.size < 2:  # no node exactly mid-wall: the mean over the axis nodes of each side
        right, left = on_x[pts[on_x, 0] > 0], on_x[pts[on_x, 0] < 0]
        return float(u[2 * right].mean() - u[2 * left].mean())
    right, left = mid[pts[mid, 0] > 0], mid[pts[mid, 0] < 0]
    return float(u[2 * right].mean() - u[2 * left].mean())
