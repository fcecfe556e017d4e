"""`make wave-generators` (tools/wave_generators.py): the notch label, measured on the real cam."""

import pytest
import trimesh

from fourarc.geometry.design import Design
from fourarc.params.schema import validate
from fourarc.parts import drive
from wave_generators import NOTCH, notched


@pytest.mark.parametrize("count", [0, 1, 3])
def test_k_notches_take_k_notch_volumes_from_the_cams_top_face(count):
    design = Design(validate({}))
    part = drive.wave_generator(design, drive.layout(design))
    mesh = trimesh.Trimesh(part.body.vertices, part.body.faces)
    top = design.params.band_width  # the cam's face; the set-screw hub stands above it, near the axis
    cut = notched(mesh, count, design.wave_cam.short_radius - 0.5 * design.params.wall, top)
    one = NOTCH["width"] * NOTCH["length"] * NOTCH["depth"]
    assert cut.is_watertight
    assert mesh.volume - cut.volume == pytest.approx(count * one, rel=2e-3)  # float32 vertices, as in an STL
    assert cut.bounds[1, 2] == pytest.approx(mesh.bounds[1, 2])  # the hub is untouched, nothing added
