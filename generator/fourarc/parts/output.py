"""The output side: a housing tube on the circular spline, the output bearing, the output
flange bolted to the flex spline's diaphragm, and the end cover that clamps the bearing.

Assembly heights (z up from the motor face, mm) follow from the stack-up; the
output loads (radial and tilting) go from the flange through the bearing into
the housing instead of through the teeth. Axial location: the bearing's outer
ring sits between the housing's lip and the end cover, its inner ring on the
flange's shoulder.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from shapely.geometry import Polygon as ShapelyPolygon

from ..geometry.design import Design
from ..params.schema import ParamError
from . import csg
from .bearings import BEARINGS_618, Bearing
from .mesh import stack_mesh

#: Radial width of the housing lip under the bearing's outer ring, and the
#: flange shoulder under its inner ring (both clear the other ring by 1 mm).
RING_SHOULDER = 1.5
LIP_THICKNESS = 2.0
AXIAL_GAP = 0.5          # between the flange disc and the housing lip
HUB_PROUD = 3.0          # hub face above the end cover, for the load
THREAD_DEPTH = 8.0       # blind tapped holes for the housing screws
MIN_ENGAGEMENT = 3.0     # shortest thread a screw may have in plastic


@dataclass(frozen=True)
class OutputStack:
    """Sizes and assembly heights of the output side, mm."""

    bearing: Bearing
    housing_bore: float       # tube bore radius (clears the flex cup and its deflection)
    housing_r: float          # housing outer radius
    z_housing: float          # housing bottom = circular spline top
    z_diaphragm: float        # top of the flex diaphragm = flange bottom
    z_bearing: float          # bearing bottom
    z_top: float              # housing top = bearing top = cover bottom
    z_hub_top: float
    flange_r: float
    shoulder_r: float         # flange shoulder under the inner ring
    lip_r: float              # housing lip / cover bore radius (clears the inner ring)
    cover_bolt_circle: float  # diameter
    load_bolt_circle: float   # tapped holes in the hub face, diameter


def _fits(b: Bearing, bolt_r: float, hole_r: float, centre_r: float, housing_r: float) -> bool:
    shoulder = 0.5 * b.bore + RING_SHOULDER
    return (shoulder <= bolt_r - hole_r - 1.0 and 0.5 * b.od + 6.0 <= housing_r
            and 0.5 * b.bore - 3.0 >= centre_r + 1.0)


def output_stack(design: Design, lay) -> OutputStack:
    """Choose the output bearing and compute the output side's stack-up."""
    p = design.inputs
    bolt_r, hole_r = 0.5 * lay.bolt_circle, 0.5 * p["output_bolt_hole"]
    housing_r, centre_r = 0.5 * lay.housing_d, 0.5 * p["centre_hole"]
    if p["output_bolts"] == 0:
        raise ParamError("output_bolts", "the output flange needs output bolts into the diaphragm")
    if p["output_bearing"] == "auto":
        fitting = [b for b in BEARINGS_618.values() if _fits(b, bolt_r, hole_r, centre_r, housing_r)]
        if not fitting:
            raise ParamError("output_bearing", "no 618xx bearing fits between the centre hole and the output "
                             f"bolt circle ({2 * bolt_r:.1f} mm); enlarge output_bolt_circle")
        bearing = max(fitting, key=lambda b: b.bore)
    else:
        bearing = BEARINGS_618[p["output_bearing"]]
        if not _fits(bearing, bolt_r, hole_r, centre_r, housing_r):
            raise ParamError("output_bearing", f"{bearing.name} ({bearing.bore:g}x{bearing.od:g} mm) does not fit "
                             f"inside the output bolt circle {2 * bolt_r:.1f} mm and around the centre hole")
    cs_root = design.circular_space.high_radius + p["clearance"]
    cam = design.cam
    flex_reach = cam.R + 0.5 * p["wall"] + 0.5 * design.delta  # the cup wall at the long axis
    housing_bore = max(cs_root, flex_reach) + 0.5
    if housing_bore > housing_r - 2.0:
        raise ParamError("housing_wall", "the housing tube would be thinner than 2 mm")
    z_housing = p["mount_thickness"] + p["head_clearance"] + p["band_width"]
    z_diaphragm = lay.band_z + lay.cup_length
    z_bearing = z_diaphragm + p["flange_thickness"] + AXIAL_GAP + LIP_THICKNESS
    z_top = z_bearing + bearing.width
    lip_r = 0.25 * (bearing.bore + bearing.od) + 1.0
    return OutputStack(
        bearing=bearing, housing_bore=housing_bore, housing_r=housing_r, z_housing=z_housing,
        z_diaphragm=z_diaphragm, z_bearing=z_bearing, z_top=z_top,
        z_hub_top=z_top + p["cover_thickness"] + HUB_PROUD,
        flange_r=lay.wall_out - 0.5, shoulder_r=0.5 * bearing.bore + RING_SHOULDER, lip_r=lip_r,
        cover_bolt_circle=housing_bore + housing_r, load_bolt_circle=0.5 * (bearing.bore + 2.0 * centre_r))


def _ring_holes(count: int, circle_d: float, hole_d: float, start_deg: float, segments: int = 24):
    out = []
    for k in range(count):
        a = math.radians(start_deg + 360.0 * k / count)
        out.append(csg.circle_points(hole_d, segments, (0.5 * circle_d * math.cos(a), 0.5 * circle_d * math.sin(a))))
    return out


def _stacked(name: str, title: str, layers: tuple[csg.Prism, ...], color: str, note: str,
             upside_down: bool = False) -> csg.Part:
    """One polyhedron from a prism stack given in assembly orientation (z0 = 0 at the bottom).

    ``upside_down`` mirrors it in z for printing (the assembly mirrors it back).
    """
    vertices, faces = stack_mesh([(q.z0, q.z1, ShapelyPolygon(q.outline, q.holes)) for q in layers])
    if upside_down:
        top = layers[-1].z1
        vertices = vertices * [1.0, 1.0, -1.0] + [0.0, 0.0, top]
        faces = faces[:, ::-1]
        layers = tuple(csg.Prism(top - q.z1, top - q.z0, q.outline, q.holes) for q in reversed(layers))
    return csg.Part(name, title, csg.Mesh(name, vertices, faces, layers), (), notes=(note,), color=color)


def housing(design: Design, lay, out: OutputStack) -> csg.Part:
    """Tube from the circular spline to the bearing seat: lip, seat, tapped holes top and bottom.

    Print-oriented as it stands (bottom on the bed); the housing screws come up
    from under the motor mount into its blind tapped holes.
    """
    p = design.inputs
    fn = p["fn"]
    b = out.bearing
    outer = csg.circle_points(2.0 * out.housing_r, fn)
    bore = csg.circle_points(2.0 * out.housing_bore, fn)
    lip = csg.circle_points(2.0 * out.lip_r, fn)
    seat = csg.circle_points(b.od + 2.0 * p["bearing_fit"], fn)
    bottom_holes = _ring_holes(p["housing_bolts"], lay.housing_bolt_circle, p["tap_hole"], 30.0)
    top_holes = _ring_holes(p["cover_bolts"], out.cover_bolt_circle, p["tap_hole"], 0.0)
    h_tube = out.z_bearing - LIP_THICKNESS - out.z_housing
    if h_tube < THREAD_DEPTH + 1.0:
        raise ParamError("cup_length", "the housing tube is too short for its tapped holes; lengthen the cup")
    z_top = out.z_top - out.z_housing
    layers = (
        csg.Prism(0.0, THREAD_DEPTH, outer, (bore, *bottom_holes)),
        csg.Prism(THREAD_DEPTH, h_tube, outer, (bore,)),
        csg.Prism(h_tube, h_tube + LIP_THICKNESS, outer, (lip, *top_holes)),
        csg.Prism(h_tube + LIP_THICKNESS, z_top, outer, (seat, *top_holes)),
    )
    # printed upside down: the seat on the bed, so the lip is a short ledge, not a 25 mm overhang
    return _stacked("housing", f"housing tube with the {b.name} output bearing seat (seat on the bed)", layers,
                    "lightsteelblue", "One polyhedron: holes and seat are baked; change them with "
                    "`fourarc build --set ...`.", upside_down=True)


def output_flange(design: Design, lay, out: OutputStack) -> csg.Part:
    """Disc bolted to the diaphragm, shoulder and hub through the output bearing.

    Print-oriented with the disc on the bed. Tapped holes: the diaphragm screws
    (from inside the cup) in the disc, the load's screws in the hub face.
    """
    p = design.inputs
    fn = p["fn"]
    b = out.bearing
    t = p["flange_thickness"]
    centre = [csg.circle_points(p["centre_hole"], max(24, fn // 2))] if p["centre_hole"] > 0 else []
    disc_holes = _ring_holes(p["output_bolts"], lay.bolt_circle, p["tap_hole"], 0.0)
    load_holes = _ring_holes(4, out.load_bolt_circle, p["tap_hole"], 45.0)
    hub = csg.circle_points(b.bore - 2.0 * p["bearing_fit"], fn)
    z_sh = out.z_bearing - out.z_diaphragm
    z_top = out.z_hub_top - out.z_diaphragm
    layers = (
        csg.Prism(0.0, t, csg.circle_points(2.0 * out.flange_r, fn), (*centre, *disc_holes)),
        csg.Prism(t, z_sh, csg.circle_points(2.0 * out.shoulder_r, fn), tuple(centre)),
        csg.Prism(z_sh, z_top - THREAD_DEPTH, hub, tuple(centre)),
        csg.Prism(z_top - THREAD_DEPTH, z_top, hub, (*centre, *load_holes)),
    )
    return _stacked("output_flange", f"output flange (hub through the {b.name})", layers, "tomato",
                    "One polyhedron: holes are baked; change them with `fourarc build --set ...`.")


def end_cover(design: Design, lay, out: OutputStack) -> csg.Part:
    """Annular plate on the housing top that clamps the bearing's outer ring."""
    p = design.inputs
    hole = csg.Var("housing_bolt_hole", p["housing_bolt_hole"], "cover screw clearance hole (M3)", "Holes",
                   1, 0.1, 12)
    count = csg.Var("cover_bolts", float(p["cover_bolts"]), "cover screws", "Holes", 3, 1, 24)
    shape = csg.Difference(csg.Circle(2.0 * out.housing_r), (
        csg.Circle(2.0 * out.lip_r),
        csg.RingOf(count, out.cover_bolt_circle, csg.Circle(hole)),
    ))
    return csg.Part("end_cover", "end cover (clamps the output bearing)",
                    csg.Extrude(p["cover_thickness"], shape), (), (hole, count), color="lightsteelblue")
