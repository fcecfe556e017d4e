// Appended to scad/harmonic_drive.scad (its last line, the fourarc_drive() call, removed) by the
// page's worker: echoes the design report from the library's own functions, every number exactly
// (OpenSCAD's str() keeps 6 digits, so a number goes out as integer chunks: see src/design.js).
function _web_exact(x) =
    is_undef(x) || x != x ? "null"
    : x == 0 ? "0"
    : let (a = abs(x), e = floor(log(a)), m = a / pow(10, e), c1 = floor(m * 1e4), r1 = m * 1e4 - c1,
           c2 = floor(r1 * 1e5), c3 = round((r1 * 1e5 - c2) * 1e5))
      str(x < 0 ? "-" : "+", c1, ":", c2, ":", c3, ":", e);

module _web_report(d) {
    g = function (k) fourarc_get(d, k);
    df = g("df"); zc = g("zc"); zf = g("zf"); lam = g("lambda"); h = g("h");
    cam = fourarc_design_cam(d);
    // strain of the rim under the teeth (wall to root, at least the wall), as the Python Design
    // (the library's fourarc_bending_strain() bends the wall alone)
    root_offset = fourarc_flex_tooth(d)[3] - cam[0];
    rim = max(g("wall"), root_offset + 0.5 * g("wall"));
    R = 0.5 * (cam[0] + cam[1]);
    strain = [0.5 * rim * abs(1 / cam[0] - 1 / R), 0.5 * rim * abs(1 / cam[1] - 1 / R),
              _FOURARC_STRAIN_LIMITS[search([g("material")], _FOURARC_STRAIN_LIMITS)[0]][1]];
    lay = fourarc_layout(d);
    out = fourarc_output_stack(d, lay);
    delta = fourarc_delta(df, zc, zf, lam);
    results = [
        ["i", fourarc_i(zc, zf)], ["delta", delta], ["E", cam[2]], ["R0", cam[0]], ["R1", cam[1]],
        ["R", 0.5 * (cam[0] + cam[1])], ["long_axis_radius", cam[0] + cam[2]], ["short_axis_radius", cam[1] - cam[2]],
        ["Zt", fourarc_Zt(df, zc, zf, lam)], ["Z1", fourarc_Z1(df, zc, zf, lam)],
        ["mt", fourarc_mt(df, zc, zf, lam, h)], ["Rc", fourarc_Rc(df, zc, zf, lam, h)],
        ["ratio", fourarc_ratio(zc, zf)], ["perimeter", fourarc_perimeter(df, zc, zf, lam)],
        ["sinusoid_perimeter", fourarc_sinusoid_perimeter(df, delta)],
        ["lambda_consistent", fourarc_lambda_consistent(df, zc, zf, h)],
        ["h_consistent", fourarc_h_consistent(df, zc, zf, lam)],
        ["strain_arc_AB", strain[0]], ["strain_arc_BC", strain[1]], ["strain_max", max(strain[0], strain[1])],
        ["strain_limit", strain[2]], ["flex_root_offset", root_offset],
        ["root_margin", root_offset - 0.5 * g("wall")]];
    for (r = results) echo(str("FA|results|", r[0], "|", _web_exact(r[1])));
    for (k = ["cup_length", "band_z", "housing_d"]) echo(str("FA|layout|", k, "|", _web_exact(fourarc_get(lay, k))));
    for (k = ["z_top", "z_diaphragm", "z_cover_top", "z_housing"])
        echo(str("FA|layout|", k, "|", _web_exact(fourarc_get(out, k))));
    echo(str("FA|layout|race|", is_undef(fourarc_get(out, "race")) ? 0 : 1));
    bearing = fourarc_get(out, "bearing");
    echo(str("FA|text|output_bearing|", is_undef(bearing) ? "printed ball race" : bearing[0]));
}
_web_report(design);
