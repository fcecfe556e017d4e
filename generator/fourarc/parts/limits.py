"""How far a part's Customizer values may go before the part breaks: the largest hole that
keeps a web of material to every edge and neighbour. Pure functions; lengths in mm.

The parts turn these into slider ranges and ``assert`` guards (:class:`fourarc.parts.csg.Limit`),
each computed with the part's other values at the design's own.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

#: Material left between a hole and any edge or other hole, mm (a bit over one 0.4 mm line).
WEB_MM = 0.5
#: M3 socket head (ISO 4762): diameter and height, mm.
M3_HEAD = (5.5, 3.0)
#: Least radial face left under a screw head round its hole, mm: about one extrusion line of a
#: 0.4 mm nozzle; a narrower ring is not printed as a face at all, and the head pulls through.
MIN_HEAD_BEARING = 0.45
#: The widest hole an M3 head can sit on, mm.
HEAD_SEAT_MAX_MM = M3_HEAD[0] - 2.0 * MIN_HEAD_BEARING


def ring_centres(count: int, circle_d: float, start_deg: float = 0.0) -> NDArray:
    """Centres (count, 2) of a ring of holes on a circle of diameter ``circle_d``, the first at ``start_deg``."""
    a = np.radians(start_deg + 360.0 * np.arange(count) / max(count, 1))
    return 0.5 * circle_d * np.stack([np.cos(a), np.sin(a)], axis=-1)


def min_gap(a: NDArray, b: NDArray) -> float:
    """Least distance between two sets of hole centres (k, 2) and (m, 2), mm."""
    return float(np.linalg.norm(np.asarray(a)[:, None, :] - np.asarray(b)[None, :, :], axis=-1).min())


def hole_ring_bounds(count: int, circle_d: float, start_deg: float, r_in: float, r_out: float,
                     others: Sequence[tuple[NDArray, float]] = ()) -> dict[str, float]:
    """Each largest diameter a ring of holes between radii ``r_in`` and ``r_out`` may take, by what it
    would reach first: ``rim``, ``bore``, ``neighbours`` (each other) and ``others`` (every other
    hole, centres (k, 2) and diameter), each leaving :data:`WEB_MM`."""
    rc = 0.5 * circle_d
    mine = ring_centres(count, circle_d, start_deg)
    return {"rim": 2.0 * (r_out - rc - WEB_MM), "bore": 2.0 * (rc - r_in - WEB_MM),
            "neighbours": 2.0 * rc * math.sin(math.pi / count) - WEB_MM if count > 1 else math.inf,
            "others": min((2.0 * (min_gap(mine, c) - 0.5 * d - WEB_MM) for c, d in others), default=math.inf)}


def hole_ring_max(count: int, circle_d: float, start_deg: float, r_in: float, r_out: float,
                  others: Sequence[tuple[NDArray, float]] = ()) -> float:
    """Largest diameter of a ring of holes that keeps every web of :func:`hole_ring_bounds`."""
    return float(min(hole_ring_bounds(count, circle_d, start_deg, r_in, r_out, others).values()))


def bore_max(others: Sequence[tuple[NDArray, float]]) -> float:
    """Largest central bore leaving :data:`WEB_MM` to every hole (centres (k, 2), diameter)."""
    return float(min(2.0 * (np.linalg.norm(np.asarray(c), axis=-1).min() - 0.5 * d - WEB_MM) for c, d in others))


#: NEMA 17 motor: the screws' square (mm), and how high their heads stand on the motor plate (mm).
NEMA17_BOLT_SQUARE = 31.0
MOTOR_SCREW_HEAD = M3_HEAD[1]
