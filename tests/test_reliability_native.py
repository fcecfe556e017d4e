"""The random designs of the sweep through the native library: its design numbers, frames and
outlines against Python's to 1e-9 (as tests/test_native_agreement.py does for the examples), and
its parts' volumes against the Python-emitted files' within 1e-4 relative (and a conjugate bore's envelope
tolerance over its face).

FOURARC_SWEEP_NATIVE designs (default 1, fixed seed; 24 in a slow run).
"""

from __future__ import annotations

import os

import conftest
import pytest
import shapely
import trimesh
from hypothesis import HealthCheck, assume, given, settings
from native_driver import echo_driver, native_stl
from test_native_agreement import HELPERS, _cam_block, _derived_block, _design_block, _limit
from test_native_conjugate import HAUSDORFF_MM
from test_reliability_sweep import designs
from vectors import _design_case

from fourarc.build import generate_files
from fourarc.files import write_files
from fourarc.geometry import outlines
from fourarc.geometry.design import Design
from fourarc.geometry.tooth_forms.registry import ring_form
from fourarc.params.schema import ParamError, validate
from fourarc.render import export

COUNT = int(os.environ.get("FOURARC_SWEEP_NATIVE", "24" if conftest.SLOW else "1"))
PARTS = ("wave_generator", "flex_spline", "circular_spline", "motor_mount")


def _envelope_allowance(design: Design, part: str) -> float:
    """What a conjugate bore may add to the circular spline's volume difference, mm3: the native envelope stands
    within test_native_conjugate's HAUSDORFF_MM of Python's, over the bore's face (its length times the band).
    On a large thin ring that outweighs 1e-4 of the volume: zc 141 on df 160 put 0.68 mm2 (a mean 1.0 um over
    687 mm of bore) and 15.7 mm3, 1.5e-4, between the two."""
    if part != "circular_spline" or not ring_form(design.params.tooth).cut_from_flex:
        return 0.0
    length = shapely.Polygon(outlines.printed_circular_outline(design)).exterior.length
    return HAUSDORFF_MM * length * design.params.band_width


@settings(max_examples=COUNT, derandomize=True, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(values=designs())
def test_random_designs_agree_natively(values, tmp_path_factory):
    try:
        design = Design(validate(values))
        design.flex_tooth, design.circular_space  # noqa: B018
        generate_files(design, "x")
    except ParamError as err:  # tooth forms that cannot exist are the sweep's rejects too
        assume(not err.param.startswith(("addendum", "dedendum", "rolling", "tip_radius", "root_fillet")))
        raise
    tmp = tmp_path_factory.mktemp("native-sweep")
    # numbers and point lists: the closed-form tooth pair (a conjugate ring has no point-list twin)
    closed = values if values["tooth"] != "conjugate" else dict(values, tooth=values["flex_tooth"])
    case = _design_case("sweep", Design(validate(closed)))
    echoed = echo_driver("\n".join([HELPERS, *_cam_block("sweep", case), *_design_block("sweep", case),
                                    *_derived_block("sweep", case)]), tmp)
    assert echoed, "the driver echoed nothing"
    for key, text in echoed.items():
        assert abs(float(text)) <= _limit(key), (key, text, values)
    # parts: native entry file with the design's values against the Python-emitted files
    files = generate_files(design, "x")
    write_files(tmp, {f"{p}.scad": files[f"{p}.scad"] for p in PARTS})
    inputs = {k: v for k, v in design.inputs.as_dict().items() if v is not None}
    for part in PARTS:
        python = trimesh.load(export(tmp / f"{part}.scad", tmp / f"{part}.stl").path)
        native = trimesh.load(native_stl(tmp / f"native_{part}.stl", part, values=inputs))
        assert native.is_watertight, (part, values)
        assert abs(native.volume - python.volume) <= 1e-4 * python.volume + _envelope_allowance(design, part), (part, values)
