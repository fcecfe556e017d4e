"""The calibration card of ``fourarc coupons``: every coupon seen from above with its notches, how to
read the labels, and each tooth ring's predicted backlash. Formats only: it draws the rows of
``coupons.json`` and the outlines it is given (Matplotlib, Agg), to PNG bytes.
"""

from __future__ import annotations

import io
import math
from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import PathPatch  # noqa: E402
from matplotlib.path import Path as MplPath  # noqa: E402
import numpy as np  # noqa: E402

COLORS = {"tooth_ring": "steelblue", "flex_band": "darkorange", "cam": "gray", "fit_plate": "dimgray"}


def _patch(rings: Sequence[np.ndarray], color: str) -> PathPatch:
    """One filled region: the outline and its holes (even-odd)."""
    verts, codes = [], []
    for ring in rings:
        ring = np.asarray(ring, float)
        verts += [*ring, ring[0]]
        codes += [MplPath.MOVETO] + [MplPath.LINETO] * (len(ring) - 1) + [MplPath.CLOSEPOLY]
    return PathPatch(MplPath(np.asarray(verts), codes), facecolor=color, edgecolor="black", lw=0.2)


def _value(row: Mapping[str, Any]) -> str:
    v = row["value"]
    values = v if isinstance(v, list) else [v]
    return " / ".join(f"{x:g}" for x in values) + " mm"


def card_png(data: Mapping[str, Any], outlines: Mapping[str, Mapping[str, Any]]) -> bytes:
    """The card as PNG bytes: ``data`` is the ``coupons.json`` object, ``outlines`` per coupon name
    its top-view ``rings`` and its ``notches`` (centres, mm), drawn as red marks (enlarged)."""
    rows = data["coupons"]
    cols = 5
    grid = math.ceil(len(rows) / cols)
    rings = sum(1 for row in rows if "predicted_backlash_arcmin" in row)
    fig = plt.figure(figsize=(11.7, 2.4 + 2.3 * grid + 0.22 * rings), dpi=110)
    top = 1.0 - 0.5 / fig.get_figheight()
    fig.text(0.02, top, f"fourarc calibration coupons: {data['design']}", fontsize=14, weight="bold", va="top")
    fig.text(0.02, top - 0.3 / fig.get_figheight(),
             f"Labels: {data['notch_code']}. Print at {data['print_estimate']['layer_height_mm']:g} mm layers, "
             f"about {data['print_estimate']['minutes']:.0f} min in all.\nRed marks: where the notches are "
             "(0.8 mm wide, 2 mm apart, cut 0.6 mm into the top face).", fontsize=8, va="top")
    cell_h = 2.3 / fig.get_figheight()
    for k, row in enumerate(rows):
        r, c = divmod(k, cols)
        ax = fig.add_axes([0.02 + c * 0.196, top - 0.6 / fig.get_figheight() - (r + 1) * cell_h, 0.18, cell_h * 0.8])
        view = outlines[row["name"]]
        ax.add_patch(_patch(view["rings"], COLORS[row["kind"]]))
        if view["notches"]:
            xy = np.asarray(view["notches"])
            ax.plot(xy[:, 0], xy[:, 1], "v", color="red", ms=2.5)
        ax.autoscale_view()
        ax.set_aspect("equal")
        ax.axis("off")
        notches = row["notches"] if isinstance(row["notches"], list) else [row["notches"]]
        label = f"{row['name']}\n{row['parameter']} = {_value(row)}"
        if any(notches):
            label += f"\nnotches {'/'.join(str(n) for n in notches)}"
        if "predicted_backlash_arcmin" in row:
            label += f"\nbacklash {row['predicted_backlash_arcmin']:.1f}'"
        ax.set_title(label, fontsize=6.5)
    y = top - 0.6 / fig.get_figheight() - grid * cell_h - 0.35 / fig.get_figheight()
    fig.text(0.02, y, "Tooth rings: turn the cam inside the band inside each ring by hand; the tightest ring "
             "that turns a full turn without skipping gives flank_clearance and tip_clearance for the printer "
             "profile.", fontsize=8, va="top")
    y -= 0.3 / fig.get_figheight()
    fig.text(0.02, y, f"{'ring':<14}{'notches':>8}{'clearance mm':>14}{'backlash arcmin':>17}{'rigid interf. um':>18}",
             family="monospace", fontsize=8, va="top")
    for row in rows:
        if "predicted_backlash_arcmin" not in row:
            continue
        y -= 0.22 / fig.get_figheight()
        fig.text(0.02, y, f"{row['name']:<14}{row['notches']:>8}{row['value']:>14.2f}"
                 f"{row['predicted_backlash_arcmin']:>17.2f}{row['rigid_interference_um']:>18.1f}",
                 family="monospace", fontsize=8, va="top")
    y -= 0.3 / fig.get_figheight()
    fig.text(0.02, y, f"Backlash: {data['backlash_model']}.\nPrint estimate: {data['print_estimate']['flow']}.",
             fontsize=7, va="top")
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    return buf.getvalue()
