"""Pictures of a simulation: the drive at its worst step (the paper's Figure 8), figures against
the wave-generator angle, and an animation of one mesh period. Matplotlib (Agg) and Pillow.

These are writers: geometry comes from :func:`fourarc.sim.engine.snapshot`, numbers from a
:class:`fourarc.sim.Simulation`; nothing here computes geometry.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.patches import PathPatch  # noqa: E402
from matplotlib.path import Path as MplPath  # noqa: E402
from PIL import Image  # noqa: E402

from ..geometry.design import Design  # noqa: E402
from ..sim import Simulation, segment_name  # noqa: E402
from ..sim.bodies import bodies  # noqa: E402
from ..sim.engine import FirstContact, Snapshot, snapshot  # noqa: E402

FLEX = "#9ec5e8"
RING = "#c8c8c8"
OVERLAP = "#e0201b"


def _ring_patch(snap: Snapshot) -> PathPatch:
    """The circular spline as a filled annulus: outer circle minus the bore (even-odd)."""
    a = np.linspace(0.0, 2.0 * math.pi, 361)
    outer = (snap.root_radius + 0.15 * (snap.root_radius - snap.tip_radius) + 1.0) * np.stack([np.cos(a), np.sin(a)], -1)
    verts = np.concatenate([outer, snap.bore[::-1], snap.bore[-1:]])
    codes = np.full(len(verts), MplPath.LINETO)
    codes[0] = codes[len(outer)] = MplPath.MOVETO
    return PathPatch(MplPath(verts, codes), facecolor=RING, edgecolor="k", lw=0.4)


def _draw(ax: plt.Axes, snap: Snapshot, lw: float = 0.4, window: tuple[float, float, float] | None = None) -> None:
    """Ring, flex cells, neutral line and overlaps; ``window`` (x, y, half size) skips cells outside it.

    One collection per kind and no limit updates: a frame draws in tens of milliseconds.
    """
    ax.add_artist(_ring_patch(snap))
    cells = snap.cells
    if window is not None:
        x, y, h = window
        centre = cells.mean(axis=1)
        cells = cells[(np.abs(centre[:, 0] - x) < 1.5 * h) & (np.abs(centre[:, 1] - y) < 1.5 * h)]
    ax.add_collection(PolyCollection(list(cells), facecolors=FLEX, edgecolors="#1f4e79", linewidths=lw),
                      autolim=False)
    ax.plot(*np.vstack([snap.neutral, snap.neutral[:1]]).T, ls="--", lw=0.6, color="#444444")
    if snap.overlaps:
        ax.add_collection(PolyCollection(list(snap.overlaps), facecolors=OVERLAP, edgecolors=OVERLAP,
                                         linewidths=0.8), autolim=False)
    ax.set_aspect("equal")


def figure8(design: Design, sim: Simulation, path: str | Path) -> Path:
    """The whole drive at the simulation's worst step, with a zoomed inset at the worst tooth (PNG)."""
    step, tooth = sim.worst
    snap = snapshot(design, float(sim.wg_angle[step]), sim.cam)
    fig, ax = plt.subplots(figsize=(8, 8), dpi=120)
    _draw(ax, snap, lw=0.25)
    lim = snap.root_radius * 1.12
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_xlabel("x (mm, wave-generator frame)")
    ax.set_ylabel("y (mm)")
    ax.set_title(f"{sim.cam} cam, wave generator at {math.degrees(sim.wg_angle[step]):.3f} deg: "
                 f"max penetration {1000 * sim.max_penetration:.1f} um, "
                 f"{int(sim.teeth_in_contact[step])} teeth in contact", fontsize=9)
    centre = snap.cells[tooth].mean(axis=0)
    half = 2.2 * float(np.ptp(snap.cells[tooth][:, 0]) + np.ptp(snap.cells[tooth][:, 1])) / 2
    inset = ax.inset_axes([0.3, 0.3, 0.4, 0.4])
    _draw(inset, snap, lw=0.8)
    inset.set_xlim(centre[0] - half, centre[0] + half)
    inset.set_ylim(centre[1] - half, centre[1] + half)
    inset.set_xticks([])
    inset.set_yticks([])
    inset.set_title(f"tooth {tooth} (arc {segment_name(sim.segment[step, tooth])}), "
                    f"depth {1000 * sim.depth[step, tooth]:.2f} um", fontsize=8)
    ax.indicate_inset_zoom(inset, edgecolor="k")
    return _save(fig, path)


def angle_plot(sim: Simulation, path: str | Path, contact: FirstContact | None = None) -> Path:
    """Penetration depth, teeth in contact and backlash against the wave-generator angle (PNG).

    With ``contact``, a fourth panel: the printed teeth within 5 and 10 um of
    the ring once the output is turned to first contact (ccw), nominal count beside.
    """
    deg = np.degrees(sim.wg_angle)
    rows = 4 if contact is not None else 3
    fig, axes = plt.subplots(rows, 1, figsize=(8, 2.3 * rows + 0.1), dpi=120, sharex=True)
    axes[0].plot(deg, 1000 * sim.depth.max(axis=1), color=OVERLAP)
    axes[0].axhline(2.0, ls=":", color="k", lw=0.8, label="interference limit 2 um")
    axes[0].set_ylabel("max penetration (um)")
    axes[0].legend(loc="upper right", fontsize=8)
    axes[1].step(deg, sim.teeth_in_contact, where="mid", color="#1f4e79")
    axes[1].set_ylabel("teeth in contact\n(nominal, 5 um)")
    axes[2].plot(deg, sim.backlash_arcmin, color="#2a7f2a", label="total")
    axes[2].plot(deg, sim.backlash_ccw_arcmin, lw=0.8, ls="--", color="#2a7f2a", label="ccw")
    axes[2].set_ylabel("backlash as printed (arcmin)")
    axes[2].legend(loc="upper right", fontsize=8)
    if contact is not None:
        cdeg = np.degrees(contact.wg_angle)
        axes[3].step(cdeg, contact.within("ccw", 0.005), where="mid", color="#7f3f00", label="within 5 um")
        axes[3].step(cdeg, contact.within("ccw", 0.010), where="mid", ls="--", color="#7f3f00",
                     label="within 10 um")
        axes[3].set_ylabel("printed teeth at\nfirst contact (ccw)")
        axes[3].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("wave-generator angle (deg), one mesh period")
    axes[0].set_title(f"{sim.cam} cam, {sim.steps} steps", fontsize=9)
    return _save(fig, path)


def animation(design: Design, sim: Simulation, path: str | Path, frames: int = 24, ms_per_frame: int = 120) -> Path:
    """GIF of one mesh period around the long axis (the +x lobe), overlaps in red."""
    idx = np.unique(np.linspace(0, sim.steps - 1, min(frames, sim.steps)).round().astype(int))
    prepared = bodies(design, sim.cam)
    first = snapshot(design, float(sim.wg_angle[0]), sim.cam, prepared)
    x0 = 0.5 * (first.tip_radius + first.root_radius)
    span = 0.18 * first.root_radius
    fig, ax = plt.subplots(figsize=(6, 6), dpi=80)  # one figure, redrawn: far cheaper than one per frame
    images = []
    for i in idx:
        snap = snapshot(design, float(sim.wg_angle[i]), sim.cam, prepared)
        ax.clear()
        _draw(ax, snap, lw=0.6, window=(x0, 0.0, 0.5 * span))
        ax.set_xlim(x0 - 0.5 * span, x0 + 0.5 * span)
        ax.set_ylim(-0.5 * span, 0.5 * span)
        ax.set_title(f"wave generator {math.degrees(sim.wg_angle[i]):.3f} deg, "
                     f"{int(sim.teeth_in_contact[i])} teeth in contact", fontsize=9)
        fig.canvas.draw()
        rgba = np.asarray(fig.canvas.buffer_rgba())
        images.append(Image.fromarray(rgba[..., :3]).convert("P", palette=Image.Palette.ADAPTIVE))
    plt.close(fig)
    path = Path(path)
    images[0].save(path, save_all=True, append_images=images[1:], duration=ms_per_frame, loop=0)
    return path


def _save(fig: plt.Figure, path: str | Path) -> Path:
    path = Path(path)
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)
    return path
