"""Engagement and interference of a whole drive over the wave generator's motion (the paper's Figure 8).

Rigid-body model in the wave-generator frame, as the paper assumes: Zf rigid
tooth cells at equal arc length L/Zf along an inextensible neutral line of
length L = pi df, each aligned with the local normal, sliding along it as the
wave generator turns (psi = -phi Zc/Zf, eqs 12-20); the circular spline
turned by -phi. Every tooth is re-placed in closed form at every step.

Why one mesh period is enough: at phi + 2 pi/Zc every tooth's arc length has
moved back by exactly L/Zf, so tooth k sits where tooth k-1 was, and the
circular spline has turned by one whole pitch onto itself. The configuration
(all teeth, both splines) at phi + 2 pi/Zc is therefore the one at phi, with
the flex teeth relabelled; one period 2 pi/Zc of the wave generator shows
every configuration a full turn shows (``periods`` > 1 repeats it, which the
tests use to confirm this). Both lobes are in every step.

Per step, every flex cell is checked against the five circular-spline teeth
around it (pruned by bounding circles), with vectorised shapely calls over
all pairs of a chunk of steps at once (no Python loop over pairs):

- nominal geometry (no clearance): penetration depth (the deepest point of
  either body's surface inside the other, measured to that other's surface),
  overlap area, minimum clearance, and contact (clearance within
  :data:`CONTACT_MM`). Exactly touching flanks give um-sized polygon slivers:
  their area is not zero but their depth is, so depth decides interference.
- as-printed geometry (flex cells nominal, the bore opened by the whole clearance and its tips rounded):
  backlash, the output angle the flex spline can turn each way with the wave
  generator and circular spline held (its teeth slide along the neutral line
  by R beta), found per tooth by conservative advancement (steps of gap over
  the fastest point's speed never overshoot) and minimised over teeth.
- ``output_angle``: the flex spline's rotation in the circular spline's
  frame, the mean of its teeth's unwrapped polar angles followed step by
  step. It is prescribed (psi = -phi Zc/Zf), so its ratio to the wave
  generator's angle is Zf/(Zc - Zf) by construction and is not reported as a
  measurement; :func:`first_contact` measures what the motion can show, the
  output's transmission error at contact.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import shapely
from numpy.typing import NDArray

from ..geometry import outlines
from ..geometry import teeth as teeth_mod
from ..geometry.plane import rotate
from ..geometry.design import Design
from .bodies import Bodies, MeshName, bodies, circular_tooth, flex_cell, neutral_line, ring_bore, ring_teeth

#: Two bodies closer than this are in contact, mm (5 um: below a printer's resolution).
CONTACT_MM = 0.005
#: Penetration above this is interference, mm (the acceptance bound for printable designs).
INTERFERENCE_MM = 0.002
#: Circular-spline teeth checked on each side of the space a flex tooth is in.
NEIGHBOURS = 2
#: Backlash search limit per direction, as a fraction of the flex angular pitch.
BACKLASH_LIMIT_PITCH = 0.25
#: Conservative advancement stops when the gap is below this, mm.
_BACKLASH_TOL_MM = 1e-5
_BACKLASH_ITERATIONS = 40
#: Steps processed per vectorised batch.
_CHUNK = 30
#: Threads for the batches (the machine kind has 2 cores).
_WORKERS = min(4, os.cpu_count() or 1)
#: A point this close to a surface lies on it (mm).
_ON_SURFACE = 1e-7
#: Rounding allowance of a bound on a placed cell's radius, mm (its floats against the placed vertices').
_BOUND_SLACK = 1e-9


@dataclass(frozen=True)
class Simulation:
    """Results of :func:`simulate`; per-step arrays have one row per step, per-tooth arrays (steps, Zf).

    Lengths in mm, areas in mm^2, angles in radians unless named ``_arcmin``.
    """

    cam: str
    wg_angle: NDArray            # (steps,) wave-generator angle phi
    tooth_s: NDArray             # (steps, Zf) arc length of each flex tooth from the long axis, in [-L/2, L/2)
    segment: NDArray             # (steps, Zf) segment index of each tooth (cam.neutral_frame)
    depth: NDArray               # (steps, Zf) deepest penetration of the tooth against any neighbour
    overlap: NDArray             # (steps, Zf) largest overlap area with any neighbour
    clearance: NDArray           # (steps, Zf) smallest nominal gap to any neighbour (inf: none in reach)
    backlash_ccw_arcmin: NDArray  # (steps,) output free play counter-clockwise, as printed
    backlash_cw_arcmin: NDArray   # (steps,) output free play clockwise, as printed
    output_angle: NDArray        # (steps + 1,) flex rotation in the circular spline's frame, measured
    end_angle: float             # wave-generator angle of output_angle[-1]
    perimeter: float             # neutral-line length L
    zf: int
    zc: int

    @property
    def steps(self) -> int:
        return int(self.wg_angle.size)

    @property
    def in_contact(self) -> NDArray:
        """(steps, Zf) tooth within CONTACT_MM of a neighbour (overlapping counts)."""
        return self.clearance <= CONTACT_MM

    @property
    def teeth_in_contact(self) -> NDArray:
        return self.in_contact.sum(axis=1)

    @property
    def backlash_arcmin(self) -> NDArray:
        """(steps,) total free play, both ways."""
        return self.backlash_ccw_arcmin + self.backlash_cw_arcmin

    @property
    def max_penetration(self) -> float:
        return float(self.depth.max())

    @property
    def interferes(self) -> bool:
        return self.max_penetration > INTERFERENCE_MM

    @property
    def worst(self) -> tuple[int, int]:
        """(step, tooth) of the deepest penetration; of the smallest clearance when nothing penetrates."""
        if self.max_penetration > 0.0:
            flat = int(np.argmax(self.depth))
        else:
            flat = int(np.argmin(self.clearance))
        return divmod(flat, self.zf)

    def lobe(self) -> NDArray:
        """(steps, Zf) lobe of each tooth: 0 for s in [-L/4, L/4) (about the +x long axis), else 1."""
        quarter = round(0.25 * self.perimeter, 9)
        s = np.round(self.tooth_s, 9)  # a tooth on the short axis belongs to one lobe, not to rounding
        return ((s < -quarter) | (s >= quarter)).astype(int)


def mesh_period(design: Design, mesh: str = MeshName.CIRCULAR) -> float:
    """The wave-generator angle after which a mesh's configuration repeats: 2 pi / Zr (rad), Zr the ring's
    teeth (Zc; Zf for the pancake's dynamic spline, against which the flex has no net rotation)."""
    return 2.0 * math.pi / ring_teeth(design, mesh)


def simulate(design: Design, steps: int = 360, cam: str = "fourarc", start: float = 0.0, periods: int = 1,
             backlash: bool = True, progress: Callable[[int, int], None] | None = None,
             mesh: str = MeshName.CIRCULAR) -> Simulation:
    """Simulate ``periods`` mesh periods from wave-generator angle ``start`` (rad) in ``steps`` steps.

    ``cam`` is ``"fourarc"`` or ``"sinusoid"`` (eq 1, same delta, length pi df)
    on the same teeth. ``progress(done, total)`` is called after each batch. ``mesh``:
    the ring meshed (``"dynamic"``: the pancake's Zf ring, in whose frame psi = -phi).
    """
    if steps < 1:
        raise ValueError("steps must be at least 1")
    b = bodies(design, cam, mesh)
    span = periods * mesh_period(design, mesh)
    phi = start + span * np.arange(steps) / steps
    end = start + span
    p = design.params
    psi_all = -np.concatenate([phi, [end]]) * b.zc / p.zf
    s_all = np.arange(b.zf) * (b.line.perimeter / b.zf) + b.line.R * psi_all[:, None]
    limit = BACKLASH_LIMIT_PITCH * 2.0 * math.pi / b.zf

    def run(lo: int) -> dict[str, NDArray]:
        hi = min(steps, lo + _CHUNK)
        chunk = _nominal(b, phi[lo:hi], s_all[lo:hi])
        if backlash:
            chunk["ccw"], chunk["cw"] = _backlash(b, phi[lo:hi], s_all[lo:hi], limit)
        else:
            chunk["ccw"] = chunk["cw"] = np.full(hi - lo, math.nan)
        return chunk

    starts = list(range(0, steps, _CHUNK))
    chunks: dict[int, dict[str, NDArray]] = {}
    from concurrent.futures import ThreadPoolExecutor  # simulate's threads: the design check has none

    # shapely's vectorised calls release the GIL: chunks run side by side on the cores
    with ThreadPoolExecutor(max_workers=max(1, min(_WORKERS, len(starts)))) as pool:
        for lo, chunk in zip(starts, pool.map(run, starts)):
            chunks[lo] = chunk
            if progress is not None:
                progress(min(steps, lo + _CHUNK), steps)
    out = {k: [chunks[lo][k] for lo in starts] for k in ("depth", "overlap", "clearance", "ccw", "cw", "segment")}
    L = b.line.perimeter
    return Simulation(
        cam=cam, wg_angle=phi, tooth_s=np.mod(s_all[:-1] + 0.5 * L, L) - 0.5 * L,
        segment=np.concatenate(out["segment"]), depth=np.concatenate(out["depth"]),
        overlap=np.concatenate(out["overlap"]), clearance=np.concatenate(out["clearance"]),
        backlash_ccw_arcmin=np.degrees(np.concatenate(out["ccw"])) * 60.0,
        backlash_cw_arcmin=np.degrees(np.concatenate(out["cw"])) * 60.0,
        output_angle=_output_angle(b, np.concatenate([phi, [end]]), s_all), end_angle=end, perimeter=L, zf=b.zf, zc=b.zc)


@dataclass(frozen=True)
class NominalCheck:
    """What the design check reads of a nominal (no clearance, no backlash) run, per mesh: the
    deepest penetration and where, and whether any tooth comes within :data:`CONTACT_MM`
    (with the smallest gap when none does). :meth:`of` reads it off a :class:`Simulation`;
    :func:`nominal_check` finds the same numbers without measuring every pair's distance."""

    max_penetration: float
    worst_step: int
    worst_tooth: int
    worst_segment: int
    worst_wg_angle: float
    touches: bool
    min_clearance: float  # nan when some tooth touches (then not needed)

    @property
    def interferes(self) -> bool:
        return self.max_penetration > INTERFERENCE_MM

    @classmethod
    def of(cls, sim: Simulation) -> "NominalCheck":
        touches = bool(sim.teeth_in_contact.max() > 0)
        return cls.at(sim.depth, sim.segment, sim.wg_angle, touches, math.nan if touches else float(np.min(sim.clearance)))

    @classmethod
    def at(cls, depth: NDArray, segment: NDArray, phi: NDArray, touches: bool, gap: float) -> "NominalCheck":
        """From per (step, tooth) depths and segments; the worst is the deepest (step 0, tooth 0 when
        nothing penetrates)."""
        step, tooth = divmod(int(np.argmax(depth)), depth.shape[1]) if depth.max() > 0.0 else (0, 0)
        return cls(float(depth.max()), step, tooth, int(segment[step, tooth]), float(phi[step]), bool(touches), gap)


def nominal_check(design: Design, steps: int, mesh: str = MeshName.CIRCULAR) -> NominalCheck:
    """:class:`NominalCheck` of ``simulate(design, steps, backlash=False, mesh=mesh)``, cheaply.

    The same placements and candidate pairs as :func:`simulate`; which pairs intersect is found
    in each circular tooth's own frame (the cell turned back by that tooth's angle), where every
    tooth is one prepared polygon and pairs whose bounding boxes stay apart are dropped. The
    overlaps and depths of the intersecting pairs (``simulate``'s distance-zero pairs) are then
    measured as ``simulate`` measures them; a tooth touches as soon as one pair intersects, and
    only a design with no pair intersecting measures every distance (the costly call), for its
    smallest gap.
    """
    tooth = circular_tooth(design, mesh=mesh)  # nominal only: the printed tooth is for backlash, not run here
    b = Bodies(line=neutral_line(design, "fourarc"), cell=flex_cell(design.flex_cell_spec), tooth=tooth,
               tooth_printed=tooth, zf=design.params.zf, zc=ring_teeth(design, mesh))
    span = mesh_period(design, mesh)
    phi = span * np.arange(steps) / steps
    psi = -np.concatenate([phi, [span]]) * b.zc / design.params.zf
    s_all = (np.arange(b.zf) * (b.line.perimeter / b.zf) + b.line.R * psi[:, None])[:-1]
    centre = b.cell.polygon.mean(axis=0)
    cell_radius = float(np.max(np.linalg.norm(b.cell.polygon - centre, axis=1)))
    ring = shapely.polygons(tooth.polygon)
    shapely.prepare(ring)  # one tooth for every pair: GEOS indexes its edges once
    box_lo, box_hi = tooth.polygon.min(axis=0), tooth.polygon.max(axis=0)
    depth = np.zeros(s_all.shape)
    segment = np.zeros(s_all.shape, dtype=int)
    pending = []  # per chunk, every candidate pair, for the distances should nothing intersect
    touches = False
    margin = 2.0 * CONTACT_MM
    local_reach = float(np.hypot(b.cell.polygon[:, 0], b.cell.polygon[:, 1]).max())
    for lo in range(0, steps, _CHUNK):
        ph, sc = phi[lo:lo + _CHUNK], s_all[lo:lo + _CHUNK]
        points, normals, seg = b.line.frame(sc.ravel())
        segment[lo:lo + _CHUNK] = seg.reshape(sc.shape)
        # only the teeth that may reach the ring are placed (|P| + the cell's outermost local point bounds
        # a placed vertex's radius), each a step of its own for _pairs: their pairs, in the same order
        frame = np.flatnonzero(np.hypot(points[:, 0], points[:, 1]) + local_reach
                               >= b.tip_radius - margin - _BOUND_SLACK)
        points, normals, frame_phi = points[frame], normals[frame], ph[frame // b.zf]
        cells = teeth_mod.place(b.cell.polygon, points, normals)
        ref = np.arctan2(points[:, 1], points[:, 0]) + frame_phi
        pick, _, j = _pairs(b, ref[:, None], cells[:, None], frame_phi, cell_radius, margin)
        if not pick.size:
            continue
        step, tooth_k = np.divmod(frame[pick], b.zf)
        back = (ph[step] - 2.0 * math.pi * j / b.zc)[:, None]  # turns tooth j's frame onto tooth 0's
        local = rotate(cells[pick], back)
        pending.append((cells[pick], j, ph[step]))
        x, y = local[..., 0], local[..., 1]  # per coordinate: numpy reduces a strided middle axis slowly
        near = np.flatnonzero((x.min(axis=1) <= box_hi[0]) & (x.max(axis=1) >= box_lo[0])
                              & (y.min(axis=1) <= box_hi[1]) & (y.max(axis=1) >= box_lo[1]))
        hit = near[shapely.intersects(ring, shapely.polygons(local[near]))]
        if not hit.size:
            continue
        touches = True
        # the overlaps and depths of the pairs that meet, as simulate measures them (its frame, its numbers)
        frames = pick[hit]
        inter = shapely.intersection(shapely.polygons(cells[frames]),
                                     shapely.polygons(_tooth_geoms(b, tooth.polygon, j[hit], ph[step[hit]])))
        pen = _depth(inter, teeth_mod.place(b.cell.surface, points[frames], normals[frames]),
                     _tooth_geoms(b, tooth.surface, j[hit], ph[step[hit]]))
        np.maximum.at(depth, (lo + step[hit], tooth_k[hit]), pen)
    gap = math.nan
    if not touches:
        gap = min((float(shapely.distance(shapely.polygons(A), shapely.polygons(_tooth_geoms(b, tooth.polygon, jj, at))).min())
                   for A, jj, at in pending), default=math.inf)
        touches = gap <= CONTACT_MM
        gap = math.nan if touches else gap
    return NominalCheck.at(depth, segment, phi, touches, gap)


# -- placement -------------------------------------------------------------------

def _place(b: Bodies, local: NDArray, s: NDArray, phi: NDArray, *more: NDArray
           ) -> tuple[NDArray, NDArray, NDArray, list[NDArray]]:
    """Cells at arc lengths s (steps, Zf) in the wave-generator frame: coords, reference angle, segment.

    The reference angle is the polar angle of the tooth's neutral-line point in
    the circular spline's frame (wave-generator frame angle + phi). ``more``
    local outlines are placed on the same frames (returned as a list).
    """
    points, normals, seg = b.line.frame(s.ravel())

    def put(uv: NDArray) -> NDArray:
        return teeth_mod.place(uv, points, normals).reshape(s.shape + uv.shape)

    ref = np.arctan2(points[:, 1], points[:, 0]).reshape(s.shape) + phi[:, None]
    return put(local), ref, seg.reshape(s.shape), [put(uv) for uv in more]


def _pairs(b: Bodies, ref: NDArray, cells: NDArray, phi: NDArray, cell_radius: float, margin: float,
           neighbours: int = NEIGHBOURS) -> tuple[NDArray, NDArray, NDArray]:
    """Candidate pairs (step, tooth, circular tooth j) whose bounding circles come within ``margin``.

    Circular tooth j spans the sector from space j's centre to space j+1's;
    the one whose sector holds the flex tooth and ``neighbours`` each side.
    """
    pitch = 2.0 * math.pi / b.zc
    if neighbours == 0:  # just the two teeth flanking the space the flex tooth is in
        nearest = np.rint(ref / pitch).astype(int)
        offsets = np.array([-1, 0])
    else:
        nearest = np.floor(ref / pitch).astype(int)
        offsets = np.arange(-neighbours, neighbours + 1)
    j = np.mod(nearest[..., None] + offsets, b.zc)  # (steps, Zf, 2N+1)
    centre_t = b.tooth.polygon.mean(axis=0)
    radius_t = float(np.max(np.linalg.norm(b.tooth.polygon - centre_t, axis=1)))
    ang_t = math.atan2(centre_t[1], centre_t[0])
    r_t = math.hypot(*centre_t)
    a = ang_t + j * pitch - phi[:, None, None]  # circular tooth centres in the wave-generator frame
    ct = np.stack([r_t * np.cos(a), r_t * np.sin(a)], axis=-1)
    cf = cells.mean(axis=-2)  # (steps, Zf, 2); the cell's vertex mean, radius bound below
    gap = np.linalg.norm(ct - cf[:, :, None, :], axis=-1) - radius_t - cell_radius
    # a cell whose outermost point stays inside the circular spline's tip circle reaches no tooth
    reach = np.hypot(cells[..., 0], cells[..., 1]).max(axis=-1) >= b.tip_radius - margin
    step, tooth, which = np.nonzero((gap <= margin) & reach[..., None])
    return step, tooth, j[step, tooth, which]


def _tooth_geoms(b: Bodies, body: NDArray, j: NDArray, phi: NDArray) -> NDArray:
    """Circular tooth j at wave-generator angle phi, coordinates (M, n, 2)."""
    return rotate(np.broadcast_to(body, (j.size,) + body.shape), (2.0 * math.pi * j / b.zc - phi)[..., None])


# -- nominal geometry ------------------------------------------------------------

def _nominal(b: Bodies, phi: NDArray, s: NDArray) -> dict[str, NDArray]:
    """Depth, overlap, clearance per (step, tooth) and segments, for one chunk of steps."""
    cells, ref, seg, (surf,) = _place(b, b.cell.polygon, s, phi, b.cell.surface)
    centre = b.cell.polygon.mean(axis=0)
    cell_radius = float(np.max(np.linalg.norm(b.cell.polygon - centre, axis=1)))
    step, tooth, j = _pairs(b, ref, cells, phi, cell_radius, 2.0 * CONTACT_MM)
    shape = s.shape
    depth = np.zeros(shape)
    overlap = np.zeros(shape)
    clearance = np.full(shape, math.inf)
    if step.size:
        pen, area, dist = measure_pairs(cells[step, tooth], surf[step, tooth],
                                        _tooth_geoms(b, b.tooth.polygon, j, phi[step]),
                                        _tooth_geoms(b, b.tooth.surface, j, phi[step]))
        np.minimum.at(clearance, (step, tooth), dist)
        np.maximum.at(overlap, (step, tooth), area)
        np.maximum.at(depth, (step, tooth), pen)
    return {"depth": depth, "overlap": overlap, "clearance": clearance, "segment": seg}


def measure_pairs(a_polygons: NDArray, a_surfaces: NDArray, b_polygons: NDArray, b_surfaces: NDArray
                  ) -> tuple[NDArray, NDArray, NDArray]:
    """Penetration depth, overlap area and clearance of body pairs (coordinates (M, n, 2) each), mm / mm^2.

    Three vectorised calls for all pairs: distance, then intersection and the
    depth of the overlapping ones (:func:`_depth`).
    """
    A, B = shapely.polygons(a_polygons), shapely.polygons(b_polygons)
    dist = shapely.distance(A, B)
    depth = np.zeros(dist.size)
    area = np.zeros(dist.size)
    hit = np.flatnonzero(dist <= 0.0)
    if hit.size:
        inter = shapely.intersection(A[hit], B[hit])
        area[hit] = shapely.area(inter)
        depth[hit] = _depth(inter, a_surfaces[hit], b_surfaces[hit])
    return depth, area, dist


def _depth(inter: NDArray, surf_a: NDArray, surf_b: NDArray) -> NDArray:
    """Per pair, the deepest vertex of the overlap: a point on one surface, measured to the other surface.

    The overlap's vertices are each body's surface points inside the other,
    crossings (depth 0) and points on cuts; a point on A's surface counts by
    its distance to B's surface and vice versa. Exactly touching flanks leave
    slivers whose vertices all lie on both surfaces to within the sampling's
    sagitta: area, but no depth. ``surf_a``, ``surf_b``: the pairs' surface polylines, (M, m, 2).
    """
    coords, index = shapely.get_coordinates(inter, return_index=True)
    out = np.zeros(inter.size)
    if index.size:
        pts = shapely.points(coords)
        lo = np.full((inter.size, 2), np.inf)
        hi = np.full((inter.size, 2), -np.inf)
        np.minimum.at(lo, index, coords)
        np.maximum.at(hi, index, coords)
        da = _surface_distance(pts, index, lo, hi, surf_a)
        db = _surface_distance(pts, index, lo, hi, surf_b)
        value = np.maximum(np.where(da < _ON_SURFACE, db, 0.0), np.where(db < _ON_SURFACE, da, 0.0))
        np.maximum.at(out, index, value)
    return out


#: An overlap vertex is first measured against the run of its surface's segments that come within
#: this of its pair's overlap box, mm (the whole surface only when that run is farther).
_NEAR_MM = 0.05


def _surface_distance(pts: NDArray, index: NDArray, lo: NDArray, hi: NDArray, surf: NDArray) -> NDArray:
    """``shapely.distance(pts, linestrings(surf)[index])``, the same floats, mostly on short runs.

    Pair i's run is its surface's vertices from the first to the last segment whose box comes within
    :data:`_NEAR_MM` of the box [lo_i, hi_i] of its points. A point within _NEAR_MM of the surface has
    its nearest segment in that run, so GEOS's minimum over the run's segments is its minimum over
    the surface; a point farther than that from the run is farther from the surface too, and is
    measured again against the whole of it.
    """
    grow = _NEAR_MM * (1.0 + 1e-9) + 1e-12  # rounding: the run holds every segment within _NEAR_MM
    a, b = surf[:, :-1], surf[:, 1:]
    near = ((np.minimum(a[..., 0], b[..., 0]) <= hi[:, None, 0] + grow)
            & (np.maximum(a[..., 0], b[..., 0]) >= lo[:, None, 0] - grow)
            & (np.minimum(a[..., 1], b[..., 1]) <= hi[:, None, 1] + grow)
            & (np.maximum(a[..., 1], b[..., 1]) >= lo[:, None, 1] - grow))
    segments = near.shape[1]
    some = near.any(axis=1)  # a pair without points has no near segment: its whole (unused) surface
    first = np.where(some, np.argmax(near, axis=1), 0)
    last = np.where(some, segments - 1 - np.argmax(near[:, ::-1], axis=1), segments - 1)
    count = last - first + 2
    owner = np.repeat(np.arange(len(surf)), count)
    start = np.cumsum(count) - count
    vertex = first[owner] + np.arange(owner.size) - start[owner]
    run = shapely.linestrings(surf[owner, vertex], indices=owner)
    d = shapely.distance(pts, run[index])
    far = np.flatnonzero(d > _NEAR_MM)
    if far.size:
        d[far] = shapely.distance(pts[far], shapely.linestrings(surf[index[far]]))
    return d


# -- as printed: backlash ----------------------------------------------------------

def _backlash(b: Bodies, phi: NDArray, s: NDArray, limit: float) -> tuple[NDArray, NDArray]:
    """Per step, the output angles (rad) the flex spline turns ccw and cw before a printed tooth touches.

    Per tooth (against the two circular-spline teeth flanking its space), safeguarded
    root finding on the gap g(beta): the conservative step gap / (R v_max)
    never passes the first contact (v_max bounds every point's speed), the
    secant step through the last two gaps lands near it in one or two more
    evaluations, and an overshoot (overlap) only tightens the bracket. The
    few teeth per step with the smallest lower bound go first; a tooth whose
    lower bound passes the step's best is dropped. Capped at ``limit``.
    """
    nsteps, zf = s.shape
    cell = b.cell.polygon
    R = b.line.R
    rate = R * b.speed_bound  # mm of the fastest point per radian of output
    cells, ref, _, _ = _place(b, cell, s, phi)
    centre = cell.mean(axis=0)
    cell_radius = float(np.max(np.linalg.norm(cell - centre, axis=1)))
    step, tooth, j = _pairs(b, ref, cells, phi, cell_radius, limit * rate + 2.0 * CONTACT_MM, neighbours=0)
    if not step.size:
        return np.full(nsteps, limit), np.full(nsteps, limit)
    rows, pair_row = np.unique(step * zf + tooth, return_inverse=True)
    row_step = rows // zf
    B = shapely.polygons(_tooth_geoms(b, b.tooth_printed.polygon, j, phi[step]))
    s_pair = s[step, tooth]
    A0 = shapely.polygons(cells[step, tooth])
    g_pair = shapely.distance(A0, B)
    g0 = np.full(rows.size, math.inf)
    np.minimum.at(g0, pair_row, g_pair)
    # the few rows per step with the smallest gap go first: they set ``best`` for the rest
    order = np.lexsort((g0, row_step))
    rank = np.empty(rows.size, dtype=int)
    rank[order] = np.arange(rows.size) - np.searchsorted(row_step[order], row_step[order], side="left")
    out = []
    for sign in (1.0, -1.0):
        best = np.full(nsteps, limit)
        pair_lower = g_pair / rate  # no contact of this pair before this output angle

        def gaps(beta: NDArray, live_rows: NDArray, sign: float = sign, best: NDArray = best,
                 pair_lower: NDArray = pair_lower) -> NDArray:
            """Smallest printed gap of each live row with its tooth slid by sign R beta.

            Pairs that cannot touch before the step's best so far are skipped.
            """
            live = np.flatnonzero(np.isin(pair_row, live_rows) & (pair_lower < best[step]))
            moved, _, _, _ = _place(b, cell, (s_pair[live] + sign * R * beta[pair_row[live]])[:, None],
                                    phi[step[live]])
            g = shapely.distance(shapely.polygons(moved[:, 0]), B[live])
            pair_lower[live] = beta[pair_row[live]] + g / rate
            gap = np.full(rows.size, math.inf)
            np.minimum.at(gap, pair_row[live], g)
            return gap[live_rows]

        np.minimum.at(best, row_step[g0 <= 0.0], 0.0)  # jammed as printed
        lower = g0 / rate
        todo = (g0 > 0.0) & np.isfinite(g0)
        for phase in (rank < 3, np.ones(rows.size, dtype=bool)):
            live = np.flatnonzero(todo & phase & (lower < best[row_step]))
            todo[live] = False
            _solve(live, g0, lower, rate, row_step, best, gaps)
        out.append(best)
    return out[0], out[1]


def _solve(live: NDArray, g0: NDArray, lower: NDArray, rate: float, row_step: NDArray, best: NDArray,
           gaps: Callable[[NDArray, NDArray], NDArray]) -> None:
    """Safeguarded secant from beta = 0 for rows ``live``; lowers ``best`` per step in place."""
    n = g0.size
    b_lo, g_lo = np.zeros(n), g0.copy()
    b_prev, g_prev = np.full(n, math.nan), np.full(n, math.nan)
    b_hi = np.full(n, math.inf)
    for _ in range(_BACKLASH_ITERATIONS):
        if not live.size:
            return
        safe = b_lo[live] + g_lo[live] / rate
        slope = (g_prev[live] - g_lo[live]) / (b_lo[live] - b_prev[live])
        secant = np.where(np.isfinite(slope) & (slope > 0.0), b_lo[live] + 0.995 * g_lo[live] / slope, safe)
        trial = np.maximum(safe, secant)
        trial = np.where(trial >= b_hi[live], 0.5 * (safe + b_hi[live]), trial)
        g = gaps(_scatter(n, live, trial), live)
        over = g <= 0.0
        b_hi[live[over]] = trial[over]
        ok = live[~over]
        b_prev[ok], g_prev[ok] = b_lo[ok], g_lo[ok]
        b_lo[ok], g_lo[ok] = trial[~over], g[~over]
        lower[live] = b_lo[live] + g_lo[live] / rate
        done = (g_lo[live] <= _BACKLASH_TOL_MM) | (b_hi[live] - b_lo[live] <= _BACKLASH_TOL_MM / rate)
        np.minimum.at(best, row_step[live[done]], b_lo[live[done]])
        keep = ~done & (lower[live] < best[row_step[live]]) & np.isfinite(g_lo[live])
        live = live[keep]


def _scatter(n: int, index: NDArray, values: NDArray) -> NDArray:
    out = np.zeros(n)
    out[index] = values
    return out


@dataclass(frozen=True)
class FirstContact:
    """The printed pair with the output turned each way to first contact, at every step.

    Computed on the as-assembled neutral line with the printed bodies (the
    bore opened by the clearance and its tips rounded, the flex teeth rounded).
    Per direction ``"ccw"``/``"cw"``, arrays (steps, Zf): ``gap`` of each flex
    tooth to the ring at that pose (mm; inf: out of reach), ``overlap_ratio``
    the radial overlap of the flex tooth's and the ring tooth's height ranges
    over the flex tooth's height, ``polar_deg`` the tooth's polar angle from
    the nearest long axis (0-90 deg); ``backlash_arcmin`` (steps,).
    """

    wg_angle: NDArray
    gap: dict[str, NDArray]
    overlap_ratio: dict[str, NDArray]
    polar_deg: dict[str, NDArray]
    backlash_arcmin: dict[str, NDArray]

    def within(self, direction: str, mm: float) -> NDArray:
        """(steps,) teeth within ``mm`` of the ring at first contact."""
        return (self.gap[direction] <= mm).sum(axis=1)


def first_contact(design: Design, steps: int = 360, cam: str = "assembled", start: float = 0.0,
                  loaded_mm: float = 2.0 * CONTACT_MM, backlash: tuple[NDArray, NDArray] | None = None,
                  mesh: str = MeshName.CIRCULAR) -> FirstContact:
    """Turn the printed output each way until a tooth touches, and measure the teeth there, per step.

    The angle is :func:`simulate`'s backlash search (conservative advancement);
    at that pose every flex tooth's gap to its two flanking ring teeth is
    measured. ``loaded_mm`` only sets how far pairs are gathered (teeth further
    than this from the ring get gap inf). ``backlash`` passes (ccw, cw) angles
    (rad) already found on the same line and bodies, e.g. by :func:`simulate`.
    """
    b = bodies(design, cam, mesh)
    p = design.params
    phi = start + mesh_period(design, mesh) * np.arange(steps) / steps
    s = np.arange(b.zf) * (b.line.perimeter / b.zf) + b.line.R * (-phi[:, None] * b.zc / p.zf)
    limit = BACKLASH_LIMIT_PITCH * 2.0 * math.pi / b.zf
    ccw, cw = backlash if backlash is not None else _backlash(b, phi, s, limit)
    tooth_local = outlines.flex_tooth_local(design)
    bore = ring_bore(design, mesh, printed=True)
    r_bore = np.hypot(bore[:, 0], bore[:, 1])
    ring_tip, ring_root = float(r_bore.min()), float(r_bore.max())
    out: dict[str, dict[str, NDArray]] = {"gap": {}, "overlap_ratio": {}, "polar_deg": {}, "backlash_arcmin": {}}
    for name, sign, beta in (("ccw", 1.0, ccw), ("cw", -1.0, cw)):
        moved = s + sign * b.line.R * beta[:, None]
        cells, ref, _, (teeth,) = _place(b, b.cell.polygon, moved, phi, tooth_local)
        centre = b.cell.polygon.mean(axis=0)
        radius = float(np.max(np.linalg.norm(b.cell.polygon - centre, axis=1)))
        step, tooth, j = _pairs(b, ref, cells, phi, radius, loaded_mm, neighbours=0)
        gap = np.full(s.shape, math.inf)
        if step.size:
            d = shapely.distance(shapely.polygons(cells[step, tooth]),
                                 shapely.polygons(_tooth_geoms(b, b.tooth_printed.polygon, j, phi[step])))
            np.minimum.at(gap, (step, tooth), d)
        r = np.hypot(teeth[..., 0], teeth[..., 1])
        tip, root = r.max(axis=-1), r.min(axis=-1)
        overlap = np.minimum(tip, ring_root) - np.maximum(root, ring_tip)
        points, _, _ = b.line.frame(moved.ravel())
        polar = np.degrees(np.arctan2(np.abs(points[:, 1]), np.abs(points[:, 0]))).reshape(s.shape)
        out["gap"][name] = gap
        out["overlap_ratio"][name] = np.clip(overlap / (tip - root), 0.0, None)
        out["polar_deg"][name] = polar
        out["backlash_arcmin"][name] = np.degrees(beta) * 60.0
    return FirstContact(wg_angle=phi, **out)


def printed_penetration(design: Design, steps: int = 360, cam: str = "assembled", start: float = 0.0,
                        mesh: str = MeshName.CIRCULAR) -> NDArray:
    """Per step, the deepest penetration (mm, 0 when clear) of the printed pair at zero output torque.

    The flex cells on the as-assembled line (on the printed cam, so with any
    ``preload``) against the printed ring teeth (:func:`fourarc.geometry.outlines.printed_circular_outline`),
    rigid, output not turned: what a preload pushes into the ring beyond the printed
    clearances, which the bodies must then take elastically.
    """
    b = bodies(design, cam, mesh)
    printed = dataclasses.replace(b, tooth=b.tooth_printed)
    p = design.params
    phi = start + mesh_period(design, mesh) * np.arange(steps) / steps
    s = np.arange(b.zf) * (b.line.perimeter / b.zf) + b.line.R * (-phi[:, None] * b.zc / p.zf)
    return np.concatenate([_nominal(printed, phi[lo:lo + _CHUNK], s[lo:lo + _CHUNK])["depth"].max(axis=1)
                           for lo in range(0, steps, _CHUNK)])


def _output_angle(b: Bodies, phi: NDArray, s: NDArray) -> NDArray:
    """Flex rotation in the circular spline's frame: mean unwrapped polar angle of its teeth, per step."""
    points, _, _ = b.line.frame(s.ravel())
    ang = np.arctan2(points[:, 1], points[:, 0]).reshape(s.shape) + phi[:, None]
    return np.unwrap(ang, axis=0).mean(axis=1)


@dataclass(frozen=True)
class Snapshot:
    """The drive at one wave-generator angle, in the wave-generator frame (for pictures), mm."""

    wg_angle: float
    cells: NDArray        # (Zf, n, 2) flex tooth cells, nominal
    bore: NDArray         # (m, 2) circular spline's bore outline, turned by -phi
    neutral: NDArray      # (k, 2) the neutral line
    overlaps: tuple[NDArray, ...]  # exterior rings of every tooth-pair overlap
    tip_radius: float
    root_radius: float


def snapshot(design: Design, wg_angle: float, cam: str = "fourarc", prepared: Bodies | None = None) -> Snapshot:
    """Nominal geometry at wave-generator angle phi (rad): every cell, the bore, the overlaps.

    ``prepared`` reuses :func:`fourarc.sim.bodies.bodies` across frames.
    """
    from ..geometry import outlines

    b = prepared if prepared is not None else bodies(design, cam)
    p = design.params
    phi = np.array([wg_angle])
    s = np.arange(b.zf) * (b.line.perimeter / b.zf) + b.line.R * (-wg_angle * p.zc / p.zf)
    cells, ref, _, _ = _place(b, b.cell.polygon, s[None, :], phi)
    centre = b.cell.polygon.mean(axis=0)
    radius = float(np.max(np.linalg.norm(b.cell.polygon - centre, axis=1)))
    step, tooth, j = _pairs(b, ref, cells, phi, radius, 2.0 * CONTACT_MM)
    rings: list[NDArray] = []
    if step.size:
        inter = shapely.intersection(shapely.polygons(cells[step, tooth]),
                                     shapely.polygons(_tooth_geoms(b, b.tooth.polygon, j, phi[step])))
        for geom in shapely.get_parts(inter[~shapely.is_empty(inter)]):
            if geom.geom_type == "Polygon" and geom.area > 0.0:
                rings.append(np.asarray(geom.exterior.coords))
    bore = rotate(outlines.circular_outline(design), np.array(-wg_angle))
    neutral, _, _ = b.line.frame(np.linspace(0.0, b.line.perimeter, 721))
    r = np.hypot(bore[:, 0], bore[:, 1])
    return Snapshot(wg_angle=wg_angle, cells=cells[0], bore=bore, neutral=neutral, overlaps=tuple(rings),
                    tip_radius=float(r.min()), root_radius=float(r.max()))
