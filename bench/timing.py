"""One timed OpenSCAD export in a fresh process, shared by the benchmark scripts."""

from __future__ import annotations

import os
import struct
import subprocess
import time
from pathlib import Path

from fourarc.render import openscad_command


#: The reference workload :func:`machine_line` times: this many additions in a pure-Python loop.
REFERENCE_STEPS = 1_000_000


def reference_ms(repeats: int = 3) -> float:
    """CPU milliseconds of :data:`REFERENCE_STEPS` pure-Python additions, best of ``repeats``: how fast the
    machine runs at that moment. On the shared machine it moved by up to 2x within minutes with nothing
    else running (docs/engineering-speed.md, 2026-12-22), which the load average does not show."""
    best = float("inf")
    for _ in range(repeats):
        start = time.process_time()
        total = 0
        for i in range(REFERENCE_STEPS):
            total += i
        best = min(best, time.process_time() - start)
    return 1000.0 * best


def machine_line() -> str:
    """The date (UTC), the load average, the cores and the reference loop's time: the conditions of every
    figure printed after it."""
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    return (f"date {time.strftime('%Y-%m-%d %H:%M:%S UTC', time.gmtime())}; load average {load} "
            f"(1, 5, 15 min) on {os.cpu_count()} cores; reference loop {reference_ms():.0f} ms CPU "
            f"({REFERENCE_STEPS:,} Python additions, best of 3)")


def timed_render(args: list[str], out: Path, timeout: float = 600.0) -> tuple[float, float, int]:
    """(seconds, peak MiB, triangles) of ``openscad ... -o out args`` (binary STL); see :func:`timed_render_cpu`."""
    seconds, _, mem, triangles = timed_render_cpu(args, out, timeout)
    return seconds, mem, triangles


def timed_render_cpu(args: list[str], out: Path, timeout: float = 600.0) -> tuple[float, float, float, int]:
    """(wall seconds, CPU seconds, peak MiB, triangles) of ``openscad ... -o out args`` (binary STL).

    CPU seconds are the child's user + system time, which other jobs on a shared
    machine stretch far less than the wall time. Peak memory is the child's own
    maximum resident size (wait4). A run past ``timeout`` is killed and reported
    as infinitely slow.
    """
    start = time.perf_counter()
    proc = subprocess.Popen([openscad_command(), "-q", "--hardwarnings", "--export-format", "binstl", "-o", str(out),
                             *args],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    while True:
        pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
        if pid:
            break
        if time.perf_counter() - start > timeout:
            proc.kill()
            os.wait4(proc.pid, 0)
            return float("inf"), float("inf"), float("nan"), 0
        time.sleep(0.01)
    seconds = time.perf_counter() - start
    if status != 0:
        raise SystemExit(f"bench: OpenSCAD failed on {args[-1]}: {proc.stderr.read().decode()[-400:]}")
    with out.open("rb") as f:
        f.seek(80)
        triangles = struct.unpack("<I", f.read(4))[0]
    return seconds, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0, triangles
