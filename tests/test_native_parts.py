"""Each part rendered natively (scad/harmonic_drive.scad with a preset) and through the
Python-emitted file (fourarc build) has the same volume, within 1 %, for every example
whose tooth form the native library draws (involute, cycloid)."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
import trimesh
from conftest import EXAMPLES
from native_driver import ENTRY, PRESETS, run

from fourarc.build import generate_files
from fourarc.files import write_files
from fourarc.geometry.design import Design
from fourarc.params.config import resolve
from fourarc.render import export

PARTS = ("wave_generator", "flex_spline", "circular_spline", "motor_mount")
NATIVE_FORMS = ("involute", "cycloid")
TOLERANCE = 0.01


def native_stl(preset: str, part: str, out: Path) -> Path:
    proc = run(["--hardwarnings", "-q", "--export-format", "binstl", "-p", str(PRESETS), "-P", preset,
                "-D", f'part="{part}"', "-o", str(out.resolve()), str(ENTRY)], timeout=300)
    assert proc.returncode == 0, f"{preset}/{part}: {proc.stderr[-800:]}"
    return out


def _supported(config: Path) -> bool:
    return resolve(config)["tooth"] in NATIVE_FORMS


@pytest.fixture(scope="module")
def volumes(tmp_path_factory) -> dict[tuple[str, str], tuple[trimesh.Trimesh, trimesh.Trimesh]]:
    tmp = tmp_path_factory.mktemp("parts")
    jobs = []
    for config in EXAMPLES:
        if not _supported(config):
            continue
        name = config.stem
        folder = tmp / name
        files = generate_files(Design(resolve(config)), name)
        write_files(folder, {f"{p}.scad": files[f"{p}.scad"] for p in PARTS})
        for part in PARTS:
            jobs.append((name, part, folder))

    def render(job):
        name, part, folder = job
        python = export(folder / f"{part}.scad", folder / f"{part}.stl").path
        native = native_stl(name, part, folder / f"native_{part}.stl")
        return (name, part), (trimesh.load(python), trimesh.load(native))

    with ThreadPoolExecutor(max_workers=2) as pool:
        return dict(pool.map(render, jobs))


def test_some_examples_are_compared(volumes):
    assert len({name for name, _ in volumes}) >= 2


@pytest.mark.parametrize("part", PARTS)
def test_native_volume_matches_python(volumes, part):
    lines, bad = [], []
    for (name, p), (python, native) in sorted(volumes.items()):
        if p != part:
            continue
        rel = (native.volume - python.volume) / python.volume
        lines.append(f"{name}: python {python.volume:.2f} native {native.volume:.2f} mm3 ({rel:+.2e})")
        assert native.is_watertight, f"{name}/{part}: native mesh is not watertight"
        assert native.body_count == 1, f"{name}/{part}: {native.body_count} bodies"
        if abs(rel) > TOLERANCE:
            bad.append(lines[-1])
        # same place too: the bounding boxes agree to well under a millimetre
        assert abs(native.bounds - python.bounds).max() < 0.05, f"{name}/{part}: bounds differ"
    print(f"\n{part}: " + "; ".join(lines))
    assert not bad, "\n".join(bad)


def test_flex_spline_mesh_is_outward_and_closed(volumes):
    """The keyhole-capped polyhedron: consistent winding (positive volume) and no open edges."""
    for (name, part), (_, native) in volumes.items():
        if part == "flex_spline":
            assert native.is_winding_consistent and native.volume > 0, name
