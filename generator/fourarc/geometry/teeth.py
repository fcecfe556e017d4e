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
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ..params.schema import FlexTooth, ParamError
from .tooth_forms.cycloid import cycloid_flank  # noqa: F401 - the flank math lives with its form
from .tooth_forms.flanks import flank
from .tooth_forms.involute import (involute_flank, involute_function, trochoid_fillet,  # noqa: F401
                                   undercut_min_teeth)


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


def round_corner(rho: NDArray, ang: NDArray, radius: float, end: str, samples: int = 6
                 ) -> tuple[NDArray, NDArray]:
    """The flank with its corner at the ``"high"`` or ``"low"`` circle rounded by ``radius`` mm.

    A circle of that radius tangent to the flank polyline and to the bounding
    circle replaces the corner: at the high end it lies inside the bump (a
    convex tip, |centre| = high - r), at the low end outside it (a concave
    root fillet, |centre| = low + r). Per flank segment A + t d, the centre
    A + t d + r n meets that circle where |Q + t d|^2 = K^2, Q = A + r n, a
    quadratic in t; the segment nearest the corner with a root in [0, 1]
    holds the tangent point. The flank stays a polar function: rho still
    rises from low to high. ``radius = 0`` returns the flank unchanged.
    Raises ValueError when the circle does not fit (the caller names the parameter).
    """
    if radius <= 0.0:
        return rho, ang
    high = end == "high"
    xy = np.stack([rho * np.cos(ang), rho * np.sin(ang)], axis=-1)
    a, d = xy[:-1], np.diff(xy, axis=0)
    length = np.linalg.norm(d, axis=1)
    inside = np.stack([d[:, 1], -d[:, 0]], axis=-1) / length[:, None]  # toward the bump's axis
    n = inside if high else -inside
    bound = float(rho[-1] if high else rho[0])
    K = bound - radius if high else bound + radius
    q = a + radius * n
    A2, B, C = np.sum(d * d, axis=1), 2.0 * np.sum(q * d, axis=1), np.sum(q * q, axis=1) - K * K
    disc = B * B - 4.0 * A2 * C
    root = np.sqrt(np.maximum(disc, 0.0))
    t = np.stack([(-B - root) / (2.0 * A2), (-B + root) / (2.0 * A2)], axis=1)
    ok = (disc >= 0.0)[:, None] & (t >= -1e-12) & (t <= 1.0 + 1e-12)
    segs = np.flatnonzero(ok.any(axis=1))
    if not segs.size:
        raise ValueError(f"a {radius:g} mm corner does not fit the flank")
    i = int(segs.max() if high else segs.min())
    ti = float(t[i][ok[i]].max() if high else t[i][ok[i]].min())
    tangent = a[i] + ti * d[i]
    centre = tangent + radius * n[i]
    on_circle = centre * (bound / np.linalg.norm(centre))
    b0 = math.atan2(*(tangent - centre)[::-1])
    b1 = math.atan2(*(on_circle - centre)[::-1])
    b1 = b0 + (b1 - b0 + math.pi) % (2.0 * math.pi) - math.pi  # the short way round
    beta = np.linspace(b0, b1, samples + 2)
    arc = centre + radius * np.stack([np.cos(beta), np.sin(beta)], axis=-1)
    pts = np.concatenate([xy[: i + 1], arc]) if high else np.concatenate([arc[::-1], xy[i + 1:]])
    r_new, a_new = np.hypot(pts[:, 0], pts[:, 1]), np.arctan2(pts[:, 1], pts[:, 0])
    keep = np.concatenate([[True], np.diff(r_new) > 1e-9])  # drop a repeated tangent point
    r_new, a_new = r_new[keep], a_new[keep]
    r_new[-1 if high else 0] = bound
    return r_new, a_new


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
    """Tooth parameters of one spline, in modules and degrees, as the schema gives them.

    ``tooth`` is a drawn form, involute or cycloid (a conjugate ring is generated, not drawn).
    """

    tooth: FlexTooth
    z: float
    module: float
    pitch_radius: float
    addendum: float
    dedendum: float
    shift: float
    pressure_angle_deg: float
    rolling_radius: float
    tip_radius: float = 0.0   # mm, the convex corner at the high circle (0: sharp)
    root_fillet: float = 0.0  # mm, the concave corner at the low circle (0: sharp)

    def __post_init__(self) -> None:
        object.__setattr__(self, "tooth", FlexTooth(self.tooth))  # anything else is a ValueError, not involute


def _form(spec: SplineTeeth, low: float, high: float, thickness: float, samples: int,
          corners: tuple[tuple[str, float, str], ...] = (), generated_root: float = 0.0,
          check: Callable[[ToothForm], None] | None = None) -> ToothForm:
    """The flank, then each corner (end, radius mm, parameter named when it does not fit) rounded.

    ``generated_root`` > 0 (an external involute gear): the root is the rack-generated
    trochoid fillet (:func:`trochoid_fillet`) instead of a circular one, unless the
    rack's tip would generate below the base circle (undercut), where the circular
    fillet stands in.
    """
    form = flank(spec.tooth)
    rho, ang = form.curve(spec, thickness, low, high, samples)
    if check is not None:  # pointed or crossing teeth are the heights' fault, before any corner is rounded
        check(ToothForm(rho, ang, spec.pitch_radius, low, high, spec.z))
    generated = form.generated_root(spec, rho, ang, thickness, high, samples, generated_root) \
        if generated_root > 0.0 else None
    if generated is not None:
        rho, ang = generated
        corners = tuple(c for c in corners if c[0] != "low")
    for end, radius, param in corners:
        if radius <= 0.0:
            continue
        land = 2.0 * (rho[-1] * ang[-1] if end == "high" else rho[0] * (math.pi / spec.z - ang[0]))
        try:
            rho, ang = round_corner(rho, ang, radius, end)
        except ValueError:
            raise ParamError(param, _corner_message(radius, end, land, spec.module)) from None
        if (end == "high" and ang[-1] <= 0.0) or (end == "low" and ang[0] >= math.pi / spec.z):
            raise ParamError(param, _corner_message(radius, end, land, spec.module))
    return ToothForm(rho, ang, spec.pitch_radius, low, high, spec.z)


def _corner_message(radius: float, end: str, land: float, module: float) -> str:
    where = "tip land" if end == "high" else "root land"
    return (f"a {radius:g} mm corner does not fit: the {where} is {land:.3f} mm wide "
            f"(module {module:.3g} mm); lower it, or the {'addendum' if end == 'high' else 'dedendum'}")


def external_tooth(spec: SplineTeeth, samples: int = 12) -> ToothForm:
    """Tooth of the flex spline's equivalent gear (Zt teeth, module mt, pitch R0 + h).

    Tip r + (ha + x) m, root r - (hf - x) m, pitch thickness m (pi/2 + 2 x tan alpha)
    (profile shift for involute teeth only); the tip corners rounded by
    ``tip_radius`` (:func:`round_corner`), the root filleted as a rack with tip radius
    ``root_fillet`` generates it for involute teeth (:func:`trochoid_fillet`), by a
    circle of that radius for cycloid teeth.
    """
    m, r = spec.module, spec.pitch_radius
    x, rack = flank(spec.tooth).shift(spec), flank(spec.tooth).rack_root(spec)
    thickness = m * (math.pi / 2 + 2.0 * x * math.tan(math.radians(spec.pressure_angle_deg)))
    form = _form(spec, r - (spec.dedendum - x) * m, r + (spec.addendum + x) * m, thickness, samples,
                 (("high", spec.tip_radius, "tip_radius"), ("low", spec.root_fillet, "root_fillet")),
                 generated_root=rack, check=_check_external)
    if rack > 0.0 and form.ang[0] >= math.pi / spec.z:
        raise ParamError("root_fillet", f"a {spec.root_fillet:g} mm rack tip does not fit the root "
                         f"(module {spec.module:.3g} mm); lower it, or the dedendum")
    return form


def _check_external(form: ToothForm) -> None:
    if form.high_land_half_angle <= 0.0:
        raise ParamError("addendum_flex", "flex teeth come to a point below the tip; lower the addendum")
    if form.low_land_half_angle <= 0.0:
        raise ParamError("dedendum_flex", "flex tooth flanks cross above the root; lower the dedendum")


def printed_root_half_angle(form: ToothForm, arc_radius: float, radius: float) -> float:
    """Half the angle a flex tooth takes at its root on the printed (round) flex, rad.

    The tooth is cut on its equivalent gear about a centre ``arc_radius`` (R0) below the neutral
    line and printed on a circle of ``radius`` R = df / 2 (eq 11): a root point (u, v) of the local
    frame then sits at atan(u / (R + v)). With the root above the neutral line (v > 0) and R > R0
    that is wider than the gear's own angle, so a root land the gear keeps can close on the print.
    """
    rho, ang = float(form.rho[0]), float(form.ang[0])
    return math.atan2(rho * math.sin(ang), radius + rho * math.cos(ang) - arc_radius)


def check_printed_root(form: ToothForm, arc_radius: float, radius: float, z: int) -> None:
    """Refuse flex teeth whose root lands close on the printed flex of ``z`` teeth (see
    :func:`printed_root_half_angle`): its outline would cross itself between the teeth."""
    if printed_root_half_angle(form, arc_radius, radius) >= math.pi / z:
        raise ParamError("dedendum_flex", "flex tooth flanks cross above the root on the printed (round) flex; "
                                          "lower the dedendum")


def _check_internal(form: ToothForm) -> None:
    if form.high_land_half_angle <= 0.0:
        raise ParamError("dedendum_circular", "circular-spline spaces close to a point; lower the dedendum")
    if form.low_land_half_angle <= 0.0:
        raise ParamError("addendum_circular", "circular-spline teeth come to a point; lower the addendum")


def internal_space(spec: SplineTeeth, samples: int = 12) -> ToothForm:
    """Tooth space of the circular spline (Zc teeth, internal; pitch radius mt Zc / 2).

    Tip (inner) r - (ha - x) m, root (outer) r + (hf + x) m, space width at the
    pitch circle m (pi/2 + 2 x tan alpha): positive x moves the flanks outward.
    """
    m, r = spec.module, spec.pitch_radius
    x = flank(spec.tooth).shift(spec)
    width = m * (math.pi / 2 + 2.0 * x * math.tan(math.radians(spec.pressure_angle_deg)))
    # the space's high corner is the ring's root; its tips are rounded as printed
    # (:func:`fourarc.geometry.outlines.printed_circular_outline`)
    form = _form(spec, r - (spec.addendum - x) * m, r + (spec.dedendum + x) * m, width, samples,
                 (("high", spec.root_fillet, "root_fillet"),), check=_check_internal)
    return form


def to_local(form: ToothForm, arc_radius: float, land_samples: int = 3) -> NDArray:
    """The bump in the tooth's local frame on the neutral line: (tangent u, normal v), mm.

    The equivalent gear's centre is the arc centre, ``arc_radius`` (R0) below
    the neutral-line point; u runs counter-clockwise, v outward from the neutral line.
    """
    xy = bump_outline(form.rho, form.ang, land_samples)
    return np.stack([xy[:, 1], xy[:, 0] - arc_radius], axis=-1)


def place(local: NDArray, points: NDArray, normals: NDArray) -> NDArray:
    """Rigidly place a local outline at every frame: X = P + v n + u t (t = (-n_y, n_x)), shape (k, n, 2)."""
    u, v = local[:, 0], local[:, 1]
    nx, ny = normals[:, 0:1], normals[:, 1:2]
    out = np.empty((len(points), len(local), 2), dtype=np.result_type(local, points, normals))
    out[..., 0] = points[:, 0:1] + v * nx + u * -ny  # per coordinate: three times faster than broadcasting the pairs
    out[..., 1] = points[:, 1:2] + v * ny + u * nx
    return out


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
