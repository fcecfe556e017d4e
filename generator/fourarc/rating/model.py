"""`fourarc rate`: the loaded drive, from the band FE (or its reduced form) and the series springs.

Torque path, per mesh of the layout (:mod:`fourarc.rating.chain`): the band's hold (the cup's
torsion, FE; or the pancake band's own tube torsion) -> toothed band (FE on the cam) -> tooth
contacts (unilateral, printed gaps) -> ring teeth (sector FE) -> ring body (in-plane torsion of
an annulus, closed form) -> mount. A cup has one mesh; a pancake two in series (circular and
dynamic spline, each on its own face), whose twists add.

Radial chain (ratcheting and the wedge): each lobe's loaded teeth's separating force F pushes
the flex teeth in by F C_ring (the ring and its housing as a printed elastic ring, its modulus
from the part's print settings) + the wave generator's travel at the sum of every mesh's force
(:mod:`fourarc.rating.supports`: balls and a 618xx's ball set as discrete unilateral supports
with Hertz contacts and the flex spanning between them, averaged over the cage's position; a
printed cam as the cam body at its printed modulus) + the band's inward give at the loaded
teeth, less flank friction resisting the climb (Coulomb, ``friction``). Nonlinear ratcheting: as that
push-in u grows towards the engagement the loaded teeth have left (force-weighted; the full depth only
at the long axis), the contacts slide out along the printed ring flanks, which steepen towards the
ring teeth's tips (:mod:`fourarc.rating.flank`), so a unit torque separates harder; the mesh holds
T(u) at push u, and the ratcheting torque is the peak of T(u) (:attr:`Drive.ratcheting_by_position`),
found at each cage position and averaged. The same climb adds to the twist: the teeth slide along the
steepening flanks by the integral of rho du (:meth:`Drive.climb_twist`).

The variants are selected in one place, :data:`LAYOUTS` (layout -> mesh chain) and
:data:`SUPPORTS` (wave generator -> radial support), keyed by the variant classes that
:mod:`fourarc.variants.registry` picks from the schema's choice.

Safety factors (:data:`SAFETY`) turn each criterion into a rated (1e7 cycles,
hot-derated material), a repeated-peak (:data:`REPEATED_PEAK_CYCLES`) and a
peak (momentary, static strength) torque; the smallest sets each and is
``limited_by`` (``repeated_peak_limited_by``, ``peak_limited_by``).
"""

from __future__ import annotations

import math
import dataclasses
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geometry.design import Design
from ..params.bearings import BALLS
from ..params.materials import MATERIALS, PV_LIMIT_PETG, Material
from ..params.schema import ParamError
from ..parts.printing import SETTINGS
from . import band as band_mod
from . import chain as chain_mod
from . import flank as flank_mod
from . import creep as creep_mod
from . import losses as losses_mod
from . import springs, supports
from .contact import Contacts, engagement_depth, first_contacts, ring_bore, sliding_speeds, tooth_engagement
from .validation import SECANT_RANGE_NM, validation
from .fe import Elastic, mesh_polygons, normal_penalty, patch_operator, splu
from ..variants.balls import Balls
from ..variants.bearing_618 import Bearing618
from ..variants.cup import Cup
from ..variants.pancake import Pancake
from ..variants.printed_cam import PrintedCam
from ..variants.registry import layout as layout_of
from ..variants.registry import wave_generator as wave_generator_of
from ..variants.rollers import Rollers
from .rollers import roller_support

#: Safety factors per criterion: rated (continuous, 1e7 cycles), repeated peak (start/stop peaks,
#: :data:`REPEATED_PEAK_CYCLES` in a life) and peak (momentary: a few shocks, static strength).
SAFETY: dict[str, dict[str, float]] = {
    "rated": {"tooth_root": 1.5, "rim_fatigue": 1.5, "ratcheting": 2.0, "buckling": 3.0},
    "repeated_peak": {"tooth_root": 1.5, "rim_fatigue": 1.5, "ratcheting": 1.5, "buckling": 2.0},
    "peak": {"tooth_root": 1.2, "rim_static": 1.2, "ratcheting": 1.2, "buckling": 1.5},
}
#: Load cycles the repeated peak torque is rated for (Harmonic Drive's repeated-peak convention is
#: of this order: peaks during starts and stops over the drive's life).
REPEATED_PEAK_CYCLES = 1e4
#: Input speed (rpm) at which the wave generator's life and sliding are stated.
INPUT_RPM = 1000.0
#: Catalogue break torques as fractions of the rated torque (Harmonic Drive's T1, T2 sit near these).
T1_FRACTION, T2_FRACTION = 0.25, 0.75
#: Lost motion is measured at +-4 % of the rated torque (catalogue convention).
LOST_MOTION_FRACTION = 0.04
#: Friction of a ball bearing wave generator (618xx), instead of ``friction``.
BALL_BEARING_FRICTION = 0.002
#: The printed part whose print settings (parts/printing.py) make each ring's section.
RING_PART = {"circular": "circular_spline", "dynamic": "output_flange"}
#: Steel of a 618xx bearing's rings and balls (MPa).
STEEL_E, STEEL_NU = 210000.0, 0.3

@dataclass(frozen=True)
class Resolution:
    """Mesh sizes (mm): band FE, tooth sectors, cup and cam."""

    band: float
    sector: float
    axisym: float

    def refined(self) -> "Resolution":
        f = 1.0 / math.sqrt(2.0)
        return Resolution(self.band * f, self.sector * f, self.axisym * f)


FULL = Resolution(band=0.4, sector=0.2, axisym=0.5)
FAST = Resolution(band=0.0, sector=0.3, axisym=1.0)



def printed_modulus(E_MPa: float, part: str, thickness: float, height: float) -> float:
    """Bending-equivalent modulus (MPa) of a printed ring section of ``part`` (its print settings in
    :data:`fourarc.parts.printing.SETTINGS`: perimeters, infill, top and bottom solid layers)."""
    s = SETTINGS[part]
    solid = s.top_layers * s.layer_height + s.bottom_layers * s.layer_height
    return supports.stacked_modulus(E_MPa, thickness, height, s.perimeters, s.width, s.infill, solid)


# -- the wave generators: design -> the radial support of :mod:`fourarc.rating.supports` ---------------

def _printed_support(design: Design, lobes: supports.Lobes, cam_body: float, EI: float, EA: float
                     ) -> supports.Support:
    return supports.printed_cam(cam_body)


def _ball_support(design: Design, lobes: supports.Lobes, cam_body: float, EI: float, EA: float
                  ) -> supports.Support:
    """Loose balls in a cage: Hertz on the cam groove (convex along, conforming across) and on the flex
    bore (concave along, straight across), the radii of :func:`fourarc.rating.balls.rate_balls`."""
    from ..parts.balls import CONFORMITY, race_of
    from .balls import _effective

    p = design.params
    race = race_of(design)
    ball = BALLS[p.ball_size]
    r = 0.5 * race.ball_d
    cam_mat, flex_mat = MATERIALS[str(p.structure_material)], MATERIALS[str(p.material)]
    R0 = race.neutral.R0
    groove = (_effective(r, R0 + race.groove_offset), _effective(r, -CONFORMITY * race.ball_d))
    bore = (_effective(r, -(R0 + race.outer_offset)), r)

    def contact(W: float) -> float:
        return (supports.hertz_approach(W, *groove, ball.E_MPa, ball.poisson, cam_mat.E_MPa, cam_mat.poisson)
                + supports.hertz_approach(W, *bore, ball.E_MPa, ball.poisson, flex_mat.E_MPa, flex_mat.poisson))

    balls = supports.BallSet(race.count, race.ball_d, design.cam.R, EI, EA, contact)
    return supports.rolling(balls, lobes, cam_body, f"{race.count} x {ball.what}, discrete supports, "
                            f"cage averaged over {supports.CAGE_POSITIONS} positions")


def _bearing_support(design: Design, lobes: supports.Lobes, cam_body: float, EI: float, EA: float
                     ) -> supports.Support:
    """A 618xx deformed onto the cam: its balls are discrete supports under the flex and its steel outer
    ring, which bends with the flex (EI added). params/bearings.py has no ball data: assumed ball diameter
    (OD - bore) / 3 and ball count pi d_m / (1.3 D_w) (thin-section 618xx layouts are of that order), each
    ring (OD - bore) / 2 - D_w thick over half; steel-steel Hertz on 0.52-conforming races."""
    b = wave_generator_of(design.params.bearing).bearing
    dw = (b.od - b.bore) / 3.0
    dm = 0.5 * (b.od + b.bore)
    count = int(math.floor(math.pi * dm / (1.3 * dw)))
    ring_t = 0.5 * (0.5 * (b.od - b.bore) - dw)
    r = 0.5 * dw
    inner = (1.0 / (1.0 / r + 1.0 / (0.5 * dm - r)), 1.0 / (1.0 / r - 1.0 / (0.52 * dw)))
    outer = (1.0 / (1.0 / r - 1.0 / (0.5 * dm + r)), 1.0 / (1.0 / r - 1.0 / (0.52 * dw)))

    def contact(W: float) -> float:
        return (supports.hertz_approach(W, *inner, STEEL_E, STEEL_NU, STEEL_E, STEEL_NU)
                + supports.hertz_approach(W, *outer, STEEL_E, STEEL_NU, STEEL_E, STEEL_NU))

    EI_ring = STEEL_E * b.width * ring_t ** 3 / 12.0
    balls = supports.BallSet(count, dw, 0.5 * dm, EI + EI_ring, EA + STEEL_E * b.width * ring_t, contact)
    return supports.rolling(balls, lobes, cam_body, f"{b.name}: {count} x {dw:.2f} mm balls (assumed), "
                            "steel outer ring bending with the flex, cage averaged")


#: THE variant tables (the hand-over point): layout -> its meshes (rating/chain.py), wave-generator
#: bearing (the schema's ``bearing`` values) -> its radial support (rating/supports.py).
#: Keyed by the registry's variant classes (fourarc.variants), so a variant registered without its
#: rating terms fails here by name (tests/test_rating_variants.py checks every registered one has them).
LAYOUTS: dict[type, Callable[..., tuple[chain_mod.Mesh, ...]]] = {Cup: chain_mod.cup, Pancake: chain_mod.pancake}
SUPPORTS: dict[type, Callable[..., supports.Support]] = {
    PrintedCam: _printed_support, Balls: _ball_support, Bearing618: _bearing_support, Rollers: roller_support}


def layout_meshes(design: Design) -> tuple[chain_mod.Mesh, ...]:
    """The design's meshes, from :data:`LAYOUTS`."""
    from ..parts.pancake import AXIAL_GAP, FLEX_PLAY, LIP_MIN

    p = design.params
    flex_mat = MATERIALS[p.material]
    face = 0.5 * (p.band_width - AXIAL_GAP)
    # the dynamic spline: its face, the flex play and its lip at the least (parts/pancake.py's stack)
    chain_of = LAYOUTS[type(layout_of(p.layout))]
    return chain_of(band_width=p.band_width, head_clearance=p.head_clearance, axial_gap=AXIAL_GAP,
                    zc=p.zc, zf=p.zf, radius=design.cam.R, rim=design.rim_thickness,
                    G_MPa=flex_mat.G_MPa, dynamic_height=face + FLEX_PLAY + LIP_MIN)


@dataclass(frozen=True, eq=False)
class Chain:
    """One mesh under load: contacts, flexibility, compliances (mm/N, N mm/rad), the wave generator."""

    mesh: chain_mod.Mesh
    contacts: Contacts
    flex: band_mod.Flexibility
    ring_compliance: float
    radial: Radial            # the ring + housing (a printed elastic ring) and the wave generator, per lobe load
    cam_radial: float         # printed cam body, per lobe load
    band_ring_radial: float   # the band bending as a ring into the cam clearance
    cam_clearance: float
    body_stiffness: float     # ring body in-plane torsion, N mm/rad
    engagement: float         # at the long axis
    tooth_engagement: NDArray  # left at each contact's tooth (mm)
    friction: float           # flank friction coefficient, resisting the climb out
    flex_sector: band_mod.SectorResult
    ring_sector: band_mod.SectorResult
    cup_stiffness: float      # the band's hold: cup torsion (wall + diaphragm), or the pancake band's tube
    ring_modulus: float
    ring_section: tuple[float, float, float]   # the ring's radius (mm), EI (N mm^2), EA (N)
    meshes: int = 1
    band: band_mod.BandModel | None = None

    @property
    def ring_radial(self) -> float:
        return self.radial.ring

    @property
    def support(self) -> supports.Support:
        return self.radial.support

    @property
    def support_radial(self) -> float:
        return self.radial.secant

    def loaded_as(self, s: band_mod.LoadState, design: Design) -> "Chain":
        """This chain with its radial terms for the lobe load shared as the teeth of state ``s`` carry it."""
        c = self.contacts
        lobe = _lobe(c) & (s.forces > 0.0) & (c.radial_in > 0.0)
        if not lobe.any():
            return self
        w = s.forces[lobe] * c.radial_in[lobe]
        lobes = supports.Lobes(np.arctan2(c.point[lobe, 1], c.point[lobe, 0]), w / w.sum())
        radial = radial_terms(design, self.ring_section, self.cam_radial, self.engagement, self.meshes, lobes)
        return dataclasses.replace(self, radial=radial)

    @cached_property
    def flex_radial(self) -> band_mod.Flexibility:
        """The band's operator plus each lobe's linear radial give (ring, wave generator): C + c r r^T per lobe."""
        c, f = self.contacts, self.flex
        r_in = np.maximum(c.radial_in, 0.0)
        C = f.C.copy()
        for lobe in (_lobe(c), ~_lobe(c)):
            v = np.concatenate([np.where(lobe, r_in, 0.0), np.zeros(f.cam_gap.size)])
            C += (self.ring_radial + self.support_radial) * np.outer(v, v)
        return dataclasses.replace(f, C=C)

    @property
    def cam_in_fe(self) -> bool:
        """The full band FE carries the cam as unilateral contacts (with its as-assembled gap)."""
        return self.flex.cam_gap.size > 0

    def support_travel(self, force: float) -> NDArray:
        """The wave generator's inward travel (mm) at each lobe per cage position, at total lobe force ``force``."""
        F, T = self.radial.grid
        if force <= F[0]:
            return T[0] * (max(force, 0.0) / F[0])
        if force >= F[-1]:
            return T[-1] * (force / F[-1])
        i = int(np.searchsorted(F, force))
        f = (math.log(force) - math.log(F[i - 1])) / (math.log(F[i]) - math.log(F[i - 1]))
        return T[i - 1] + f * (T[i] - T[i - 1])


def _lobe(contacts: Contacts) -> NDArray:
    """Contacts of the lobe at +x (the other lobe is its mirror in the point)."""
    return contacts.point[:, 0] > 0.0


def annulus_torsion_stiffness(inner: float, outer: float, height: float, G_MPa: float) -> float:
    """In-plane torsion of an annulus, N mm/rad: shear tau = T / (2 pi r^2 h) gives
    d phi / d r = T / (2 pi G h r^3), so K = 4 pi G h / (1/a^2 - 1/b^2) (Timoshenko & Goodier, sec. 31)."""
    return 4.0 * math.pi * G_MPa * height / (inner ** -2 - outer ** -2)


def rim_green(design: Design, E_MPa: float, cup_stiffness: float, angles: NDArray, face: float | None = None
              ) -> NDArray:
    """Tangential compliance (mm/N) between points of the rim at polar ``angles``: the reduced band.

    The rim is a closed curved bar (EA = E face rim; ``face`` unset: band_width) on the cup as a
    tangential foundation k = K_cup / (2 pi R^3) per mm (the cup's torsional
    stiffness spread round the circumference). -EA u'' + k u = F delta on a loop
    of length L = 2 pi R has the Green's function
    u(s) = cosh(b (L/2 - |s|)) / (2 EA b sinh(b L / 2)), b = sqrt(k / EA)
    (bar on an elastic foundation, Hetenyi, Beams on Elastic Foundation, 1946, ch. II, taken periodic).
    """
    R = design.cam.R
    EA = E_MPa * (design.params.band_width if face is None else face) * design.rim_thickness
    k = cup_stiffness / (2.0 * math.pi * R ** 3)
    b = math.sqrt(k / EA)
    L = 2.0 * math.pi * R
    ds = R * np.abs(np.angle(np.exp(1j * (angles[:, None] - angles[None, :]))))
    return np.cosh(b * (0.5 * L - ds)) / (2.0 * EA * b * math.sinh(0.5 * b * L))


def cam_radial_compliance(design: Design, E_MPa: float, poisson: float, span_rad: float, max_edge_mm: float
                          ) -> float:
    """Inward travel per N (mm/N) of the printed cam's long-axis faces under two opposed loads
    spread over ``span_rad`` each side; the cam is held at its shaft bore (FE, solid plate)."""
    from ..geometry.cam import cam_outline, polar_radius

    p = design.params
    outline = cam_outline(design.cam, -0.5 * p.wall - p.clearance, segments=720)
    rs = 0.5 * p.shaft_diameter + p.shaft_fit
    a = np.linspace(0.0, 2.0 * math.pi, 96, endpoint=False)
    hole = rs * np.stack([np.cos(a), -np.sin(a)], -1)
    model = Elastic(mesh_polygons([outline, hole], [(0.0, 0.0)], max_edge_mm), E_MPa, poisson, p.band_width)
    pts = model.dof_points[model.boundary_nodes]
    r, ang = np.linalg.norm(pts, axis=1), np.arctan2(pts[:, 1], pts[:, 0])
    held = model.boundary_nodes[r < rs + 1e-6]
    K = model.K
    for d in ([1.0, 0.0], [0.0, 1.0]):
        K = K + normal_penalty(model, held, np.tile(d, (len(held), 1)), 1e3 * E_MPa * p.band_width)
    f = np.zeros(model.ndofs)
    r_long = float(polar_radius(design.cam, 0.0))
    rows = []
    for centre in (0.0, math.pi):
        near = np.abs(np.angle(np.exp(1j * (ang - centre)))) <= span_rad
        near &= r > 0.5 * r_long
        nodes = model.boundary_nodes[near]
        direction = -np.array([math.cos(centre), math.sin(centre)])
        row = patch_operator(model, nodes, direction)
        f += row.T.toarray()[:, 0]
        rows.append(row)
    u = splu(K).solve(f)
    return float(np.mean([(row @ u)[0] for row in rows]))

def _lobes(contacts: Contacts) -> supports.Lobes:
    """The lobe at +x's loaded teeth for the support: their band angles, weighted by their radial share."""
    lobe = _lobe(contacts) & (contacts.radial_in > 0.0)
    if not lobe.any():
        return supports.Lobes(np.zeros(1), np.ones(1))
    w = contacts.radial_in[lobe]
    return supports.Lobes(np.arctan2(contacts.point[lobe, 1], contacts.point[lobe, 0]), w / w.sum())


def lobe_ring_compliance(radius: float, EI: float, EA: float, lobes: supports.Lobes) -> float:
    """Outward travel (mm/N) of a free ring at a lobe's loads (force-weighted) under both lobes' loads
    of 1 N each (point-symmetric, so self-equilibrated): the Fourier ring of :func:`supports.ring_green`."""
    d = lobes.angles[:, None] - lobes.angles[None, :]
    G = supports.ring_green(radius, EI, EA, d) + supports.ring_green(radius, EI, EA, d + math.pi)
    return float(lobes.weights @ G @ lobes.weights)


@dataclass(frozen=True, eq=False)
class Radial:
    """A mesh's radial chain for one distribution of its lobe's load: the ring's travel per N, the
    wave generator, its travel table (lobe force N -> (positions, 2) mm), its secant per N of this mesh."""

    lobes: supports.Lobes
    ring: float
    support: supports.Support
    grid: tuple[NDArray, NDArray]
    secant: float


def radial_terms(design: Design, ring: tuple[float, float, float], cam_radial: float, engagement: float,
                 meshes: int, lobes: supports.Lobes) -> Radial:
    """The ring (radius, EI, EA) and the wave generator (:data:`SUPPORTS`) under a lobe load shared as
    ``lobes`` says; the secant taken where the ring and support alone would let the teeth skip."""
    p = design.params
    flex_mat = MATERIALS[p.material]
    ring_radial = lobe_ring_compliance(*ring, lobes)
    rim = design.rim_thickness
    support_of = SUPPORTS[type(wave_generator_of(p.bearing))]
    support = support_of(design, lobes, cam_radial, flex_mat.E_MPa * p.band_width * rim ** 3 / 12.0,
                         flex_mat.E_MPa * p.band_width * rim)
    # total lobe forces from a thousandth to ten times what the ring alone would let skip
    f_top = 10.0 * engagement * meshes / ring_radial
    grid = np.geomspace(1e-3 * f_top, f_top, 16)
    travel = np.array([support.travel(float(f)) for f in grid])
    sep = grid / meshes * ring_radial + travel.mean(axis=(1, 2))
    f_skip = float(np.interp(engagement, sep, grid))
    secant = float(np.mean(support.travel(f_skip))) / f_skip * meshes
    return Radial(lobes=lobes, ring=ring_radial, support=support, grid=(grid, travel), secant=secant)


def build_chain(design: Design, res: Resolution, full: bool, mesh: chain_mod.Mesh | None = None,
                meshes: int = 1) -> Chain:
    """Contacts, the band's flexibility (full FE or reduced) and every series compliance of one mesh
    (unset: the layout's first); ``meshes``: how many meshes load the one wave generator."""
    p = design.params
    mesh = layout_meshes(design)[0] if mesh is None else mesh
    flex_mat, ring_mat = MATERIALS[p.material], MATERIALS[str(p.structure_material)]
    if design.root_margin < 0.0:  # the band FE needs a rim under the teeth, as the parts do
        raise ParamError("h", design._root_message())
    contacts = first_contacts(design, 1.0, mesh.name, mesh.motion)
    if not len(contacts.tooth):
        raise ParamError("tooth", f"no flex tooth reaches the {mesh.name} spline within a quarter pitch of output "
                         "turn: nothing would carry torque")
    R, wall = design.cam.R, p.wall
    if mesh.hold is None:  # the cup's torsion (FE)
        cup_length = p.cup_length if p.cup_length is not None else 0.8 * p.df
        hold = springs.cup_torsion_stiffness(R, wall, cup_length, p.diaphragm, p.band_width, _clamp_radius(design),
                                             p.centre_hole, flex_mat.G_MPa, res.axisym)
    else:
        hold = mesh.hold
    bore = ring_bore(design, mesh.name, printed=True)
    teeth = p.zc if mesh.name == "circular" else p.zf
    first = int(np.argmin(contacts.beta))
    fs = band_mod.flex_sector(design, flex_mat.E_MPa, flex_mat.poisson, contacts.point[first],
                              contacts.normal[first], res.sector, face=mesh.face,
                              others=(contacts.point, contacts.normal))
    rs = band_mod.ring_sector(design, ring_mat.E_MPa, ring_mat.poisson, contacts.ring_point[first],
                              contacts.ring_normal[first], res.sector, face=mesh.face, bore=bore, teeth=teeth,
                              others=(contacts.ring_point, contacts.ring_normal))
    band = None
    if full:
        band = band_mod.band_model(design, flex_mat.E_MPa, flex_mat.poisson, hold, res.band, face=mesh.face)
        flex = band_mod.band_flexibility(band, contacts, band_mod.patch_radius(design),
                                         band_mod.assembled_gap(design, band.patch_angles))
    else:
        m = contacts.moment_arm
        n = len(m)
        G = rim_green(design, flex_mat.E_MPa, hold, np.arctan2(contacts.point[:, 1], contacts.point[:, 0]),
                      face=mesh.face)
        coupling = np.outer(m, m) / design.cam.R ** 2 * G
        flex = band_mod.Flexibility(a=-m, C=np.eye(n) / fs.stiffness + coupling, t_theta=0.0,
                                    t_lam=m.copy(), radial=np.eye(n) * fs.radial_compliance,
                                    radial_theta=np.zeros(n))
    # the ring and its housing: a printed elastic ring of housing_wall beyond the roots, ring_height tall
    bore_root = float(np.hypot(bore[:, 0], bore[:, 1]).max())
    t_ring, h_ring = p.housing_wall, mesh.ring_height
    E_ring = printed_modulus(ring_mat.E_MPa, RING_PART[mesh.name], t_ring, h_ring)
    ring = (bore_root + 0.5 * t_ring, E_ring * h_ring * t_ring ** 3 / 12.0, E_ring * h_ring * t_ring)
    band_ring = springs.ring_radial_compliance(R, design.rim_thickness, p.band_width, flex_mat.E_MPa)
    span = 0.5 * float(np.ptp(np.arctan2(contacts.point[_lobe(contacts), 1], contacts.point[_lobe(contacts), 0])))
    # the cam body at its printed modulus (rim of perimeters round sparse infill); coarse mesh: it is far stiffer
    cam_t = design.cam.long_radius - 0.5 * wall - 0.5 * p.shaft_diameter
    E_cam = printed_modulus(ring_mat.E_MPa, "wave_generator", cam_t, p.band_width)
    cam_radial = cam_radial_compliance(design, E_cam, ring_mat.poisson, max(span, 0.05),
                                       max(res.axisym * 3.0, p.df / 40.0))
    engagement = engagement_depth(design, mesh.name)
    bolt_radius = bore_root + 0.5 * t_ring
    body = annulus_torsion_stiffness(bore_root, bolt_radius, h_ring, E_ring / (2.0 * (1.0 + ring_mat.poisson)))
    radial = radial_terms(design, ring, cam_radial, engagement, meshes, _lobes(contacts))
    return Chain(mesh=mesh, contacts=contacts, flex=flex, ring_compliance=1.0 / rs.stiffness, radial=radial,
                 cam_radial=cam_radial, band_ring_radial=band_ring, ring_section=ring, meshes=meshes,
                 cam_clearance=max(p.cam_fit, 0.0) if wave_generator_of(p.bearing).sliding else 0.0, body_stiffness=body,
                 engagement=engagement, tooth_engagement=tooth_engagement(design, contacts.tooth, mesh.name),
                 friction=p.friction, flex_sector=fs, ring_sector=rs, cup_stiffness=hold, ring_modulus=E_ring,
                 band=band)


def _clamp_radius(design: Design) -> float:
    """Radius out to which the output flange holds the diaphragm (its bolt circle plus a bolt head), mm."""
    p = design.params
    if p.output_bolt_circle is not None:
        circle = p.output_bolt_circle
    else:
        circle = 0.5 * (p.centre_hole + p.df - p.wall)
    return 0.5 * circle + 0.5 * p.output_bolt_hole + 1.5



def state(chain: Chain, theta: float, start: band_mod.LoadState | None = None) -> band_mod.LoadState:
    """Load state at output rotation theta (rad), with the lobes' radial give.

    The separating force of each lobe pushes its flex teeth in (ring and wave-generator
    compliance: linear, in the contact operator). In the full model the band
    FE lifts off or closes the cam's as-assembled gap itself (unilateral cam
    contact); the reduced one lets the band first close the cam's radial
    clearance as a ring, min(F C_band, c), opening every contact of that lobe by
    the travel times its normal's radial part. ``start`` warm-starts the active set.
    """
    c = chain.contacts
    flex = chain.flex_radial
    guess = None if start is None else np.concatenate([start.forces, start.cam_forces]) > 0.0
    s = band_mod.solve_contacts(flex, c.gap_mm, chain.ring_compliance, theta, guess)
    if chain.cam_in_fe:
        return s
    lobes = [_lobe(c), ~_lobe(c)]
    r_in = np.maximum(c.radial_in, 0.0)
    offset = np.zeros(len(c.tooth))
    for _ in range(12):
        new = np.zeros(len(c.tooth))
        for lobe in lobes:
            force = float(np.sum(s.forces[lobe] * r_in[lobe]))
            new[lobe] = min(force * chain.band_ring_radial, chain.cam_clearance) * r_in[lobe]
        if np.allclose(new, offset, atol=1e-7):
            break
        offset = 0.5 * (offset + new)
        s = band_mod.solve_contacts(flex, c.gap_mm + offset, chain.ring_compliance, theta)
    return s


def all_forces(s: band_mod.LoadState) -> NDArray:
    """Tooth then cam contact forces of a state, the order of the flexibility's unknowns (N)."""
    return np.concatenate([s.forces, s.cam_forces])


@dataclass(frozen=True)
class Table:
    """Load states on a grid of output rotations from the first contact past ratcheting."""

    theta: NDArray
    torque: NDArray
    states: tuple[band_mod.LoadState, ...]

    def theta_at(self, torque: float) -> float:
        """Output rotation (rad) carrying ``torque`` (N mm): linear between grid states."""
        return float(np.interp(torque, self.torque, self.theta))

    def reached(self, metric: NDArray, limit: float) -> float:
        """Smallest torque (N mm) at which ``metric`` (one value per state) reaches ``limit``; inf if never."""
        hit = np.flatnonzero(metric >= limit)
        if not hit.size:
            return math.inf
        i = int(hit[0])
        if i == 0:
            return 0.0
        f = (limit - metric[i - 1]) / (metric[i] - metric[i - 1])
        return float(self.torque[i - 1] + f * (self.torque[i] - self.torque[i - 1]))

def load_table(chain: Chain, points: int = 121, meshes: int = 1) -> Table:
    """States from the first contact to 1.3 x the rotation at which the teeth would skip (every mesh
    taken to load the wave generator as this one does)."""
    lo = float(chain.contacts.beta.min())
    step = max(lo, 1e-3) * 0.25
    hi = lo + step

    def skip(st: band_mod.LoadState) -> bool:
        return float(np.mean(skip_margin(chain, st, (meshes - 1) * climbing_force(chain, st)))) >= 0.0

    while not skip(state(chain, hi)) and hi < 1.0:
        hi = lo + 2.0 * (hi - lo)
    theta = np.concatenate([[0.0], np.linspace(lo, lo + 1.3 * (hi - lo), points)])
    states: list[band_mod.LoadState] = []
    for t in theta:
        states.append(state(chain, t, states[-1] if states else None))
    torque = np.maximum.accumulate(np.array([st.torque for st in states]))
    return Table(theta=theta, torque=torque, states=tuple(states))


def separation(chain: Chain, s: band_mod.LoadState, other_force: float = 0.0) -> NDArray:
    """Radial travel (mm) pushing the loaded flex teeth out of the ring at a load state, per cage
    position (the worse lobe at each); ``other_force``: the other meshes' lobe force on the same
    wave generator (N)."""
    force = climbing_force(chain, s)
    squeeze = chain.flex.radial @ all_forces(s)  # the band's own inward give under the contact forces
    local = float(np.max(np.where(s.forces > 0.0, squeeze, 0.0))) if s.forces.size else 0.0
    # the full FE closes the cam's gap itself; the reduced band closes it as a ring
    loosen = 0.0 if chain.cam_in_fe else min(force * chain.band_ring_radial, chain.cam_clearance)
    travel = chain.support_travel(force + other_force).max(axis=1)
    return force * chain.ring_radial + travel + max(local, 0.0) + loosen


def separating_force(chain: Chain, s: band_mod.LoadState) -> float:
    """Inward radial force (N) of the lobe at +x's teeth on the flex."""
    lobe = _lobe(chain.contacts)
    return float(np.sum(s.forces[lobe] * np.maximum(chain.contacts.radial_in[lobe], 0.0)))


def climbing_force(chain: Chain, s: band_mod.LoadState) -> float:
    """The lobe's separating force as the teeth climb out (N): flank friction, mu times the normal force
    along the flank, resists each loaded tooth sliding in, so it takes mu |n . e_theta| off each radial part
    (Coulomb; the flank's tangent has the radial part |n . e_theta| of a unit normal n)."""
    c = chain.contacts
    lobe = _lobe(c)
    r = np.maximum(c.radial_in[lobe], 0.0)
    along = np.sqrt(np.maximum(1.0 - c.radial_in[lobe] ** 2, 0.0))
    return float(np.sum(s.forces[lobe] * np.maximum(r - chain.friction * along, 0.0)))


def engagement_left(chain: Chain, s: band_mod.LoadState) -> float:
    """The engagement (mm) the lobe's loaded teeth have left, force-weighted: what they must be pushed in by
    to skip (the long axis's full depth before any tooth carries load)."""
    lobe = _lobe(chain.contacts) & (s.forces > 0.0)
    if not lobe.any():
        return chain.engagement
    return float(np.average(chain.tooth_engagement[lobe], weights=s.forces[lobe]))


def skip_margin(chain: Chain, s: band_mod.LoadState, other_force: float = 0.0) -> NDArray:
    """How far (mm) the loaded teeth are pushed in beyond the engagement they have left, per cage position:
    they skip where it reaches 0."""
    return separation(chain, s, other_force) - engagement_left(chain, s)


def twist(chain: Chain, table: Table, torque: float) -> float:
    """Elastic output twist (rad) of one mesh from its first tooth contact: band rotation past it plus the ring body."""
    return table.theta_at(torque) - float(chain.contacts.beta.min()) + torque / chain.body_stiffness


def flank_steepening(design: Design, chain: Chain, s: band_mod.LoadState) -> flank_mod.Steepening:
    """The lobe's flank under push-in, from 0 to the engagement the loaded teeth have left
    (:func:`fourarc.rating.flank.steepening`: the loaded teeth slide out along the printed ring flanks,
    which steepen towards the ring teeth's tips), weighted by the forces of state ``s``."""
    c = chain.contacts
    lobe = _lobe(c) & (s.forces > 0.0)
    left = engagement_left(chain, s)
    if not lobe.any():
        return flank_mod.Steepening(np.array([0.0, left]), np.ones(2), np.zeros(2), design.cam.R)
    return flank_mod.steepening(ring_bore(design, chain.mesh.name, printed=True), c.ring_point[lobe],
                                -c.ring_normal[lobe], s.forces[lobe], chain.tooth_engagement[lobe], left,
                                chain.friction, band_mod.patch_radius(design))


def _holding(table: Table, force: NDArray, separation: NDArray) -> Callable[[float, float], float]:
    """torque_at(u, r) of :func:`fourarc.rating.flank.peak_holding` from one mesh's load table: the lobe force
    that pushes the teeth in by u (the table's separation against its lobe force), taken r times as easily
    per unit torque, and the torque at which the base flank makes that force over r."""
    F = np.maximum.accumulate(np.maximum(force, 0.0))
    S = np.maximum.accumulate(separation)
    T = table.torque

    def torque_at(u: float, r: float) -> float:
        if u > S[-1]:
            return math.inf
        return float(np.interp(float(np.interp(u, S, F)) / r, F, T))

    return torque_at


@dataclass(frozen=True, eq=False)
class Drive:
    """Every mesh of the layout with its load table; the meshes are in series and carry the same torque.
    ``steepening``: per mesh, :func:`flank_steepening`'s push-ins and force ratios (None: a constant flank)."""

    chains: tuple[Chain, ...]
    tables: tuple[Table, ...]
    steepening: tuple[flank_mod.Steepening, ...] | None = None

    def twist(self, torque: float) -> float:
        """Output twist (rad): the meshes' twists added (in series), each with the extra slide of its loaded
        teeth along their steepening flanks (:meth:`climb_twist`)."""
        linear = sum(twist(c, t, torque) for c, t in zip(self.chains, self.tables))
        if self.steepening is None:
            return linear
        return linear + sum(self.climb_twist(i, torque) for i in range(len(self.chains)))

    @cached_property
    def _climb(self) -> list[tuple[NDArray, NDArray, NDArray]]:
        """Per mesh: the holdable torque's rising branch T(u), its push-ins u, and the linear separation at
        each table state (mean over cage positions)."""
        out = []
        for i, (c, t) in enumerate(zip(self.chains, self.tables)):
            st = self.steepening[i]
            sep = self.separations(i).mean(axis=1)
            at = _holding(t, self.lobe_forces[i], sep)
            T = np.array([at(float(u), float(r)) if r > 0.0 else math.inf for u, r in zip(st.pushes, st.ratio)])
            T[0] = 0.0
            finite = np.isfinite(T)
            end = int(np.flatnonzero(~finite)[0]) if not finite.all() else T.size
            k = int(np.argmax(T[:end])) + 1
            out.append((np.maximum.accumulate(T[:k]), st.pushes[:k], np.maximum.accumulate(sep)))
        return out

    def climb_twist(self, i: int, torque: float) -> float:
        """Mesh i's twist (rad) beyond the linear model's at ``torque``: pushed in by u(T) (the holdable torque's
        rising branch; its peak's push beyond it), the loaded teeth slide along their flanks by the integral of
        rho du, where the linear operator slid them by rho(0) times its own separation."""
        T, u, sep = self._climb[i]
        st = self.steepening[i]
        held = min(torque, float(T[-1]))  # past the peak the teeth skip: the twist is the peak's
        push = float(np.interp(held, T, u))
        linear = float(np.interp(held, self.tables[i].torque, sep))
        return max(st.slide(push) - float(st.slope[0]) * min(linear, push), 0.0) / st.radius

    @cached_property
    def lobe_forces(self) -> list[NDArray]:
        """Per mesh, its lobe's separating force as the teeth climb (N) at each state of its table."""
        return [np.array([climbing_force(c, st) for st in t.states]) for c, t in zip(self.chains, self.tables)]

    def lobe_force(self, i: int, torque: float) -> float:
        """Mesh i's lobe separating force (N) at ``torque`` (N mm)."""
        return float(np.interp(torque, self.tables[i].torque, self.lobe_forces[i]))

    def separations(self, i: int) -> NDArray:
        """Mesh i's separation (mm) at each of its states (rows) and cage position (columns), the other
        meshes' lobe forces at the same torque on the same wave generator."""
        return self._separations[i]

    @cached_property
    def _separations(self) -> list[NDArray]:
        out = []
        for i, (c, t) in enumerate(zip(self.chains, self.tables)):
            others = [j for j in range(len(self.chains)) if j != i]
            out.append(np.array([separation(c, st, sum(self.lobe_force(j, T) for j in others))
                                 for st, T in zip(t.states, t.torque)]))
        return out

    def margins(self, i: int) -> NDArray:
        """Mesh i's :func:`skip_margin` (mm) at each state (rows) and cage position (columns)."""
        t = self.tables[i]
        left = np.array([engagement_left(self.chains[i], st) for st in t.states])
        return self.separations(i) - left[:, None]

    @cached_property
    def ratcheting_by_position(self) -> NDArray:
        """The skip torque (N mm) at each cage position: the first mesh whose loaded teeth are pushed in by
        the engagement they have left."""
        per_mesh = []
        for i, (c, t) in enumerate(zip(self.chains, self.tables)):
            if self.steepening is None:
                margin = self.margins(i)
                per_mesh.append([t.reached(margin[:, k], 0.0) for k in range(margin.shape[1])])
                continue
            sep, force = self.separations(i), self.lobe_forces[i]
            st = self.steepening[i]
            per_mesh.append([flank_mod.peak_holding(st.pushes, st.ratio, _holding(t, force, sep[:, k]))
                             for k in range(sep.shape[1])])
        return np.min(np.array(per_mesh), axis=0)

    @property
    def ratcheting(self) -> float:
        """Ratcheting torque (N mm), averaged over the cage's positions through a turn."""
        return float(np.mean(self.ratcheting_by_position))

    def reached(self, metric: Callable[[Chain, Table], NDArray], limit: float) -> float:
        """Smallest torque (N mm) at which any mesh's ``metric(chain, table)`` reaches ``limit``."""
        return min(t.reached(metric(c, t), limit) for c, t in zip(self.chains, self.tables))

    def state_at(self, torque: float) -> list[band_mod.LoadState]:
        return [state(c, t.theta_at(torque)) for c, t in zip(self.chains, self.tables)]


def build_drive(design: Design, res: Resolution, full: bool) -> Drive:
    """Every mesh of the design's layout, built and tabulated. The radial terms are first taken for the
    lobe's load shared by the geometric radial parts of every contact, then once more for the teeth that
    carry it at the skip (the ring and the balls see where the load really is)."""
    meshes = layout_meshes(design)
    chains = tuple(build_chain(design, res, full, m, len(meshes)) for m in meshes)
    drive = Drive(chains=chains, tables=tuple(load_table(c, meshes=len(meshes)) for c in chains))
    at = min(drive.ratcheting, float(drive.tables[0].torque[-1]))
    chains = tuple(c.loaded_as(s, design) for c, s in zip(chains, drive.state_at(at)))
    drive = Drive(chains=chains, tables=tuple(load_table(c, meshes=len(meshes)) for c in chains))
    at = min(drive.ratcheting, float(drive.tables[0].torque[-1]))
    steep = tuple(flank_steepening(design, c, s) for c, s in zip(chains, drive.state_at(at)))
    return dataclasses.replace(drive, steepening=steep)


@dataclass(frozen=True)
class Rating:
    """The rating's figures (see :func:`summary`); torques in N mm inside, N m in the summary.
    ``chain`` is the first mesh's (the circular spline's), ``drive`` every mesh's."""

    chain: Chain
    criteria_rated: dict[str, float]
    criteria_peak: dict[str, float]
    rated: float
    peak: float
    limited_by: str
    peak_limited_by: str
    values: dict[str, Any] = field(default_factory=dict)
    drive: Drive | None = None


def rim_deformation_stress(design: Design, mat: Material) -> tuple[float, float]:
    """Rim bending stress from the cam (amplitude, mean), MPa: E times the strains
    (t/2)|1/R_arc - 1/R| of arcs AB and BC (curved beam), alternating as the wave passes."""
    r = design.results()
    a, b = r["strain_arc_AB"], r["strain_arc_BC"]
    return mat.E_MPa * 0.5 * (a + b), mat.E_MPa * 0.5 * abs(a - b)

def rate(design: Design, fast: bool = False, convergence: bool = True) -> dict[str, Any]:
    """The ``fourarc rate --json`` object for a design (``fast``: the reduced band)."""
    return rate_with_model(design, fast, convergence)[0]


def rate_with_model(design: Design, fast: bool = False, convergence: bool = True) -> tuple[dict[str, Any], Rating]:
    """The JSON object and the :class:`Rating` behind it (for pictures). The reduced band runs on one BLAS
    thread: its products are small, and a second thread only spins (0.4 s of CPU on the default design,
    no wall time saved; the same floats)."""
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1 if fast else None, user_api="blas"):
        return _rate_with_model(design, fast, convergence)


def _rate_with_model(design: Design, fast: bool, convergence: bool) -> tuple[dict[str, Any], Rating]:
    res = FAST if fast else FULL
    rating = _rate(design, res, full=not fast)
    out = summary(design, rating)
    if not fast:
        out["reduced_check"] = reduced_check(design, rating)
    if convergence:
        finer = _rate(design, res.refined(), full=not fast)
        out["mesh_convergence"] = {
            "K1": _rel(finer.values["K1"], rating.values["K1"]),
            "ratcheting_torque": _rel(finer.values["ratcheting"], rating.values["ratcheting"]),
            "secant_stiffness": _rel(*(_secant(r.drive)[0] or math.nan for r in (finer, rating))),
            "rated_torque": _rel(finer.rated, rating.rated),
            "repeated_peak_torque": _rel(finer.values["repeated_peak"], rating.values["repeated_peak"]),
            "momentary_torque": _rel(finer.peak, rating.peak),
            "efficiency": _rel(finer.values["efficiency"], rating.values["efficiency"]),
            # per newton: sharp printed root corners make these mesh-dependent (a stress singularity)
            "tooth_root_stress_flex": _rel(finer.chain.flex_sector.root_stress_per_N,
                                           rating.chain.flex_sector.root_stress_per_N),
            # every ring's (the pancake's dynamic spline too: its root sets the momentary torque of pancake_30)
            **{f"tooth_root_stress_{c.mesh.name}": _rel(f.ring_sector.root_stress_per_N, c.ring_sector.root_stress_per_N)
               for c, f in zip(rating.drive.chains, finer.drive.chains)},
        }
    return out, rating


@dataclass(frozen=True)
class StressField:
    """Von Mises stress (MPa) per triangle at rated torque, for a picture: nodes (n, 2) mm, triangles (m, 3)."""

    nodes: NDArray
    triangles: NDArray
    von_mises: NDArray
    what: str


def stress_field(rating: Rating) -> StressField:
    """The band FE's stress at rated torque (full model), or the loaded flex sector per its largest force."""
    chain, s = rating.chain, rating.values["state"]
    if chain.band is not None and chain.flex.basis_lam is not None:
        u = chain.flex.basis_theta * s.theta + chain.flex.basis_lam @ all_forces(s)
        model, what = chain.band.model, "band FE at rated torque (load only)"
    else:
        model = chain.flex_sector.model
        u = chain.flex_sector.displacement * (float(s.forces.max()) if s.forces.size else 0.0)
        what = "flex tooth sector at the largest tooth force"
    vm, _, _ = model.stresses(u)
    return StressField(nodes=model.mesh.p.T.copy(), triangles=model.mesh.t.T.copy(), von_mises=vm, what=what)

def reduced_check(design: Design, full: Rating) -> dict[str, float | None]:
    """The reduced band (sector tooth stiffness + curved-bar rim) against the full band FE, on the
    same torques: secant stiffness to T1 and T2, the ratcheting torque, the largest tooth force and the
    efficiency at T2."""
    red = build_drive(design, FAST, full=False)
    fd = full.drive
    T1, T2 = full.values["T1"], full.values["T2"]
    out: dict[str, float | None] = {}
    for name, T in (("K_T1", T1), ("K_T2", T2)):
        r, f = T / red.twist(T), T / fd.twist(T)
        out[f"{name}_full_Nm_per_rad"], out[f"{name}_reduced_Nm_per_rad"] = f / 1000.0, r / 1000.0
        out[f"{name}_rel"] = _rel(r, f)
    out["ratcheting_rel"] = _rel(red.ratcheting, full.values["ratcheting"])
    f_red = max(float(s.forces.max()) for s in red.state_at(T2))
    f_full = max(float(s.forces.max()) for s in fd.state_at(T2))
    out["max_tooth_force_T2_rel"] = _rel(f_red, f_full)
    # the running efficiency at T2, both bands on the same torque and loss terms
    pre, out_power = full.values["preload"], T2 / design.results()["ratio"]
    etas = [losses_mod.efficiency(out_power, power_losses(design, d, d.state_at(T2), pre, design.params.friction))
            for d in (red, fd)]
    out["efficiency_T2_rel"] = _rel(*etas)
    return out


def _rel(a: float, b: float) -> float | None:
    if not (math.isfinite(a) and math.isfinite(b)) or b == 0:
        return None
    return round(abs(a - b) / abs(b), 5)

def _fmax(table: Table) -> NDArray:
    return np.array([float(st.forces.max()) if st.forces.size else 0.0 for st in table.states])


def _at_teeth(table: Table, per_N: NDArray) -> NDArray:
    """Largest stress (MPa) over the loaded teeth at each state: each tooth's force times the stress per N
    of a load at its own contact point (issue 24 item 7: not the first tooth's)."""
    return np.array([float(np.max(st.forces * per_N)) if st.forces.size else 0.0 for st in table.states])


def _rate(design: Design, res: Resolution, full: bool) -> Rating:
    p = design.params
    drive = build_drive(design, res, full)
    chain = drive.chains[0]
    flex_mat, ring_mat = MATERIALS[p.material], MATERIALS[str(p.structure_material)]
    hot_f, hot_r = flex_mat.hot_derating, ring_mat.hot_derating
    sig_a0, sig_m0 = rim_deformation_stress(design, flex_mat)
    ratchet = drive.ratcheting

    def goodman_of(sector: band_mod.SectorResult, cycles: float = 1e7) -> Callable[[Any], Any]:
        def g(force: NDArray | float) -> NDArray | float:
            sig_t = np.asarray(force) * sector.rim_stress_per_N
            sa, sm = sig_a0 + 0.5 * sig_t, sig_m0 + 0.5 * sig_t
            return 1.0 / (sa / (flex_mat.fatigue_MPa(cycles) * hot_f) + sm / (flex_mat.ultimate_MPa * hot_f))
        return g

    def flex_root(c: Chain, t: Table) -> NDArray:
        return _at_teeth(t, c.flex_sector.root_at)

    def ring_root(name: str) -> Callable[[Chain, Table], NDArray]:
        return lambda c, t: _at_teeth(t, c.ring_sector.root_at) if c.mesh.name == name else np.zeros(len(t.states))

    def rim_force(c: Chain, t: Table) -> NDArray:
        """The force that, at the first tooth's rim stress per N, gives the loaded teeth's largest rim stress."""
        return _at_teeth(t, c.flex_sector.rim_at) / c.flex_sector.rim_stress_per_N

    def fatigue(cycles: float) -> Callable[[Chain, Table], NDArray]:
        return lambda c, t: -goodman_of(c.flex_sector, cycles)(rim_force(c, t))

    def rim_static(c: Chain, t: Table) -> NDArray:
        return sig_a0 + sig_m0 + _at_teeth(t, c.flex_sector.rim_at)

    rings = [c.mesh.name for c in drive.chains]
    cup = layout_of(p.layout).meshes == 1  # one mesh: its torque runs through the cup wall (buckling)
    buckle = math.inf
    if cup:
        cup_length = p.cup_length if p.cup_length is not None else 0.8 * p.df
        buckle = springs.torsional_buckling_torque(design.cam.R, p.wall, cup_length, flex_mat.E_MPa * hot_f,
                                                   flex_mat.poisson)

    def criteria(kind: str, flex_limit: float, ring_limit: float, cycles: float | None) -> dict[str, float]:
        sf = SAFETY[kind]
        out = {"flex_tooth_root": drive.reached(flex_root, flex_limit / sf["tooth_root"])}
        for name in rings:
            out[f"{name}_tooth_root"] = drive.reached(ring_root(name), ring_limit / sf["tooth_root"])
        if cycles is None:
            out["rim_static"] = drive.reached(rim_static, flex_mat.yield_MPa * hot_f / sf["rim_static"])
        else:
            out["rim_fatigue"] = drive.reached(fatigue(cycles), -sf["rim_fatigue"])
        out["ratcheting"] = ratchet / sf["ratcheting"]
        if cup:  # the pancake has no cup to buckle
            out["buckling"] = buckle / sf["buckling"]
        return out

    n_q = REPEATED_PEAK_CYCLES
    rated = criteria("rated", flex_mat.fatigue_1e7_MPa * hot_f, ring_mat.fatigue_1e7_MPa * hot_r, 1e7)
    repeated = criteria("repeated_peak", flex_mat.fatigue_MPa(n_q) * hot_f, ring_mat.fatigue_MPa(n_q) * hot_r, n_q)
    peak = criteria("peak", flex_mat.yield_MPa * hot_f, ring_mat.yield_MPa * hot_r, None)
    rated_by = min(rated, key=lambda k: rated[k])
    repeated_by = min(repeated, key=lambda k: repeated[k])
    peak_by = min(peak, key=lambda k: peak[k])
    t_rated = rated[rated_by]
    t_repeated = max(repeated[repeated_by], t_rated)
    t_peak = max(peak[peak_by], t_repeated)
    values = _figures(design, drive, t_rated, t_peak, goodman_of(chain.flex_sector), sig_a0, sig_m0)
    return Rating(chain=chain, criteria_rated=rated, criteria_peak=peak, rated=t_rated, peak=t_peak,
                  limited_by=rated_by, peak_limited_by=peak_by, drive=drive,
                  values={**values, "ratcheting": ratchet, "buckling": buckle, "repeated_peak": t_repeated,
                          "repeated_peak_by": repeated_by, "criteria_repeated": repeated})


def _figures(design: Design, drive: Drive, t_rated: float, t_peak: float, goodman: Any,
             sig_a0: float, sig_m0: float) -> dict[str, Any]:
    p = design.params
    chain, table = drive.chains[0], drive.tables[0]
    t_ref = t_rated if t_rated > 0 else t_peak
    T1, T2 = T1_FRACTION * t_ref, T2_FRACTION * t_ref
    t_top = max(t_peak, 1.05 * T2)
    phi1, phi2, phi3 = drive.twist(T1), drive.twist(T2), drive.twist(t_top)
    K1, K2, K3 = T1 / phi1, (T2 - T1) / (phi2 - phi1), (t_top - T2) / (phi3 - phi2)
    curve = [[round(t / 1000.0, 6), round(math.degrees(drive.twist(t)) * 60.0, 5) if t > 0 else 0.0]
             for t in np.linspace(0.0, t_top, 21)]
    backlash = sum(c.contacts.backlash_rad + first_contacts(design, -1.0, c.mesh.name, c.mesh.motion).backlash_rad
                   for c in drive.chains)
    lost = backlash + 2.0 * drive.twist(LOST_MOTION_FRACTION * t_ref)
    states = drive.state_at(t_ref)
    s_r = states[0]

    def fmax(st: band_mod.LoadState) -> float:
        return float(st.forces.max()) if st.forces.size else 0.0

    loaded = sum(int((st.forces > 1e-6 * max(fmax(st), 1e-12)).sum()) for st in states)
    f_top = max(fmax(st) for st in states)
    sig_t = f_top * chain.flex_sector.rim_stress_per_N
    # the cam spreads the band's long axis by delta/2 (+ the cam's preload) each side: a ring under two opposed
    # loads; at zero torque the tooth contacts carry nothing (rigid: a preload within the flank gap)
    preload = (design.wave_cam.long_radius - design.cam.R) / springs.ring_radial_compliance(
        design.cam.R, design.rim_thickness, p.band_width, MATERIALS[p.material].E_MPa)
    ratio = design.results()["ratio"]
    out_power = t_ref / ratio
    running = power_losses(design, drive, states, preload, p.friction)
    static = power_losses(design, drive, states, preload, p.static_friction)
    efficiency = losses_mod.efficiency(out_power, running)
    # drag at zero torque: the wave generator on the spreading preload and the meshes' interference, teeth on the latter
    drag = sum(power_losses(design, drive, None, preload, p.friction).values())
    roots = {c.mesh.name: float(np.max(st.forces * c.ring_sector.root_at, initial=0.0))
             for c, st in zip(drive.chains, states)}
    return {
        "K1": K1, "K2": K2, "K3": K3, "T1": T1, "T2": T2, "curve": curve,
        "backlash_rad": backlash, "lost_motion_rad": lost, "teeth_loaded": loaded,
        "max_tooth_force": f_top,
        "root_flex": max(float(np.max(st.forces * c.flex_sector.root_at, initial=0.0))
                         for c, st in zip(drive.chains, states)),
        "root_circular": roots["circular"], "root_rings": roots,
        "rim_deformation": sig_a0 + sig_m0, "rim_torque": sig_t, "fatigue_safety": float(goodman(f_top)),
        "drag": drag, "efficiency": efficiency, "losses": running, "out_power": out_power,
        "efficiency_static": losses_mod.efficiency(out_power, static), "state": s_r, "preload": preload, "table": table,
        "wave_generator": wave_generator(design, drive, states, preload),
        "cam_contact": cam_contact(chain, table, s_r),
    }


def power_losses(design: Design, drive: Drive, states: list[band_mod.LoadState] | None, preload: float,
                 mu: float, interference: float | None = None,
                 tan_delta: float = losses_mod.LOSS_TANGENT) -> dict[str, float]:
    """Each loss (N mm per radian of the wave generator) at the load states ``states`` (one per mesh; None: no
    torque), friction ``mu`` at the teeth and a sliding cam (:mod:`fourarc.rating.losses`): tooth sliding, the
    meshes' designed interference on their teeth, the wave generator on its lobe load, the flex's hysteresis.
    ``interference`` (mm; unset: ``mesh_interference``) and ``tan_delta`` override the design's."""
    p = design.params
    fit = p.mesh_interference if interference is None else interference
    flex_mat = MATERIALS[p.material]
    wg = wave_generator_of(p.bearing)
    tooth = wedge = lobe_load = 0.0
    for i, c in enumerate(drive.chains):
        cc = c.contacts
        speeds = sliding_speeds(design, cc, 1.0, c.mesh.name, c.mesh.ring_turn)
        interference = losses_mod.interference_force(fit, c.ring_radial, c.support_radial)
        st = None if states is None else states[i]
        forces = st.forces if st is not None else np.zeros(len(cc.tooth))
        tooth += losses_mod.tooth_sliding(mu, forces, speeds)
        # the interference wedges the teeth that carry load, or at no torque the first to touch
        carrying = forces if forces.any() else np.where(cc.beta <= cc.beta.min() + 1e-9, 1.0, 0.0)
        wedge += losses_mod.interference_sliding(mu, interference, carrying, speeds, cc.radial_in)
        lobe_load += interference + (separating_force(c, st) if st is not None else 0.0)
    load = preload + lobe_load
    r_long = design.cam.long_radius
    if wg.rolling:
        from .balls import rolling_contacts

        groove, bore, ball_r, path = rolling_contacts(design, load)
        mu_wg = sum(losses_mod.ball_rolling_coefficient(a, ball_r, tan_delta) for a in (groove, bore))
        r_long = path
    else:
        mu_wg = mu if wg.sliding else BALL_BEARING_FRICTION
    sig_a, _ = rim_deformation_stress(design, flex_mat)
    volume = 2.0 * math.pi * design.cam.R * design.rim_thickness * p.band_width
    return {"teeth": tooth, "interference": wedge, "wave_generator": 2.0 * mu_wg * load * r_long,
            "flex_hysteresis": losses_mod.flex_hysteresis(flex_mat.E_MPa, sig_a / flex_mat.E_MPa, volume, tan_delta)}


def wave_generator(design: Design, drive: Drive, states: list[band_mod.LoadState], preload: float
                   ) -> dict[str, Any]:
    """What limits the wave generator at a load state (rated torque), at :data:`INPUT_RPM`.

    Radial load per lobe: the band's spreading preload plus every mesh's separating force.
    Printed cam: the mean pressure of that load on the face ``band_width`` times the arc of
    the lobe's loaded teeth (at least one pitch), the sliding speed of the cam's long
    axis under the band, their product PV against :data:`~fourarc.params.materials.PV_LIMIT_PETG`;
    the full model adds the largest cam-patch pressure of the band FE. Balls: the most loaded ball
    from the flex ring on the discrete balls (:mod:`fourarc.rating.supports`) and its Hertz stress.
    A 618xx bearing: its radial load only (no dynamic load rating is in ``params/bearings.py`` yet, so no L10).
    """
    p = design.params
    chain, s = drive.chains[0], states[0]
    c = chain.contacts
    lobe = _lobe(c)
    load = preload + sum(separating_force(ch, st) for ch, st in zip(drive.chains, states))
    out: dict[str, Any] = {"input_rpm": INPUT_RPM, "radial_load_per_lobe_N": round(load, 3),
                           "support": chain.support.what}
    wave_generator = wave_generator_of(p.bearing)
    if wave_generator.rolling:  # the rolling wave generator: ball load and Hertz stress (rating/balls.py)
        from .balls import rate_balls

        return {**out, **rate_balls(design, load, chain.support.reactions(load) if load > 0 else None)}
    if not wave_generator.sliding:  # a 618xx
        out.update({"bearing": p.bearing, "L10_h": None,
                    "note": "no dynamic load rating C for the 618xx series in params/bearings.py"})
        return out
    loaded = lobe & (s.forces > 0.0)
    ang = np.arctan2(c.point[loaded, 1], c.point[loaded, 0]) if loaded.any() else np.zeros(1)
    arc = design.cam.R * max(float(np.ptp(ang)), 2.0 * math.pi / p.zf)
    pressure = load / (p.band_width * arc)
    speed = 2.0 * math.pi * INPUT_RPM / 60.0 * design.cam.long_radius / 1000.0  # m/s
    out.update({"mean_pressure_MPa": round(pressure, 4), "sliding_speed_m_per_s": round(speed, 4),
                "pv_MPa_m_per_s": round(pressure * speed, 4), "pv_limit_MPa_m_per_s": PV_LIMIT_PETG,
                "pv_ratio": round(pressure * speed / PV_LIMIT_PETG, 3),
                "input_rpm_at_pv_limit": round(INPUT_RPM * PV_LIMIT_PETG / (pressure * speed), 1) if pressure > 0 else None})
    if chain.cam_in_fe and s.cam_forces.size:
        patch = 2.0 * math.pi / s.cam_forces.size * chain.band.inner_radius
        peak = float(s.cam_forces.max()) / (p.band_width * patch)
        out["peak_patch_pressure_MPa"] = round(peak, 4)
        out["peak_pv_MPa_m_per_s"] = round(peak * speed, 4)
    return out


def cam_contact(chain: Chain, table: Table, at: band_mod.LoadState) -> dict[str, Any] | None:
    """Where the band bears on the cam at a load state (full model), and how the active set converged.

    Arcs are runs of patches pushing on the band, as [from, to] polar angles (deg, band frame,
    0 on the +x long axis); ``extent_deg`` their total. Over the whole torque table:
    the most pivot rounds one solve took, how many fell back to NNLS, the largest
    complementarity residual (relative to the largest entry of the problem's gap vector, load term included).
    """
    flex = chain.flex
    if not chain.cam_in_fe:
        return None
    n = flex.cam_gap.size
    width = 360.0 / n
    on = at.cam_forces > 1e-9 * max(float(at.cam_forces.max(initial=0.0)), 1e-300)
    arcs: list[list[float]] = []
    if on.any() and not on.all():
        first = int(np.flatnonzero(~on)[0])  # start the walk just after a lifted patch
        order = (np.arange(n) + first) % n
        run: list[int] = []
        for i in list(order) + [order[0]]:
            if on[i]:
                run.append(int(i))
            elif run:
                a0 = run[0] * width - 0.5 * width
                arcs.append([round((a0 + 180.0) % 360.0 - 180.0, 1), round((a0 + len(run) * width + 180.0) % 360.0 - 180.0, 1)])
                run = []
    elif on.all():
        arcs = [[-180.0, 180.0]]
    rounds = np.array([st.pivots for st in table.states])
    return {
        "patches": n, "patch_deg": round(width, 3),
        "patches_in_contact": int(on.sum()), "extent_deg": round(float(on.sum()) * width, 1), "arcs_deg": arcs,
        "force_N": round(float(at.cam_forces.sum()), 3),
        "as_assembled_gap_mm": {"min": round(float(flex.cam_gap.min()), 5), "max": round(float(flex.cam_gap.max()), 5)},
        "active_set": {"solves": int(rounds.size), "max_rounds": int(rounds.max(initial=0)),
                       "nnls_fallbacks": int(np.sum(rounds > band_mod.LCP_ROUNDS)),
                       "max_residual": float(max((st.residual for st in table.states), default=0.0))},
    }



def summary(design: Design, rating: Rating) -> dict[str, Any]:
    """The JSON object (torques N m, stiffness N m/rad, angles arcmin, stresses MPa, forces N)."""
    v = rating.values
    arcmin = 60.0 * 180.0 / math.pi

    def nm(x: float) -> float | None:
        return round(x / 1000.0, 5) if math.isfinite(x) else None

    chain = rating.chain
    drive = rating.drive
    by_pos = drive.ratcheting_by_position
    secant = _secant(drive)
    return {
        "model": "full" if chain.band is not None else "fast",
        "layout": str(design.params.layout), "meshes": [c.mesh.name for c in drive.chains],
        "torque_twist": v["curve"],
        "stiffness_Nm_per_rad": {"K1": round(v["K1"] / 1000.0, 3), "K2": round(v["K2"] / 1000.0, 3),
                                 "K3": round(v["K3"] / 1000.0, 3), "T1_Nm": nm(v["T1"]), "T2_Nm": nm(v["T2"])},
        "backlash_arcmin": round(v["backlash_rad"] * arcmin, 4),
        "lost_motion_arcmin": round(v["lost_motion_rad"] * arcmin, 4),
        "teeth_loaded": v["teeth_loaded"],
        "max_tooth_force_N": round(v["max_tooth_force"], 3),
        "tooth_root_stress_MPa": {"flex": round(v["root_flex"], 3),
                                  **{k: round(x, 3) for k, x in v["root_rings"].items()}},
        "rim_stress_MPa": {"from_deformation": round(v["rim_deformation"], 3),
                           "from_torque": round(v["rim_torque"], 3)},
        "fatigue_safety": round(v["fatigue_safety"], 3),
        "ratcheting_torque_Nm": nm(v["ratcheting"]),
        "ratcheting_by_cage_position_Nm": {"positions": int(by_pos.size), "min": nm(float(by_pos.min())),
                                           "max": nm(float(by_pos.max()))},
        "buckling_torque_Nm": nm(v["buckling"]),  # None: a pancake has no cup
        "rated_torque_Nm": nm(rating.rated),
        "peak_torque_Nm": nm(rating.peak),
        "limited_by": rating.limited_by,
        "peak_limited_by": rating.peak_limited_by,
        "repeated_peak_torque_Nm": nm(v["repeated_peak"]),
        "repeated_peak_limited_by": v["repeated_peak_by"],
        "momentary_torque_Nm": nm(rating.peak),
        "repeated_peak_cycles": REPEATED_PEAK_CYCLES,
        "wave_generator": v["wave_generator"],
        "criteria_Nm": {"rated": {k: nm(x) for k, x in rating.criteria_rated.items()},
                        "repeated_peak": {k: nm(x) for k, x in v["criteria_repeated"].items()},
                        "peak": {k: nm(x) for k, x in rating.criteria_peak.items()}},
        "safety_factors": SAFETY,
        "drag_torque_Nm": round(v["drag"] / 1000.0, 5),
        "efficiency": round(v["efficiency"], 4),
        "efficiency_static": round(v["efficiency_static"], 4),
        "losses_at_rated": _loss_shares(design, v),
        "engagement_depth_mm": round(chain.engagement, 5),
        "cam_contact_at_rated": v["cam_contact"],
        "compliances": {"ring_radial_mm_per_N": chain.ring_radial, "cam_radial_mm_per_N": chain.cam_radial,
                        "wave_generator_radial_mm_per_N": chain.support_radial,
                        "band_ring_radial_mm_per_N": chain.band_ring_radial,
                        "cam_clearance_mm": chain.cam_clearance,
                        "circular_body_Nm_per_rad": round(chain.body_stiffness / 1000.0, 3),
                        "cup_torsion_Nm_per_rad": round(chain.cup_stiffness / 1000.0, 3),
                        "flex_tooth_N_per_mm": round(chain.flex_sector.stiffness, 3),
                        "circular_tooth_N_per_mm": round(1.0 / chain.ring_compliance, 3)},
        "mesh_chain": [_mesh_summary(c) for c in drive.chains],
        "validation": validation(*secant, efficiency_static=_static_over_test_range(design, rating)),
        "creep": creep_mod.hold_summary(secant[0]),
    }


def _loss_shares(design: Design, v: dict[str, Any]) -> dict[str, Any]:
    """Each loss at rated torque as a share of the input power, running (``friction``), and the coefficients."""
    p = design.params
    total = v["out_power"] + sum(v["losses"].values())
    shares = {k: round(x / total, 4) if total > 0 else None for k, x in v["losses"].items()}
    return {**shares, "friction": p.friction, "static_friction": p.static_friction,
            "mesh_interference_mm": p.mesh_interference, "loss_tangent": losses_mod.LOSS_TANGENT}


def _static_over_test_range(design: Design, rating: Rating) -> dict[str, Any] | None:
    """The stalled efficiency (``static_friction``) at each end of the published test range, cut at the model's
    skip, and across :data:`~fourarc.rating.losses.STATIC_FRICTION_RANGE` (its source's spread)."""
    drive, v = rating.drive, rating.values
    span = _test_range(drive)
    if span is None:
        return None
    lo, hi = span
    ratio = design.results()["ratio"]

    def eta(t: float, mu: float) -> float:
        return losses_mod.efficiency(t / ratio, power_losses(design, drive, drive.state_at(t), v["preload"], mu))

    mus = (design.params.static_friction, *losses_mod.STATIC_FRICTION_RANGE)
    at = {f"{t / 1000.0:.4g}_Nm": [round(eta(t, mu), 4) for mu in mus] for t in (lo, hi)}
    return {"friction": list(mus), "efficiency": at,
            "note": "per torque: at static_friction, then at the low and high end of its source's range"}


def _test_range(drive: Drive) -> tuple[float, float] | None:
    """The published test range (N mm), cut at the model's own skip torque; None if that leaves nothing or the
    load table cannot reach it."""
    lo, hi = (1000.0 * t for t in SECANT_RANGE_NM)
    hi = min(hi, drive.ratcheting)
    if hi <= lo or min(float(t.torque[-1]) for t in drive.tables) < hi:
        return None
    return lo, hi


def _secant(drive: Drive) -> tuple[float | None, list[float]]:
    """Secant stiffness (N m/rad) over the published test range, cut at the model's own skip torque (past it the
    teeth ratchet: no twist is defined), and the range used (N m); None if the load table cannot reach it."""
    span = _test_range(drive)
    if span is None:
        lo, hi = (1000.0 * t for t in SECANT_RANGE_NM)
        return None, [lo / 1000.0, min(hi, drive.ratcheting) / 1000.0]
    lo, hi = span
    return round((hi - lo) / (drive.twist(hi) - drive.twist(lo)) / 1000.0, 3), [lo / 1000.0, round(hi / 1000.0, 4)]


def _mesh_summary(c: Chain) -> dict[str, Any]:
    """One mesh's terms (compliances mm/N, stiffnesses N m/rad, modulus MPa)."""
    return {"mesh": c.mesh.name, "face_mm": round(c.mesh.face, 4), "ring_height_mm": round(c.mesh.ring_height, 4),
            "ring_printed_modulus_MPa": round(c.ring_modulus, 1), "ring_radial_mm_per_N": c.ring_radial,
            "wave_generator_radial_mm_per_N": c.support_radial, "cam_body_radial_mm_per_N": c.cam_radial,
            "band_hold_Nm_per_rad": round(c.cup_stiffness / 1000.0, 3),
            "ring_body_Nm_per_rad": round(c.body_stiffness / 1000.0, 3),
            "engagement_depth_mm": round(c.engagement, 5), "backlash_ccw_arcmin": round(
                c.contacts.backlash_rad * 60.0 * 180.0 / math.pi, 4)}
