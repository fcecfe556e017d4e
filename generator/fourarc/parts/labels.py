"""Font-free labels: a row of notches cut down into a part's top face (count = code).

Debian's OpenSCAD and the web builds may have no fonts, so a value is printed as
k notches, read against a key (the wave generators' preload steps, the coupons'
ladders). One helper for every labelled part.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .mesh import subtract

#: Notch size and spacing, mm: 0.8 wide (two 0.4 mm lines), 0.6 deep (three 0.2 mm layers), 2 apart.
NOTCH_WIDTH = 0.8
NOTCH_DEPTH = 0.6
NOTCH_PITCH = 2.0


def box_mesh(lo: tuple[float, float, float], hi: tuple[float, float, float]) -> tuple[NDArray, NDArray]:
    """An axis-aligned box from corner ``lo`` to ``hi`` (mm), outward-wound triangles."""
    x = np.array([[lo[0], hi[0]][i >> 0 & 1] for i in range(8)])
    y = np.array([[lo[1], hi[1]][i >> 1 & 1] for i in range(8)])
    z = np.array([[lo[2], hi[2]][i >> 2 & 1] for i in range(8)])
    faces = np.array([[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
                      [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]])
    return np.column_stack([x, y, z]), faces


def notch_boxes(count: int, y0: float, y1: float, top: float, x0: float = 0.0) -> list[tuple[NDArray, NDArray]]:
    """``count`` notch boxes in a row centred on x = x0, spanning y0..y1 (mm), from ``top`` down by
    NOTCH_DEPTH (each reaching 1 mm above ``top`` so that the cut leaves no skin)."""
    out = []
    for i in range(count):
        x = x0 + (i - 0.5 * (count - 1)) * NOTCH_PITCH
        out.append(box_mesh((x - 0.5 * NOTCH_WIDTH, y0, top - NOTCH_DEPTH), (x + 0.5 * NOTCH_WIDTH, y1, top + 1.0)))
    return out


def notched(vertices: NDArray, faces: NDArray, count: int, y0: float, y1: float,
            top: float, x0: float = 0.0) -> tuple[NDArray, NDArray]:
    """The closed mesh with ``count`` notches (:func:`notch_boxes`) cut into its face at height ``top``
    (mm), in double precision (manifold3d); unchanged for count 0."""
    mesh = (np.asarray(vertices, float), np.asarray(faces, np.int64))
    boxes = notch_boxes(count, y0, y1, top, x0)
    if not boxes:
        return mesh
    # the boxes are disjoint, so their concatenation is one closed mesh: a single boolean
    v = np.vstack([b[0] for b in boxes])
    f = np.vstack([b[1] + 8 * i for i, b in enumerate(boxes)])
    return subtract(mesh, (v, f))
