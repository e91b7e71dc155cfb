#!/usr/bin/env python3
"""Measures the coefficients of the service's compute-cost estimate (server/src/budget.rs).

Runs the reference gearbox with the release binary for several tolerances (dopri5) and
steps (newmark), reads the accepted steps from each result's `solver` section and times the
run, then fits

    dopri5, dop853:  steps per simulated second = A * tolerance^-B     (log-log least squares)
    newmark: steps per simulated second = max(1 / step_s, film-limited rate)
    both:    wall seconds = c0 + steps * seconds_per_step      (least squares)

Usage: cargo build --release -p rattle-server && scripts/measure-cost.py [target/release/rattle]
"""

import json
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/rattle"


def run(sim: dict) -> tuple[int, float, float]:
    """(accepted steps, wall seconds, simulated seconds) of the reference with `sim` set."""
    config = json.loads(subprocess.check_output([BIN, "reference-config"]))
    config["simulation"].update(sim)
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "c.json"
        out = Path(d) / "r.json"
        path.write_text(json.dumps(config))
        start = time.perf_counter()
        subprocess.check_call([BIN, "simulate", "--config", str(path), "--out", str(out)])
        wall = time.perf_counter() - start
        steps = json.loads(out.read_text())["solver"]["steps"]
    return steps, wall, config["simulation"]["duration_s"]


def fit_line(xs, ys):
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    slope = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    return my - slope * mx, slope


def main():
    rows = {"dopri5": [], "dop853": [], "newmark": []}
    for pair in ["dopri5", "dop853"]:
        for tol in [1e-4, 1e-6, 1e-8, 1e-10, 1e-12]:
            duration = 0.5 if tol >= 1e-10 else 0.2
            sim = {"integrator": pair, "tolerance": tol, "duration_s": duration,
                   "discard_s": 0.1}
            steps, wall, d = run(sim)
            rows[pair].append((tol, steps / d, steps, wall))
            print(f"{pair}  tolerance {tol:.0e}: {steps / d:10.4g} steps/s, {steps:9d} steps, "
                  f"{wall:7.3f} s wall", flush=True)
    for step in [1e-4, 1e-5, 1e-6, 1e-7]:
        duration = 0.5 if step >= 1e-6 else 0.15
        sim = {"integrator": "newmark", "step_s": step, "duration_s": duration,
               "discard_s": 0.1}
        steps, wall, d = run(sim)
        rows["newmark"].append((step, steps / d, steps, wall))
        print(f"newmark step_s    {step:.0e}: {steps / d:10.4g} steps/s, {steps:9d} steps, "
              f"{wall:7.3f} s wall", flush=True)

    # dopri5: log(steps/s) = log A - B log(tol), over the tolerances where the error, not
    # the largest step, limits the step.
    for pair in ["dopri5", "dop853"]:
        pts = [(math.log(t), math.log(r)) for t, r, _, _ in rows[pair] if r > 1.5e4]
        log_a, slope = fit_line([p[0] for p in pts], [p[1] for p in pts])
        print(f"\n{pair.upper()}_A = {math.exp(log_a):.4g}, {pair.upper()}_B = {-slope:.4g}")
    film = rows["newmark"][0][1]
    print(f"NEWMARK_FILM_STEPS_PER_S = {film:.4g} (at step_s = 1e-4)")
    for name in ["dopri5", "dop853", "newmark"]:
        c0, per_step = fit_line([r[2] for r in rows[name]], [r[3] for r in rows[name]])
        print(f"{name.upper()}_S_PER_STEP = {per_step:.4g} (fixed part {c0:.3f} s)")


if __name__ == "__main__":
    main()
