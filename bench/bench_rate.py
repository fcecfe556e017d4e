"""Benchmark of `fourarc rate`: each layout's default design's full rating (band FE plus one mesh
refinement) and its --fast form (the cup's default and examples/pancake_30.toml), and HDP30 as built (examples/reference/hdp30.toml, both flex materials).

Run: ``.venv/bin/python bench/bench_rate.py [--repeat K]``. Prints best-of-K CPU seconds (user + sys of
this process: the machine may be shared, so wall-clock would measure the neighbours) and wall-clock
seconds, and the headline figures; no thresholds (issue 24's goals for the default design, full model
with its refinement at most 20 s and --fast at most 2 s of CPU, are read off this table). The last row is
``fourarc rate --fast --json`` as a whole process (its imports included, the median of max(K, 5) fresh processes,
user + sys by wait4, the on-disk cache off: a cold computation; Python's bytecode cache on, as an
installed package's is: :func:`bench_cli.run_cpu`).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from fourarc.geometry.design import Design
from fourarc.params.config import resolve
from fourarc.rating.model import rate

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_cli import median_run, run_cpu  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    pancake = "examples/pancake_30.toml"
    hdp30 = "examples/reference/hdp30.toml"
    cases = [("default, full (+ refinement)", None, {}, False), ("default, --fast", None, {}, True),
             ("pancake_30, full (+ refinement)", pancake, {}, False),
             ("pancake_30, --fast", pancake, {}, True),
             ("hdp30 PETG, full (+ refinement)", hdp30, {}, False), ("hdp30 PETG, --fast", hdp30, {}, True),
             ("hdp30 PLA, full (+ refinement)", hdp30, {"material": "pla"}, False)]
    print(f"{'case':<38} {'CPU s':>7} {'wall s':>7} {'rated N m':>10} {'ratchet N m':>12} {'K1 N m/rad':>11} "
          f"{'K 0.85-1.5':>11} {'limited by':>20}")
    for label, config, over, fast in cases:
        best, cpu, out = float("inf"), float("inf"), {}
        for _ in range(args.repeat):
            t, c = time.perf_counter(), time.process_time()
            out = rate(Design(resolve(str(ROOT / config) if config else None, over)), fast=fast,
                       convergence=not fast)
            best, cpu = min(best, time.perf_counter() - t), min(cpu, time.process_time() - c)
        secant = out["validation"]["secant_stiffness_Nm_per_rad"]
        print(f"{label:<38} {cpu:7.2f} {best:7.2f} {out['rated_torque_Nm']:10.3f} {out['ratcheting_torque_Nm']:12.3f} "
              f"{out['stiffness_Nm_per_rad']['K1']:11.1f} {secant if secant is not None else 'n/a':>11} "
              f"{out['limited_by']:>20}", flush=True)
    run_cpu(["rate", "--fast", "--json"], "off")  # warm: the bytecode cache written
    cpu, wall, _ = median_run(["rate", "--fast", "--json"], max(args.repeat, 5), "off")
    print(f"{'fourarc rate --fast (whole process)':<38} {cpu:7.2f} {wall:7.2f}   (median of {max(args.repeat, 5)})",
          flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
