"""`make wave-generators` (tools/wave_generators.py): the notch label, measured on a plain solid."""

import sys
from pathlib import Path

import pytest
import trimesh

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tools"))
from wave_generators import NOTCH, notched  # noqa: E402


@pytest.mark.parametrize("count", [0, 1, 3])
def test_k_notches_take_k_notch_volumes_from_the_top_face(count):
    disc = trimesh.creation.cylinder(radius=40.0, height=10.0, sections=256)
    disc.apply_translation([0.0, 0.0, 5.0])
    cut = notched(disc, count, 40.0)
    one = NOTCH["width"] * NOTCH["length"] * NOTCH["depth"]
    assert cut.is_watertight
    assert disc.volume - cut.volume == pytest.approx(count * one, rel=1e-3)  # float32 vertices, as in an STL
    assert cut.bounds[1, 2] == pytest.approx(10.0)  # cut into the top, nothing added
