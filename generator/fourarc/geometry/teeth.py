"""Tooth forms: involute and cycloid outlines as point lists (paper section 3).

A *bump* is one tooth of an external gear, or one tooth space of an internal
gear: both are the same shape, symmetric about the +x axis, rising from a
``low`` radius to a ``high`` radius. A flank is given in polar form
``(rho, ang)`` for the +angle side, ordered from ``low`` to ``high``; the
bump outline mirrors it. Gear frame: centre at the origin, lengths in mm,
angles in radians. All functions are pure.

- External gear (flex spline's equivalent gear): low = root radius, high = tip.
- Internal gear (circular spline): the bump is a tooth *space*; low = the
  ring's tip radius (inner), high = its root radius (outer). An internal gear's
  addendum points inward, so its involute flank and its cycloid pair (inner
  hypocycloid, outer epicycloid) are the external construction applied to the space.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..params.schema import ParamError


def involute_function(alpha: NDArray | float) -> NDArray | float:
    """inv(alpha) = tan(alpha) - alpha (eq 21)."""
    return np.tan(alpha) - alpha


def involute_flank(r_ref: float, alpha: float, thickness: float, low: float, high: float,
                   samples: int = 12) -> tuple[NDArray, NDArray]:
    """+side flank of an involute bump of arc ``thickness`` at ``r_ref``.

    Half-angle psi(rho) = thickness/(2 r_ref) + inv(alpha) - inv(alpha_rho) with
    cos(alpha_rho) = r_b / rho, r_b = r_ref cos(alpha); below the base circle
    the flank continues radially. Samples are equally spaced in roll angle.
    """
    rb = r_ref * math.cos(alpha)
    start = max(low, rb)
    t = np.linspace(math.sqrt(max(start * start / (rb * rb) - 1.0, 0.0)),
                    math.sqrt(high * high / (rb * rb) - 1.0), samples)
    rho = rb * np.sqrt(1.0 + t * t)
    ang = thickness / (2.0 * r_ref) + involute_function(alpha) - (t - np.arctan(t))
    if low < rb:
        rho = np.concatenate([[low], rho])
        ang = np.concatenate([[ang[0]], ang])
    return rho, ang


def cycloid_flank(r_pitch: float, rolling: float, thickness: float, low: float, high: float,
                  samples: int = 12) -> tuple[NDArray, NDArray]:
    """+side flank of a cycloid bump: hypocycloid below the pitch circle, epicycloid above.

    A circle of radius ``rolling`` rolls inside the pitch circle (hypocycloid,
    from ``low`` up to the pitch point) and outside it (epicycloid, up to ``high``).
    """
    beta = thickness / (2.0 * r_pitch)
    rr = rolling
    # Hypocycloid rolling inside: |P|^2 = (r-rr)^2 + rr^2 + 2 rr (r-rr) cos(r t / rr).
    cos_h = (low * low - (r_pitch - rr) ** 2 - rr * rr) / (2.0 * rr * (r_pitch - rr))
    cos_e = ((r_pitch + rr) ** 2 + rr * rr - high * high) / (2.0 * rr * (r_pitch + rr))
    if not -1.0 <= cos_h <= 1.0 or rr >= r_pitch:
        raise ParamError("rolling_radius", f"a rolling circle of {rr:.3g} mm cannot reach the root "
                         f"(needs at least half the dedendum, {0.5 * (r_pitch - low):.3g} mm)")
    if not -1.0 <= cos_e <= 1.0:
        raise ParamError("rolling_radius", f"a rolling circle of {rr:.3g} mm cannot reach the tip "
                         f"(needs at least half the addendum, {0.5 * (high - r_pitch):.3g} mm)")
    th = np.linspace(rr / r_pitch * math.acos(cos_h), 0.0, samples)  # root -> pitch
    hx = (r_pitch - rr) * np.cos(th) + rr * np.cos((r_pitch - rr) * th / rr)
    hy = (r_pitch - rr) * np.sin(th) - rr * np.sin((r_pitch - rr) * th / rr)
    te = np.linspace(0.0, rr / r_pitch * math.acos(cos_e), samples)[1:]  # pitch -> tip
    ex = (r_pitch + rr) * np.cos(te) - rr * np.cos((r_pitch + rr) * te / rr)
    ey = -((r_pitch + rr) * np.sin(te) - rr * np.sin((r_pitch + rr) * te / rr))
    x = np.concatenate([hx, ex])
    y = np.concatenate([hy, ey])
    return np.hypot(x, y), np.arctan2(y, x) + beta


def bump_outline(rho: NDArray, ang: NDArray, land_samples: int = 3) -> NDArray:
    """Closed-side polyline of one bump, counter-clockwise, from -ang[0] to +ang[0].

    Up the -angle flank, across the high land (an arc), down the +angle flank.
    """
    top = np.linspace(-ang[-1], ang[-1], land_samples + 2)[1:-1]
    r = np.concatenate([rho, np.full(top.size, rho[-1]), rho[::-1]])
    a = np.concatenate([-ang, top, ang[::-1]])
    return np.stack([r * np.cos(a), r * np.sin(a)], axis=-1)


def gear_outline(rho: NDArray, ang: NDArray, z: int, land_samples: int = 3) -> NDArray:
    """Closed outline of a whole gear of ``z`` bumps (integer z), counter-clockwise.

    Each cell spans [-pi/z, pi/z) with low lands at rho[0]; no point repeats.
    """
    half = math.pi / z
    low = rho[0]
    left = np.linspace(-half, -ang[0], land_samples + 1, endpoint=False)
    right = np.linspace(ang[0], half, land_samples + 1, endpoint=False)[1:]
    bump = bump_outline(rho, ang, land_samples)
    bump_r = np.hypot(bump[:, 0], bump[:, 1])
    bump_a = np.arctan2(bump[:, 1], bump[:, 0])
    cell_r = np.concatenate([np.full(left.size, low), bump_r, np.full(right.size, low)])
    cell_a = np.concatenate([left, bump_a, right])
    turns = (2.0 * math.pi / z) * np.arange(z)
    a = (cell_a[None, :] + turns[:, None]).ravel()
    r = np.tile(cell_r, z)
    return np.stack([r * np.cos(a), r * np.sin(a)], axis=-1)


@dataclass(frozen=True)
class ToothForm:
    """One flank of one bump plus the radii that bound it (mm, rad)."""

    rho: NDArray
    ang: NDArray
    pitch_radius: float
    low_radius: float
    high_radius: float
    z: float

    @property
    def low_land_half_angle(self) -> float:
        """Half-angle left for the low land, pi/z - ang(low); <= 0 means flanks cross."""
        return math.pi / self.z - float(self.ang[0])

    @property
    def high_land_half_angle(self) -> float:
        """Half-angle of the high land, ang(high); <= 0 means a pointed bump."""
        return float(self.ang[-1])


@dataclass(frozen=True)
class SplineTeeth:
    """Tooth parameters of one spline, in modules and degrees, as the schema gives them."""

    tooth: str
    z: float
    module: float
    pitch_radius: float
    addendum: float
    dedendum: float
    shift: float
    pressure_angle_deg: float
    rolling_radius: float


def _form(spec: SplineTeeth, low: float, high: float, thickness: float, samples: int) -> ToothForm:
    if spec.tooth == "cycloid":
        rho, ang = cycloid_flank(spec.pitch_radius, spec.rolling_radius * spec.module, thickness,
                                 low, high, samples)
    else:
        rho, ang = involute_flank(spec.pitch_radius, math.radians(spec.pressure_angle_deg),
                                  thickness, low, high, samples)
    return ToothForm(rho, ang, spec.pitch_radius, low, high, spec.z)


def external_tooth(spec: SplineTeeth, samples: int = 12) -> ToothForm:
    """Tooth of the flex spline's equivalent gear (Zt teeth, module mt, pitch R0 + h).

    Tip r + (ha + x) m, root r - (hf - x) m, pitch thickness m (pi/2 + 2 x tan alpha)
    (profile shift for involute teeth only).
    """
    m, r = spec.module, spec.pitch_radius
    x = spec.shift if spec.tooth == "involute" else 0.0
    thickness = m * (math.pi / 2 + 2.0 * x * math.tan(math.radians(spec.pressure_angle_deg)))
    form = _form(spec, r - (spec.dedendum - x) * m, r + (spec.addendum + x) * m, thickness, samples)
    if form.high_land_half_angle <= 0.0:
        raise ParamError("addendum_flex", "flex teeth come to a point below the tip; lower the addendum")
    if form.low_land_half_angle <= 0.0:
        raise ParamError("dedendum_flex", "flex tooth flanks cross above the root; lower the dedendum")
    return form


def internal_space(spec: SplineTeeth, samples: int = 12) -> ToothForm:
    """Tooth space of the circular spline (Zc teeth, internal; pitch radius mt Zc / 2).

    Tip (inner) r - (ha - x) m, root (outer) r + (hf + x) m, space width at the
    pitch circle m (pi/2 + 2 x tan alpha): positive x moves the flanks outward.
    """
    m, r = spec.module, spec.pitch_radius
    x = spec.shift if spec.tooth == "involute" else 0.0
    width = m * (math.pi / 2 + 2.0 * x * math.tan(math.radians(spec.pressure_angle_deg)))
    form = _form(spec, r - (spec.addendum - x) * m, r + (spec.dedendum + x) * m, width, samples)
    if form.high_land_half_angle <= 0.0:
        raise ParamError("dedendum_circular", "circular-spline spaces close to a point; lower the dedendum")
    if form.low_land_half_angle <= 0.0:
        raise ParamError("addendum_circular", "circular-spline teeth come to a point; lower the addendum")
    return form


def undercut_min_teeth(addendum: float, shift: float, pressure_angle_deg: float) -> float:
    """Fewest teeth a rack-generated involute gear has without undercut: 2 (ha - x) / sin^2 alpha."""
    return 2.0 * (addendum - shift) / math.sin(math.radians(pressure_angle_deg)) ** 2


def to_local(form: ToothForm, arc_radius: float, land_samples: int = 3) -> NDArray:
    """The bump in the tooth's local frame on the neutral line: (tangent u, normal v), mm.

    The equivalent gear's centre is the arc centre, ``arc_radius`` (R0) below
    the neutral-line point; u runs counter-clockwise, v outward from the neutral line.
    """
    xy = bump_outline(form.rho, form.ang, land_samples)
    return np.stack([xy[:, 1], xy[:, 0] - arc_radius], axis=-1)


def place(local: NDArray, points: NDArray, normals: NDArray) -> NDArray:
    """Rigidly place a local outline at every frame: X = P + v n + u t, shape (k, n, 2)."""
    tangents = np.stack([-normals[:, 1], normals[:, 0]], axis=-1)
    return (points[:, None, :] + local[None, :, 1:2] * normals[:, None, :]
            + local[None, :, 0:1] * tangents[:, None, :])


def join_teeth(teeth: NDArray, land_samples: int = 3) -> NDArray:
    """Close placed teeth (k, n, 2), in counter-clockwise order, into one outline.

    Between tooth j's last point and tooth j+1's first, the root land is an arc
    about the origin, radius interpolated linearly.
    """
    last = teeth[:, -1, :]
    first = np.roll(teeth[:, 0, :], -1, axis=0)
    r0, r1 = np.hypot(*last.T), np.hypot(*first.T)
    a0 = np.arctan2(last[:, 1], last[:, 0])
    a1 = a0 + np.mod(np.arctan2(first[:, 1], first[:, 0]) - a0, 2.0 * math.pi)
    f = np.linspace(0.0, 1.0, land_samples + 2)[1:-1]
    r = r0[:, None] + (r1 - r0)[:, None] * f[None, :]
    a = a0[:, None] + (a1 - a0)[:, None] * f[None, :]
    lands = np.stack([r * np.cos(a), r * np.sin(a)], axis=-1)
    return np.concatenate([teeth, lands], axis=1).reshape(-1, 2)


def drop_repeats(points: NDArray, tol: float = 1e-9) -> NDArray:
    """Remove consecutive (and closing) points closer than ``tol`` mm."""
    step = np.linalg.norm(np.diff(points, axis=0, append=points[:1]), axis=1)
    return points[step > tol]
