#!/usr/bin/env python3
"""Submit the reference gearbox (shortened), wait for it, read its metrics into pandas.

Uses the client generated from the server's OpenAPI document (clients/python/rattle_client,
see README.md beside this file). Usage: example.py [http://127.0.0.1:8080]
"""

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import pandas as pd  # noqa: E402
from rattle_client import Client  # noqa: E402
from rattle_client.api.configuration import reference_config  # noqa: E402
from rattle_client.api.results import result  # noqa: E402
from rattle_client.api.simulations import get_simulation, submit  # noqa: E402

url = sys.argv[1] if len(sys.argv) > 1 else "http://127.0.0.1:8080"
client = Client(base_url=url, timeout=60.0)

config = reference_config.sync(client=client)
# A typed model: every field of the configuration, as the OpenAPI document describes it.
config.name = "python client example"
config.simulation.duration_s = 0.3  # a short run; the reference is 1 s
config.simulation.discard_s = 0.1
job = submit.sync(client=client, body=config)
print(f"simulation {job.id}: {job.status}, share link {url}{job.links.share}")
while job.status not in ("succeeded", "failed", "cancelled", "expired"):
    time.sleep(0.5)
    job = get_simulation.sync(job.id, client=client)
if job.status != "succeeded":
    sys.exit(f"the simulation did not succeed: {job.error}")

summary = result.sync(job.id, client=client).to_dict()
gears = pd.DataFrame(summary["metrics"]["gears"]).T
print(gears[["rattles", "impacts_drive", "impacts_coast", "mean_impact_velocity_m_s"]])
print(f"total rattle power: {summary['metrics']['total_rattle_power_w']:.4g} W")
