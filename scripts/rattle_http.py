"""What the measurement scripts share (standard library only): starting the `rattle` binary
on a free port and reading its address, and JSON over HTTP.

    from rattle_http import start, get_json, post_json
"""
import json
import os
import re
import subprocess
import urllib.request


def start(binary, args, log="error"):
    """Starts `binary ARGS...` with its standard output piped and RUST_LOG set to `log`.
    Returns the process and, for `serve`, its base URL from the line it prints when it
    listens (None for the other commands, which print no such line)."""
    proc = subprocess.Popen([binary, *args], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, text=True,
                            env={**os.environ, "RUST_LOG": log})
    if args[0] != "serve":
        return proc, None
    line = proc.stdout.readline()
    found = re.search(r"listening on (http://\S+)", line)
    if found is None:
        proc.kill()
        raise SystemExit(f"{binary} serve did not start: {line!r}")
    return proc, found.group(1)


def get_bytes(url, timeout=120):
    """The body of a GET."""
    with urllib.request.urlopen(url, timeout=timeout) as r:
        return r.read()


def get_json(url, timeout=120):
    """The JSON body of a GET."""
    return json.loads(get_bytes(url, timeout))


def post_json(url, body, timeout=120):
    """POSTs `body` as JSON; returns the JSON answer."""
    req = urllib.request.Request(url, data=json.dumps(body).encode(), method="POST",
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=timeout) as r:
        return json.loads(r.read())
