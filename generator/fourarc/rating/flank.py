"""How a ring flank steepens under a climbing flex tooth: the separating force per unit torque as the flex is pushed in.

When the separating force pushes a loaded flex tooth in by u, the tooth slides out along the ring
tooth's flank, and the contact moves from where it was (radius r0 on the ring) towards the ring
tooth's tip (r_tip); it reaches the tip when u is the engagement that tooth has left. The contact
is taken to move linearly in radius with u (first order: both flanks are smooth and tangent at the
contact). At each position the force on the flex is along the ring flank's normal there, so a unit
torque separates with

    g(u) = sum_i w_i max(rho_i - mu t_i, 0) / sum_i w_i a_i

(w_i the loaded teeth's forces, rho_i and t_i the inward radial and the tangential part of the unit
normal, a_i its moment arm about the axis, mu the flank friction resisting the climb: Coulomb).
The flank's tangent is the chord of the printed bore over +-``window`` of arc (the tooth contact's
patch, the same width the band FE spreads a tooth force over), so the normal does not jump between
the bore outline's vertices. Pure geometry on the printed bore polyline (numpy only).

Units: mm, N.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

#: Push-in samples from zero to the engagement left (the peak is then refined between samples).
PUSH_SAMPLES = 257


def _arc(bore: NDArray) -> NDArray:
    """Cumulative arc length (mm) along a closed polyline, starting 0 at vertex 0 (length n + 1)."""
    seg = np.linalg.norm(np.roll(bore, -1, axis=0) - bore, axis=1)
    return np.concatenate([[0.0], np.cumsum(seg)])


def _at(bore: NDArray, arc: NDArray, s: NDArray) -> NDArray:
    """Points of the closed polyline at arc lengths ``s`` (wrapped)."""
    L = arc[-1]
    s = np.mod(s, L)
    closed = np.vstack([bore, bore[:1]])
    return np.stack([np.interp(s, arc, closed[:, 0]), np.interp(s, arc, closed[:, 1])], -1)


def flank_walk(bore: NDArray, point: NDArray, force_dir: NDArray, window: float, samples: int
               ) -> tuple[NDArray, NDArray]:
    """Contact points and unit force directions on the flex (``samples`` of them) from the ring contact
    ``point`` to the tip of that ring tooth, equally spaced in radius; ``force_dir`` is the force on the
    flex at ``point`` (it picks the normal's sign)."""
    arc = _arc(bore)
    L = arc[-1]
    i0 = int(np.argmin(np.linalg.norm(bore - point, axis=1)))
    s0 = arc[i0]
    r_of = lambda s: np.linalg.norm(_at(bore, arc, s), axis=1)  # noqa: E731
    step = max(0.25 * window, 1e-4)
    # the ring tooth's tip is inward (an internal ring): walk the way the radius falls
    ahead, back = r_of(np.array([s0 + step]))[0], r_of(np.array([s0 - step]))[0]
    way = 1.0 if ahead < back else -1.0
    ss = s0 + way * step * np.arange(int(0.25 * L / step))
    rr = r_of(ss)
    rise = np.flatnonzero(np.diff(rr) > 1e-7)
    end = int(rise[0]) + 1 if rise.size else rr.size
    ss, rr = ss[:end], rr[:end]
    r0 = float(np.linalg.norm(point))
    target = np.linspace(r0, float(rr[-1]), samples)
    # the radius falls along the walk: invert it (np.interp needs increasing abscissae)
    s_at = np.interp(-target, -rr, ss) if rr.size > 1 else np.full(samples, s0)
    pts = _at(bore, arc, s_at)
    tangent = _at(bore, arc, s_at + window) - _at(bore, arc, s_at - window)
    tangent /= np.linalg.norm(tangent, axis=1)[:, None]
    normal = np.stack([-tangent[:, 1], tangent[:, 0]], -1)
    normal *= np.sign(normal @ force_dir)[:, None]
    return pts, normal


def separation_per_torque(points: NDArray, normals: NDArray, weights: NDArray, friction: float) -> float:
    """g: the lobe's separating force (N) per N mm of the torque its teeth carry, for contacts at ``points``
    with unit forces on the flex ``normals`` shared by ``weights`` (module docstring)."""
    r = np.linalg.norm(points, axis=1)
    er = points / r[:, None]
    radial_in = -np.einsum("ij,ij->i", normals, er)
    along = np.sqrt(np.maximum(1.0 - radial_in ** 2, 0.0))
    arm = np.abs(points[:, 0] * normals[:, 1] - points[:, 1] * normals[:, 0])
    return float(np.sum(weights * np.maximum(radial_in - friction * along, 0.0)) / np.sum(weights * arm))


@dataclass(frozen=True)
class Steepening:
    """A lobe's flank under push-in: ``pushes`` u (mm, 0 to the engagement left), ``ratio`` g(u) / g(0),
    ``slope`` the force-weighted radial-per-tangential ratio rho(u) of the flank normals (a tooth pushed in
    by du slides tangentially by rho du along its flank), ``radius`` the contacts' force-weighted radius (mm)."""

    pushes: NDArray
    ratio: NDArray
    slope: NDArray
    radius: float

    def slide(self, u: float) -> float:
        """Tangential slide (mm) of the loaded teeth along their flanks while pushed in from 0 to ``u``."""
        x = np.concatenate([self.pushes[self.pushes < u], [u]])
        y = np.interp(x, self.pushes, self.slope)
        return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x)))


def steepening(bore: NDArray, points: NDArray, force_dirs: NDArray, weights: NDArray, engagement: NDArray,
               left: float, friction: float, window: float, samples: int = PUSH_SAMPLES) -> Steepening:
    """The lobe's :class:`Steepening` from 0 to ``left`` (the force-weighted engagement left). Tooth i (ring
    contact ``points[i]``, force on the flex ``force_dirs[i]``, engagement left ``engagement[i]``) has its
    contact at u / engagement[i] of the way (in radius) to its ring tooth's tip."""
    u = np.linspace(0.0, left, samples)
    walks = [flank_walk(bore, p, f, window, samples) for p, f in zip(points, force_dirs)]
    g = np.empty(samples)
    slope = np.empty(samples)
    w = weights / np.sum(weights)
    # every push and tooth at once: tooth i is frac = min(u / engagement_i, 1) (samples - 1) along its walk
    wp, wn = (np.stack([walk[c] for walk in walks]) if walks else np.zeros((0, samples, 2)) for c in (0, 1))
    frac = np.minimum(u[:, None] / np.maximum(np.asarray(engagement, float), 1e-9)[None, :], 1.0) * (samples - 1)
    j = np.minimum(frac.astype(int), samples - 2)  # frac >= 0: the truncation is the floor
    t = (frac - j)[..., None]
    tooth = np.arange(len(walks))[None, :]
    at = (1.0 - t) * wp[tooth, j] + t * wp[tooth, j + 1]
    n = (1.0 - t) * wn[tooth, j] + t * wn[tooth, j + 1]
    unit = n / np.sqrt(n[..., 0] * n[..., 0] + n[..., 1] * n[..., 1])[..., None]  # what norm() sums for a pair
    for k in range(samples):
        pts, nrm = at[k], unit[k]
        g[k] = separation_per_torque(pts, nrm, weights, friction)
        er = pts / np.linalg.norm(pts, axis=1)[:, None]
        radial = -np.einsum("ij,ij->i", nrm, er)
        tangential = np.maximum(np.sqrt(np.maximum(1.0 - radial ** 2, 0.0)), 1e-6)
        slope[k] = float(w @ (radial / tangential))
    base = g[0]
    if base <= 0.0:  # friction holds the flank at first: the ratio is taken from the first flank that separates
        pos = np.flatnonzero(g > 0.0)
        base = float(g[pos[0]]) if pos.size else 1.0
    return Steepening(pushes=u, ratio=np.maximum(g / base, 0.0), slope=slope,
                      radius=float(w @ np.linalg.norm(points, axis=1)))


def peak_holding(pushes: NDArray, ratio: NDArray, torque_at) -> float:  # noqa: ANN001
    """The largest torque the mesh holds over the push-ins: ``torque_at(u, r)`` is the torque at which the
    teeth, separating r times as hard per unit torque as on the first flank, are pushed in by u; the
    holdable torque T(u) = torque_at(u, r(u)) peaks where a further push needs less torque (the skip).
    The peak between samples is refined by a parabola through the three samples round it."""
    ok = ratio > 0.0
    u, r = pushes[ok][1:], ratio[ok][1:]
    if not u.size:
        return math.inf
    T = np.array([torque_at(float(a), float(b)) for a, b in zip(u, r)])
    k = int(np.argmax(T))
    if 0 < k < T.size - 1 and np.isfinite(T[k - 1:k + 2]).all():
        a, b, c = T[k - 1], T[k], T[k + 1]
        den = a - 2.0 * b + c
        if den < 0.0:
            return float(b - 0.125 * (a - c) ** 2 / den)
    return float(T[k])
