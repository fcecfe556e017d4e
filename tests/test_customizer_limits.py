"""Every Customizer variable of an emitted part file is safe over its whole slider range: at
both ends the part renders closed and exactly as the Python model predicts for that value,
and a value past a guard stops the render with a message naming the variable. Values shared
by several parts (bolt counts, tip radius) and ``fn`` of baked polyhedra are not variables."""

from __future__ import annotations

import re
import subprocess

import pytest
import trimesh

from fourarc.build import generate_files
from fourarc.geometry.design import Design
from fourarc.params.config import resolve
from fourarc.params.schema import validate
from fourarc.parts import csg, drive, measure
from fourarc.render import openscad_command

#: Values that several parts must share: never a variable of one part's file.
SHARED = {"housing_bolts", "cover_bolts", "tip_radius", "output_bolts"}
CASES = {"default": {}, "bearing_61814": {"bearing": "61814", "df": 91.0}}


def _render(scad, out, defines: dict[str, float]) -> subprocess.CompletedProcess:
    args = [a for name, v in defines.items() for a in ("-D", f"{name}={v!r}")]
    return subprocess.run([openscad_command(), "--hardwarnings", "-q", "--export-format", "binstl", *args,
                           "-o", str(out), str(scad)], capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="module", params=list(CASES), ids=list(CASES))
def built(request, tmp_path_factory):
    design = Design(validate(CASES[request.param]) if CASES[request.param] else resolve(None))
    folder = tmp_path_factory.mktemp(request.param)
    for name, text in generate_files(design, request.param).items():
        (folder / name).write_text(text)
    _, parts = drive.build_parts(design)
    return design, folder, parts


def test_no_shared_value_and_no_idle_fn_is_a_variable(built):
    design, folder, parts = built
    for part in parts:
        names = {v.name for v in part.variables}
        assert not names & SHARED, (part.name, names & SHARED)
        text = (folder / f"{part.name}.scad").read_text()
        assert ("$fn = fn;" in text) == (not isinstance(part.body, csg.Mesh)), part.name


def test_both_ends_of_every_slider_render_as_predicted(built, tmp_path):
    design, folder, parts = built
    checked = 0
    for part in parts:
        for var in part.variables:
            for end in (var.lo, var.hi):
                out = tmp_path / f"{part.name}_{var.name}_{end}.stl"
                proc = _render(folder / f"{part.name}.scad", out, {var.name: end})
                assert proc.returncode == 0, (part.name, var.name, end, proc.stderr[-400:])
                mesh = trimesh.load(out, force="mesh")
                assert mesh.is_watertight and mesh.body_count == 1, (part.name, var.name, end)
                pred = measure.predict(csg.with_values(part, {var.name: end}), design.params.fn)
                assert mesh.volume == pytest.approx(pred.volume, rel=1e-4), (part.name, var.name, end)
                checked += 1
    assert checked >= 10  # circular spline 2, motor mount 3 variables, two ends each (the end cover is baked)


def test_two_sliders_moved_together_stop_at_their_shared_guard(built, tmp_path):
    """Each value inside its own slider, the pair past a two-variable guard: the guard's own message."""
    design, folder, parts = built
    coupled = [(part, g) for part in parts for g in part.limits if len(g.terms) == 2]
    assert len(coupled) >= 4  # circular spline 1, motor mount 3
    exercised = 0
    for part, guard in coupled:
        (c1, v1), (c2, v2) = guard.terms
        if c1 * v1.hi + c2 * v2.hi <= guard.bound + 1e-6:
            continue  # both sliders at their tops still keep the web: nothing to break here
        # v2 at its top, v1 just past what the guard leaves it, both within their sliders
        x1 = min(v1.hi, (guard.bound - c2 * v2.hi) / c1 + v1.step)
        values = {v1.name: round(x1, 4), v2.name: v2.hi}
        if c1 * values[v1.name] + c2 * values[v2.name] <= guard.bound:
            continue
        proc = _render(folder / f"{part.name}.scad", tmp_path / "x.stl", values)
        assert proc.returncode != 0, (part.name, values)
        assert guard.reason in proc.stderr, (part.name, values, proc.stderr[-300:])
        exercised += 1
    assert exercised >= 2  # ring: clearance + bolt hole; mount: pilot + NEMA hole


def test_a_value_past_either_end_of_a_slider_stops_with_its_name(built, tmp_path):
    _, folder, parts = built
    for part in parts:
        for var in part.variables:
            for value in (var.lo - var.step, var.hi + var.step):
                proc = _render(folder / f"{part.name}.scad", tmp_path / "x.stl", {var.name: round(value, 6)})
                assert proc.returncode != 0, (part.name, var.name, value)
                assert f'"{var.name}: outside' in proc.stderr, proc.stderr[-300:]


def test_guards_hold_at_the_designs_own_values_for_every_example():
    from conftest import EXAMPLES

    for path in EXAMPLES:
        _, parts = drive.build_parts(Design(resolve(path)))
        for part in parts:
            assert all(g.holds() for g in part.limits), (path.stem, part.name)
            for var in part.variables:
                assert var.lo <= var.value <= var.hi, (path.stem, part.name, var.name)
