"""Pictures of a rating: the torque-twist curve, the load on each tooth, the stress field at rated torque.

A writer only: every number comes from :mod:`fourarc.rating.model`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.tri import Triangulation  # noqa: E402

from ..rating.model import Rating, stress_field  # noqa: E402


def rating_plot(obj: dict[str, Any], rating: Rating, path: str | Path) -> Path:
    """Three panels: torque against twist, force per flex tooth at rated torque, von Mises field."""
    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(16, 5))
    curve = np.array(obj["torque_twist"])
    ax1.plot(curve[:, 1], curve[:, 0], "o-", ms=3)
    for key, style in (("rated_torque_Nm", "g--"), ("peak_torque_Nm", "r--")):
        if obj[key] is not None:
            ax1.axhline(obj[key], color=style[0], ls="--", lw=1, label=f"{key[:-3].replace('_', ' ')} {obj[key]:.2f} N m")
    ax1.set_xlabel("output twist from first contact [arcmin]")
    ax1.set_ylabel("torque [N m]")
    ax1.set_title(f"K1/K2/K3 = {obj['stiffness_Nm_per_rad']['K1']:.0f}/{obj['stiffness_Nm_per_rad']['K2']:.0f}/"
                  f"{obj['stiffness_Nm_per_rad']['K3']:.0f} N m/rad")
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    chain, s = rating.chain, rating.values["state"]
    ax2.bar(chain.contacts.tooth, s.forces, width=0.8)
    ax2.set_xlabel("flex tooth (0 on the long axis)")
    ax2.set_ylabel("contact force at rated torque [N]")
    ax2.set_title(f"{obj['teeth_loaded']} teeth loaded, max {obj['max_tooth_force_N']:.1f} N")
    ax2.grid(alpha=0.3)
    field = stress_field(rating)
    tri = Triangulation(field.nodes[:, 0], field.nodes[:, 1], field.triangles)
    pc = ax3.tripcolor(tri, facecolors=field.von_mises, cmap="inferno", shading="flat")
    fig.colorbar(pc, ax=ax3, label="von Mises [MPa]")
    centre = chain.contacts.point[int(np.argmax(s.forces))] if s.forces.size else field.nodes.mean(axis=0)
    ax3.set_xlim(centre[0] - 4.0, centre[0] + 3.0)
    ax3.set_ylim(centre[1] - 3.5, centre[1] + 3.5)
    ax3.set_aspect("equal")
    ax3.set_title(field.what, fontsize=9)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
