"""CPU time and peak memory of the commands a maker waits on (issue #26's table): `fourarc design
--json` on the default design, and `fourarc print` as a whole process, the OpenSCAD renders it starts
included; each on a design seen before (its slow results and meshes kept by :mod:`fourarc.cache`,
Python's bytecode cache and the OS's caches already there: the issue's "warm") and on one not seen
(what a maker trying a new value waits for: `design` with the cache off, `print` with an empty one).

Each run is a fresh process; CPU is user + system of it and every child it waited for (wait4),
which other jobs on a shared machine stretch far less than the wall time. The runs use a cache
folder of their own (FOURARC_CACHE), never the user's. Nothing is asserted.
Run alone: ``.venv/bin/python bench/bench_cli.py [--repeats N]``.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def fourarc_command() -> list[str]:
    """The venv's ``fourarc`` script beside this interpreter, else ``python -m fourarc.cli``."""
    script = Path(sys.executable).with_name("fourarc")
    return [str(script)] if script.exists() else [sys.executable, "-m", "fourarc.cli"]


#: The commands' environment: Python writes and reads its bytecode cache, as an installed package's is
#: (a shell with PYTHONDONTWRITEBYTECODE set would compile every module on every run: 0.2 s of design's CPU).
ENV = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}


def run_cpu(args: list[str], cache: Path | str) -> tuple[float, float, float]:
    """(CPU s, wall s, peak MiB of the largest process) of ``fourarc args`` in a fresh process, ``cache``
    its FOURARC_CACHE (a folder, or ``"off"``: nothing read or written)."""
    start = time.perf_counter()
    proc = subprocess.Popen([*fourarc_command(), *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            env={**ENV, "FOURARC_CACHE": str(cache)})
    _, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - start
    if status != 0:
        raise SystemExit(f"bench: fourarc {' '.join(args)} failed: {proc.stderr.read().decode()[-400:]}")
    return usage.ru_utime + usage.ru_stime, wall, usage.ru_maxrss / 1024.0


def median_run(args: list[str], repeats: int, cache: Path | str | None = None, fresh: Path | None = None
               ) -> tuple[float, float, float]:
    """Median CPU and wall of ``repeats`` runs, and the largest peak memory: with the one ``cache``
    (a folder, or ``"off"``), or each with an empty folder of its own under ``fresh`` (a design not seen
    before)."""
    runs = []
    for k in range(repeats):
        folder = cache if fresh is None else Path(tempfile.mkdtemp(prefix=f"cache-{k}-", dir=fresh))
        runs.append(run_cpu(args, folder))
    return (statistics.median(r[0] for r in runs), statistics.median(r[1] for r in runs), max(r[2] for r in runs))


def run(repeats: int = 5) -> dict[str, tuple[float, float, float]]:
    """{row: (median CPU s, median wall s, peak MiB)} for `design --json` and `print`, each on a design
    seen before (the issue's warm rows) and on a new one; the new design's `design --json` runs with
    the cache off (FOURARC_CACHE=off: every result computed, nothing written), issue #26's goal row."""
    design = ["design", "--json"]
    out = {}
    with tempfile.TemporaryDirectory(prefix="fourarc-bench-cli-") as tmp:
        cache, fresh = Path(tmp) / "cache", Path(tmp) / "fresh"
        fresh.mkdir()
        run_cpu(design, cache)  # warm: the bytecode cache written, the design's results kept
        out["fourarc design --json"] = median_run(design, repeats, cache)
        out["fourarc design --json, new (cache off)"] = median_run(design, repeats, "off")
        build = ["print", "--out", str(Path(tmp) / "build")]
        run_cpu(build, cache)  # warm: the folders exist, the meshes are kept, the files in the OS's cache
        out["fourarc print (whole process, warm)"] = median_run(build, max(1, repeats // 2), cache)
        out["fourarc print, new design"] = median_run(build, 1, fresh=fresh)
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print(f"{'command (default design)':<38} {'CPU s':>7} {'wall s':>7} {'peak MiB':>9}   (median of runs)")
    for row, (cpu, wall, mem) in run(args.repeats).items():
        print(f"{row:<38} {cpu:7.2f} {wall:7.2f} {mem:9.0f}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
