"""Every ``// Example:`` block of scad/fourarc.scad runs.

By default all examples run in one OpenSCAD process exported as CSG: every function and
module is evaluated (asserts, echoes, the geometry tree) without CGAL, in seconds. Each
example is wrapped in its own module and echoes a marker when it has run, so a failing
assert names the first example that stopped. In the slow tier each example is also
rendered alone to STL (3-D) or DXF (2-D) by CGAL, as F6 would.
"""

from __future__ import annotations

import re
from concurrent.futures import ThreadPoolExecutor

import pytest
from native_driver import LIBRARY, echo_driver, run


def examples() -> list[tuple[str, str]]:
    """(the documented function, its example code) for every Example block, in file order."""
    out, name, lines = [], "", LIBRARY.read_text(encoding="utf-8").splitlines()
    for i, line in enumerate(lines):
        m = re.match(r"// (?:Function|Module|Function&Module): (\w+)\(\)", line)
        if m:
            name = m.group(1)
        if line.strip() == "// Example:":
            code = []
            for follow in lines[i + 1:]:
                if not follow.startswith("//   "):
                    break
                code.append(follow[len("//   "):])
            out.append((name, "\n".join(code)))
    return out


def test_examples_are_found():
    found = examples()
    assert len(found) >= 70 and all(code.strip() for _, code in found)
    documented = re.findall(r"^// (?:Function|Module|Function&Module): (\w+)\(\)", LIBRARY.read_text(), re.M)
    assert sorted({name for name, _ in found}) == sorted(set(documented)), "a documented function has no example"


def test_every_example_evaluates(tmp_path):
    blocks = [f"module _example{k}() {{\n{code}\necho(str(\"FA|ex{k}|\", \"ran\"));\n}}\n_example{k}();"
              for k, (_, code) in enumerate(examples())]
    found = echo_driver("\n".join(blocks), tmp_path, name="examples")
    missing = [f"{name}: {code!r}" for k, (name, code) in enumerate(examples()) if f"ex{k}" not in found]
    assert not missing, f"examples that did not run: {missing[:5]}"


def _is_2d(code: str) -> bool:
    return bool(re.search(r"\b(polygon|circle|square|fourarc_\w*(outline|tooth|bump|bore|space|teeth_on_cam))\(", code)) \
        and not re.search(r"fourarc_(drive|flex_spline|wave_generator|circular_spline|motor_mount|assembly|"
                          r"housing|output_flange|end_cover)\(", code)


@pytest.mark.slow  # each example rendered by CGAL
def test_every_example_renders_alone(tmp_path):
    def one(k_code):
        k, (name, code) = k_code
        if not re.search(r"^\s*(?!echo|\w+\s*=)\w", code, re.M):
            return None  # echo and assignments only: nothing to render (the batch above ran it)
        if re.search(r"\bfourarc_\w*assembly\(", code):
            return None  # a preview of every part in place (cup or pancake), not for F6 (the batch above evaluated it)
        scad = tmp_path / f"example{k}.scad"
        scad.write_text(f"use <{LIBRARY}>\n{code}\n", encoding="utf-8")
        out = tmp_path / f"example{k}.{'dxf' if _is_2d(code) else 'stl'}"
        proc = run(["-q", "--hardwarnings", "-o", str(out), str(scad)], timeout=900)
        return None if proc.returncode == 0 else f"{name}: {proc.stderr[-300:]}"

    with ThreadPoolExecutor(max_workers=2) as pool:
        bad = [r for r in pool.map(one, enumerate(examples())) if r]
    assert not bad, "\n".join(bad)
