"""scad/fourarc.scad agrees with the Python generator, through tests/vectors/native.json.

One OpenSCAD run evaluates every vector: the driver embeds the Python values
with full precision and echoes only differences (2021.01 prints 6 digits).
Numbers must agree to 1e-9 relative, points and lengths to 1e-9 mm, angles to
1e-9 degrees, and segment indices and point counts exactly. Besides the
geometry, every figure the native side derives: the part layout, the output
stack, the rim and its bending strain, the root margin, and the text of the
h refusal's hint (exactly).
"""

from __future__ import annotations

import json
import math
import re

import pytest
from native_driver import DXF_TOLERANCE_MM, VECTORS, dxf_segments, echo_driver, lit, run, LIBRARY  # noqa: F401

from fourarc.params.schema import PARAMS

REL = 1e-9
ABS_MM = 1e-9

NUMBER_EXPR = {
    "i": "fourarc_i(zc, zf)",
    "ratio": "fourarc_ratio(zc, zf)",
    "delta": "fourarc_delta(df, zc, zf, lam)",
    "E": "fourarc_E(df, zc, zf, lam)",
    "R0": "fourarc_R0(df, zc, zf, lam)",
    "R1": "fourarc_R1(df, zc, zf, lam)",
    "Zt": "fourarc_Zt(df, zc, zf, lam)",
    "Z1": "fourarc_Z1(df, zc, zf, lam)",
    "mt": "fourarc_mt(df, zc, zf, lam, h)",
    "Rc": "fourarc_Rc(df, zc, zf, lam, h)",
    "perimeter": "fourarc_perimeter(df, zc, zf, lam)",
    "h_consistent": "fourarc_h_consistent(df, zc, zf, lam)",
    "lambda_consistent": "fourarc_lambda_consistent(df, zc, zf, h)",
    "sinusoid_perimeter": "fourarc_sinusoid_perimeter(df, fourarc_delta(df, zc, zf, lam))",
}

HELPERS = """
function _rel(v, e) = is_undef(e) ? (is_undef(v) ? 0 : 1) : (v - e) / (abs(e) > 0 ? abs(e) : 1);
function _max(v) = len(v) == 0 ? 0 : max(v);
function _pts(a, b) = len(a) != len(b) ? 1e300 : _max([for (j = [0 : 1 : len(a) - 1]) norm(a[j] - b[j])]);
function _nums(a, b) = len(a) != len(b) ? 1e300 : _max([for (j = [0 : 1 : len(a) - 1]) abs(a[j] - b[j])]);
function _mismatch(a, b) = len(a) != len(b) ? 1e300 : len([for (j = [0 : 1 : len(a) - 1]) if (a[j] != b[j]) j]);
function _every(v, k) = [for (j = [0 : k : len(v) - 1]) v[j]];
module _out(key, x) echo(str("FA|", key, "|", x));
"""


def _ident(tag: str) -> str:
    return re.sub(r"[^A-Za-z0-9_]", "_", tag)


def _cam_block(tag: str, case: dict) -> list[str]:
    x = case["inputs"]
    out = [f"module _cam_{_ident(tag)}() {{",
           f"df = {lit(x['df'])}; zc = {lit(x['zc'])}; zf = {lit(x['zf'])}; lam = {lit(x['lambda'])}; h = {lit(x['h'])};",
           "cam = fourarc_cam(df, zc, zf, lam);"]
    for key, value in case["numbers"].items():
        out.append(f'_out("{tag}/num/{key}", _rel({NUMBER_EXPR[key]}, {lit(value)}));')
    for k, fr in enumerate(case["frames"]):
        t, s = fr["offset"], lit(fr["s"])
        if t == 0:
            pts = f"[for (s = {s}) fourarc_point(df, zc, zf, lam, s)]"
            nrm = f"[for (s = {s}) fourarc_normal(df, zc, zf, lam, s)]"
            seg = f"[for (s = {s}) fourarc_segment(df, zc, zf, lam, s)]"
        else:
            pts = f"[for (s = {s}) fourarc_frame_point(fourarc_frame(df, zc, zf, lam, s, {lit(t)}))]"
            nrm = f"[for (s = {s}) fourarc_frame_normal(fourarc_cam_frame(cam, s, {lit(t)}))]"
            seg = f"[for (s = {s}) fourarc_frame_segment(fourarc_cam_frame(cam, s, {lit(t)}))]"
        out.append(f'_out("{tag}/frame{k}/points_mm", _pts({pts}, {lit(fr["points"])}));')
        out.append(f'_out("{tag}/frame{k}/normals", _pts({nrm}, {lit(fr["normals"])}));')
        out.append(f'_out("{tag}/frame{k}/segments_count", _mismatch({seg}, {lit(fr["segments"])}));')
    for k, lay in enumerate(case["tooth_layouts"]):
        expr = f"fourarc_tooth_arc_lengths(cam, zf, fourarc_flex_rotation({lit(lay['wg_angle_deg'])}, zc, zf))"
        out.append(f'_out("{tag}/layout{k}/s_mm", _nums({expr}, {lit(lay["s"])}));')
    co = case["cam_outline"]
    out.append(f'_out("{tag}/cam_outline/points_mm", _pts(fourarc_cam_outline(cam, {lit(co["offset"])}, '
               f'{co["segments"]}), {lit(co["points"])}));')
    out.append(f"}}\n_cam_{_ident(tag)}();")
    return out


def _design_block(tag: str, case: dict) -> list[str]:
    pairs = ", ".join(f"[{lit(k)}, {lit(v)}]" for k, v in case["values"].items())
    stride = case["outline_stride"]
    ft, cs = case["flex_tooth"], case["circular_space"]
    fo, co = case["flex_outline"], case["circular_outline"]
    toc = case["teeth_on_cam"]
    return [
        f"module _design_{_ident(tag)}() {{", f"d = fourarc_design([{pairs}]);",
        "ft = fourarc_flex_tooth(d); cs = fourarc_circular_space(d);",
        f'_out("{tag}/flex_tooth/rho_mm", _nums(fourarc_tooth_rho(ft), {lit(ft["rho"])}));',
        f'_out("{tag}/flex_tooth/ang_deg", _nums(fourarc_tooth_ang(ft), {lit(ft["ang_deg"])}));',
        f'_out("{tag}/flex_tooth/low_high_mm", _nums([fourarc_tooth_low(ft), fourarc_tooth_high(ft)], {lit([ft["low"], ft["high"]])}));',
        f'_out("{tag}/circular_space/rho_mm", _nums(fourarc_tooth_rho(cs), {lit(cs["rho"])}));',
        f'_out("{tag}/circular_space/ang_deg", _nums(fourarc_tooth_ang(cs), {lit(cs["ang_deg"])}));',
        f'_out("{tag}/circular_space/low_high_mm", _nums([fourarc_tooth_low(cs), fourarc_tooth_high(cs)], {lit([cs["low"], cs["high"]])}));',
        "fo = fourarc_flex_outline(d); co = fourarc_circular_outline(d);",
        f'_out("{tag}/flex_outline/count", len(fo) - {fo["count"]});',
        f'_out("{tag}/flex_outline/points_mm", _pts(_every(fo, {stride}), {lit(fo["points"])}));',
        f'_out("{tag}/circular_outline/count", len(co) - {co["count"]});',
        f'_out("{tag}/circular_outline/points_mm", _pts(_every(co, {stride}), {lit(co["points"])}));',
        f"toc = fourarc_flex_teeth_on_cam(d, {lit(toc['wg_angle_deg'])});",
        f'_out("{tag}/teeth_on_cam/points_mm", _pts([for (k = [0 : 7 : len(toc) - 1]) each toc[k]], '
        f'{lit(toc["points"])}));',
        f"}}\n_design_{_ident(tag)}();",
    ]


def _derived_block(tag: str, case: dict) -> list[str]:
    """Layout, output stack, bearing/race, rim, strain and root margin: one relative difference each."""
    pairs = ", ".join(f"[{lit(k)}, {lit(v)}]" for k, v in case["values"].items())
    der = case["derived"]
    out = [f"module _derived_{_ident(tag)}() {{", f"d = fourarc_design([{pairs}]);",
           "lay = fourarc_layout(d); out = fourarc_output_stack(d, lay);"]
    for k, v in der["layout"].items():
        out.append(f'_out("{tag}/num/layout_{k}", _rel(fourarc_get(lay, {lit(k)}), {lit(v)}));')
    for k, v in der["output_stack"].items():
        out.append(f'_out("{tag}/num/output_{k}", _rel(fourarc_get(out, {lit(k)}), {lit(v)}));')
    for key, value in (("bearing", der["output_bearing"]), ("race", der["race"])):
        if value is None:
            out.append(f'_out("{tag}/num/output_{key}", is_undef(fourarc_get(out, "{key}")) ? 0 : 1);')
        else:  # a bearing's name is text: compared for equality
            out.append(f'_out("{tag}/num/output_{key}", fourarc_get(out, "{key}") == {lit(value)} ? 0 : 1);')
    out.append(f'_out("{tag}/num/rim_thickness", _rel(fourarc_rim_thickness(d), {lit(der["rim_thickness"])}));')
    for k, v in zip(("AB", "BC", "limit"), der["strain"]):
        i = ("AB", "BC", "limit").index(k)
        out.append(f'_out("{tag}/num/strain_{k}", _rel(fourarc_bending_strain(d)[{i}], {lit(v)}));')
    out.append(f'_out("{tag}/num/root_margin", _rel(fourarc_root_hint(d)[0], {lit(der["root_margin"])}));')
    out.append(f"}}\n_derived_{_ident(tag)}();")
    return out


@pytest.fixture(scope="module")
def vectors() -> dict:
    return json.loads(VECTORS.read_text(encoding="utf-8"))


@pytest.fixture(scope="module")
def echoed(vectors, tmp_path_factory) -> dict[str, str]:
    lines = [HELPERS]
    for case in vectors["designs"]:
        lines += _cam_block(case["name"], case) + _design_block(case["name"], case) + _derived_block(case["name"], case)
    for k, case in enumerate(vectors["cams"]):
        lines += _cam_block(f"cam{k}", case)
    return echo_driver("\n".join(lines), tmp_path_factory.mktemp("agreement"))


def _limit(key: str) -> float:
    if key.endswith("count") or key.endswith("segments_count"):
        return 0.0
    if "/num/" in key:
        return REL
    return ABS_MM  # mm, unit normals and degrees


def test_vectors_cover_every_example_and_the_extra_cams(vectors):
    from conftest import EXAMPLES

    from vectors import EXTRA_DESIGNS

    assert sorted(c["name"] for c in vectors["designs"]) == sorted([p.stem for p in EXAMPLES] + [n for n, _ in EXTRA_DESIGNS])
    assert {c["values"]["bearing"] for c in vectors["designs"]} >= {"printed", "balls", "rollers", "61816"}
    assert len(vectors["cams"]) >= 4
    forms = {c["values"]["tooth"] for c in vectors["designs"]}
    assert {"involute", "cycloid"} <= forms


def test_every_vector_was_evaluated(vectors, echoed):
    per_cam = len(vectors["cams"][0]["numbers"]) + 3 * len(vectors["cams"][0]["frames"]) \
        + len(vectors["cams"][0]["tooth_layouts"]) + 1
    der = vectors["designs"][0]["derived"]
    per_design = per_cam + 11  # flex tooth 3, circular space 3, two outlines 2 each, teeth on cam 1
    per_design += len(der["layout"]) + len(der["output_stack"]) + 2 + 1 + 3 + 1  # bearing, race, rim, strain, margin
    assert len(echoed) == per_design * len(vectors["designs"]) + per_cam * len(vectors["cams"])


def test_native_library_agrees_with_python(echoed):
    worst: dict[str, tuple[float, str]] = {}
    failures = []
    for key, text in echoed.items():
        value = float(text)
        limit = _limit(key)
        kind = key.split("/", 1)[1].split("/")[0] if "/num/" not in key else "num"
        if not math.isfinite(value) or abs(value) > limit:
            failures.append(f"{key} = {text} (limit {limit:g})")
        if abs(value) >= worst.get(kind, (-1.0, ""))[0]:
            worst[kind] = (abs(value), key)
    report = ", ".join(f"{k}: {v:.3g} ({where})" for k, (v, where) in sorted(worst.items()))
    print(f"\nworst native-vs-Python differences: {report}")
    assert not failures, "\n".join(failures[:20])


def test_derived_figures_cover_strain_layout_and_output(vectors):
    """The derived vectors hold what the native side computes (a design with a 618xx and one with the race)."""
    der = [c["derived"] for c in vectors["designs"]]
    assert all(len(d["layout"]) == 9 and len(d["output_stack"]) == 13 for d in der)
    assert all(d["strain"][0] > 0 and d["rim_thickness"] >= c["values"]["wall"]
               for d, c in zip(der, vectors["designs"]))


def test_root_hint_text_is_python_s(vectors, tmp_path):
    """The h refusal's words and numbers, for roots in the wall (both forms, a shifted involute, a wall too
    thick for any positive dedendum), are exactly the Python side's ParamError."""
    cases = vectors["root_hints"]
    assert any(" or a flex dedendum" not in c["message"] for c in cases)
    body = []
    for k, case in enumerate(cases):
        pairs = ", ".join(f"[{lit(a)}, {lit(b)}]" for a, b in case["values"].items())
        body.append(f'echo(str("FA|hint{k}|", _fa_root_message(fourarc_root_hint(fourarc_design([{pairs}])))));')
        body.append(f'echo(str("FA|margin{k}|", _rel(fourarc_root_hint(fourarc_design([{pairs}]))[0], '
                    f'{lit(case["root_margin"])})));')
    found = echo_driver(HELPERS + "\n".join(body), tmp_path)
    for k, case in enumerate(cases):
        assert found[f"hint{k}"] == case["message"], (case["values"], found[f"hint{k}"])
        assert abs(float(found[f"margin{k}"])) <= REL, (case["values"], found[f"margin{k}"])


def test_warnings_are_python_s(vectors, tmp_path):
    """fourarc_warnings() gives the Python report's warnings (those the library computes), word for word."""
    cases = vectors["warnings"]
    kinds = {w.split(" ", 2)[1] for c in cases for w in c["warnings"]}
    assert {"1.03", "the", "bending", "0.2"} <= kinds and any(not c["warnings"] for c in cases)
    body = []
    for k, case in enumerate(cases):
        pairs = ", ".join(f"[{lit(a)}, {lit(b)}]" for a, b in case["values"].items())
        body.append(f"w{k} = fourarc_warnings(fourarc_design([{pairs}]));")
        body.append(f'echo(str("FA|count{k}|", len(w{k})));')
        body.append(f'for (i = [0 : 1 : len(w{k}) - 1]) echo(str("FA|w{k}_", i, "|", w{k}[i]));')
    found = echo_driver("\n".join(body), tmp_path)
    for k, case in enumerate(cases):
        native = [found[f"w{k}_{i}"] for i in range(int(found[f"count{k}"]))]
        assert native == case["warnings"], (case["values"], native)


def test_lambda_consistent_is_undef_when_no_root(tmp_path):
    # h so large that (R0 + h)(Zc - Zt) = E Zt has no real root: the Python side returns NaN
    from fourarc.geometry.kinematics import lambda_consistent

    args = (30.0, 32, 30, 5.0)
    assert math.isnan(lambda_consistent(*args))
    found = echo_driver(f'echo(str("FA|lc|", is_undef(fourarc_lambda_consistent({", ".join(map(str, args))}))));',
                        tmp_path)
    assert found["lc"] == "true"


def test_place_puts_children_on_the_tooth_frames(tmp_path, vectors):
    """fourarc_place(): a marker at local (0, 1) lands at the frame point at offset 1, for every tooth."""
    case = vectors["designs"][0]
    x = case["inputs"]
    lay = case["tooth_layouts"][1]
    args = f"{lit(x['df'])}, {x['zc']}, {x['zf']}, {lit(x['lambda'])}"
    body = (f"s = fourarc_tooth_arc_lengths(fourarc_cam({args}), {x['zf']}, "
            f"fourarc_flex_rotation({lit(lay['wg_angle_deg'])}, {x['zc']}, {x['zf']}));\n"
            f"fourarc_place({args}, wg_angle = {lit(lay['wg_angle_deg'])}) "
            "echo(str(\"FA|idx\", $idx, \"|\", abs($s - s[$idx])));\n")
    found = echo_driver(body, tmp_path)
    assert len(found) == x["zf"]
    assert max(float(v) for v in found.values()) <= ABS_MM
    # the geometry itself: a thin triangle with its apex at local (0, 1), exported as DXF
    scad = tmp_path / "place.scad"
    scad.write_text(f"use <{LIBRARY}>\nfourarc_place({args}, wg_angle = {lit(lay['wg_angle_deg'])}, offset = 0.5)\n"
                    "    polygon([[-0.05, 0], [0.05, 0], [0, 1]]);\n", encoding="utf-8")
    dxf = tmp_path / "place.dxf"
    proc = run(["-o", str(dxf), str(scad)])
    assert proc.returncode == 0, proc.stderr[-500:]
    vertices = {p for seg in dxf_segments(dxf.read_text()) for p in seg}
    from fourarc.geometry import cam as cam_mod
    import numpy as np

    cam = cam_mod.four_arc_cam(x["df"], x["zc"], x["zf"], x["lambda"])
    apex, _, _ = cam_mod.neutral_frame(cam, np.array(lay["s"]), 1.5)
    base_p, normals, _ = cam_mod.neutral_frame(cam, np.array(lay["s"]), 0.5)
    tangent = np.stack([-normals[:, 1], normals[:, 0]], axis=-1)
    corners = np.concatenate([apex, base_p + 0.05 * tangent, base_p - 0.05 * tangent])
    v = np.array(sorted(vertices))
    dist = np.min(np.linalg.norm(v[None, :, :] - corners[:, None, :], axis=2), axis=1)
    assert dist.max() < DXF_TOLERANCE_MM, f"placed marker off by {dist.max():.3g} mm"
    assert len(v) == 3 * x["zf"]


def test_schema_block_matches_the_schema(tmp_path):
    """The library's generated schema rows are the schema's (names, defaults, ranges)."""
    body = "\n".join(
        f'echo(str("FA|{p.name}|", fourarc_get(fourarc_design(), {lit(p.name)}) == '
        f'{lit(p.default) if p.default is not None else "undef"}));' for p in PARAMS)
    found = echo_driver(body, tmp_path)
    assert found == {p.name: "true" for p in PARAMS}
