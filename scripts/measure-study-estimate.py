#!/usr/bin/env python3
"""Checks the Study tab's run-time estimate (web/js/study.js, docs/web.md "Study") against a
real `rattle serve` with 2 workers: a grid of N runs over the oil temperature (the
`oil-temperature` preset's base), timed from submission to the last member done.

    python3 scripts/measure-study-estimate.py target/release/rattle [MEMBERS [DURATION_S]]

Prints the wall time, the wall time per simulated second of each wave of `workers` members
(the figure the page's estimate uses), and the page's estimate for the same study.
"""
import re, sys, tempfile, time

from rattle_http import get_json, post_json, start

def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/rattle"
    members = int(sys.argv[2]) if len(sys.argv) > 2 else 16
    duration = float(sys.argv[3]) if len(sys.argv) > 3 else 1.0
    with open("web/js/study.js") as f:
        per_s = float(re.search(r"WALL_S_PER_SIMULATED_S = ([0-9.]+)", f.read()).group(1))
    data = tempfile.mkdtemp(prefix="rattle-estimate-")
    server, base = start(binary, ["serve", "--addr", "127.0.0.1:0", "--workers", "2",
                                  "--data-dir", data])
    try:
        workers = get_json(f"{base}/healthz")["workers"]
        presets = {p["name"]: p for p in get_json(f"{base}/api/v1/studies/presets")}
        spec = presets["oil-temperature"]["spec"]
        spec["name"] = "estimate check"
        spec["base"]["simulation"]["duration_s"] = duration
        spec["base"]["simulation"]["discard_s"] = min(0.2, duration / 4)
        spec["parameters"] = [{"path": "lubricant.viscosity_temperature.oil_temperature_c",
                               "start": 10, "stop": 90, "count": members}]
        began = time.time()
        s = post_json(f"{base}/api/v1/studies", spec)
        while s["status"] not in ("succeeded", "failed", "cancelled"):
            time.sleep(0.1)
            s = get_json(f"{base}/api/v1/studies/{s['id']}")
        wall = time.time() - began
        waves = -(-members // workers)
        print(f"{members} members of {duration} s on {workers} workers: {wall:.2f} s wall "
              f"({s['status']}); {wall / (waves * duration):.3f} s of wall time per simulated "
              f"second per wave; the page estimates {waves * duration * per_s:.2f} s")
    finally:
        server.terminate()
        server.wait()

if __name__ == "__main__":
    main()
