#!/usr/bin/env python3
"""Throughput of `rattle worker` processes on one PostgreSQL database (issue 12).

Runs the same study (MEMBERS runs of the reference gearbox at different speeds) with one
`rattle serve --workers 0` and first 1, then 2 worker processes of one thread each, in
alternating pairs on fresh databases, and prints the wall time from submission to the
study's end and the ratio of each pair. Needs a cluster: run it as

    scripts/with-postgres.sh python3 scripts/bench-workers.py [--pairs 3] [--members 40]

with a release binary (`cargo build --release -p rattle-server`).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request

BIN = os.environ.get("RATTLE_BIN", "target/release/rattle")


def start(args):
    p = subprocess.Popen([BIN, *args], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                         env={**os.environ, "RUST_LOG": "error"}, text=True)
    return p, p.stdout.readline().strip()


def request(url, body=None):
    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(url, data=data, headers={"content-type": "application/json"})
    with urllib.request.urlopen(req) as r:
        return json.load(r)


def fresh_database(admin, name):
    subprocess.run(["psql", admin, "-q", "-c", f"CREATE DATABASE {name}"], check=True)
    return admin.rsplit("/", 1)[0] + "/" + name


def run_study(admin, workers, members, duration_s, tag):
    db = fresh_database(admin, f"bench_{tag}")
    with tempfile.TemporaryDirectory() as tmp:
        server, line = start(["serve", "--addr", "127.0.0.1:0", "--workers", "0",
                              "--database", db, "--data-dir", tmp])
        url = line.removeprefix("rattle listening on ")
        procs = [start(["worker", "--database", db, "--threads", "1",
                        "--artifacts-dir", f"{tmp}/artifacts"])[0] for _ in range(workers)]
        try:
            base = request(f"{url}/api/v1/reference-config")
            base["simulation"]["duration_s"] = duration_s
            spec = {"name": f"bench {tag}", "kind": "grid", "base": base,
                    "parameters": [{"path": "excitation.mean_speed_rpm",
                                    "values": [650 + 5 * i for i in range(members)]}]}
            t0 = time.monotonic()
            study = request(f"{url}/api/v1/studies", spec)
            while True:
                s = request(f"{url}/api/v1/studies/{study['id']}")
                if s["status"] not in ("queued", "running"):
                    break
                time.sleep(0.05)
            elapsed = time.monotonic() - t0
            if s["status"] != "succeeded":
                sys.exit(f"study ended {s['status']}")
            return elapsed
        finally:
            for p in [server, *procs]:
                p.kill()
                p.wait()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--members", type=int, default=40)
    ap.add_argument("--duration", type=float, default=1.0, help="simulated seconds a member")
    a = ap.parse_args()
    admin = os.environ["RATTLE_TEST_POSTGRES"]
    ratios, one, two = [], [], []
    for k in range(a.pairs):
        t1 = run_study(admin, 1, a.members, a.duration, f"{k}_1")
        t2 = run_study(admin, 2, a.members, a.duration, f"{k}_2")
        one.append(t1)
        two.append(t2)
        ratios.append(t1 / t2)
        print(f"pair {k + 1}: 1 worker {t1:.2f} s, 2 workers {t2:.2f} s, ratio {t1 / t2:.2f}",
              flush=True)
    print(f"{a.members} members of {a.duration} s: median 1 worker {statistics.median(one):.2f} s, "
          f"2 workers {statistics.median(two):.2f} s, median ratio {statistics.median(ratios):.2f}")


if __name__ == "__main__":
    main()
