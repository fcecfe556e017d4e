"""A design's output files as text, by name: the parts' .scad files, the assembly and design.json.

Pure: the CLI writes what this returns (see :mod:`fourarc.files`).
"""

from __future__ import annotations

from .emit import openscad
from .emit.report import design_object, to_json
from .geometry.design import Design
from .parts import drive


def summary_lines(design: Design) -> list[str]:
    """Key inputs and results for file headers."""
    p, r = design.inputs, design.results()
    return [
        f"inputs: zc={p['zc']} zf={p['zf']} lambda={p['lambda']:g} df={p['df']:g} mm h={p['h']:g} mm "
        f"tooth={p['tooth']} wall={p['wall']:g} mm clearance={p['clearance']:g} mm bearing={p['bearing']}",
        f"results: ratio {r['ratio']:g}:1, R0={r['R0']:.4f} R1={r['R1']:.4f} E={r['E']:.4f} "
        f"Zt={r['Zt']:.4f} mt={r['mt']:.4f} mm (eqs 5, 8, 9, 18, 19)",
    ]


def generate_files(design: Design, name: str) -> dict[str, str]:
    """``{file name: text}`` for a buildable design; ParamError if it cannot be built."""
    lay, parts = drive.build_parts(design)
    title = design.inputs["title"]
    summary = summary_lines(design)
    fn = design.inputs["fn"]
    files = {f"{part.name}.scad": openscad.part_file(part, name, title, summary, fn) for part in parts}
    files["assembly.scad"] = openscad.assembly_file(parts, drive.placements(design, lay), name, title,
                                                    summary, fn)
    files["design.json"] = to_json(design_object(design))
    return files
