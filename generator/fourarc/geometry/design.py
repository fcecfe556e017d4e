"""A whole design: every number of the paper's sections 2-3 from validated inputs.

This is the one place that maps schema names onto the pure geometry
functions; everything above it (parts, emitters, simulation, CLI) reads a
:class:`Design`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from ..params.fields import Params
from ..params.schema import FlexTooth, Inputs, ParamError, check_printable
from . import cam as cam_mod
from . import conjugate
from . import fits as fits_mod
from . import kinematics as kin
from . import teeth as teeth_mod
from .cam import FourArcCam
from .flexcell import FlexCellSpec
from .tooth_forms.flanks import flank
from .tooth_forms.registry import ring_form
from .wave_generators.registry import support


#: How far the assembled flex spline's long-axis radius may stray from R + delta/2, mm.
ASSEMBLED_TOLERANCE = 0.02


@dataclass(frozen=True)
class Design:
    """Inputs plus derived geometry. Lengths in mm."""

    inputs: Inputs

    @cached_property
    def params(self) -> Params:
        """The inputs as typed fields: what parts, simulation and rating read (``design.params.wall``)."""
        return Params.of(self.inputs)

    # -- cam (eqs 1-11) -------------------------------------------------------
    @cached_property
    def cam(self) -> FourArcCam:
        p = self.params
        return cam_mod.four_arc_cam(p.df, p.zc, p.zf, p.lambda_)

    @cached_property
    def wave_cam(self) -> FourArcCam:
        """The printed wave generator's line: the four-arc cam of delta + 2 preload, mm.

        Preload p keeps the paper's construction: eqs (8), (9) and (5) with delta + 2p,
        so the line is still pi df long (eq 10) and its long-axis radius is
        R + delta/2 + p (eq 6); the printed cam is its offset to the cam surface.
        The circular spline is cut for the design cam (:attr:`cam`); at p = 0 this is it.
        """
        p = self.params
        if p.preload == 0.0:
            return self.cam
        return cam_mod.four_arc_cam_of_delta(p.df, self.delta + 2.0 * p.preload)

    @property
    def delta(self) -> float:
        p = self.params
        return cam_mod.deformation(p.df, p.zc, p.zf, p.lambda_)

    @cached_property
    def Zt_Z1(self) -> tuple[float, float]:
        return cam_mod.equivalent_teeth(self.params.zf, self.cam)

    @property
    def Zt(self) -> float:
        return self.Zt_Z1[0]

    @property
    def mt(self) -> float:
        return cam_mod.equivalent_module(self.cam, self.Zt, self.params.h)

    @property
    def Rc(self) -> float:
        """Circular-spline pitch radius with module mt and Zc teeth (section 3.1, third step)."""
        return 0.5 * self.mt * self.params.zc

    # -- the wave generator as assembled ------------------------------------------
    @cached_property
    def assembled(self) -> fits_mod.AssembledLine:
        """The flex spline's neutral line on its wave generator, from the fits (:mod:`fourarc.geometry.fits`)."""
        p = self.params
        return support(p.bearing).assembled(self.wave_cam, p)

    # -- teeth ----------------------------------------------------------------
    @property
    def flex_form(self) -> FlexTooth:
        """Flex tooth form: ``tooth``, or ``flex_tooth`` when the circular spline is conjugate."""
        p = self.params
        return ring_form(p.tooth).flex_form(p)

    def _spec(self, z: float, pitch_radius: float, addendum: float | None, dedendum: float | None,
              shift: float) -> teeth_mod.SplineTeeth:
        """One spline's teeth; an unset addendum or dedendum is the shared one."""
        p = self.params
        return teeth_mod.SplineTeeth(
            tooth=self.flex_form, z=z, module=self.mt, pitch_radius=pitch_radius,
            addendum=p.addendum if addendum is None else addendum,
            dedendum=p.dedendum if dedendum is None else dedendum,
            shift=shift, pressure_angle_deg=p.pressure_angle,
            rolling_radius=p.rolling_radius, tip_radius=p.tip_radius, root_fillet=p.root_fillet)

    @cached_property
    def flex_spec(self) -> teeth_mod.SplineTeeth:
        """Flex equivalent gear: Zt teeth, module mt, pitch radius R0 + h (eq 19)."""
        p = self.params
        return self._spec(self.Zt, self.cam.R0 + p.h, p.addendum_flex, p.dedendum_flex, p.shift_flex)

    @cached_property
    def circular_spec(self) -> teeth_mod.SplineTeeth:
        p = self.params
        return self._spec(float(p.zc), self.Rc, p.addendum_circular, p.dedendum_circular, p.shift_circular)

    @cached_property
    def flex_cell_spec(self) -> FlexCellSpec:
        """The flex tooth cell's geometry: cam and flex teeth (what the sweep and the simulation move)."""
        return FlexCellSpec(self.cam, self.flex_spec)

    @property
    def sweep_spec(self) -> conjugate.SweepSpec:
        """What the conjugate circular spline depends on (the bore is cached on it)."""
        return conjugate.SweepSpec(self.flex_cell_spec, self.params.zc, self.params.zf)

    @cached_property
    def flex_tooth(self) -> teeth_mod.ToothForm:
        """The flex tooth on its equivalent gear, refused where its root lands close on the printed flex."""
        form = self.flex_cell_spec.form
        teeth_mod.check_printed_root(form, self.cam.R0, self.cam.R, self.params.zf)
        return form

    @cached_property
    def circular_space(self) -> teeth_mod.ToothForm:
        return ring_form(self.params.tooth).circular_space(self)

    @property
    def flex_root_offset(self) -> float:
        """Tooth root above the neutral line: h - (hf - x) mt."""
        return self.flex_tooth.low_radius - self.cam.R0

    @property
    def root_margin(self) -> float:
        """Root above the wall's outer face (root offset - wall/2); negative = root in the wall."""
        return self.flex_root_offset - 0.5 * self.params.wall

    @property
    def rim_thickness(self) -> float:
        """What bends under the teeth: from the wall's inner face to the tooth root, at least the wall."""
        return max(self.params.wall, self.flex_root_offset + 0.5 * self.params.wall)

    def check_buildable(self) -> None:
        """Raise for what a design report only warns about but a part cannot have."""
        check_printable(self.inputs.values)
        if self.root_margin < 0.0:
            raise ParamError("h", self._root_message())
        self.flex_tooth, self.circular_space  # noqa: B018 - raises on impossible teeth

    def _root_message(self) -> str:
        p = self.params
        m = self.mt
        ded = self.flex_spec.dedendum
        x = flank(self.flex_form).shift(self.flex_spec)
        # root = h - (ded - x) mt with mt = 2 (R0 + h) / Zt (eq 19) also growing with h
        k = 2.0 * (ded - x) / self.Zt
        h_min = (0.5 * p.wall + k * self.cam.R0) / (1.0 - k)
        ded_max = (p.h - 0.5 * p.wall) / m + x
        hint = f" or a flex dedendum <= {ded_max:.3f} modules" if ded_max > 0 else ""
        return (f"the flex tooth root lies {-self.root_margin:.3f} mm inside the wall; use "
                f"h >= {h_min:.3f} mm{hint}")

    # -- report ---------------------------------------------------------------
    def results(self) -> dict[str, Any]:
        """Every derived number, keyed as in the README's results table (a fresh copy)."""
        return dict(self._results)

    @cached_property
    def _results(self) -> dict[str, Any]:
        # computed once: the report, its warnings and the file headers all read it
        p = self.params
        cam, zc, zf = self.cam, p.zc, p.zf
        Zt, Z1 = self.Zt_Z1
        kp = kin.kinematic_pitch(cam, zc, Zt)
        sin_len = cam_mod.sinusoid_perimeter(p.df, self.delta)
        radial_diff, radial_at = cam_mod.max_radial_difference(cam, p.df, self.delta)
        strain = kin.bending_strain(self.wave_cam, self.rim_thickness, p.material)  # the printed cam bends it
        eq24 = kin.eq24_eccentricity(self.mt, zc, Zt)
        out: dict[str, Any] = {
            "i": cam_mod.ratio_i(zc, zf),
            "delta": self.delta,
            "E": cam.E,
            "R0": cam.R0,
            "R1": cam.R1,
            "R": cam.R,
            "long_axis_radius": cam.long_radius,
            "short_axis_radius": cam.short_radius,
            "Zt": Zt,
            "Z1": Z1,
            "Zt_eq18_rounded": cam_mod.equivalent_teeth_eq18_rounded(zf, zc, p.lambda_),
            "mt": self.mt,
            "Rc": self.Rc,
            "ratio": kin.reduction_ratio(zc, zf),
            "perimeter": cam.perimeter,
            "sinusoid_perimeter": sin_len,
            "sinusoid_equivalent_diameter": sin_len / math.pi,
            "cam_max_radial_difference": radial_diff,
            "cam_max_radial_difference_at_deg": math.degrees(radial_at),
            "pitch_radius_flex_kinematic": kp.r_t,
            "pitch_radius_circular_kinematic": kp.r_c,
            "module_kinematic": kp.module,
            "eq24_E": eq24,
            "eq24_mismatch": eq24 - cam.E,
            "lambda_consistent": kin.lambda_consistent(p.df, zc, zf, p.h),
            "h_consistent": kin.h_consistent(cam, zc, Zt),
            "strain_arc_AB": strain.arc_AB,
            "strain_arc_BC": strain.arc_BC,
            "strain_max": strain.max,
            "strain_limit": strain.limit,
        }
        line = self.assembled
        out.update({
            "assembled_long_axis_radius": line.long_axis_radius,
            "assembled_long_axis_error": line.long_axis_error,
            "assembled_delta": line.delta,
            "assembled_max_deviation_AB": line.max_deviation_AB,
            "assembled_hoop_strain": line.ring.hoop_strain,
        })
        out.update(self._tooth_results())
        return out

    def _tooth_results(self) -> dict[str, Any]:
        p = self.params
        out: dict[str, Any] = {
            "flex_pitch_radius": self.flex_spec.pitch_radius,
            "flex_root_offset": self.flex_root_offset,
            "flex_tip_offset": self.flex_spec.pitch_radius
            + (self.flex_spec.addendum + flank(self.flex_form).shift(self.flex_spec))
            * self.mt - self.cam.R0,
            "root_margin": self.root_margin,
        }
        out.update(flank(self.flex_form).results(self))  # the form's own numbers (involute: eqs 21-22)
        return out

    def warnings(self) -> list[str]:
        """Design concerns that do not stop a report."""
        p = self.params
        r = self.results()
        out: list[str] = []
        if not 0.98 <= p.lambda_ <= 1.02:
            out.append(f"lambda: {p.lambda_:g} is outside the paper's range 0.98-1.02")
        if r["h_consistent"] < -1e-9:
            out.append(f"h: the kinematically consistent offset h_consistent = {r['h_consistent']:.4f} mm "
                       "is negative (impossible) for this lambda; eq (24) cannot hold")
        if self.root_margin < 0.0:
            out.append(f"h: {self._root_message()} (an error when building parts)")
        if r["strain_max"] > r["strain_limit"]:
            out.append(f"wall: bending strain {100 * r['strain_max']:.2f} % of the {self.rim_thickness:.2f} mm rim "
                       "under the teeth exceeds the "
                       f"{p.material} limit {100 * r['strain_limit']:.2f} %")
        if p.preload > 0.0 and p.preload >= p.tip_clearance:  # the root gap at the long axis is tip_clearance
            out.append(f"preload: {p.preload:g} mm pushes the flex tips to the circular spline's roots at the long "
                       f"axis (tip_clearance {p.tip_clearance:g} mm): raise tip_clearance or lower the preload")
        line = self.assembled
        if abs(line.long_axis_error) > ASSEMBLED_TOLERANCE:
            fit = support(p.bearing).fit_param
            out.append(f"{fit}: the assembled flex spline reaches {line.long_axis_error:+.3f} mm from the design "
                       f"long-axis radius (delta {line.delta:.3f} instead of {self.delta:.3f} mm)")
        if line.ring.hoop_strain > 0.25 * r["strain_limit"]:
            out.append(f"cam_fit: the cam stretches the flex bore by {100 * line.ring.hoop_strain:.2f} % "
                       "(a quarter of the bending-strain limit or more)")
        if r.get("undercut"):
            out.append(f"addendum: the flex teeth (Zt = {self.Zt:.2f}) are undercut "
                       f"(fewer than {r['undercut_min_teeth']:.1f})")
        return out

