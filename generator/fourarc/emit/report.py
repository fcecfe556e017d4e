"""Text and JSON formatting of a design report."""

from __future__ import annotations

import json
import math
from typing import Any

from ..geometry.design import Design

#: (key, label, unit, paper reference) for the readable report, in order.
REPORT_ROWS: tuple[tuple[str, str, str, str], ...] = (
    ("ratio", "reduction ratio Zf/(Zc-Zf), circular spline fixed", "", ""),
    ("i", "tooth ratio i = Zc/Zf", "", "eq 2"),
    ("delta", "radial deformation delta (diametral)", "mm", "eq 3"),
    ("E", "eccentricity E", "mm", "eq 8"),
    ("R0", "arc AB radius R0", "mm", "eq 9"),
    ("R1", "arc BC radius R1", "mm", "eq 5"),
    ("R", "neutral radius R = df/2", "mm", "eq 11"),
    ("perimeter", "neutral-line length pi (R0 + R1)", "mm", "eq 10"),
    ("Zt", "equivalent teeth on arc AB Zt", "", "eq 18"),
    ("Z1", "equivalent teeth on arc BC Z1", "", "eqs 14, 17"),
    ("mt", "equivalent module mt", "mm", "eq 19"),
    ("Rc", "circular-spline pitch radius mt Zc/2", "mm", "sec 3.1"),
    ("sinusoid_equivalent_diameter", "sinusoid cam L/pi, same delta", "mm", "eq 1"),
    ("cam_max_radial_difference", "largest four-arc vs sinusoid radial gap", "mm", "Fig 5"),
    ("pitch_radius_flex_kinematic", "kinematic pitch radius of arc-AB gear r_t", "mm", ""),
    ("pitch_radius_circular_kinematic", "kinematic pitch radius of circular spline r_c", "mm", ""),
    ("eq24_mismatch", "eq (25) E minus the cam's E", "mm", "eqs 24-25"),
    ("h_consistent", "h that makes eq (24) hold", "mm", "eq 24"),
    ("lambda_consistent", "lambda that makes eq (24) hold for h", "", "eq 24"),
    ("flex_root_offset", "flex tooth root above the neutral line", "mm", ""),
    ("root_margin", "root above the wall's outer face", "mm", ""),
    ("assembled_long_axis_error", "assembled long-axis radius minus R + delta/2", "mm", ""),
    ("assembled_max_deviation_AB", "assembled line's largest offset from the four-arc on AB", "mm", ""),
    ("strain_max", "flex bending strain (max of arcs)", "", ""),
    ("strain_limit", "material strain limit", "", ""),
)


def _clean(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def design_object(design: Design) -> dict[str, Any]:
    """The object ``fourarc design --json`` prints (and builds save as design.json)."""
    return {
        "inputs": design.inputs.as_dict(),
        "results": {k: _clean(v) for k, v in design.results().items()},
        "as_assembled": {k: _clean(v) for k, v in design.assembled.as_dict().items()},
        "warnings": design.warnings(),
    }


def to_json(obj: dict[str, Any]) -> str:
    return json.dumps(obj, indent=2, sort_keys=False, allow_nan=False) + "\n"


def text_report(design: Design, name: str) -> str:
    obj = design_object(design)
    p, r = obj["inputs"], obj["results"]
    lines = [f"fourarc design '{name}': zc={p['zc']} zf={p['zf']} lambda={p['lambda']:g} "
             f"df={p['df']:g} mm h={p['h']:g} mm tooth={p['tooth']}", ""]
    width = max(len(label) for _, label, _, _ in REPORT_ROWS)
    for key, label, unit, ref in REPORT_ROWS:
        value = r.get(key)
        text = "n/a" if value is None else f"{value:.6g}" if abs(value) >= 1e4 else f"{value:.4f}"
        lines.append(f"  {label:<{width}}  {text:>10} {unit:<3} {ref}")
    if obj["warnings"]:
        lines.append("")
        lines.extend(f"warning: {w}" for w in obj["warnings"])
    return "\n".join(lines) + "\n"
