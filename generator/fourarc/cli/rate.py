"""`fourarc rate`: the drive under load (torsional stiffness, strength, ratcheting, a torque rating).

Prints a summary (or ``--json``: the object of :func:`fourarc.rating.model.rate`);
``--plot`` writes the torque-twist curve, the tooth loads and the stress field;
``--fast`` uses the reduced band (a few seconds) instead of the full band FE.
"""

from __future__ import annotations

import argparse
import os
import sys

from . import EnvironmentFault, add_design_options, inputs_from
from .build import check_picture


def register(sub: argparse._SubParsersAction) -> None:
    parser = sub.add_parser("rate", help="rate the loaded drive: stiffness, strength, ratcheting, torque")
    add_design_options(parser)
    parser.add_argument("--json", action="store_true", help="one JSON object on stdout")
    parser.add_argument("--plot", metavar="FILE.png", help="torque-twist curve, tooth loads, stress field")
    parser.add_argument("--fast", action="store_true", help="reduced band model (no full band FE, no refinement)")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.fast:  # one BLAS thread, set before numpy loads OpenBLAS: an idle worker spins 0.1 s of CPU at start
        os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    from ..emit.report import to_json
    from ..geometry.design import Design
    from ..rating.model import rate_with_model
    from ..rating.remembered import remember

    check_picture("plot", args.plot, ".png")
    inputs, name = inputs_from(args)
    design = Design(inputs)
    design.flex_tooth, design.circular_space  # noqa: B018 - impossible teeth are input errors
    obj, rating = rate_with_model(design, fast=args.fast, convergence=not args.fast)
    remember(design, obj, fast=args.fast)  # `fourarc design --json` shows it from now on
    if args.plot:
        from ..emit.rating_plot import rating_plot

        try:
            written = rating_plot(obj, rating, args.plot)
        except OSError as err:
            raise EnvironmentFault(f"cannot write a picture: {err.strerror or err}") from None
        print(f"wrote {written}", file=sys.stderr)
    sys.stdout.write(to_json(obj) if args.json else _text(name, design, obj))
    return 0


def _text(name: str, design, obj: dict) -> str:  # noqa: ANN001
    p = design.params
    k = obj["stiffness_Nm_per_rad"]

    def nm(x: float | None) -> str:
        return "n/a" if x is None else f"{x:.3f} N m"

    rows = [
        f"fourarc rate '{name}': {obj['model']} model, {p.material} flex spline, {p.cam_shape} cam, "
        f"friction {p.friction:g}",
        "",
        f"  rated torque            {nm(obj['rated_torque_Nm']):>14}   limited by {obj['limited_by']}",
        f"  repeated peak torque    {nm(obj['repeated_peak_torque_Nm']):>14}   limited by "
        f"{obj['repeated_peak_limited_by']} ({obj['repeated_peak_cycles']:.0e} cycles)",
        f"  momentary (peak) torque {nm(obj['peak_torque_Nm']):>14}   limited by {obj['peak_limited_by']}",
        f"  ratcheting torque       {nm(obj['ratcheting_torque_Nm']):>14}",
        f"  buckling torque (cup)   {nm(obj['buckling_torque_Nm']):>14}",
        f"  stiffness K1/K2/K3      {k['K1']:.0f} / {k['K2']:.0f} / {k['K3']:.0f} N m/rad "
        f"(T1 {k['T1_Nm']:.3f}, T2 {k['T2_Nm']:.3f} N m)",
        f"  backlash / lost motion  {obj['backlash_arcmin']:.2f} / {obj['lost_motion_arcmin']:.2f} arcmin "
        "(lost motion at +-4 % rated torque)",
        f"  at rated torque         {obj['teeth_loaded']} teeth loaded, max {obj['max_tooth_force_N']:.2f} N; "
        f"root stress flex {obj['tooth_root_stress_MPa']['flex']:.2f}, circular "
        f"{obj['tooth_root_stress_MPa']['circular']:.2f} MPa",
        f"  rim stress              {obj['rim_stress_MPa']['from_deformation']:.2f} MPa from the cam, "
        f"{obj['rim_stress_MPa']['from_torque']:.2f} MPa from torque; Goodman safety {obj['fatigue_safety']:.2f}",
        f"  drag / efficiency       {obj['drag_torque_Nm']:.4f} N m at the input / {100 * obj['efficiency']:.1f} % "
        f"running, {100 * obj['efficiency_static']:.1f} % stalled (static_friction {p.static_friction:g})",
    ]
    wg = obj["wave_generator"]
    if "pv_MPa_m_per_s" in wg:
        rows.append(f"  {'cam at ' + format(wg['input_rpm'], '.0f') + ' rpm':<24}{wg['radial_load_per_lobe_N']:.1f} N a lobe, "
                    f"PV {wg['pv_MPa_m_per_s']:.3f} MPa m/s ({wg['pv_ratio']:.2f} x the assumed "
                    f"{wg['pv_limit_MPa_m_per_s']:g}; reached at {wg['input_rpm_at_pv_limit']} rpm)")
    elif "ball_load_N" in wg:  # the rolling wave generator (rating/balls.py)
        from ..rating.balls import warnings as ball_warnings

        rows.append(f"  {'balls':<24}{wg['radial_load_per_lobe_N']:.1f} N a lobe, {wg['ball_load_N']:.1f} N on the most "
                    f"loaded of {wg['balls']}; Hertz {wg['cam_groove_pressure_MPa']:.0f} MPa on the cam groove, "
                    f"{wg['flex_bore_pressure_MPa']:.0f} MPa on the flex bore (limits {wg['cam_limit_MPa']:g} / "
                    f"{wg['flex_limit_MPa']:g}); cage {wg['cage_turns_per_input_turn']:.4f} turns per input turn")
        rows += [f"warning: {w}" for w in ball_warnings(wg)]
    else:
        rows.append(f"  {wg['bearing'] + ' bearing':<24}{wg['radial_load_per_lobe_N']:.1f} N a lobe (no L10: {wg['note']})")
    cam = obj.get("cam_contact_at_rated")
    if cam:
        rows.append(f"  cam contact at rated    {cam['extent_deg']:.0f} deg of 360 in {len(cam['arcs_deg'])} arcs, "
                    f"{cam['force_N']:.1f} N; active set <= {cam['active_set']['max_rounds']} rounds, "
                    f"{cam['active_set']['nnls_fallbacks']} NNLS fall-backs")
    if "mesh_convergence" in obj:
        c = obj["mesh_convergence"]
        rows.append(f"  mesh convergence        K1 {c['K1']}, ratcheting {c['ratcheting_torque']} (one refinement)")
    return "\n".join(rows) + "\n"
