"""Every part of every example, rendered by headless OpenSCAD 2021.01 with --hardwarnings:
closed, consistently wound, one body, volume as the design predicts (1e-4) and bounding box (1 %)."""

import numpy as np
import pytest

from conftest import EXAMPLES
from fourarc.build import generate_files
from fourarc.geometry.design import Design
from fourarc.params.config import resolve
from fourarc.params.schema import validate
from fourarc.parts import drive, measure
from stl import render_stl

VARIANTS = {
    "bearing_61814": dict(bearing="61814", df=91.0),
    "round_shaft": dict(shaft="round", set_screw=0.0),
    "keyed_shaft": dict(shaft="keyed", shaft_diameter=8.0),
    "bb6_race": dict(output_bearing="bb6"),
}


def _cases():
    for path in EXAMPLES:
        yield path.stem, lambda p=path: resolve(p)
    for name, kw in VARIANTS.items():
        yield name, lambda kw=kw: validate(kw)


@pytest.mark.parametrize("name,inputs", list(_cases()), ids=[n for n, _ in _cases()])
def test_parts_render_watertight_and_as_predicted(name, inputs, tmp_path, example_stls):
    design = Design(inputs())
    files = generate_files(design, name)
    for fname, text in files.items():
        (tmp_path / fname).write_text(text)
        assert "include <" not in text and "use <" not in text
    _, parts = drive.build_parts(design)
    fn = design.inputs["fn"]
    # an example's STLs are rendered once per session (conftest.rendered_parts, shared with test_overhangs)
    shared = example_stls(name) if name in {p.stem for p in EXAMPLES} else None
    for part in parts:
        mesh = shared[part.name] if shared else render_stl(tmp_path / f"{part.name}.scad", tmp_path)
        assert mesh.is_watertight, part.name
        assert mesh.is_winding_consistent, part.name
        assert mesh.body_count == 1, part.name
        pred = measure.predict(part, fn)
        assert mesh.volume == pytest.approx(pred.volume, rel=1e-4), part.name
        assert np.allclose(mesh.bounds[0], pred.bbox_min, atol=0.01 * np.ptp(mesh.bounds, axis=0).max())
        assert np.allclose(mesh.bounds[1], pred.bbox_max, atol=0.01 * np.ptp(mesh.bounds, axis=0).max())
        assert mesh.bounds[0][2] == pytest.approx(0.0, abs=1e-6), f"{part.name} is not on the bed"
