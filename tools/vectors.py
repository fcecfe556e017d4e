"""The shared test vectors ``tests/vectors/native.json``: inputs -> design numbers, frames,
tooth layouts, outlines, part layout, bending strain and root hints from the Python generator,
which ``tests/test_native_agreement.py`` compares ``scad/fourarc.scad`` against; and the
refusals (inputs -> the parameter the Python side names, and where it raises), which
``tests/test_native_refusals.py`` checks the native library refuses too. Written by
``tools/generate.py``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import traceback
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from fourarc.geometry import cam as cam_mod
from fourarc.geometry import kinematics as kin
from fourarc.geometry import outlines
from fourarc.geometry.design import Design
from fourarc.params.config import resolve
from fourarc.params.schema import ParamError
from fourarc.parts import drive

VECTORS_NAME = "native.json"

#: Whole designs beyond the examples, one per wave generator they lack (over the defaults): each puts the cam's
#: surface and the bearing's width in the layout its own way (the sweep found the balls' apart natively).
EXTRA_DESIGNS: tuple[tuple[str, dict[str, Any]], ...] = (
    ("wave-balls", {"bearing": "balls"}),
    ("wave-rollers", {"bearing": "rollers"}),
    ("wave-61816", {"bearing": "61816", "df": 101.0, "wall": 1.0, "h": 2.0}),
)

#: Cam-only cases beyond the examples: both tooth differences, lambda either side of 1.
EXTRA_CAMS: tuple[tuple[float, int, int, float, float], ...] = (
    (56.0, 102, 100, 1.0, 0.8),
    (30.0, 44, 40, 0.985, 0.5),
    (200.0, 162, 160, 1.02, 2.5),
    (120.0, 124, 120, 0.99, 1.0),
)
ARC_FRACTIONS = (-0.31, 0.0, 0.0625, 0.125, 0.2, 0.37, 0.5, 0.61, 0.74, 0.875, 0.93, 1.4)
OFFSETS = (0.0, 1.5, -2.25)
WG_ANGLES_RAD = (0.0, 0.3, -1.1, 2.9)
OUTLINE_STRIDE = 5

#: Designs whose flex tooth root lies in the wall: the h refusal's hint (the least h, and a flex
#: dedendum only when a positive one would do) on both forms.
ROOT_HINTS: tuple[dict[str, Any], ...] = (
    {"h": 0.6},
    {"h": 0.6, "tooth": "cycloid"},
    {"tooth": "involute", "shift_flex": 0.3, "h": 0.9},
    {"wall": 10.0},
)

#: Designs the report warns about: lambda out of range, negative h_consistent, root in the wall, strain.
WARNINGS: tuple[dict[str, Any], ...] = (
    {},
    {"lambda": 1.03},
    {"lambda": 0.99},
    {"h": 0.6},
    {"wall": 10.0},
    {"df": 30.0, "zc": 44, "zf": 40, "material": "pla", "wall": 2.0, "h": 2.0, "tooth": "involute"},
    {"df": 30.0, "zc": 44, "zf": 40, "material": "pla", "wall": 1.5, "h": 1.5, "tooth": "cycloid", "lambda": 1.02},
    {"preload": 0.2, "tip_clearance": 0.15},
    {"preload": 0.1, "clearance": 0.1},
)
#: Warnings of the Python report that need what the native library does not compute (the assembled line,
#: the cam's hoop strain, undercut): by their first words.
PYTHON_ONLY_WARNINGS = ("cam_fit: ", "df: the assembled", "addendum: the flex teeth")

#: Inputs every part of both sides must refuse (over the defaults), and a word of the native
#: library's message. The parameter each names, and where the Python side raises, are computed.
REFUSALS: tuple[tuple[dict[str, Any], str], ...] = (
    ({"zc": 80}, "must exceed zf"),
    ({"zc": 81}, "multiple of 2"),
    ({"zc": 82.5}, "whole number"),
    ({"zc": 500}, "above the maximum"),
    ({"df": 5.0}, "below the minimum"),
    ({"lambda": 0.97}, "must exceed 1"),
    ({"zc": 86}, "takes 2 or 4"),
    ({"tooth": "helical"}, "not one of"),
    ({"material": "steel"}, "not one of"),
    ({"wall": 0.1}, "below the minimum"),
    ({"h": 0.6}, "inside the wall"),
    ({"tooth": "cycloid", "rolling_radius": 0.1}, "cannot reach"),
    ({"addendum": 1.5, "dedendum": 0.4, "h": 3.0, "pressure_angle": 30.0}, "point"),
    ({"tooth": "involute", "dedendum_circular": 2.0}, "close to a point"),
    # the gear keeps a 0.003 mm root land; on the round print the root sits wider and closes it
    ({"zc": 114, "zf": 110, "df": 101.5, "h": 1.449, "tooth": "cycloid", "addendum": 0.428, "dedendum": 0.647,
      "rolling_radius": 0.343}, "printed (round) flex"),
    ({"centre_hole": 88.0, "output_bolts": 0}, "wider than the flex bore"),
    ({"output_bolt_circle": 14.0}, "reach the centre hole"),
    ({"output_bolt_circle": 86.0}, "reach the wall"),
    ({"output_bolts": 24, "output_bolt_hole": 7.0}, "do not fit"),
    ({"bearing": "61804"}, "needs df"),
    ({"bearing": "61814", "df": 91.0, "band_width": 9.0}, "wider than the band"),
    ({"bearing": "balls", "ball_size": "6mm", "df": 36.0, "shaft_diameter": 16.0}, "put the groove bottom"),
    ({"bearing": "balls", "ball_count": 6}, "fewer than two"),
    ({"bearing": "balls", "ball_size": "6mm"}, "does not hold the"),
    ({"bearing": "rollers", "roller_size": "625", "band_width": 6.0}, "does not hold the"),
    ({"bearing": "rollers", "roller_count": 16, "roller_size": "688"}, "collide"),
    ({"bearing": "rollers", "df": 40.0, "zc": 50, "zf": 48, "h": 1.1, "wall": 0.8, "output_bearing": "bb6",
      "roller_size": "623", "set_screw": 3.4}, "leave the carrier's core"),
    ({"shaft_diameter": 30.0, "df": 36.0}, "leaves under 3 mm"),
    ({"shaft_flat": 2.6}, "deeper than the shaft"),
    ({"shaft": "keyed", "key_width": 5.0}, "wider than the shaft"),
    ({"tooth": "involute", "housing_bolt_hole": 9.0}, "does not fit"),
    ({"cup_length": 12.0}, "no wall"),
    ({"set_screw": 3.5}, "above the maximum"),
    ({"set_screw": 1.5}, "takes an M3 grub screw"),
    ({"cup_length": 18.1, "diaphragm": 4.0, "flange_thickness": 12.0}, "set-screw hub on the cam"),
    ({"df": 30.0, "zc": 44, "zf": 40, "h": 1.1, "wall": 0.8, "output_bearing": "bb6", "centre_hole": 1.8,
      "output_bolt_circle": 17.5, "shaft_diameter": 18.0}, "set-screw hub is wider"),
    ({"head_clearance": 1.0}, "leaves no room under the cam"),
    ({"head_clearance": 3.4}, "leaves no room under the cam"),
    ({"pilot_diameter": 40.0, "nema_hole": 6.0}, "pilot hole reaches"),
    ({"mount_bolt_hole": 7.5, "housing_wall": 8.0}, "does not fit in a"),
    ({"df": 30.0, "zc": 44, "zf": 40, "h": 1.1, "wall": 0.8, "output_bearing": "bb6", "centre_hole": 4.0,
      "housing_wall": 3.0, "housing_bolt_hole": 2.0, "mount_bolt_hole": 2.0}, "too small for a NEMA 17"),
    ({"df": 30.0, "zc": 44, "zf": 40, "h": 1.1, "wall": 0.8, "output_bearing": "bb6", "centre_hole": 4.0,
      "housing_bolts": 24}, "of the NEMA 17 holes"),
    ({"df": 20.0, "zc": 32, "zf": 30, "h": 1.0, "wall": 0.6, "output_bearing": "bb6", "centre_hole": 2.0,
      "housing_bolts": 24, "housing_bolt_hole": 4.0, "mount_bolt_hole": 4.0, "nema_hole": 2.0,
      "output_bolt_hole": 2.0, "output_bolts": 3, "cup_length": 17.0, "set_screw": 0.0}, "do not fit on the"),
    ({"housing_wall": 4.5}, "of the"),
    ({"mount_bolt_hole": 5.0}, "use at most"),
    ({"housing_bolt_hole": 5.0}, "use at most"),
    ({"nema_hole": 5.0}, "use at most"),
    ({"output_bolt_hole": 5.0}, "use at most"),
    ({"tooth": "involute", "output_bolts": 0}, "needs output bolts"),
    ({"tooth": "involute", "output_bearing": "61820"}, "does not fit"),
    ({"tooth": "involute", "output_bolt_circle": 26.0}, "no 618xx bearing fits"),
    ({"tooth": "involute", "lambda": 1.1, "housing_wall": 3.0, "housing_bolt_hole": 2.0, "mount_bolt_hole": 2.0},
     "thinner than 2 mm"),
    ({"tooth": "involute", "output_bearing": "bb6", "centre_hole": 30.0, "output_bolt_circle": 40.0}, "hub groove"),
    ({"df": 30.0, "zc": 44, "zf": 40, "h": 1.1, "wall": 0.8, "output_bearing": "bb6", "centre_hole": 4.0},
     "cut into the"),
    ({"df": 30.0, "zc": 44, "zf": 40, "h": 1.1, "wall": 0.8, "output_bearing": "bb6", "centre_hole": 0.0},
     "cut into each other"),
    ({"tooth": "involute", "band_width": 30.0, "diaphragm": 1.0, "cup_length": 35.5, "flange_thickness": 2.0, "set_screw": 0.0},
     "too short for its tapped holes"),
    ({"tooth": "involute", "band_width": 30.0, "diaphragm": 1.0, "cup_length": 35.5, "flange_thickness": 2.0,
      "output_bearing": "bb6", "set_screw": 0.0}, "too short for its tapped holes"),
)


def _floats(a: np.ndarray) -> list:
    return np.asarray(a, dtype=float).tolist()


def _cam_case(df: float, zc: int, zf: int, lam: float, h: float) -> dict[str, Any]:
    cam = cam_mod.four_arc_cam(df, zc, zf, lam)
    zt, z1 = cam_mod.equivalent_teeth(zf, cam)
    mt = cam_mod.equivalent_module(cam, zt, h)
    lam_c = kin.lambda_consistent(df, zc, zf, h)
    L = cam.perimeter
    frames = []
    for t in OFFSETS:
        s = np.array(ARC_FRACTIONS) * L
        points, normals, seg = cam_mod.neutral_frame(cam, s, t)
        frames.append({"offset": t, "s": _floats(s), "points": _floats(points), "normals": _floats(normals),
                       "segments": [int(k) for k in seg]})
    layouts = []
    for phi in WG_ANGLES_RAD:
        psi = cam_mod.flex_rotation(phi, zc, zf)
        layouts.append({"wg_angle_deg": math.degrees(phi), "s": _floats(cam_mod.tooth_arc_lengths(cam, zf, psi))})
    outline = cam_mod.cam_outline(cam, -1.0, 96)
    delta = cam_mod.deformation(df, zc, zf, lam)
    return {
        "inputs": {"df": df, "zc": zc, "zf": zf, "lambda": lam, "h": h},
        "numbers": {
            "i": cam_mod.ratio_i(zc, zf), "ratio": kin.reduction_ratio(zc, zf), "delta": delta,
            "E": cam.E, "R0": cam.R0, "R1": cam.R1, "Zt": zt, "Z1": z1, "mt": mt, "Rc": 0.5 * mt * zc,
            "perimeter": L, "h_consistent": kin.h_consistent(cam, zc, zt),
            "lambda_consistent": None if math.isnan(lam_c) else lam_c,
            "sinusoid_perimeter": cam_mod.sinusoid_perimeter(df, delta),
        },
        "frames": frames,
        "tooth_layouts": layouts,
        "cam_outline": {"offset": -1.0, "segments": 96, "points": _floats(outline)},
    }


def _outline_sample(points: np.ndarray) -> dict[str, Any]:
    """Point count and every OUTLINE_STRIDE-th point of an outline (keeps the vectors small)."""
    return {"count": int(len(points)), "points": _floats(points[::OUTLINE_STRIDE])}


def _design_case(name: str, design: Design) -> dict[str, Any]:
    """A whole example: its tooth forms and outlines (every point), for the native design functions."""
    p = design.params
    case = _cam_case(p.df, p.zc, p.zf, p.lambda_, p.h)
    flex, space = design.flex_tooth, design.circular_space
    case.update({
        "name": name,
        "values": {k: v for k, v in design.inputs.as_dict().items() if k != "title"},
        "flex_tooth": {"rho": _floats(flex.rho), "ang_deg": _floats(np.degrees(flex.ang)),
                       "low": flex.low_radius, "high": flex.high_radius},
        "circular_space": {"rho": _floats(space.rho), "ang_deg": _floats(np.degrees(space.ang)),
                           "low": space.low_radius, "high": space.high_radius},
        "outline_stride": OUTLINE_STRIDE,
        "flex_outline": _outline_sample(outlines.flex_outline(design)),
        "circular_outline": _outline_sample(outlines.circular_outline(design)),
        "teeth_on_cam": {"wg_angle_deg": math.degrees(0.3),
                         "points": _floats(outlines.flex_teeth_on_cam(design, 0.3)[::7].reshape(-1, 2))},
        "derived": _derived(design),
    })
    return case


def _derived(design: Design) -> dict[str, Any]:
    """What the native side derives beyond the geometry: part layout, output stack, strain, root margin."""
    lay = drive.layout(design)
    out = lay.output
    r = design.results()
    layout = {f.name: getattr(lay, f.name) for f in dataclasses.fields(lay) if f.name not in ("output", "pancake")}
    stack = {f.name: getattr(out, f.name) for f in dataclasses.fields(out) if f.name not in ("bearing", "race")}
    return {
        "layout": layout, "output_stack": stack,
        "output_bearing": None if out.bearing is None else
        [out.bearing.name, out.bearing.bore, out.bearing.od, out.bearing.width],
        "race": None if out.race is None else
        [out.race.ball, out.race.pitch_d, out.race.groove_r, out.race.z_centre, out.race.count],
        "rim_thickness": design.rim_thickness,
        "strain": [r["strain_arc_AB"], r["strain_arc_BC"], r["strain_limit"]],
        "root_margin": design.root_margin,
    }


def _root_hint(overrides: dict[str, Any]) -> dict[str, Any]:
    design = Design(resolve(None, overrides))
    assert design.root_margin < 0, overrides
    with_param = None
    try:
        design.check_buildable()
    except ParamError as err:
        with_param = f"{err.param}: {err.reason}"
    return {"values": overrides, "root_margin": design.root_margin, "message": with_param}


def _warnings(overrides: dict[str, Any]) -> dict[str, Any]:
    found = Design(resolve(None, overrides)).warnings()
    return {"values": overrides, "warnings": [w for w in found if not w.startswith(PYTHON_ONLY_WARNINGS)]}


def _raise_site(err: BaseException) -> str:
    """Where in the package a ParamError was raised: 'parts/drive.py:layout'."""
    frames = [f for f in traceback.extract_tb(err.__traceback__) if "/fourarc/" in f.filename.replace("\\", "/")]
    last = frames[-1]
    return f"{last.filename.replace(chr(92), '/').rsplit('/fourarc/', 1)[1]}:{last.name}"


def _refusal(overrides: dict[str, Any], words: str) -> dict[str, Any]:
    """The parameter the Python side names for these inputs (schema, design or any part: the one
    rule set of :func:`fourarc.build.check_parts`), and where."""
    from fourarc.build import check_parts

    try:
        check_parts(Design(resolve(None, overrides)))
    except ParamError as err:
        return {"values": overrides, "param": err.param, "site": _raise_site(err), "words": words,
                "message": str(err)}
    raise AssertionError(f"the Python side accepts {overrides}")


def _native_inputs(config: Path | None, overrides: dict[str, Any] | None = None):
    """An example (or the defaults) with point-list twins on both sides: a conjugate ring (drawn natively
    as a 2-D union, with no point list to compare) becomes its flex tooth form for the vectors."""
    inputs = resolve(config, overrides or {})
    if inputs["tooth"] not in ("involute", "cycloid"):
        inputs = resolve(config, {**(overrides or {}), "tooth": inputs["flex_tooth"]})
    return inputs


def agreement_vectors(configs: Sequence[Path]) -> dict[str, Any]:
    """Inputs -> design numbers, frames, tooth layouts and outlines, from the Python side.

    One design case per example (conjugate examples with ``tooth = flex_tooth``: the
    native conjugate ring is compared by the parts' tests instead), the :data:`EXTRA_DESIGNS` and the
    :data:`EXTRA_CAMS`.
    """
    designs = [_design_case(Path(c).stem, Design(_native_inputs(Path(c))))
               for c in sorted(configs, key=lambda c: Path(c).stem)]
    designs += [_design_case(name, Design(_native_inputs(None, overrides))) for name, overrides in EXTRA_DESIGNS]
    cams = [_cam_case(*args) for args in EXTRA_CAMS]
    return {"note": "generated by tools/generate.py from the Python generator; angles in degrees where named _deg, "
                    "lengths in mm; tests/test_native_agreement.py and tests/test_native_refusals.py compare "
                    "scad/fourarc.scad against it",
            "designs": designs, "cams": cams,
            "root_hints": [_root_hint(o) for o in ROOT_HINTS],
            "warnings": [_warnings(o) for o in WARNINGS],
            "refusals": [_refusal(o, w) for o, w in REFUSALS]}


def vectors_json(configs: Sequence[Path]) -> str:
    return json.dumps(agreement_vectors(configs), separators=(",", ":"), allow_nan=False) + "\n"
