"""`fourarc rate`: the loaded drive, from the band FE (or its reduced form) and the series springs.

Torque path: output flange -> cup (torsion, FE) -> toothed band (FE on the cam)
-> tooth contacts (unilateral, printed gaps) -> circular-spline teeth (sector FE)
-> circular spline body (in-plane torsion of an annulus, closed form) -> mount.
The housing tube carries the output bearing, not the torque: it is not in the
torsional chain; it is in the radial chain of ratcheting as the ring it holds.

Ratcheting: the loaded teeth's separating force (inward on the flex, outward
on the ring) per lobe, F, pushes the flex teeth in by
F (C_ring + C_cam) + the band's inward give at the loaded teeth; in the full
model the band FE, on its unilateral cam, closes any as-assembled cam gap
itself, the reduced band adds min(F C_band, c_cam) instead (the band closing
the printed cam's radial clearance, bending as a ring). The teeth skip when
that equals the engagement depth (printed tip overlap at the long axis).
Ring formulas: :mod:`fourarc.rating.springs`.

Safety factors (:data:`SAFETY`) turn each criterion into a rated (1e7 cycles,
hot-derated material), a repeated-peak (:data:`REPEATED_PEAK_CYCLES`) and a
peak (momentary, static strength) torque; the smallest sets each and is
``limited_by`` (``repeated_peak_limited_by``, ``peak_limited_by``).
"""

from __future__ import annotations

import math
import dataclasses
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..geometry.design import Design
from ..params.materials import MATERIALS, PV_LIMIT_PETG, Material
from ..params.schema import ParamError
from . import band as band_mod
from . import springs
from .contact import Contacts, engagement_depth, first_contacts, sliding_speeds
from .fe import Elastic, mesh_polygons, normal_penalty, patch_operator, splu

#: Material of the printed circular spline, cam and housing (the README's print table).
STRUCTURE_MATERIAL = "petg"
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


@dataclass(frozen=True, eq=False)
class Chain:
    """Everything a load state needs: contacts, flexibility, compliances (mm/N, N mm/rad)."""

    contacts: Contacts
    flex: band_mod.Flexibility
    ring_compliance: float
    ring_radial: float        # circular spline + housing ring, per lobe load
    cam_radial: float         # printed cam, per lobe load
    band_ring_radial: float   # the band bending as a ring into the cam clearance
    cam_clearance: float
    body_stiffness: float     # circular-spline body in-plane torsion, N mm/rad
    engagement: float
    flex_sector: band_mod.SectorResult
    ring_sector: band_mod.SectorResult
    cup_stiffness: float      # cup torsion (wall + diaphragm), N mm/rad
    band: band_mod.BandModel | None = None

    @cached_property
    def flex_radial(self) -> band_mod.Flexibility:
        """The band's operator plus each lobe's linear radial give (ring, cam): C + c r r^T per lobe."""
        c, f = self.contacts, self.flex
        r_in = np.maximum(c.radial_in, 0.0)
        C = f.C.copy()
        for lobe in (_lobe(c), ~_lobe(c)):
            v = np.concatenate([np.where(lobe, r_in, 0.0), np.zeros(f.cam_gap.size)])
            C += (self.ring_radial + self.cam_radial) * np.outer(v, v)
        return dataclasses.replace(f, C=C)

    @property
    def cam_in_fe(self) -> bool:
        """The full band FE carries the cam as unilateral contacts (with its as-assembled gap)."""
        return self.flex.cam_gap.size > 0


def _lobe(contacts: Contacts) -> NDArray:
    """Contacts of the lobe at +x (the other lobe is its mirror in the point)."""
    return contacts.point[:, 0] > 0.0


def annulus_torsion_stiffness(inner: float, outer: float, height: float, G_MPa: float) -> float:
    """In-plane torsion of an annulus, N mm/rad: shear tau = T / (2 pi r^2 h) gives
    d phi / d r = T / (2 pi G h r^3), so K = 4 pi G h / (1/a^2 - 1/b^2) (Timoshenko & Goodier, sec. 31)."""
    return 4.0 * math.pi * G_MPa * height / (inner ** -2 - outer ** -2)


def rim_green(design: Design, E_MPa: float, cup_stiffness: float, angles: NDArray) -> NDArray:
    """Tangential compliance (mm/N) between points of the rim at polar ``angles``: the reduced band.

    The rim is a closed curved bar (EA = E band_width rim) on the cup as a
    tangential foundation k = K_cup / (2 pi R^3) per mm (the cup's torsional
    stiffness spread round the circumference). -EA u'' + k u = F delta on a loop
    of length L = 2 pi R has the Green's function
    u(s) = cosh(b (L/2 - |s|)) / (2 EA b sinh(b L / 2)), b = sqrt(k / EA)
    (bar on an elastic foundation, Hetenyi, Beams on Elastic Foundation, 1946, ch. II, taken periodic).
    """
    R = design.cam.R
    EA = E_MPa * design.params.band_width * design.rim_thickness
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


def build_chain(design: Design, res: Resolution, full: bool) -> Chain:
    """Contacts, the band's flexibility (full FE or reduced) and every series compliance."""
    p = design.params
    flex_mat, ring_mat = MATERIALS[p.material], MATERIALS[STRUCTURE_MATERIAL]
    if p.layout == "pancake":  # its torque runs ring to ring through the band, over two meshes: not this model
        raise ParamError("layout", "fourarc rate models the cup layout (one mesh, the cup's torsion and "
                         "buckling); a pancake's two meshes are not rated yet")
    if design.root_margin < 0.0:  # the band FE needs a rim under the teeth, as the parts do
        raise ParamError("h", design._root_message())
    contacts = first_contacts(design, 1.0)
    if not len(contacts.tooth):
        raise ParamError("tooth", "no flex tooth reaches the circular spline within a quarter pitch of output "
                         "turn: nothing would carry torque")
    R, wall = design.cam.R, p.wall
    cup_length = p.cup_length if p.cup_length is not None else 0.8 * p.df
    clamp = _clamp_radius(design)
    K_cup = springs.cup_torsion_stiffness(R, wall, cup_length, p.diaphragm, p.band_width, clamp,
                                          p.centre_hole, flex_mat.G_MPa, res.axisym)
    first = int(np.argmin(contacts.beta))
    fs = band_mod.flex_sector(design, flex_mat.E_MPa, flex_mat.poisson, contacts.point[first],
                              contacts.normal[first], res.sector)
    rs = band_mod.ring_sector(design, ring_mat.E_MPa, ring_mat.poisson, contacts.ring_point[first],
                              contacts.ring_normal[first], res.sector)
    band = None
    if full:
        band = band_mod.band_model(design, flex_mat.E_MPa, flex_mat.poisson, K_cup, res.band)
        flex = band_mod.band_flexibility(band, contacts, band_mod.patch_radius(design),
                                         band_mod.assembled_gap(design, band.patch_angles))
    else:
        m = contacts.moment_arm
        n = len(m)
        G = rim_green(design, flex_mat.E_MPa, K_cup, np.arctan2(contacts.point[:, 1], contacts.point[:, 0]))
        coupling = np.outer(m, m) / design.cam.R ** 2 * G
        flex = band_mod.Flexibility(a=-m, C=np.eye(n) / fs.stiffness + coupling, t_theta=0.0,
                                    t_lam=m.copy(), radial=np.eye(n) * fs.radial_compliance,
                                    radial_theta=np.zeros(n))
    bore_root = design.circular_space.high_radius + p.clearance
    ring_height = p.head_clearance + p.band_width
    ring_radius = bore_root + 0.5 * p.housing_wall
    ring_radial = springs.ring_radial_compliance(ring_radius, p.housing_wall, ring_height, ring_mat.E_MPa)
    band_ring = springs.ring_radial_compliance(R, design.rim_thickness, p.band_width, flex_mat.E_MPa)
    span = 0.5 * float(np.ptp(np.arctan2(contacts.point[_lobe(contacts), 1], contacts.point[_lobe(contacts), 0])))
    # the cam is far stiffer than the ring it pushes against: a coarse mesh is enough
    cam_radial = cam_radial_compliance(design, ring_mat.E_MPa, ring_mat.poisson, max(span, 0.05),
                                       max(res.axisym * 3.0, p.df / 40.0))
    bolt_radius = bore_root + 0.5 * p.housing_wall
    body = annulus_torsion_stiffness(bore_root, bolt_radius, ring_height, ring_mat.G_MPa)
    return Chain(contacts=contacts, flex=flex, ring_compliance=1.0 / rs.stiffness, ring_radial=ring_radial,
                 cam_radial=cam_radial, band_ring_radial=band_ring,
                 cam_clearance=max(p.cam_fit, 0.0) if p.bearing == "printed" else 0.0, body_stiffness=body,
                 engagement=engagement_depth(design), flex_sector=fs, ring_sector=rs,
                 cup_stiffness=K_cup, band=band)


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

    The separating force of each lobe pushes its flex teeth in (ring and cam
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


def load_table(chain: Chain, points: int = 121) -> Table:
    """States from the first contact to 1.3 x the rotation at which the teeth would skip."""
    lo = float(chain.contacts.beta.min())
    step = max(lo, 1e-3) * 0.25
    hi = lo + step
    while separation(chain, state(chain, hi)) < chain.engagement and hi < 1.0:
        hi = lo + 2.0 * (hi - lo)
    theta = np.concatenate([[0.0], np.linspace(lo, lo + 1.3 * (hi - lo), points)])
    states: list[band_mod.LoadState] = []
    for t in theta:
        states.append(state(chain, t, states[-1] if states else None))
    torque = np.maximum.accumulate(np.array([st.torque for st in states]))
    return Table(theta=theta, torque=torque, states=tuple(states))


def separation(chain: Chain, s: band_mod.LoadState) -> float:
    """Radial travel (mm) pushing the loaded flex teeth out of the ring at a load state."""
    lobe = _lobe(chain.contacts)
    force = float(np.sum(s.forces[lobe] * np.maximum(chain.contacts.radial_in[lobe], 0.0)))
    squeeze = chain.flex.radial @ all_forces(s)  # the band's own inward give under the contact forces
    local = float(np.max(np.where(s.forces > 0.0, squeeze, 0.0))) if s.forces.size else 0.0
    # the full FE closes the cam's gap itself; the reduced band closes it as a ring
    loosen = 0.0 if chain.cam_in_fe else min(force * chain.band_ring_radial, chain.cam_clearance)
    return force * (chain.ring_radial + chain.cam_radial) + max(local, 0.0) + loosen


def separating_force(chain: Chain, s: band_mod.LoadState) -> float:
    lobe = _lobe(chain.contacts)
    return float(np.sum(s.forces[lobe] * np.maximum(chain.contacts.radial_in[lobe], 0.0)))


@dataclass(frozen=True)
class Rating:
    """The rating's figures (see :func:`summary`); torques in N mm inside, N m in the summary."""

    chain: Chain
    criteria_rated: dict[str, float]
    criteria_peak: dict[str, float]
    rated: float
    peak: float
    limited_by: str
    peak_limited_by: str
    values: dict[str, Any] = field(default_factory=dict)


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
    """The JSON object and the :class:`Rating` behind it (for pictures)."""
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
            # per newton: sharp printed root corners make these mesh-dependent (a stress singularity)
            "tooth_root_stress_flex": _rel(finer.chain.flex_sector.root_stress_per_N,
                                           rating.chain.flex_sector.root_stress_per_N),
            "tooth_root_stress_circular": _rel(finer.chain.ring_sector.root_stress_per_N,
                                               rating.chain.ring_sector.root_stress_per_N),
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
    same torques: secant stiffness to T1 and T2, the ratcheting torque, the largest tooth force at T2."""
    chain = build_chain(design, FAST, full=False)
    table = load_table(chain)
    ft = full.values["table"]
    T1, T2 = full.values["T1"], full.values["T2"]
    out: dict[str, float | None] = {}
    for name, T in (("K_T1", T1), ("K_T2", T2)):
        red, ful = T / twist(chain, table, T), T / twist(full.chain, ft, T)
        out[f"{name}_full_Nm_per_rad"], out[f"{name}_reduced_Nm_per_rad"] = ful / 1000.0, red / 1000.0
        out[f"{name}_rel"] = _rel(red, ful)
    sep = np.array([separation(chain, st) for st in table.states])
    out["ratcheting_rel"] = _rel(table.reached(sep, chain.engagement), full.values["ratcheting"])
    f_red = float(state(chain, table.theta_at(T2)).forces.max())
    f_full = float(state(full.chain, ft.theta_at(T2)).forces.max())
    out["max_tooth_force_T2_rel"] = _rel(f_red, f_full)
    return out


def _rel(a: float, b: float) -> float | None:
    if not (math.isfinite(a) and math.isfinite(b)) or b == 0:
        return None
    return round(abs(a - b) / abs(b), 5)


def _rate(design: Design, res: Resolution, full: bool) -> Rating:
    p = design.params
    chain = build_chain(design, res, full)
    flex_mat, ring_mat = MATERIALS[p.material], MATERIALS[STRUCTURE_MATERIAL]
    hot_f, hot_r = flex_mat.hot_derating, ring_mat.hot_derating
    fs, rs = chain.flex_sector, chain.ring_sector
    sig_a0, sig_m0 = rim_deformation_stress(design, flex_mat)
    table = load_table(chain)
    fmax = np.array([float(st.forces.max()) if st.forces.size else 0.0 for st in table.states])
    sep = np.array([separation(chain, st) for st in table.states])
    ratchet = table.reached(sep, chain.engagement)

    def goodman(force: NDArray | float, cycles: float = 1e7) -> NDArray | float:
        sig_t = np.asarray(force) * fs.rim_stress_per_N
        sa, sm = sig_a0 + 0.5 * sig_t, sig_m0 + 0.5 * sig_t
        return 1.0 / (sa / (flex_mat.fatigue_MPa(cycles) * hot_f) + sm / (flex_mat.ultimate_MPa * hot_f))

    cup_length = p.cup_length if p.cup_length is not None else 0.8 * p.df
    buckle = springs.torsional_buckling_torque(design.cam.R, p.wall, cup_length, flex_mat.E_MPa * hot_f,
                                               flex_mat.poisson)
    sf_r, sf_p = SAFETY["rated"], SAFETY["peak"]
    rated = {
        "flex_tooth_root": table.reached(fmax * fs.root_stress_per_N,
                                         flex_mat.fatigue_1e7_MPa * hot_f / sf_r["tooth_root"]),
        "circular_tooth_root": table.reached(fmax * rs.root_stress_per_N,
                                             ring_mat.fatigue_1e7_MPa * hot_r / sf_r["tooth_root"]),
        "rim_fatigue": table.reached(-goodman(fmax), -sf_r["rim_fatigue"]),
        "ratcheting": ratchet / sf_r["ratcheting"],
        "buckling": buckle / sf_r["buckling"],
    }
    sf_q, n_q = SAFETY["repeated_peak"], REPEATED_PEAK_CYCLES
    repeated = {
        "flex_tooth_root": table.reached(fmax * fs.root_stress_per_N,
                                         flex_mat.fatigue_MPa(n_q) * hot_f / sf_q["tooth_root"]),
        "circular_tooth_root": table.reached(fmax * rs.root_stress_per_N,
                                             ring_mat.fatigue_MPa(n_q) * hot_r / sf_q["tooth_root"]),
        "rim_fatigue": table.reached(-goodman(fmax, n_q), -sf_q["rim_fatigue"]),
        "ratcheting": ratchet / sf_q["ratcheting"],
        "buckling": buckle / sf_q["buckling"],
    }
    peak = {
        "flex_tooth_root": table.reached(fmax * fs.root_stress_per_N,
                                         flex_mat.yield_MPa * hot_f / sf_p["tooth_root"]),
        "circular_tooth_root": table.reached(fmax * rs.root_stress_per_N,
                                             ring_mat.yield_MPa * hot_r / sf_p["tooth_root"]),
        "rim_static": table.reached(sig_a0 + sig_m0 + fmax * fs.rim_stress_per_N,
                                    flex_mat.yield_MPa * hot_f / sf_p["rim_static"]),
        "ratcheting": ratchet / sf_p["ratcheting"],
        "buckling": buckle / sf_p["buckling"],
    }
    rated_by = min(rated, key=lambda k: rated[k])
    repeated_by = min(repeated, key=lambda k: repeated[k])
    peak_by = min(peak, key=lambda k: peak[k])
    t_rated = rated[rated_by]
    t_repeated = max(repeated[repeated_by], t_rated)
    t_peak = max(peak[peak_by], t_repeated)
    values = _figures(design, chain, table, t_rated, t_peak, goodman, sig_a0, sig_m0)
    return Rating(chain=chain, criteria_rated=rated, criteria_peak=peak, rated=t_rated, peak=t_peak,
                  limited_by=rated_by, peak_limited_by=peak_by,
                  values={**values, "ratcheting": ratchet, "buckling": buckle, "repeated_peak": t_repeated,
                          "repeated_peak_by": repeated_by, "criteria_repeated": repeated})


def twist(chain: Chain, table: Table, torque: float) -> float:
    """Elastic output twist (rad) from the first tooth contact: band rotation past it plus the ring body."""
    return table.theta_at(torque) - float(chain.contacts.beta.min()) + torque / chain.body_stiffness


def _figures(design: Design, chain: Chain, table: Table, t_rated: float, t_peak: float, goodman: Any,
             sig_a0: float, sig_m0: float) -> dict[str, Any]:
    p = design.params
    t_ref = t_rated if t_rated > 0 else t_peak
    T1, T2 = T1_FRACTION * t_ref, T2_FRACTION * t_ref
    t_top = max(t_peak, 1.05 * T2)
    phi1, phi2, phi3 = twist(chain, table, T1), twist(chain, table, T2), twist(chain, table, t_top)
    K1, K2, K3 = T1 / phi1, (T2 - T1) / (phi2 - phi1), (t_top - T2) / (phi3 - phi2)
    curve = [[round(t / 1000.0, 6), round(math.degrees(twist(chain, table, t)) * 60.0, 5) if t > 0 else 0.0]
             for t in np.linspace(0.0, t_top, 21)]
    back_cw = first_contacts(design, -1.0).backlash_rad
    backlash = chain.contacts.backlash_rad + back_cw
    lost = backlash + 2.0 * twist(chain, table, LOST_MOTION_FRACTION * t_ref)
    s_r = state(chain, table.theta_at(t_ref))

    def fmax(st: band_mod.LoadState) -> float:
        return float(st.forces.max()) if st.forces.size else 0.0

    loaded = s_r.forces > 1e-6 * max(fmax(s_r), 1e-12)
    sig_t = fmax(s_r) * chain.flex_sector.rim_stress_per_N
    # friction: cam (preload of the band spread by delta, plus the separating force) and teeth
    mu = p.friction if p.bearing == "printed" else BALL_BEARING_FRICTION
    # the cam spreads the band's long axis by delta/2 (+ the cam's preload) each side: a ring under two opposed
    # loads; at zero torque the tooth contacts carry nothing (rigid: a preload within the flank gap), so this
    # cam friction is the whole drag
    preload = (design.wave_cam.long_radius - design.cam.R) / springs.ring_radial_compliance(
        design.cam.R, design.rim_thickness, p.band_width, MATERIALS[p.material].E_MPa)
    r_long = design.cam.long_radius
    drag = 2.0 * mu * preload * r_long
    slip = sliding_speeds(design, chain.contacts)
    ratio = design.results()["ratio"]
    cam_loss = 2.0 * mu * (preload + separating_force(chain, s_r)) * r_long
    tooth_loss = p.friction * float(np.sum(s_r.forces * slip))
    out_power = t_ref / ratio
    efficiency = out_power / (out_power + cam_loss + tooth_loss) if t_ref > 0 else 0.0
    return {
        "K1": K1, "K2": K2, "K3": K3, "T1": T1, "T2": T2, "curve": curve,
        "backlash_rad": backlash, "lost_motion_rad": lost, "teeth_loaded": int(loaded.sum()),
        "max_tooth_force": fmax(s_r), "root_flex": fmax(s_r) * chain.flex_sector.root_stress_per_N,
        "root_circular": fmax(s_r) * chain.ring_sector.root_stress_per_N,
        "rim_deformation": sig_a0 + sig_m0, "rim_torque": sig_t, "fatigue_safety": float(goodman(fmax(s_r))),
        "drag": drag, "efficiency": efficiency, "state": s_r, "preload": preload, "table": table,
        "wave_generator": wave_generator(design, chain, s_r, preload),
        "cam_contact": cam_contact(chain, table, s_r),
    }


def wave_generator(design: Design, chain: Chain, s: band_mod.LoadState, preload: float) -> dict[str, Any]:
    """What limits the wave generator at a load state (rated torque), at :data:`INPUT_RPM`.

    Radial load per lobe: the band's spreading preload plus the lobe's separating force.
    Printed cam: the mean pressure of that load on the face ``band_width`` times the arc of
    the lobe's loaded teeth (at least one pitch), the sliding speed of the cam's long
    axis under the band, their product PV against :data:`~fourarc.params.materials.PV_LIMIT_PETG`;
    the full model adds the largest cam-patch pressure of the band FE. A 618xx bearing:
    its radial load only (no dynamic load rating is in ``params/bearings.py`` yet, so no L10).
    """
    p = design.params
    c = chain.contacts
    lobe = _lobe(c)
    load = preload + separating_force(chain, s)
    out: dict[str, Any] = {"input_rpm": INPUT_RPM, "radial_load_per_lobe_N": round(load, 3)}
    if p.bearing == "balls":  # the rolling wave generator: Stribeck's ball load and Hertz stress (rating/balls.py)
        from .balls import rate_balls

        return {**out, **rate_balls(design, load)}
    if p.bearing != "printed":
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
    return {
        "model": "full" if chain.band is not None else "fast",
        "torque_twist": v["curve"],
        "stiffness_Nm_per_rad": {"K1": round(v["K1"] / 1000.0, 3), "K2": round(v["K2"] / 1000.0, 3),
                                 "K3": round(v["K3"] / 1000.0, 3), "T1_Nm": nm(v["T1"]), "T2_Nm": nm(v["T2"])},
        "backlash_arcmin": round(v["backlash_rad"] * arcmin, 4),
        "lost_motion_arcmin": round(v["lost_motion_rad"] * arcmin, 4),
        "teeth_loaded": v["teeth_loaded"],
        "max_tooth_force_N": round(v["max_tooth_force"], 3),
        "tooth_root_stress_MPa": {"flex": round(v["root_flex"], 3), "circular": round(v["root_circular"], 3)},
        "rim_stress_MPa": {"from_deformation": round(v["rim_deformation"], 3),
                           "from_torque": round(v["rim_torque"], 3)},
        "fatigue_safety": round(v["fatigue_safety"], 3),
        "ratcheting_torque_Nm": nm(v["ratcheting"]),
        "buckling_torque_Nm": nm(v["buckling"]),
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
        "engagement_depth_mm": round(chain.engagement, 5),
        "cam_contact_at_rated": v["cam_contact"],
        "compliances": {"ring_radial_mm_per_N": chain.ring_radial, "cam_radial_mm_per_N": chain.cam_radial,
                        "band_ring_radial_mm_per_N": chain.band_ring_radial,
                        "cam_clearance_mm": chain.cam_clearance,
                        "circular_body_Nm_per_rad": round(chain.body_stiffness / 1000.0, 3),
                        "cup_torsion_Nm_per_rad": round(chain.cup_stiffness / 1000.0, 3),
                        "flex_tooth_N_per_mm": round(chain.flex_sector.stiffness, 3),
                        "circular_tooth_N_per_mm": round(1.0 / chain.ring_compliance, 3)},
    }
