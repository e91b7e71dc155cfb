#!/usr/bin/env python3
"""Server memory and /healthz latency while a largest run computes and 40 clients download
the artifacts of another one (docs/performance.md, "Light results").

    cargo build --release -p rattle-server
    python3 scripts/measure-load.py [target/release/rattle]

Starts `rattle serve` on a free port with a temporary database, runs one largest accepted
run (240 000 samples per channel) to completion, then submits a second one and, while it
computes, starts 40 clients at once on the first one's artifacts: 15 Parquet downloads, 10
CSV downloads of three channels, 10 loops of channel envelopes and windows, and 5 slow
readers of the full CSV (64 kB every 100 ms). Samples the server's VmRSS every 50 ms and
times GET /healthz every 100 ms. Prints the figures; asserts nothing.
"""

import os
import sys
import tempfile
import threading
import time
import urllib.request

from rattle_http import get_bytes, get_json, post_json, start

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/rattle"
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def start_server(data):
    return start(BIN, ["serve", "--addr", "127.0.0.1:0", "--data-dir", data, "--workers", "1",
                       "--web-dir", os.path.join(ROOT, "web")], log="warn")


def largest(url, name):
    c = get_json(f"{url}/api/v1/reference-config")
    c["name"] = name
    c["simulation"]["duration_s"] = 20.199
    c["simulation"]["discard_s"] = 0.2
    return c


def wait(url, job_id):
    while True:
        s = get_json(f"{url}/api/v1/simulations/{job_id}")
        if s["status"] not in ("queued", "running"):
            return s
        time.sleep(0.05)


def rss_kb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def main():
    data = tempfile.mkdtemp(prefix="rattle-load-")
    proc, url = start_server(data)
    try:
        t = time.time()
        first = post_json(f"{url}/api/v1/simulations", largest(url, "largest A"))["id"]
        wait(url, first)
        print(f"largest run A computed and stored in {time.time() - t:.1f} s")
        peak_alone = rss_kb(proc.pid)
        base = f"{url}/api/v1/simulations/{first}"
        second = post_json(f"{url}/api/v1/simulations", largest(url, "largest B"))["id"]

        stop = threading.Event()
        rss, health = [], []

        def sample():
            while not stop.is_set():
                rss.append(rss_kb(proc.pid))
                time.sleep(0.05)

        def probe():
            while not stop.is_set():
                t0 = time.perf_counter()
                get_bytes(f"{url}/healthz", timeout=30)
                health.append(time.perf_counter() - t0)
                time.sleep(0.1)

        done = {"bytes": 0, "errors": 0}
        lock = threading.Lock()

        def count(n):
            with lock:
                done["bytes"] += n

        def download(path, slow=False):
            try:
                with urllib.request.urlopen(f"{base}{path}", timeout=300) as r:
                    while chunk := r.read(65536):
                        count(len(chunk))
                        if slow:
                            time.sleep(0.1)
                            if stop.is_set():
                                break
            except Exception as e:  # noqa: BLE001 - counted, reported
                with lock:
                    done["errors"] += 1
                print("client error:", e)

        def channels():
            for name in ["x1", "y1", "film_3rd_drive", "accel_phi_3"] * 3:
                for q in ["?points=1400", "?from_s=5&to_s=5.1", "?from_s=1&to_s=15&points=700"]:
                    download(f"/channels/{name}{q}")

        clients = (
            [threading.Thread(target=download, args=("/result/time-histories.parquet",)) for _ in range(15)]
            + [threading.Thread(target=download, args=("/result/time-histories.csv?channels=x1,y1,x2",)) for _ in range(10)]
            + [threading.Thread(target=channels) for _ in range(10)]
            + [threading.Thread(target=download, args=("/result/time-histories.csv", True)) for _ in range(5)]
        )
        monitors = [threading.Thread(target=sample), threading.Thread(target=probe)]
        for m in monitors:
            m.start()
        t = time.time()
        for c in clients:
            c.start()
        status = wait(url, second)
        computed = time.time() - t
        for c in clients[:35]:
            c.join()
        fast_done = time.time() - t
        time.sleep(2)  # the slow readers go on a little
        stop.set()
        for c in clients + monitors:
            c.join()
        health.sort()
        p95 = health[int(0.95 * (len(health) - 1))]
        print(f"largest run B {status['status']} {computed:.1f} s after the 40 clients started; "
              f"the 35 fast clients done after {fast_done:.1f} s, {done['bytes'] / 1e6:.0f} MB "
              f"served, {done['errors']} errors")
        print(f"VmRSS: {peak_alone / 1024:.0f} MB after run A; peak {max(rss) / 1024:.0f} MB "
              f"during B and the 40 clients ({len(rss)} samples)")
        print(f"/healthz: {len(health)} probes, median {1e3 * health[len(health) // 2]:.1f} ms, "
              f"p95 {1e3 * p95:.1f} ms, max {1e3 * health[-1]:.1f} ms")
        sizes = {f: os.path.getsize(os.path.join(data, "artifacts", first, f))
                 for f in os.listdir(os.path.join(data, "artifacts", first))}
        print(f"files of a largest run: {sizes}")
    finally:
        proc.terminate()
        proc.wait()


if __name__ == "__main__":
    main()
