"""Native-library benchmark (called by `make bench` through bench/bench.py, or alone):
the time OpenSCAD takes to render each part of the default preset from
scad/harmonic_drive.scad (the library computes every outline itself, the
conjugate circular spline's sweep included), against the same part from the
Python-emitted self-contained file (outlines baked in).

Each render is a fresh headless OpenSCAD process exporting binary STL; the
best of --repeats runs is shown. Numbers are measured here; nothing is asserted.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ENTRY = ROOT / "scad" / "harmonic_drive.scad"
PRESETS = ROOT / "scad" / "harmonic_drive.json"
sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import timed_render  # noqa: E402

PARTS = ("flex_spline", "wave_generator", "circular_spline", "motor_mount")


def native(part: str, out: Path, repeats: int, preset: str | None = None, values: dict | None = None
           ) -> tuple[float, float, int]:
    from fourarc.emit.customizer import scad_literal

    source = ["-p", str(PRESETS), "-P", preset] if preset else \
        [arg for k, v in (values or {}).items() for arg in ("-D", f"{k}={scad_literal(v)}")]
    args = [*source, "-D", f'part="{part}"', str(ENTRY)]
    return min((timed_render(args, out) for _ in range(repeats)), key=lambda r: r[0])


def python_emitted(scad: Path, out: Path, repeats: int) -> tuple[float, float, int]:
    return min((timed_render([str(scad)], out) for _ in range(repeats)), key=lambda r: r[0])


def run(repeats: int = 3, preset: str | None = None) -> dict[str, dict[str, tuple[float, float, int]]]:
    """{part: {"native": (s, MiB, triangles), "python": (...)}} for the default preset.

    Every part comes from the preset itself. For a conjugate preset the circular spline
    and motor mount are also timed on the same design with tooth = flex_tooth (the
    closed-form ring; keys "circular_spline*" and "motor_mount*").
    """
    from fourarc.build import generate_files
    from fourarc.cli.scad import preset_names
    from fourarc.geometry.design import Design
    from fourarc.params.config import DEFAULT_DESIGN, resolve

    preset = preset or DEFAULT_DESIGN
    if preset not in preset_names(ROOT):  # OpenSCAD would silently render the defaults instead
        raise SystemExit(f"bench_native: no preset {preset!r} in {PRESETS.name}")
    config = ROOT / "examples" / f"{preset}.toml"
    inputs = resolve(config if config.exists() else None)
    jobs = [(part, part, inputs, preset) for part in PARTS]
    if inputs["tooth"] not in ("involute", "cycloid"):
        variant = resolve(config if config.exists() else None, {"tooth": inputs["flex_tooth"]})
        jobs += [(f"{part}*", part, variant, None) for part in ("circular_spline", "motor_mount")]
    results: dict[str, dict[str, tuple[float, float, int]]] = {}
    with tempfile.TemporaryDirectory(prefix="fourarc-bench-native-") as tmp_name:
        tmp = Path(tmp_name)
        for key, part, design_inputs, own_preset in jobs:
            files = generate_files(Design(design_inputs), preset)
            scad = tmp / f"{part}.scad"
            scad.write_text(files[f"{part}.scad"], encoding="utf-8")
            values = {k: v for k, v in design_inputs.as_dict().items() if v is not None}
            results[key] = {
                "native": native(part, tmp / f"n_{part}.stl", repeats, own_preset, values),
                "python": python_emitted(scad, tmp / f"p_{part}.stl", repeats)}
    return results


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--preset", default=None, help="parameter set (default: the default design)")
    args = parser.parse_args(argv)
    from fourarc.params.config import DEFAULT_DESIGN

    print(f"native library vs Python-emitted files, preset {args.preset or DEFAULT_DESIGN}, "
          f"best of {args.repeats} (binary STL, OpenSCAD {_version()})")
    print(f"{'part':16} {'native s':>9} {'MiB':>6} {'tris':>7} {'python s':>9} {'MiB':>6} {'tris':>7}")
    results = run(args.repeats, args.preset)
    for part, row in results.items():
        n = row["native"]
        line = f"{part:16} {n[0]:9.2f} {n[1]:6.0f} {n[2]:7d}"
        p = row["python"]
        line += f" {p[0]:9.2f} {p[1]:6.0f} {p[2]:7d}"
        print(line, flush=True)
    if any(k.endswith("*") for k in results):
        print("* the same design with tooth = flex_tooth (closed-form involute/cycloid ring), for comparison")
    return 0


def _version() -> str:
    from fourarc.render import openscad_command

    proc = subprocess.run([openscad_command(), "--version"], capture_output=True, text=True)
    return (proc.stderr or proc.stdout).strip().split()[-1] if (proc.stderr or proc.stdout).strip() else "?"


if __name__ == "__main__":
    sys.exit(main())
