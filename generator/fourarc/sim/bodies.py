"""Rigid bodies and neutral lines of the simulation.

The paper's model (section 2): an inextensible neutral line of length pi df,
Zf rigid teeth at equal arc length along it, each aligned with the local
normal; the circular spline a rigid ring. A flex tooth is simulated as its
*cell* (:func:`fourarc.geometry.flexcell.flex_cell`: the tooth and its root
land to half a pitch each side), so circular-spline tips that hit the root
land count. Each body carries a closed polygon and its material *surface*
(an open polyline; the other edges are cuts); penetration depths are measured
to surfaces, so the cuts never count.

Frames: cells in their local (tangent u, normal v) frame, v = 0 on the
neutral line; circular-spline tooth 0 (between space 0, centred on +x, and
space 1) in the circular spline's frame. Lengths in mm, angles in radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import StrEnum
from functools import cached_property
from typing import Protocol

import numpy as np
import shapely
from numpy.typing import ArrayLike, NDArray

from ..geometry import cam as cam_mod
from ..geometry import outlines
from ..geometry import sinusoid as sin_mod
from ..geometry.flexcell import Body, flex_cell, open_run
from ..geometry.design import Design

class SimCam(StrEnum):
    """The neutral line a simulation runs on."""

    FOURARC = "fourarc"      # the paper's four-arc line
    SINUSOID = "sinusoid"    # eq (1) with the same delta
    ASSEMBLED = "assembled"  # the flex bore on the printed cam (geometry/fits.py)


CAMS = tuple(c.value for c in SimCam)


class NeutralLine(Protocol):
    """A cam's neutral line by arc length s (mm) from the long axis, counter-clockwise."""

    @property
    def perimeter(self) -> float: ...

    @property
    def R(self) -> float: ...

    @property
    def min_curvature_radius(self) -> float: ...

    def frame(self, s: ArrayLike, offset: float = 0.0) -> tuple[NDArray, NDArray, NDArray]: ...


@dataclass(frozen=True)
class FourArcLine:
    """The four-arc line (:func:`fourarc.geometry.cam.neutral_frame`, closed form)."""

    cam: cam_mod.FourArcCam

    @property
    def perimeter(self) -> float:
        return self.cam.perimeter

    @property
    def R(self) -> float:
        return self.cam.R

    @property
    def min_curvature_radius(self) -> float:
        return self.cam.R0

    def frame(self, s: ArrayLike, offset: float = 0.0) -> tuple[NDArray, NDArray, NDArray]:
        return cam_mod.neutral_frame(self.cam, s, offset)


@dataclass(frozen=True)
class SinusoidLine:
    """The eq (1) cam of the same delta, re-parametrised to length pi df (:mod:`fourarc.geometry.sinusoid`)."""

    cam: sin_mod.SinusoidCam

    @property
    def perimeter(self) -> float:
        return self.cam.perimeter

    @property
    def R(self) -> float:
        return self.cam.R

    @property
    def min_curvature_radius(self) -> float:
        return self.cam.min_curvature_radius

    def frame(self, s: ArrayLike, offset: float = 0.0) -> tuple[NDArray, NDArray, NDArray]:
        return sin_mod.sinusoid_frame(self.cam, s, offset)


@dataclass(frozen=True)
class SampledLine:
    """A closed neutral line known at equal arc length (the ring model's chords), as a periodic cubic spline."""

    xy: NDArray       # (n, 2) nodes at s = k L / n, counter-clockwise from the long axis
    perimeter: float
    R: float

    @property
    def min_curvature_radius(self) -> float:
        s = np.linspace(0.0, self.perimeter, 4 * len(self.xy), endpoint=False)
        d1, d2 = self._spline(s, 1), self._spline(s, 2)
        kappa = np.abs(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]) / np.hypot(d1[:, 0], d1[:, 1]) ** 3
        return float(1.0 / kappa.max())

    @cached_property
    def _curve(self):
        from scipy.interpolate import CubicSpline

        nodes = np.linspace(0.0, self.perimeter, len(self.xy) + 1)
        return CubicSpline(nodes, np.concatenate([self.xy, self.xy[:1]]), bc_type="periodic")

    def _spline(self, s: NDArray, nu: int = 0) -> NDArray:
        return self._curve(np.mod(s, self.perimeter), nu)  # built once: frame() runs per chunk and step

    def frame(self, s: ArrayLike, offset: float = 0.0) -> tuple[NDArray, NDArray, NDArray]:
        s = np.atleast_1d(np.asarray(s, dtype=float))
        d = self._spline(s, 1)
        normal = np.stack([d[:, 1], -d[:, 0]], axis=-1) / np.hypot(d[:, 0], d[:, 1])[:, None]
        points = self._spline(s) + offset * normal
        u = np.mod(s + 0.125 * self.perimeter, self.perimeter)
        return points, normal, np.floor(u / (0.25 * self.perimeter)).astype(int)  # AB = even quarter


def neutral_line(design: Design, cam: str = "fourarc") -> NeutralLine:
    """The design's neutral line.

    ``"fourarc"``: the paper's; ``"sinusoid"``: eq (1) with the same delta;
    ``"assembled"``: the line the printed flex spline takes on its wave
    generator (:attr:`fourarc.geometry.design.Design.assembled`, on the printed
    cam :attr:`~fourarc.geometry.design.Design.wave_cam`, so with any preload) --
    the design four-arc itself when the fits leave no slack and preload = 0.
    """
    if cam == SimCam.SINUSOID:
        return SinusoidLine(sin_mod.sinusoid_cam(design.params.df, design.delta))
    if cam == SimCam.ASSEMBLED:
        line = design.assembled
        if line.on_support is not None:  # no slack (or stretched): the ring lies on a four-arc
            return FourArcLine(line.on_support)
        xy = line.ring.closed()
        return SampledLine(xy=xy, perimeter=design.cam.perimeter, R=design.cam.R)
    if cam != SimCam.FOURARC:
        raise ValueError(f"cam must be one of {CAMS}, got {cam!r}")
    return FourArcLine(design.cam)


class MeshName(StrEnum):
    """Which ring a simulation meshes the flex teeth with."""

    CIRCULAR = "circular"  # the fixed Zc ring (both layouts)
    DYNAMIC = "dynamic"    # the pancake's Zf dynamic spline, the output


def ring_teeth(design: Design, mesh: str = MeshName.CIRCULAR) -> int:
    """Teeth of the ring meshed: Zc, or Zf for the dynamic spline."""
    return design.params.zf if mesh == MeshName.DYNAMIC else design.params.zc


def ring_bore(design: Design, mesh: str = MeshName.CIRCULAR, printed: bool = False) -> NDArray:
    """The meshed ring's bore, nominal or as printed (:mod:`fourarc.geometry.outlines`), mm."""
    if mesh == MeshName.DYNAMIC:
        return outlines.printed_dynamic_outline(design) if printed else outlines.dynamic_outline(design)
    return outlines.printed_circular_outline(design) if printed else outlines.circular_outline(design)


def circular_tooth(design: Design, printed: bool = False, mesh: str = MeshName.CIRCULAR) -> Body:
    """Tooth 0 of the meshed ring (circular spline, or the pancake's dynamic spline) in its own frame,
    nominal or as printed (bore opened by the clearance).

    Cut from the ring outside :func:`ring_bore` by the radial lines through the
    centres of spaces 0 and 1, closed by an arc outside the root.
    """
    bore = ring_bore(design, mesh, printed)
    zc = ring_teeth(design, mesh)
    pitch = 2.0 * math.pi / zc
    r_out = float(np.hypot(bore[:, 0], bore[:, 1]).max()) + 0.5 * design.mt
    a = np.linspace(0.0, pitch, 33)
    wedge = shapely.Polygon(np.concatenate([[[0.0, 0.0]], 2.0 * r_out * np.stack([np.cos(a), np.sin(a)], -1)]))
    full = np.linspace(0.0, 2.0 * math.pi, 8 * zc, endpoint=False)
    outer = shapely.Polygon(r_out * np.stack([np.cos(full), np.sin(full)], -1))
    bore_poly = shapely.Polygon(bore)
    tooth = outer.difference(bore_poly).intersection(wedge)
    if tooth.geom_type != "Polygon":
        tooth = max(tooth.geoms, key=lambda g: g.area)
    ring = np.asarray(shapely.geometry.polygon.orient(tooth, 1.0).exterior.coords)[:-1]
    on_bore = shapely.distance(shapely.points(ring), bore_poly.exterior) < 1e-9
    ang = np.arctan2(ring[:, 1], ring[:, 0])
    on_cut = (np.abs(ang) < 1e-9) | (np.abs(ang - pitch) < 1e-9)
    return Body(polygon=ring, surface=open_run(ring, on_bore & ~on_cut))


@dataclass(frozen=True)
class Bodies:
    """Everything the simulation moves: the flex cell (local; printed nominal) and circular-spline
    tooth 0, nominal and printed (the clearance is all in the ring)."""

    line: NeutralLine
    cell: Body
    tooth: Body
    tooth_printed: Body
    zf: int
    zc: int

    @property
    def tip_radius(self) -> float:
        """Innermost radius of the circular spline's teeth (nominal; the printed ones lie outside it), mm."""
        return float(np.hypot(self.tooth.polygon[:, 0], self.tooth.polygon[:, 1]).min())

    @property
    def speed_bound(self) -> float:
        """Upper bound of any cell point's speed per unit arc length slid along the line.

        On an arc of radius rho a point at (u, v) turns about the centre: speed
        |(u, rho + v)| / rho; the smallest rho bounds it (5 % margin for the
        sinusoid, whose curvature varies along the tooth).
        """
        rho = self.line.min_curvature_radius
        uv = self.cell.polygon
        return 1.05 * float(np.max(np.hypot(uv[:, 0], rho + uv[:, 1]))) / rho


def bodies(design: Design, cam: str = "fourarc", mesh: str = MeshName.CIRCULAR) -> Bodies:
    """The simulation's bodies for a design, cam and meshed ring (``zc`` is that ring's teeth)."""
    p = design.params
    return Bodies(line=neutral_line(design, cam), cell=flex_cell(design.flex_cell_spec),
                  tooth=circular_tooth(design, mesh=mesh), tooth_printed=circular_tooth(design, True, mesh),
                  zf=p.zf, zc=ring_teeth(design, mesh))
