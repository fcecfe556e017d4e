"""Benchmark of `fourarc rate`: the default design's full rating (band FE plus one mesh refinement),
its --fast form, and the HDP30-like reference.

Run: ``.venv/bin/python bench/bench_rate.py [--repeat K]``. Prints best-of-K wall-clock
seconds and the headline figures; no thresholds (the issue's goal, under 30 s for the
default design, is read off this table).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from fourarc.geometry.design import Design
from fourarc.params.config import resolve
from fourarc.rating.model import rate

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2)
    args = ap.parse_args()
    cases = [("default, full (+ refinement)", None, False), ("default, --fast", None, True),
             ("hdp30_like, full (+ refinement)", "examples/reference/hdp30_like.toml", False),
             ("hdp30_like, --fast", "examples/reference/hdp30_like.toml", True)]
    print(f"{'case':<34} {'best s':>8} {'rated N m':>10} {'ratchet N m':>12} {'K1 N m/rad':>11} {'limited by':>20}")
    for label, config, fast in cases:
        best, out = float("inf"), {}
        for _ in range(args.repeat):
            t = time.perf_counter()
            out = rate(Design(resolve(str(ROOT / config) if config else None, {})), fast=fast,
                       convergence=not fast)
            best = min(best, time.perf_counter() - t)
        print(f"{label:<34} {best:8.2f} {out['rated_torque_Nm']:10.3f} {out['ratcheting_torque_Nm']:12.3f} "
              f"{out['stiffness_Nm_per_rad']['K1']:11.1f} {out['limited_by']:>20}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
