"""The four-arc neutral line (paper section 2) and the sinusoidal cam of eq (1).

Frame: the wave generator's, long axis on x. Two arcs of radius R0 about
(+-E, 0) span +-45 deg about the long axis (arcs AB, A on the x axis); two
arcs of radius R1 about (0, -+E) span 45-135 deg (arcs BC, C on the y axis).
Arc length s is measured counter-clockwise from A. Lengths in mm, angles in
radians. Every function here is pure and vectorised over numpy arrays.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .plane import sorted_union

SQRT2 = math.sqrt(2.0)


def ratio_i(zc: int, zf: int) -> float:
    """Tooth ratio i = Zc / Zf (eq 2)."""
    return zc / zf


def deformation(df: float, zc: int, zf: int, lam: float) -> float:
    """Radial deformation delta = df (lambda i - 1) in mm, diametral (eq 3)."""
    return df * (lam * zc / zf - 1.0)


def lambda_from_delta(df: float, zc: int, zf: int, delta: float) -> float:
    """Deviation coefficient lambda = (1 + delta / df) / i (eq 4)."""
    return (1.0 + delta / df) * zf / zc


@dataclass(frozen=True)
class FourArcCam:
    """The four-arc neutral line: radii R0, R1 and eccentricity E, in mm."""

    R0: float
    R1: float
    E: float

    @property
    def R(self) -> float:
        """Undeformed neutral-line radius R = R0 + E/sqrt(2) = df/2 (eq 11)."""
        return 0.5 * (self.R0 + self.R1)

    @property
    def a(self) -> float:
        """Arc length from A to B, pi R0 / 4 (half of arc AB)."""
        return math.pi * self.R0 / 4.0

    @property
    def b(self) -> float:
        """Arc length of one arc BC, pi R1 / 2."""
        return math.pi * self.R1 / 2.0

    @property
    def perimeter(self) -> float:
        """Neutral-line length 4a + 2b = pi (R0 + R1) = pi df (eq 10)."""
        return math.pi * (self.R0 + self.R1)

    @property
    def long_radius(self) -> float:
        """Long-axis radius R0 + E = df/2 + delta/2 (eq 6)."""
        return self.R0 + self.E

    @property
    def short_radius(self) -> float:
        """Short-axis radius R1 - E = df/2 - delta/2 (eq 7)."""
        return self.R1 - self.E

    @property
    def polar_angle_B(self) -> float:
        """Polar angle of B, where arc AB ends (rad): atan(R0 / (sqrt 2 E + R0))."""
        return math.atan2(self.R0 / SQRT2, self.E + self.R0 / SQRT2)

    def offset(self, t: float) -> "FourArcCam":
        """The curve at normal offset t (outward positive): same centres, radii + t."""
        return FourArcCam(self.R0 + t, self.R1 + t, self.E)


def four_arc_cam(df: float, zc: int, zf: int, lam: float) -> FourArcCam:
    """Four-arc neutral line of a design, in closed form (delta of eq 3, then :func:`four_arc_cam_of_delta`)."""
    return four_arc_cam_of_delta(df, deformation(df, zc, zf, lam))


def four_arc_cam_of_delta(df: float, delta: float) -> FourArcCam:
    """Four-arc neutral line of length pi df and diametral deformation delta (mm), in closed form.

    E = delta / (2 - sqrt 2) (eq 8); R0 = [df - (1 + sqrt 2) delta] / 2 (eq 9,
    exact: the paper's eq 18 rounds 1 + sqrt 2 to 2.414); R1 = R0 + sqrt(2) E (eq 5).
    """
    E = delta / (2.0 - SQRT2)
    R0 = 0.5 * (df - (1.0 + SQRT2) * delta)
    R1 = R0 + SQRT2 * E
    return FourArcCam(R0=R0, R1=R1, E=E)


def equivalent_teeth(zf: int, cam: FourArcCam) -> tuple[float, float]:
    """Equivalent tooth numbers (Zt, Z1) = Zf (R0/R, R1/R) (eqs 13-18).

    Exact form of eq (18): Zt = Zf[(2 + sqrt 2) - (1 + sqrt 2) lambda i]; the
    paper prints 3.414 and 2.414. Zt + Z1 = 2 Zf. Neither is an integer.
    """
    return zf * cam.R0 / cam.R, zf * cam.R1 / cam.R


def equivalent_teeth_eq18_rounded(zf: int, zc: int, lam: float) -> float:
    """Zt as the paper prints eq (18), with 3.414 and 2.414 (for comparison only)."""
    return zf * (3.414 - 2.414 * lam * zc / zf)


def equivalent_module(cam: FourArcCam, zt: float, h: float) -> float:
    """Equivalent module mt = 2 (R0 + h) / Zt in mm (eq 19)."""
    return 2.0 * (cam.R0 + h) / zt


def _segments(cam: FourArcCam, s: NDArray) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Centre, radius, angle parameter and segment index of arc length s.

    Segments: 0 = arc about (E, 0) (through A), 1 = about (0, -E) (through C),
    2 = about (-E, 0), 3 = about (0, E).
    """
    a, b, L = cam.a, cam.b, cam.perimeter
    u = np.mod(np.asarray(s, dtype=float) + a, L)  # 0 at the start of segment 0
    bounds = np.array([2 * a, 2 * a + b, 4 * a + b])
    seg = np.searchsorted(bounds, u, side="right")
    starts = np.array([0.0, 2 * a, 2 * a + b, 4 * a + b])
    theta0 = np.array([-math.pi / 4, math.pi / 4, 3 * math.pi / 4, 5 * math.pi / 4])
    radii = np.array([cam.R0, cam.R1, cam.R0, cam.R1])
    centres = np.array([[cam.E, 0.0], [0.0, -cam.E], [-cam.E, 0.0], [0.0, cam.E]])
    radius = radii[seg]
    theta = theta0[seg] + (u - starts[seg]) / radius
    return centres[seg], radius, theta, seg


def neutral_frame(cam: FourArcCam, s: ArrayLike, offset: float = 0.0
                  ) -> tuple[NDArray, NDArray, NDArray]:
    """Point at normal offset, unit normal and segment at arc length s (mm).

    The tooth axis is the normal (cos theta, sin theta); a point at offset h
    is centre + (R_seg + h)(cos theta, sin theta) (notes to eqs 12-20).
    Returns ``(points (n, 2), normals (n, 2), segment (n,))``.
    """
    centre, radius, theta, seg = _segments(cam, np.atleast_1d(np.asarray(s, dtype=float)))
    normal = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
    points = centre + (radius + offset)[:, None] * normal
    return points, normal, seg


def tooth_arc_lengths(cam: FourArcCam, zf: int, psi: float) -> NDArray:
    """Arc length s_k of every flex tooth k = 0..Zf-1, in mm (eqs 12-20).

    Teeth sit at equal neutral-line spacing L/Zf, continuing across B (eq 20
    is exactly that); psi is the flex spline's rotation relative to the wave
    generator (rad). s_k = mod(k L/Zf + R psi + a, L) - a, in [-a, L - a).
    """
    L = cam.perimeter
    k = np.arange(zf, dtype=float)
    return np.mod(k * L / zf + cam.R * psi + cam.a, L) - cam.a


def flex_rotation(wg_angle: float, zc: int, zf: int) -> float:
    """Flex rotation psi relative to the wave generator, circular spline fixed.

    psi = -phi Zc / Zf for wave-generator angle phi (rad); in that frame the
    circular spline turns by -phi.
    """
    return -wg_angle * zc / zf


def cam_outline(cam: FourArcCam, offset: float = 0.0, segments: int = 360) -> NDArray:
    """Closed outline (no repeated end point) of the neutral line offset by ``offset``.

    Points at equal arc length, counter-clockwise from A; both B junctions of
    every quadrant are included so the tangency is exact.
    """
    c = cam.offset(offset)
    L = c.perimeter
    s = np.linspace(-c.a, L - c.a, segments, endpoint=False)
    junctions = np.array([c.a, c.a + c.b, 3 * c.a + c.b, 3 * c.a + 2 * c.b])
    s = sorted_union(s, junctions)
    points, _, _ = neutral_frame(c, s)
    return points


def polar_radius(cam: FourArcCam, phi: ArrayLike) -> NDArray:
    """Distance from the centre to the four-arc line along polar angle phi (rad).

    Ray/circle intersection with the arc that owns the angle: arc AB for
    |phi| below the polar angle of B, arc BC otherwise (symmetric quadrants).
    """
    phi = np.asarray(phi, dtype=float)
    q = np.abs(np.mod(phi + math.pi / 2, math.pi) - math.pi / 2)  # fold into [0, pi/2]
    phi_b = cam.polar_angle_B
    c, s = np.cos(q), np.sin(q)
    r_ab = cam.E * c + np.sqrt(cam.R0 ** 2 - (cam.E * s) ** 2)
    r_bc = -cam.E * s + np.sqrt(cam.R1 ** 2 - (cam.E * c) ** 2)
    return np.where(q <= phi_b, r_ab, r_bc)


def sinusoid_radius(phi: ArrayLike, df: float, delta: float) -> NDArray:
    """Sinusoidal cam r(theta) = df/2 + (delta/2) cos 2 theta (eq 1)."""
    return 0.5 * df + 0.5 * delta * np.cos(2.0 * np.asarray(phi, dtype=float))


def sinusoid_perimeter(df: float, delta: float, samples: int = 4096) -> float:
    """Length of the eq (1) curve, in mm.

    Integrates sqrt(r^2 + r'^2) with the periodic trapezoidal rule, which
    converges geometrically for this smooth periodic integrand (4096 samples
    reach machine precision). Not pi df: L/pi is about df + delta^2/df.
    """
    phi = np.linspace(0.0, 2.0 * math.pi, samples, endpoint=False)
    r = sinusoid_radius(phi, df, delta)
    dr = -delta * np.sin(2.0 * phi)
    return float(np.sum(np.hypot(r, dr)) * 2.0 * math.pi / samples)


def max_radial_difference(cam: FourArcCam, df: float, delta: float, samples: int = 20001
                          ) -> tuple[float, float]:
    """Largest |r_four_arc - r_sinusoid| at equal polar angle, and where (Figure 5).

    Returns ``(difference_mm, polar_angle_rad)``; sampled on one quadrant (the
    curves share their symmetry); 20001 samples resolve the peak to ~1e-9 mm.
    """
    phi = np.linspace(0.0, math.pi / 2, samples)
    diff = np.abs(polar_radius(cam, phi) - sinusoid_radius(phi, df, delta))
    k = int(np.argmax(diff))
    return float(diff[k]), float(phi[k])
