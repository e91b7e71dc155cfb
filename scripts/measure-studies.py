#!/usr/bin/env python3
"""Measures issue 11's study bars through the API of a real `rattle serve` (release build):
a 5 x 5 grid of 1 s reference runs (oil temperature x idle speed) and a 200-member Monte
Carlo of 1 s runs over the 3rd gear's backlash, drag clearance and wheel inertia.

    python3 scripts/measure-studies.py target/release/rattle

Prints the wall time from submission to the last member done, the database growth (the
SQLite file and its WAL) and the artifacts directory's growth, and checks that the Monte
Carlo statistics of two submissions of the same seed are identical.
"""
import json, os, sys, tempfile, time

from rattle_http import get_json, post_json, start

def size(path):
    total = 0
    for root, _, files in os.walk(path):
        total += sum(os.path.getsize(os.path.join(root, f)) for f in files)
    return total

def run(base, spec, data):
    db0, art0 = size(os.path.join(data, "db")), size(os.path.join(data, "artifacts"))
    began = time.time()
    s = post_json(f"{base}/api/v1/studies", spec)
    while s["status"] not in ("succeeded", "failed", "cancelled"):
        time.sleep(0.2)
        s = get_json(f"{base}/api/v1/studies/{s['id']}")
    wall = time.time() - began
    db, art = size(os.path.join(data, "db")) - db0, size(os.path.join(data, "artifacts")) - art0
    return s, wall, db, art

def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "target/release/rattle"
    data = tempfile.mkdtemp(prefix="rattle-studies-")
    os.makedirs(os.path.join(data, "db"))
    server, base = start(binary, [
        "serve", "--addr", "127.0.0.1:0", "--workers", "2",
        "--database", f"sqlite://{data}/db/rattle.db", "--artifacts-dir", f"{data}/artifacts"])
    try:
        presets = {p["name"]: p for p in get_json(f"{base}/api/v1/studies/presets")}
        grid = presets["operating-envelope"]["spec"]
        grid["name"] = "5 x 5 envelope"
        grid["parameters"] = [
            {"path": "lubricant.viscosity_temperature.oil_temperature_c",
             "values": [0, 20, 40, 60, 80]},
            {"path": "excitation.mean_speed_rpm", "values": [700, 750, 794.4, 850, 900]},
        ]
        s, wall, db, art = run(base, grid, data)
        print(f"5 x 5 grid: {s['status']}, {s['progress']['done']} of "
              f"{s['progress']['total']} members in {wall:.1f} s wall; database +{db / 1e6:.1f} MB, "
              f"artifacts +{art / 1e6:.1f} MB")
        mc = presets["production-scatter"]["spec"]
        s, wall, db, art = run(base, mc, data)
        print(f"200-member Monte Carlo: {s['status']}, {s['progress']['done']} members in "
              f"{wall:.1f} s wall; database +{db / 1e6:.1f} MB, artifacts +{art / 1e6:.1f} MB")
        again = post_json(f"{base}/api/v1/studies", mc)
        print("same seed, same statistics:",
              json.dumps(again["summary"], sort_keys=True) == json.dumps(s["summary"], sort_keys=True))
        rho = s["summary"]["statistics"]["3rd.rattle_ratio"]["sensitivity"]
        print("3rd rattle ratio, rank correlations:", {k.split(".")[-1]: round(v, 3) for k, v in rho.items()})
    finally:
        server.terminate()
        server.wait()

if __name__ == "__main__":
    main()
