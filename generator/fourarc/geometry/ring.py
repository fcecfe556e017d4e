"""The flex ring as assembled: an inextensible elastic ring enclosing the wave generator.

The paper takes the flex spline's neutral line to *be* the four-arc line. A
printed flex spline is a round ring of neutral-line length L = pi df, and it
takes whatever shape its bending energy allows around the part it rides on
(the printed cam, or a bearing's outer ring). This module finds that shape.

Model: a thin ring of uniform bending stiffness, inextensible along its
neutral line (hoop strain of a PETG band is ~1e-3 of the bending strain
here), frictionless against a rigid, convex, doubly symmetric obstacle. Its
equilibrium minimises the bending energy int (kappa - 1/R)^2 ds over closed
curves of length L whose inner face (the neutral line offset by -wall/2)
stays outside the obstacle; since int kappa ds = 2 pi on every closed curve,
that is the elastica of least int kappa^2 ds enclosing the obstacle grown by
wall/2. Solved on one quadrant (the cam's two mirror lines) as N equal
chords whose directions are the unknowns (exact length), by SLSQP with
analytic gradients.

Two cases need no solve:

- *No slack* (L equals the grown obstacle's perimeter): the only closed
  convex curve of that length enclosing a convex set is its boundary, so the
  ring is the obstacle's outline -- the design four-arc for a cam whose
  perimeter matches the flex bore's.
- *Interference* (L shorter): the ring is stretched onto the obstacle; the
  hoop strain is reported.

Frames: the wave generator's, long axis on x. Lengths in mm, angles in radians.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

#: Chords per quadrant of the ring model.
NODES = 200
#: Relative slack below which the ring is taken to lie on the obstacle (no solve).
_NO_SLACK = 1e-7

Polar = Callable[[NDArray], NDArray]


@dataclass(frozen=True)
class RingShape:
    """The assembled neutral line on one quadrant, from the long axis (+x) to the short axis (+y).

    ``points`` (n, 2) are chord ends at equal arc length L / (4 N); ``gap`` the
    radial distance of each to the grown obstacle (0: in contact). ``slack``
    is L minus the grown obstacle's perimeter (mm; negative: the ring is
    stretched by ``hoop_strain``).
    """

    points: NDArray
    gap: NDArray
    slack: float
    hoop_strain: float
    solved: bool

    @property
    def theta(self) -> NDArray:
        """Polar angle of each node (rad), 0 at the long axis."""
        return np.arctan2(self.points[:, 1], self.points[:, 0])

    @property
    def radius(self) -> NDArray:
        return np.hypot(self.points[:, 0], self.points[:, 1])

    @property
    def long_axis_radius(self) -> float:
        return float(self.radius[0])

    @property
    def short_axis_radius(self) -> float:
        return float(self.radius[-1])

    @property
    def contact_deg(self) -> tuple[float, float]:
        """Polar range (deg, first quadrant) where the ring touches the obstacle (within 1 um)."""
        touching = np.degrees(self.theta[self.gap < 1e-3])
        return (float(touching.min()), float(touching.max())) if touching.size else (math.nan, math.nan)

    def closed(self) -> NDArray:
        """The whole neutral line, counter-clockwise from the long axis, by the two mirror lines (n, 2)."""
        q = self.points
        q2 = (q[::-1] * [-1.0, 1.0])[1:]
        top = np.concatenate([q, q2])
        return np.concatenate([top, (top[::-1] * [1.0, -1.0])[1:-1]])

    def deviation(self, reference: Polar, max_deg: float = 90.0) -> float:
        """Largest |r - reference(theta)| (mm) over polar angles up to ``max_deg``."""
        keep = np.degrees(self.theta) <= max_deg + 1e-9
        return float(np.abs(self.radius[keep] - reference(self.theta[keep])).max())


def ring_on_obstacle(obstacle: Polar, obstacle_perimeter: float, length: float, R: float,
                     nodes: int = NODES) -> RingShape:
    """The equilibrium neutral line of a ring of ``length`` (mm) around a grown obstacle.

    ``obstacle(theta)`` is the polar radius (mm) of the curve the neutral line
    must stay outside of -- the support grown by the wall's half thickness --,
    convex and symmetric about both axes; ``obstacle_perimeter`` its length.
    ``R`` is the ring's unstressed neutral radius (L / 2 pi for a round print).
    """
    slack = length - obstacle_perimeter
    if slack <= _NO_SLACK * length:
        theta = np.linspace(0.0, 0.5 * math.pi, nodes + 1)
        r = obstacle(theta)
        pts = np.stack([r * np.cos(theta), r * np.sin(theta)], axis=-1)
        return RingShape(points=pts, gap=np.zeros(nodes + 1), slack=slack,
                         hoop_strain=max(0.0, -slack / length), solved=False)
    return _solve(obstacle, slack, length, R, nodes)


def _solve(obstacle: Polar, slack: float, length: float, R: float, n: int) -> RingShape:
    from scipy.optimize import minimize
    from threadpoolctl import threadpool_limits

    h = 0.25 * length / n
    weight = np.ones(n + 1)
    weight[[0, -1]] = 0.5  # the end nodes are shared with the mirrored quadrants
    lower = np.tril(np.ones((n + 1, n)), -1)  # node k moves with chords i < k
    dth = 1e-6

    def turns(phi: NDArray) -> NDArray:
        # mirror images of the first and last chords about the x and y axes
        return np.concatenate([[2.0 * phi[0] - math.pi], np.diff(phi), [2.0 * math.pi - 2.0 * phi[-1]]])

    def nodes_of(z: NDArray) -> tuple[NDArray, NDArray]:
        phi = z[1:]
        x = z[0] + h * np.concatenate([[0.0], np.cumsum(np.cos(phi))])
        y = h * np.concatenate([[0.0], np.cumsum(np.sin(phi))])
        return x, y

    def energy(z: NDArray) -> float:
        return float(np.sum(weight * (turns(z[1:]) / h - 1.0 / R) ** 2) * h)

    def energy_grad(z: NDArray) -> NDArray:
        w = 2.0 * weight * (turns(z[1:]) / h - 1.0 / R)
        g = np.zeros_like(z)  # the transpose of the turning-angle differences, without BLAS (see below)
        g[1:] = w[:-1] - w[1:]
        g[1] += w[0]
        g[-1] -= w[-1]
        return g

    def closure(z: NDArray) -> NDArray:  # the last node on the short axis
        return np.array([nodes_of(z)[0][-1]])

    def closure_jac(z: NDArray) -> NDArray:
        return np.concatenate([[1.0], -h * np.sin(z[1:])])[None, :]

    def gap(z: NDArray) -> NDArray:
        x, y = nodes_of(z)
        return np.hypot(x, y) - obstacle(np.arctan2(y, x))

    def gap_jac(z: NDArray) -> NDArray:
        x, y = nodes_of(z)
        r2 = x * x + y * y
        r, t = np.sqrt(r2), np.arctan2(y, x)
        slope = (obstacle(t + dth) - obstacle(t - dth)) / (2.0 * dth)
        gx, gy = x / r + slope * y / r2, y / r - slope * x / r2
        phi = z[1:]
        J = np.empty((n + 1, n + 1))
        J[:, 0] = gx
        J[:, 1:] = lower * h * (gx[:, None] * -np.sin(phi)[None, :] + gy[:, None] * np.cos(phi)[None, :])
        return J

    # start from the unstressed circle, closed on the short axis
    phi0 = 0.5 * math.pi + (np.arange(n) + 0.5) * (0.5 * math.pi / n)
    z0 = np.concatenate([[-h * float(np.sum(np.cos(phi0)))], phi0])
    # one BLAS thread: threads spin on matrices this small (40x slower on a loaded 2-core machine)
    with threadpool_limits(limits=1):
        res = minimize(energy, z0, jac=energy_grad, method="SLSQP",
                       constraints=[{"type": "eq", "fun": closure, "jac": closure_jac},
                                    {"type": "ineq", "fun": gap, "jac": gap_jac}],
                       options={"maxiter": 400, "ftol": 1e-15})
    x, y = nodes_of(res.x)
    x[-1] = 0.0
    g = gap(res.x)
    return RingShape(points=np.stack([x, y], axis=-1), gap=np.maximum(g, 0.0), slack=slack, hoop_strain=0.0,
                     solved=bool(res.success or (g.min() > -1e-6 and abs(closure(res.x)[0]) < 1e-6)))


def polygon_polar(points: NDArray) -> Polar:
    """Polar radius function of a closed polygon star-shaped about the origin (exact ray/edge hits).

    For sliced or emitted outlines; vectorised over the query angles.
    """
    pts = np.asarray(points, dtype=float)
    ang = np.arctan2(pts[:, 1], pts[:, 0])
    order = np.argsort(ang)
    pts, ang = pts[order], ang[order]
    nxt = np.roll(pts, -1, axis=0)

    def radius(theta: NDArray) -> NDArray:
        t = np.mod(np.asarray(theta, dtype=float) + math.pi, 2.0 * math.pi) - math.pi
        k = np.searchsorted(ang, t, side="right") - 1  # edge k runs from vertex k to k+1 (wrapping)
        a, b = pts[k], nxt[k]
        d = np.stack([np.cos(t), np.sin(t)], axis=-1)
        e = b - a
        # a + u e = r d  ->  r = cross(a, e) / cross(d, e)
        return (a[..., 0] * e[..., 1] - a[..., 1] * e[..., 0]) / (d[..., 0] * e[..., 1] - d[..., 1] * e[..., 0])

    return radius
