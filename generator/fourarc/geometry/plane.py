"""Plane primitives shared by the geometry, the simulation and the parts. Pure, vectorised."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray


def rotate(xy: NDArray, angle: ArrayLike) -> NDArray:
    """Points ``xy`` (..., 2) turned counter-clockwise by ``angle`` (rad) about the origin.

    ``angle`` broadcasts against ``xy[..., 0]``: a scalar turns every point, an array of
    shape (k, 1) turns a (k, n, 2) stack pose by pose.
    """
    a = np.asarray(angle, dtype=float)
    c, s = np.cos(a), np.sin(a)
    x, y = xy[..., 0], xy[..., 1]
    return np.stack([c * x - s * y, s * x + c * y], axis=-1)


def sorted_union(a: ArrayLike, b: ArrayLike) -> NDArray:
    """``np.union1d(a, b)`` (the sorted distinct values of both) for values without NaN, by numpy's own
    sort and compare: ``np.unique`` imports ``numpy.ma`` on first use (10 ms of `fourarc design`)."""
    aux = np.concatenate((np.asarray(a), np.asarray(b)), axis=None)
    aux.sort()
    keep = np.empty(aux.shape, dtype=bool)
    keep[:1] = True
    np.not_equal(aux[1:], aux[:-1], out=keep[1:])
    return aux[keep]
