"""`make bench`: render time, peak memory and triangle count per part of the default design
on this machine's OpenSCAD, against a naive per-tooth CSG reference; then `make print`'s
wall time, and the simulation and native-library benchmarks where present.

Numbers are measured here, each render a fresh OpenSCAD process; nothing is asserted.
"""

from __future__ import annotations

import argparse
import os
import struct
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

from fourarc.build import generate_files  # noqa: E402
from fourarc.geometry.design import Design  # noqa: E402
from fourarc.params.config import resolve  # noqa: E402
from fourarc.params.schema import validate  # noqa: E402
from fourarc.parts import drive  # noqa: E402
from fourarc.render import openscad_command  # noqa: E402
from naive import naive_circular, naive_flex  # noqa: E402


def render(scad: Path, timeout: float) -> tuple[float, float, int]:
    """(seconds, peak MiB, triangles) of one OpenSCAD export in a fresh process."""
    out = scad.with_suffix(".stl")
    start = time.perf_counter()
    proc = subprocess.Popen([openscad_command(), "-q", "--export-format", "binstl", "-o", str(out), str(scad)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = start + timeout
    while True:
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            break
        if time.perf_counter() > deadline:
            proc.kill()
            os.wait4(proc.pid, 0)
            return float("inf"), float("nan"), 0
        time.sleep(0.01)
    seconds = time.perf_counter() - start
    if status != 0:
        raise SystemExit(f"bench: OpenSCAD failed on {scad.name}")
    with out.open("rb") as f:
        f.seek(80)
        triangles = struct.unpack("<I", f.read(4))[0]
    return seconds, usage.ru_maxrss / 1024.0, triangles


def best_of(scad: Path, repeats: int, timeout: float) -> tuple[float, float, int]:
    runs = [render(scad, timeout) for _ in range(repeats)]
    return min(runs, key=lambda r: r[0])


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", help="design (default: the default design)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-naive", action="store_true", help="skip the slow naive reference")
    args = ap.parse_args()
    inputs = resolve(args.config) if args.config else validate({})
    design = Design(inputs)
    lay, parts = drive.build_parts(design)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        start = time.perf_counter()
        files = generate_files(design, "bench")
        gen = time.perf_counter() - start
        for name, text in files.items():
            (tmp / name).write_text(text)
        print(f"OpenSCAD: {subprocess.run([openscad_command(), '--version'], capture_output=True, text=True).stderr.strip()}")
        print(f"generate all .scad files in Python: {gen:.3f} s\n")
        print(f"{'part':<16} {'time s':>8} {'peak MiB':>9} {'triangles':>10} | {'naive s':>8} {'MiB':>6} {'tris':>8} {'ratio':>6}")
        naive = {"flex_spline": naive_flex(design, lay), "circular_spline": naive_circular(design, lay)}
        for part in drive.PART_NAMES:
            t, mem, tris = best_of(tmp / f"{part}.scad", args.repeats, 600)
            row = f"{part:<16} {t:8.3f} {mem:9.1f} {tris:10d} |"
            if part in naive and not args.no_naive:
                ref = tmp / f"naive_{part}.scad"
                ref.write_text(naive[part])
                nt, nmem, ntris = render(ref, 1800)
                row += f" {nt:8.2f} {nmem:6.0f} {ntris:8d} {nt / t:6.0f}x"
            else:
                row += f" {'-':>8} {'-':>6} {'-':>8} {'-':>6}"
            print(row, flush=True)
    start = time.perf_counter()
    subprocess.run(["make", "-s", "print"], cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
    print(f"\nmake print (default design, set-up already done): {time.perf_counter() - start:.2f} s wall")
    for extra in ("bench_sim.py", "bench_native.py"):
        path = Path(__file__).with_name(extra)
        if path.exists():
            print(f"\n== {extra}", flush=True)
            subprocess.run([sys.executable, str(path)], check=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
