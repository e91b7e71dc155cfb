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
import os
import statistics
import subprocess
import sys
import tempfile
import time

from rattle_http import get_json, post_json, start

BIN = os.environ.get("RATTLE_BIN", "target/release/rattle")


TICK = os.sysconf("SC_CLK_TCK")


def cpu_s(pid, children=False):
    """CPU seconds (user + system) of process `pid`, with its reaped children's if asked."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            fields = f.read().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    ticks = int(fields[11]) + int(fields[12])
    if children:
        ticks += int(fields[13]) + int(fields[14])
    return ticks / TICK


def postgres_cpu_s():
    """CPU seconds of every PostgreSQL process, the exited backends' through the postmaster."""
    total = 0.0
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/comm") as f:
                if f.read().strip() != "postgres":
                    continue
            with open(f"/proc/{entry}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
        except OSError:
            continue
        total += cpu_s(entry, children=ppid != 0 and not is_postgres(ppid))
    return total


def is_postgres(pid):
    try:
        with open(f"/proc/{pid}/comm") as f:
            return f.read().strip() == "postgres"
    except OSError:
        return False


def fresh_database(admin, name):
    subprocess.run(["psql", admin, "-q", "-c", f"CREATE DATABASE {name}"], check=True)
    return admin.rsplit("/", 1)[0] + "/" + name


def run_study(admin, workers, members, duration_s, tag):
    db = fresh_database(admin, f"bench_{tag}")
    with tempfile.TemporaryDirectory() as tmp:
        server, url = start(BIN, ["serve", "--addr", "127.0.0.1:0", "--workers", "0",
                                  "--database", db, "--data-dir", tmp])
        procs = [start(BIN, ["worker", "--database", db, "--threads", "1",
                             "--artifacts-dir", f"{tmp}/artifacts"])[0] for _ in range(workers)]
        try:
            base = get_json(f"{url}/api/v1/reference-config")
            base["simulation"]["duration_s"] = duration_s
            spec = {"name": f"bench {tag}", "kind": "grid", "base": base,
                    "parameters": [{"path": "excitation.mean_speed_rpm",
                                    "values": [650 + 5 * i for i in range(members)]}]}
            pg0 = postgres_cpu_s()
            own0 = time.process_time()
            study = post_json(f"{url}/api/v1/studies", spec)
            # Poll seldom (each answer costs the server and this script CPU that the workers
            # would otherwise have); the time is the database's, from the first member's
            # submission to the last one's end (milliseconds, `now_ms`).
            while True:
                s = get_json(f"{url}/api/v1/studies/{study['id']}")
                if s["status"] not in ("queued", "running"):
                    break
                time.sleep(0.5)
            if s["status"] != "succeeded":
                sys.exit(f"study ended {s['status']}")
            span = subprocess.run(
                ["psql", db, "-tA", "-c",
                 "SELECT MAX(finished_at) - MIN(created_at) FROM simulations"],
                check=True, capture_output=True, text=True).stdout
            elapsed = int(span) / 1000
            cpu = {"workers": sum(cpu_s(p.pid) for p in procs), "server": cpu_s(server.pid),
                   "postgres": postgres_cpu_s() - pg0, "poller": time.process_time() - own0}
            return elapsed, cpu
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
        t1, c1 = run_study(admin, 1, a.members, a.duration, f"{k}_1")
        t2, c2 = run_study(admin, 2, a.members, a.duration, f"{k}_2")
        one.append(t1)
        two.append(t2)
        ratios.append(t1 / t2)
        print(f"pair {k + 1}: 1 worker {t1:.2f} s, 2 workers {t2:.2f} s, ratio {t1 / t2:.2f}",
              flush=True)
        for n, c in ((1, c1), (2, c2)):
            print(f"  CPU s with {n}: " + ", ".join(f"{k} {v:.2f}" for k, v in c.items()),
                  flush=True)
    print(f"{a.members} members of {a.duration} s: median 1 worker {statistics.median(one):.2f} s, "
          f"2 workers {statistics.median(two):.2f} s, median ratio {statistics.median(ratios):.2f}")


if __name__ == "__main__":
    main()
