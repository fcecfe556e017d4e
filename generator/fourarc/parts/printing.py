"""Per-part print settings, the slicer profile they make, and a print-time and filament estimate.

Pure: settings are data, the estimate is arithmetic on a part's volume and surface areas, and
the profile is text; the CLI writes the files. The profile is PrusaSlicer's ``.ini`` format (2.5),
which ``fourarc print`` ships beside each STL and embeds in each 3MF.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

import numpy as np
from numpy.typing import NDArray

from . import csg, measure

#: g/cm^3 of solid printed material (PrusaSlicer's ``filament_density``).
DENSITY: Mapping[str, float] = MappingProxyType({"petg": 1.27, "pla": 1.24, "nylon": 1.14, "tpu": 1.21})


@dataclass(frozen=True)
class Machine:
    """The printer the profiles assume: a 0.4 mm nozzle, 1.75 mm filament, bed ``bed_mm`` square.

    Speeds in mm/s as the profile writes them (``external_perimeter`` is the outer wall's);
    ``max_flow`` (mm^3/s) caps every move's volumetric rate (PETG through a stock hot end);
    accelerations in mm/s^2 (PrusaSlicer's time estimate uses them)."""

    nozzle: float = 0.4
    filament_diameter: float = 1.75
    bed_mm: float = 256.0
    perimeter_speed: float = 45.0
    external_perimeter_speed: float = 30.0
    infill_speed: float = 80.0
    solid_infill_speed: float = 60.0
    top_solid_infill_speed: float = 40.0
    first_layer_speed: float = 20.0
    travel_speed: float = 150.0
    max_flow: float = 10.0
    acceleration: float = 1000.0


MACHINE = Machine()


def machine_for(bed_size: float) -> Machine:
    """:data:`MACHINE` with the design's ``bed_size`` (mm, the bed's side and the build height)."""
    return dataclasses.replace(MACHINE, bed_mm=float(bed_size))


@dataclass(frozen=True)
class PrintSettings:
    """How one part is sliced. Lengths in mm; ``infill`` is the sparse-infill fraction (0..1);
    ``pattern`` PrusaSlicer's ``fill_pattern``; ``width`` the extrusion width of every line;
    ``why`` one line for the README."""

    layer_height: float
    first_layer_height: float
    perimeters: int
    top_layers: int
    bottom_layers: int
    infill: float
    pattern: str
    width: float
    why: str


#: The shipped settings, one per part. The rating (``fourarc rate``) takes the circular spline and the
#: cam as solid: their teeth and bores lie inside 4 perimeters (1.7 mm); the housing, end cover, motor
#: mount and output flange are not in its stiffness chain and get the lean settings.
SETTINGS: Mapping[str, PrintSettings] = MappingProxyType({
    "wave_generator": PrintSettings(0.2, 0.2, 4, 5, 4, 0.25, "gyroid", 0.45,
                                    "the cam's rim and bore lie in 4 solid walls; 25 % gyroid carries the "
                                    "band's pressure to the hub"),
    "flex_spline": PrintSettings(0.15, 0.2, 2, 5, 4, 1.00, "rectilinear", 0.51,
                                 "PETG or nylon (PLA fatigues); 0.51 mm lines make the 1 mm wall 2 walls; solid diaphragm"),
    "circular_spline": PrintSettings(0.2, 0.2, 4, 5, 4, 0.40, "gyroid", 0.45,
                                     "its teeth are upright prisms, which layer height does not shape; "
                                     "they lie inside the 4 walls"),
    "motor_mount": PrintSettings(0.3, 0.2, 3, 4, 3, 0.15, "gyroid", 0.45,
                                 "a bolted plate, not in the stiffness chain"),
    "housing": PrintSettings(0.3, 0.2, 3, 4, 3, 0.15, "gyroid", 0.45,
                             "a 1.35 mm skin (3 walls) on bosses: lean infill; prints top plate down"),
    "output_flange": PrintSettings(0.25, 0.2, 4, 4, 4, 0.25, "gyroid", 0.45,
                                   "takes the output torque at its bolts: 4 walls"),
    "end_cover": PrintSettings(0.3, 0.2, 3, 4, 3, 0.15, "gyroid", 0.45,
                               "holds the output bearing under its clamp face: prints that face down"),
    "ball_cage": PrintSettings(0.15, 0.2, 2, 4, 4, 1.00, "rectilinear", 0.45,
                               "a thin ring that bends onto the ball path: solid walls, fine layers for the windows' roofs"),
})


def part_material(part: str, flex_material: str) -> str:
    """The flex spline is printed in the design's ``material``; every other part in PETG."""
    return flex_material if part == "flex_spline" else "petg"


# -- the solid the estimate needs ---------------------------------------------------------------

@dataclass(frozen=True)
class Solid:
    """What the estimate reads of a part: volume (mm^3); surface areas (mm^2) projected on the bed
    facing up and facing down, and on the vertical (the walls); height (mm); bed footprint
    ((xmin, ymin), (xmax, ymax)) in mm; ``turning``: the walls' outline turning, summed over the
    height (mm x rad: a cylinder of height H turns 2 pi H, a toothed ring far more), where every
    wall line brakes and speeds up again."""

    volume: float
    area_up: float
    area_down: float
    area_side: float
    height: float
    footprint: tuple[tuple[float, float], tuple[float, float]]
    turning: float = 0.0


def solid_from_mesh(vertices: NDArray, faces: NDArray) -> Solid:
    """The :class:`Solid` of a closed triangle mesh (an STL's or a part's polyhedron): each face's
    area split by its normal into up, down (|n_z| share) and side (horizontal share)."""
    tri = np.asarray(vertices, dtype=float)[np.asarray(faces)]
    cross = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    area = 0.5 * np.linalg.norm(cross, axis=1)
    nz = np.divide(cross[:, 2], 2.0 * area, out=np.zeros_like(area), where=area > 0)
    volume = float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6.0)
    lo, hi = tri.reshape(-1, 3).min(axis=0), tri.reshape(-1, 3).max(axis=0)
    normals = np.divide(cross, 2.0 * area[:, None], out=np.zeros_like(cross), where=area[:, None] > 0)
    return Solid(volume, float(np.sum(area * np.clip(nz, 0.0, None))), float(np.sum(area * np.clip(-nz, 0.0, None))),
                 float(np.sum(area * np.sqrt(np.clip(1.0 - nz * nz, 0.0, None)))), float(hi[2] - lo[2]),
                 ((float(lo[0]), float(lo[1])), (float(hi[0]), float(hi[1]))),
                 _mesh_turning(np.asarray(vertices, dtype=float), np.asarray(faces), normals))


def _mesh_turning(vertices: NDArray, faces: NDArray, normals: NDArray) -> float:
    """Sum over the edges between two wall faces (|n_z| < 0.5) of the angle between their normals
    (rad) times the edge's z-extent (mm); each edge shared by exactly two faces (a closed mesh)."""
    edges = np.sort(np.stack([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]], axis=1).reshape(-1, 2), axis=1)
    owner = np.repeat(np.arange(len(faces)), 3)
    order = np.lexsort((edges[:, 1], edges[:, 0]))
    e, f = edges[order], owner[order]
    pair = np.flatnonzero(np.all(e[1:] == e[:-1], axis=1))
    a, b, edge = f[pair], f[pair + 1], e[pair]
    wall = (np.abs(normals[a, 2]) < 0.5) & (np.abs(normals[b, 2]) < 0.5)
    angle = np.arctan2(np.linalg.norm(np.cross(normals[a], normals[b]), axis=1),
                       np.einsum("ij,ij->i", normals[a], normals[b]))
    dz = np.abs(vertices[edge[:, 0], 2] - vertices[edge[:, 1], 2])
    return float(np.sum((angle * dz)[wall]))


def _section_turning(section, height: float) -> float:
    """Turning of an extrusion: its section's rings' summed absolute turning angle (rad) x height."""
    import shapely

    total = 0.0
    for poly in shapely.get_parts(section):
        for ring in (poly.exterior, *poly.interiors):
            p = np.asarray(ring.coords)[:-1]
            d1, d2 = p - np.roll(p, 1, axis=0), np.roll(p, -1, axis=0) - p
            total += float(np.sum(np.abs(np.arctan2(d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0],
                                                    np.einsum("ij,ij->i", d1, d2)))))
    return total * height


def solid_of_part(part: csg.Part, fn: int) -> Solid:
    """The :class:`Solid` a part's description predicts (no render): a polyhedron's from its faces,
    an extrusion's from its cross-section (area A and boundary length P: up = down = A,
    side = P x height; radial holes take their volume, their small wall area is left out)."""
    if isinstance(part.body, csg.Mesh):
        return solid_from_mesh(part.body.vertices, part.body.faces)
    section = measure.shape2d(part.body.shape, fn)
    pred = measure.predict(part, fn)
    h = pred.bbox_max[2] - pred.bbox_min[2]
    return Solid(pred.volume, section.area, section.area, section.length * h, h,
                 (pred.bbox_min[:2], pred.bbox_max[:2]), _section_turning(section, h))


# -- the estimate ----------------------------------------------------------------------------------

@dataclass(frozen=True)
class Rates:
    """The estimate's fitted constants (``tools/slice.py --fit`` against PrusaSlicer 2.5 with the
    shipped profiles): effective speeds in mm/s of the line laid down for walls, solid layers (and
    100 % infill, which PrusaSlicer lays as solid) and sparse infill (acceleration and short moves
    make them slower than the profile's); seconds per layer (layer change, travel); seconds per
    radian a wall line turns (braking into curves: teeth); the sparse infill's extruded fraction
    per unit of density."""

    wall_speed: float
    solid_speed: float
    sparse_speed: float
    layer_seconds: float
    turn_seconds: float
    sparse_factor: float


#: Fitted 2026-12-16 on the 28 parts of examples/*.toml as they print now (lighter output side, chamfered
#: flex band, set-screw hub; `tools/slice.py --fit examples/*.toml`); the layer term fitted to zero
#: (PrusaSlicer's layer changes are short beside its accelerations).
RATES = Rates(wall_speed=29.9, solid_speed=43.9, sparse_speed=31.8, layer_seconds=0.0, turn_seconds=0.0016,
              sparse_factor=0.944)


@dataclass(frozen=True)
class Estimate:
    """Print time (h) and filament (g) of one part, its layer count, and the split of the extruded
    volume (cm^3) into walls, solid layers and infill (``infill_solid``: laid as solid, at 100 %);
    ``turns``: radians the wall lines turn in all (every perimeter, every layer)."""

    hours: float
    grams: float
    layers: int
    walls_cm3: float
    solid_cm3: float
    sparse_cm3: float
    infill_solid: bool
    turns: float

    def by_speed(self) -> tuple[float, float, float]:
        """Volumes (cm^3) laid at the wall, solid and sparse speeds of :class:`Rates`."""
        solid = self.solid_cm3 + (self.sparse_cm3 if self.infill_solid else 0.0)
        return (self.walls_cm3, solid, 0.0 if self.infill_solid else self.sparse_cm3)


def layer_count(height: float, s: PrintSettings) -> int:
    """Layers of a part ``height`` mm tall: the first at ``first_layer_height``, then ``layer_height``."""
    return 1 + max(0, math.ceil((height - s.first_layer_height) / s.layer_height - 1e-6))


def line_area(s: PrintSettings) -> float:
    """Cross-section (mm^2) of one extruded line: spacing d = w - h(1 - pi/4) times h (PrusaSlicer's flow)."""
    return (s.width - s.layer_height * (1.0 - 0.25 * math.pi)) * s.layer_height


def print_estimate(solid: Solid, s: PrintSettings, density: float, rates: Rates = RATES,
                   machine: Machine = MACHINE) -> Estimate:
    """Hours and grams to print ``solid`` with settings ``s`` in a material of ``density`` g/cm^3.

    The model, volumes in mm^3, w the line width, h the layer height, d = w - h(1 - pi/4) the line
    spacing (PrusaSlicer's; a line's cross-section is d x h):

    - walls: side area x perimeters x d, at most the volume (a wall thinner than its perimeters
      is all perimeter);
    - solid layers: up area x top layers x h + down area x bottom layers x h, at most what the
      walls leave;
    - infill: ``sparse_factor`` x infill x the rest (laid as solid at 100 %);
    - grams = density x (walls + solid + infill);
    - hours: each volume laid as lines of d x h at its effective speed (``rates``), no faster than
      ``machine.max_flow`` mm^3/s; plus ``turn_seconds`` per radian of wall line turning
      (turning / h x perimeters) and ``layer_seconds`` per layer.
    """
    h = s.layer_height
    line = line_area(s)
    walls = min(solid.volume, solid.area_side * s.perimeters * line / h)
    caps = min(solid.volume - walls, (solid.area_up * s.top_layers + solid.area_down * s.bottom_layers) * h)
    sparse = rates.sparse_factor * s.infill * max(0.0, solid.volume - walls - caps)
    layers = layer_count(solid.height, s)
    turns = solid.turning / h * s.perimeters
    e = Estimate(0.0, density * (walls + caps + sparse) / 1000.0, layers, walls / 1000.0, caps / 1000.0,
                 sparse / 1000.0, s.infill >= 1.0, turns)
    speeds = (rates.wall_speed, rates.solid_speed, rates.sparse_speed)
    t = sum(1000.0 * v / min(speed * line, machine.max_flow) for v, speed in zip(e.by_speed(), speeds))
    return dataclasses.replace(e, hours=(t + turns * rates.turn_seconds + layers * rates.layer_seconds) / 3600.0)


@dataclass(frozen=True)
class PartEstimate:
    name: str
    material: str
    settings: PrintSettings
    estimate: Estimate


def drive_estimate(parts: tuple[csg.Part, ...], fn: int, flex_material: str) -> tuple[PartEstimate, ...]:
    """The estimate of every part of a drive with the shipped :data:`SETTINGS`."""
    out = []
    for part in parts:
        material = part_material(part.name, flex_material)
        s = SETTINGS[part.name]
        out.append(PartEstimate(part.name, material, s, print_estimate(solid_of_part(part, fn), s, DENSITY[material])))
    return tuple(out)


# -- the slicer profile ----------------------------------------------------------------------------

#: Filament temperatures (nozzle, bed) in C per material.
TEMPERATURES: Mapping[str, tuple[int, int]] = MappingProxyType(
    {"petg": (240, 85), "pla": (210, 60), "nylon": (255, 90), "tpu": (230, 50)})


def profile(part: str, material: str, machine: Machine = MACHINE) -> dict[str, str]:
    """PrusaSlicer 2.5 settings of ``part`` printed in ``material``: the machine, the filament and
    :data:`SETTINGS` (keys and values as its ``.ini`` files write them)."""
    s = SETTINGS[part]
    m = machine
    nozzle_c, bed_c = TEMPERATURES[material]
    b = m.bed_mm
    width = f"{s.width:g}"
    return {
        "bed_shape": f"0x0,{b:g}x0,{b:g}x{b:g},0x{b:g}", "max_print_height": f"{b:g}",
        "nozzle_diameter": f"{m.nozzle:g}", "filament_diameter": f"{m.filament_diameter:g}",
        "filament_density": f"{DENSITY[material]:g}", "filament_type": material.upper(),
        "filament_max_volumetric_speed": f"{m.max_flow:g}", "max_volumetric_speed": f"{m.max_flow:g}",
        "temperature": str(nozzle_c), "first_layer_temperature": str(nozzle_c),
        "bed_temperature": str(bed_c), "first_layer_bed_temperature": str(bed_c),
        "layer_height": f"{s.layer_height:g}", "first_layer_height": f"{s.first_layer_height:g}",
        "perimeters": str(s.perimeters), "top_solid_layers": str(s.top_layers),
        "bottom_solid_layers": str(s.bottom_layers), "fill_density": f"{round(100 * s.infill):d}%",
        "fill_pattern": s.pattern, "extrusion_width": width, "perimeter_extrusion_width": width,
        "external_perimeter_extrusion_width": width, "infill_extrusion_width": width,
        "solid_infill_extrusion_width": width, "top_infill_extrusion_width": width,
        "first_layer_extrusion_width": width,
        "perimeter_speed": f"{m.perimeter_speed:g}", "external_perimeter_speed": f"{m.external_perimeter_speed:g}",
        "small_perimeter_speed": f"{m.external_perimeter_speed:g}", "infill_speed": f"{m.infill_speed:g}",
        "solid_infill_speed": f"{m.solid_infill_speed:g}", "top_solid_infill_speed": f"{m.top_solid_infill_speed:g}",
        "gap_fill_speed": f"{m.external_perimeter_speed:g}", "bridge_speed": f"{m.external_perimeter_speed:g}",
        "first_layer_speed": f"{m.first_layer_speed:g}", "travel_speed": f"{m.travel_speed:g}",
        "default_acceleration": f"{m.acceleration:g}", "perimeter_acceleration": f"{m.acceleration:g}",
        "infill_acceleration": f"{m.acceleration:g}", "machine_max_acceleration_extruding": f"{m.acceleration:g}",
        "support_material": "0", "skirts": "1", "brim_width": "0",
    }


#: The settings PrusaSlicer takes per object (a 3MF object's own settings).
OBJECT_KEYS = ("layer_height", "perimeters", "top_solid_layers", "bottom_solid_layers", "fill_density", "fill_pattern",
               "perimeter_extrusion_width", "external_perimeter_extrusion_width", "infill_extrusion_width",
               "solid_infill_extrusion_width", "top_infill_extrusion_width")


def object_settings(part: str, material: str) -> dict[str, str]:
    """The part's :func:`profile` entries that PrusaSlicer keeps per object (:data:`OBJECT_KEYS`)."""
    full = profile(part, material)
    return {k: full[k] for k in OBJECT_KEYS}


def profile_ini(part: str, material: str, machine: Machine = MACHINE) -> str:
    """The ``.ini`` text of :func:`profile`, loadable with ``prusa-slicer --load``."""
    s = SETTINGS[part]
    head = [f"# fourarc: PrusaSlicer 2.5 profile for the {part.replace('_', ' ')} ({material.upper()})",
            f"# {s.why}", f"# prusa-slicer --export-gcode --load {part}.ini {part}.stl"]
    return "\n".join(head + [f"{k} = {v}" for k, v in profile(part, material, machine).items()]) + "\n"
