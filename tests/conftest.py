"""Shared test settings: hypothesis runs a fixed, fast profile unless FOURARC_SLOW=1."""

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").glob("*.toml"))
#: The pancake layout's examples: presets of the native library (tests/test_native_pancake.py compares its parts),
#: but kept out of the per-example tests, which check cup parts (test_check_fits' BOM expects an output flange's
#: screws, test_as_printed's tooth corners): PRESET_EXAMPLES is every example, one preset each.
PANCAKE_EXAMPLES = [p for p in EXAMPLES if 'layout = "pancake"' in p.read_text()]
PRESET_EXAMPLES = EXAMPLES
EXAMPLES = [p for p in EXAMPLES if p not in PANCAKE_EXAMPLES]
#: The examples a heavy per-example test runs by default: the default design alone, every example
#: with FOURARC_SLOW=1 (the other examples still run through the lighter per-example tests).
HEAVY_EXAMPLES = EXAMPLES if os.environ.get("FOURARC_SLOW") else [p for p in EXAMPLES if p.stem == "robot_joint_40"]
#: The examples a native-agreement test renders by default: the default design and the paper's
#: Table 1 design (a second size and tooth count); every example with FOURARC_SLOW=1.
NATIVE_EXAMPLES = EXAMPLES if os.environ.get("FOURARC_SLOW") else [
    p for p in EXAMPLES if p.stem in ("robot_joint_40", "paper_table1")]

settings.register_profile("ci", max_examples=200, derandomize=True, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.register_profile("slow", max_examples=3000, deadline=None,
                          suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("slow" if os.environ.get("FOURARC_SLOW") else "ci")


# -- rendered STLs, shared: each example's parts are generated and rendered by OpenSCAD once per session
_RENDERED: dict = {}


def rendered_parts(stem: str, folder: Path) -> dict:
    """``{part name: trimesh}`` of example ``stem``'s parts, rendered (tests/stl.py render_stl) into
    ``folder`` on first use and cached for the session."""
    if stem not in _RENDERED:
        from fourarc.build import generate_files
        from fourarc.geometry.design import Design
        from fourarc.params.config import resolve
        from fourarc.parts import drive
        from stl import render_stl

        design = Design(resolve(ROOT / "examples" / f"{stem}.toml"))
        for fname, text in generate_files(design, stem).items():
            (folder / fname).write_text(text)
        _RENDERED[stem] = {name: render_stl(folder / f"{name}.scad", folder) for name in drive.PART_NAMES}
    return _RENDERED[stem]


@pytest.fixture(scope="session")
def example_stls(tmp_path_factory):
    """``example_stls(stem)``: that example's rendered parts (:func:`rendered_parts`)."""
    return lambda stem: rendered_parts(stem, tmp_path_factory.mktemp(f"stl-{stem}"))
