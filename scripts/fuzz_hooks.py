"""Schemathesis hooks of scripts/fuzz.sh.

The OpenAPI document gives every field's type, range, length and choices (the range table,
model/src/ranges.rs); what it cannot give are the relations between fields, which validation
checks and answers with 422 (docs/configuration.md). A request generated as *valid* from the
document may break one of them, and the server is right to refuse it, so on the valid
(positive) requests only, this hook restores each relation below, leaving every other value as
generated. Invalid (negative) requests are left alone. Each rule names the check of
model/src/validate.rs or of the server it stands for; none loosens a range.
"""

import hashlib
import json
import math
import os
import re
import time
import urllib.error
import urllib.parse
import urllib.request

import schemathesis

URL = os.environ["RATTLE_FUZZ_URL"]
with urllib.request.urlopen(f"{URL}/api/v1/reference-config") as answer:
    REFERENCE = json.load(answer)

# check_pair -> gear::MeshGeometry::new and check_layout: the involute geometry of a pair must
# mesh, pairs on one shaft share a centre distance, the 6th wheel meshes with the 4th pinion,
# the reverse centre distance closes the triangle. These fields keep the reference's values.
GEOMETRY = [
    "normal_module_mm",
    "pinion_teeth",
    "wheel_teeth",
    "normal_pressure_angle_deg",
    "helix_angle_deg",
    "pinion_profile_shift",
    "wheel_profile_shift",
    "addendum_coefficient",
    "centre_distance_mm",
]
# The server's --max-output-samples default (scripts/fuzz.sh does not change it).
MAX_OUTPUT_SAMPLES = 240_000
# Channels every run has whatever its bearings are called: for the audio endpoint
# (accelerations, housing) and for the CSV downloads.
AUDIO_CHANNELS = ["accel_phi_1", "accel_phi_rev", "accel_x1", "housing"]
CSV_CHANNELS = ["x1", "y2", "accel_phi_3"]
# Metrics every result has (docs/studies.md, the gate).
METRICS = ["total_rattle_power_w", "gears.3rd.impacts_per_cycle_drive", "gears.1st.rattle_ratio"]


def keep_relations(config):
    """The generated configuration with the relations of validation restored."""
    if not isinstance(config, dict):
        return config
    reference_film = (config.get("modal") or {}).get("reference_film", "per_mesh")
    for pair_id, pair in (config.get("gear_pairs") or {}).items():
        ref = REFERENCE["gear_pairs"][pair_id]
        for field in GEOMETRY:
            pair[field] = ref[field]
        # check_pair: a coast film needs a drive film; per_mesh needs a drive film (check_all).
        if "reference_coast_film_um" in pair and "reference_film_um" not in pair:
            del pair["reference_coast_film_um"]
        if reference_film == "per_mesh" and "reference_film_um" not in pair:
            pair["reference_film_um"] = ref["reference_film_um"]
        # check_pair: each film below the backlash.
        for film in ("reference_film_um", "reference_coast_film_um"):
            if film in pair and pair[film] >= pair["backlash_um"]:
                if pair["backlash_um"] / 2 >= 0.01:
                    pair[film] = pair["backlash_um"] / 2
                else:
                    pair["backlash_um"] = ref["backlash_um"]
                    pair[film] = min(pair[film], ref["backlash_um"] / 2)
    # check_bearing_names: a bearing's name names its force channels, one per name.
    seen = set()
    for shaft in (config.get("output_shafts") or {}).values():
        for bearing in shaft.get("bearings") or []:
            name = bearing.get("name")
            if name in seen:
                k = len(seen)
                while f"b{k}" in seen:
                    k += 1
                bearing["name"] = f"b{k}"
            seen.add(bearing.get("name"))
    # check_lubricant: the viscosity-temperature line's relations.
    line = (config.get("lubricant") or {}).get("viscosity_temperature")
    if isinstance(line, dict):
        keep_viscosity_line(line)
    # check_excitation: the amplitudes sum to less than the mean speed.
    excitation = config.get("excitation") or {}
    if excitation.get("kind") == "measured":
        keep_measured_record(excitation)
    orders = excitation.get("orders") or []
    total = sum(abs(o.get("amplitude_rpm", 0)) for o in orders)
    mean = excitation.get("mean_speed_rpm", 0)
    if orders and total >= mean:
        for o in orders:
            o["amplitude_rpm"] = o.get("amplitude_rpm", 0) * 0.5 * mean / total
    # check_physics: the rearm level above the impact level (defaults 5 and 10 um).
    physics = config.get("physics")
    if isinstance(physics, dict):
        impact = physics.get("impact_level_um", 5.0)
        rearm = physics.get("rearm_level_um", 10.0)
        if rearm <= impact:
            physics["impact_level_um"], physics["rearm_level_um"] = 5.0, 10.0
    # check_simulation: discard_s below duration_s; the output size.
    sim = config.get("simulation") or {}
    if "duration_s" in sim and "discard_s" in sim:
        if sim["discard_s"] >= sim["duration_s"]:
            sim["discard_s"] = sim["duration_s"] / 2
        kept = sim["duration_s"] - sim["discard_s"]
        rate = sim.get("sample_rate_hz", 12000.0)
        if kept * rate > MAX_OUTPUT_SAMPLES:
            sim["sample_rate_hz"] = max(100.0, 0.99 * MAX_OUTPUT_SAMPLES / kept)
    return config


def walther_viscosity_pa_s(line):
    """model/src/config.rs (ViscosityTemperatureConfig::dynamic_viscosity_pa_s)."""
    (p1, p2) = line["points"]
    ll = lambda nu: math.log10(math.log10(nu + 0.7))
    lt = lambda t: math.log10(t + 273.15)
    x1, y1 = lt(p1["temperature_c"]), ll(p1["kinematic_viscosity_cst"])
    x2, y2 = lt(p2["temperature_c"]), ll(p2["kinematic_viscosity_cst"])
    y = y1 + (y2 - y1) / (x2 - x1) * (lt(line["oil_temperature_c"]) - x1)
    try:
        return (10 ** (10 ** y) - 0.7) * 1e-6 * line["density_kg_m3"]
    except OverflowError:
        return math.inf


def keep_viscosity_line(line):
    """check_lubricant: two temperatures at least 5 C apart, the viscosity falling as the
    temperature rises, and a dynamic viscosity at the oil temperature from 1e-4 to 10 Pa s."""
    (p1, p2) = line["points"]
    if abs(p1["temperature_c"] - p2["temperature_c"]) < 5:
        t = p1["temperature_c"]
        p2["temperature_c"] = t + 60 if t <= 190 else t - 60
    if p1["kinematic_viscosity_cst"] == p2["kinematic_viscosity_cst"]:
        p2["kinematic_viscosity_cst"] = min(p2["kinematic_viscosity_cst"] * 2, 1e5) or 2.0
        if p1["kinematic_viscosity_cst"] == p2["kinematic_viscosity_cst"]:
            p2["kinematic_viscosity_cst"] /= 2
    if (p1["kinematic_viscosity_cst"] > p2["kinematic_viscosity_cst"]) != (
        p1["temperature_c"] < p2["temperature_c"]
    ):
        p1["kinematic_viscosity_cst"], p2["kinematic_viscosity_cst"] = (
            p2["kinematic_viscosity_cst"],
            p1["kinematic_viscosity_cst"],
        )
    if not 1e-4 <= walther_viscosity_pa_s(line) <= 10:
        # The reference oil's line (40 C: 68 cSt, 100 C: 8.6 cSt) at 870 kg/m^3 and 60 C.
        p1.update(temperature_c=40.0, kinematic_viscosity_cst=68.0)
        p2.update(temperature_c=100.0, kinematic_viscosity_cst=8.6)
        line["density_kg_m3"], line["oil_temperature_c"] = 870.0, 60.0


# model/src/ranges.rs MEASURED_SPEED's maximum, 10 000 rpm, in rad/s.
FASTEST_RAD_S = 10_000.0 * math.pi / 30.0


def keep_measured_record(excitation):
    """check_excitation (measured): times strictly increasing, as many values as times, a
    speed record that repeats (its last sample its first), an angle that increases no
    faster than the fastest speed."""
    times = excitation["time_s"]
    # Samples at least 1 us apart, a record of at most 3600 s (MIN_SAMPLE_INTERVAL_S,
    # MAX_RECORD_S).
    if any(b - a < 1e-6 for a, b in zip(times, times[1:])) or times[-1] - times[0] > 3600:
        times = sorted(set(times))
        if len(times) != len(excitation["time_s"]) or any(
            b - a < 1e-6 for a, b in zip(times, times[1:])
        ) or times[-1] - times[0] > 3600:
            times = [i * 1e-3 for i in range(len(excitation["time_s"]))]
        excitation["time_s"] = times
    n = len(times)
    for name in ("speed_rpm", "angle_rad"):
        values = excitation.get(name)
        if values is None:
            continue
        values = (values + [values[-1]] * n)[:n] if values else [800.0] * n
        if name == "speed_rpm":
            values[-1] = values[0]
            if not spline_stays_forwards(times, values, overshoot=2.0):
                values = [values[0]] * n
        elif any(b <= a for a, b in zip(values, values[1:])) or any(
            (b - a) / (tb - ta) > FASTEST_RAD_S
            for a, b, ta, tb in zip(values, values[1:], times, times[1:])
        ) or not spline_stays_forwards(
            times,
            [(b - a) / (tb - ta) for a, b, ta, tb in zip(values, values[1:], times, times[1:])],
            FASTEST_RAD_S,
            overshoot=5.0,
        ):
            # check_angle_record: increasing, at most 10 000 rpm between samples (the values'
            # own range, +-1e7 rad, is the document's); a steady 764 rpm otherwise.
            values = [80.0 * (t - times[0]) for t in times]
        excitation[name] = values


def spline_stays_forwards(times, speeds, fastest=10_000.0, overshoot=2.0):
    """check_spline_speed (validate.rs): the cubic spline through a record must turn forwards,
    and no faster than `fastest`, between its samples too. A sufficient condition in place of
    the spline: steady speeds, or uniform times and a fluctuation that stays inside when
    stretched by `overshoot` about its middle (a speed record's spline overshoots its samples
    by at most its Lebesgue constant, about 1.55 on a uniform grid: 2 is used; an angle
    record's speed, given its speeds between samples, by less than 5)."""
    lo, hi = min(speeds), max(speeds)
    if lo == hi:
        return True
    steps = [b - a for a, b in zip(times, times[1:])]
    if max(steps) - min(steps) > 1e-9 * max(steps):
        return False
    mid, half = (lo + hi) / 2, overshoot * (hi - lo) / 2
    return mid - half > 0 and mid + half < fastest


def pick(names, generated):
    """One of `names`, chosen by the generated value (so shrinking stays deterministic)."""
    digest = hashlib.sha256(str(generated).encode()).digest()
    return names[digest[0] % len(names)]


def path_parameter(case, key):
    """A path parameter as the server reads it: a value the stateful phase took from an
    earlier request comes percent-encoded (`spectrum%3Ax1`)."""
    return urllib.parse.unquote(str((case.path_parameters or {}).get(key, "")))


def channel_axis(case, lo_key):
    """The axis [first, last] of a stored run's channel, as the server states it when asked
    for a window that starts before the axis (routes/results.rs, checked_window: the field
    error's machine-readable `allowed` range); None when the run or the channel does not
    exist."""
    run = urllib.parse.quote(path_parameter(case, "id"), safe="")
    name = urllib.parse.quote(path_parameter(case, "name"), safe="")
    url = f"{URL}/api/v1/simulations/{run}/channels/{name}?{lo_key}=-1e300"
    try:
        urllib.request.urlopen(url, timeout=10).close()
    except urllib.error.HTTPError as refused:
        if refused.code != 400:
            return None
        for error in json.load(refused).get("errors", []):
            allowed = error.get("allowed") or {}
            if error.get("field") == lo_key and "min" in allowed and "max" in allowed:
                return float(allowed["min"]), float(allowed["max"])
    except (OSError, ValueError):
        pass
    return None


def short_reference():
    """The reference gearbox for 0.05 s (0.01 s discarded)."""
    config = json.loads(json.dumps(REFERENCE))
    config["simulation"].update(duration_s=0.05, discard_s=0.01)
    return config


def stored(resource, body):
    """The id of a job of `resource` (`simulations`, `studies`) submitted with `body`, once
    it has succeeded."""
    submit = urllib.request.Request(
        f"{URL}/api/v1/{resource}",
        data=json.dumps(body).encode(),
        headers={"content-type": "application/json"},
        method="POST",
    )
    with urllib.request.urlopen(submit, timeout=30) as answer:
        job = json.load(answer)["id"]
    deadline = time.monotonic() + 120
    while True:
        with urllib.request.urlopen(f"{URL}/api/v1/{resource}/{job}", timeout=30) as answer:
            status = json.load(answer)["status"]
        if status == "succeeded":
            return job
        if status not in ("queued", "running") or time.monotonic() > deadline:
            raise RuntimeError(f"the fuzzer's stored {resource} {job} did not succeed: {status}")
        time.sleep(0.1)


def stored_run():
    """A finished short run of the reference gearbox: its id and the names of its channels
    from its summary's index, all of them and the time histories."""
    run = stored("simulations", short_reference())
    with urllib.request.urlopen(f"{URL}/api/v1/simulations/{run}/result", timeout=30) as answer:
        index = json.load(answer)["channels"]
    names = [c["name"] for c in index]
    histories = [c["name"] for c in index if c["kind"] == "time_history"]
    return run, names, histories


# A job id is generated at random, so a valid request for a run's data met a stored run only
# through the links of the stateful phase, rarely (the summary's warning listed such
# operations as answering 404 again and again). The hooks store one short run when they load;
# a valid request to a run's data takes its id three times in four (the fourth keeps the
# generated id, a 404), and then one of its channels or files by name.
RUN_ID, RUN_CHANNELS, RUN_HISTORIES = stored_run()
RESULT_FILES = ["time-histories.parquet", "spectra.parquet", "time-histories.csv", "spectra.csv"]
# The same for a study (two members of the short run, two idle speeds), whose id a valid `GET
# /api/v1/studies/{id}`, `POST /api/v1/studies/{id}/cancel` or `GET /s/{id}` takes three
# times in four (and `GET /r/{id}` the run's).
STUDY_ID = stored(
    "studies",
    {
        "name": "fuzz",
        "kind": "grid",
        "base": short_reference(),
        "parameters": [{"path": "excitation.mean_speed_rpm", "values": [700, 800]}],
    },
)


def on_stored_run(case):
    """Points a valid request to a run at the stored run (see RUN_ID), and one to a study at
    the stored study."""
    path = case.operation.path
    params = case.path_parameters
    if path == "/s/{id}" or path.startswith("/api/v1/studies/{id}"):
        # (`cancel` too: the stored study has finished, so it answers with the study as it
        # is, still succeeded)
        job = STUDY_ID
    elif path == "/r/{id}" or path.startswith("/api/v1/simulations/{id}"):
        # (`cancel` too: the stored run has succeeded, so it answers 409 and stays)
        job = RUN_ID
    else:
        return
    if not params:
        return
    if pick([True, True, True, False], params.get("id")):
        params["id"] = job
    if params["id"] != RUN_ID:
        return
    if path.endswith("/time-frequency/{name}"):
        params["name"] = pick(RUN_HISTORIES, params.get("name"))
    elif path.endswith("/channels/{name}"):
        params["name"] = pick(RUN_CHANNELS, params.get("name"))
    elif path.endswith("/result/{file}"):
        params["file"] = pick(RESULT_FILES, params.get("file"))


with urllib.request.urlopen(f"{URL}/api/openapi.json") as answer:
    CONFIG_SCHEMA = json.load(answer)["components"]["schemas"]["GearboxConfig"]
# model/src/study.rs (members): every member is validated, so a study's parameters are
# fields without relations to others, and each value inside its field's range (from the
# document); the member count is within the server's --max-study-members (fuzz.sh: 4).
STUDY_PATHS = [
    "gear_pairs.3rd.face_width_mm",
    "gear_pairs.1st.wheel_inertia_kg_m2",
    "input_shaft.inertia_kg_m2",
    "output_shafts.shaft_1.mass_kg",
    "lubricant.viscosity_pa_s",
    "simulation.tolerance",
]
MAX_MEMBERS = 4


def field_range(path):
    schema = CONFIG_SCHEMA
    for key in path.split("."):
        # A field of several forms (oneOf): the form that has the key.
        forms = schema.get("oneOf", [schema])
        schema = next(f["properties"][key] for f in forms if key in f.get("properties", {}))
    low = schema.get("minimum", schema.get("exclusiveMinimum"))
    return low, schema["maximum"], "exclusiveMinimum" in schema


def inside(path, x):
    """`x` moved into the field's range (an open end stays open)."""
    low, high, open_low = field_range(path)
    if not isinstance(x, (int, float)) or x != x:
        x = high
    x = min(max(x, low), high)
    if open_low and x <= low:
        x = low + (high - low) * 1e-3
    return x


def keep_study_relations(study):
    if not isinstance(study, dict):
        return study
    study["base"] = keep_relations(study.get("base"))
    # check_lubricant: a base given by its viscosity-temperature line has no viscosity_pa_s
    # to vary (setting it would give both forms).
    lubricant = (study["base"] or {}).get("lubricant") if isinstance(study["base"], dict) else {}
    paths = [
        q for q in STUDY_PATHS
        if q != "lubricant.viscosity_pa_s" or "viscosity_pa_s" in (lubricant or {})
    ]
    parameters = study.get("parameters") or []
    used = []
    for p in parameters:
        choices = [q for q in paths if q not in used] or paths
        p["path"] = pick(choices, p.get("path"))
        used.append(p["path"])
    del parameters[len(paths):]
    if study.get("kind") == "grid":
        budget = MAX_MEMBERS
        for p in parameters:
            share = 2 if budget >= 2 * max(1, len(parameters) - 1) else 1
            if "values" in p:
                p["values"] = [inside(p["path"], x) for x in p["values"][:share]]
            else:
                p["start"], p["stop"] = inside(p["path"], p["start"]), inside(p["path"], p["stop"])
                p["count"] = min(p["count"], share)
            budget //= max(1, share)
    else:
        study["samples"] = min(study.get("samples", 2), MAX_MEMBERS)
        for p in parameters:
            (kind, d), = p["distribution"].items()
            path = p["path"]
            if kind == "uniform":
                lo, hi = sorted((inside(path, d["low"]), inside(path, d["high"])))
                if lo >= hi:  # model/src/study.rs: low < high
                    lo, hi = inside(path, field_range(path)[0]), field_range(path)[1]
                d["low"], d["high"] = lo, hi
            elif kind == "normal":
                d["mean"] = inside(path, d["mean"])
                low, high, _ = field_range(path)
                d["sd"] = min(d["sd"], (high - low) / 10) or (high - low) / 10
                d["low"], d["high"] = inside(path, d["mean"] - d["sd"]), inside(path, d["mean"] + d["sd"])
                if d["low"] >= d["high"]:
                    d.pop("low"), d.pop("high")
                    d["mean"], d["sd"] = (low + high) / 2, (high - low) / 10
                    d["low"], d["high"] = inside(path, low), high
            else:
                low, high, _ = field_range(path)
                d["nominal"] = (low + high) / 2
                d["plus_minus"] = min(d["plus_minus"], (high - low) / 4) or (high - low) / 4
    return study


CONFIG_BODIES = {("POST", "/api/v1/simulations"), ("POST", "/api/v1/modal")}


@schemathesis.hook
def map_case(context, case):
    meta = case.meta
    if meta is None or not meta.generation.mode.is_positive:
        return case
    key = (case.method.upper(), case.operation.path)
    if key in CONFIG_BODIES:
        case.body = keep_relations(case.body)
    if key == ("POST", "/api/v1/studies"):
        case.body = keep_study_relations(case.body)
    on_stored_run(case)
    query = case.query
    if query:
        # routes/results.rs: a run has the channels its summary lists (the names follow from
        # its bearing names), so a valid request asks for one of them.
        if "channel" in query:
            query["channel"] = pick(AUDIO_CHANNELS, query["channel"])
        if "channels" in query:
            query["channels"] = pick(CSV_CHANNELS, query["channels"])
    # model/src/study.rs (Criterion::value_in): a criterion names one of a run's metrics (the
    # document's pattern gives its form, METRIC OP VALUE; the metric names are the result's).
    if "fail_if" in query:
        criteria = str(query["fail_if"]).split(";")
        # (the pattern separates by spaces; str.split would also split at \x1c-\x1f)
        query["fail_if"] = ";".join(
            " ".join([pick(METRICS, c), *re.split(" +", c.strip(" "))[1:]]) for c in criteria
        )
    # routes/simulations.rs: a key names one configuration; a key seen before with another
    # body is refused (422), so a valid request's key is made its body's own.
    key = case.headers.get("Idempotency-Key") if case.headers else None
    if isinstance(key, str) and key:
        digest = hashlib.sha256(json.dumps(case.body, sort_keys=True).encode()).hexdigest()[:16]
        case.headers["Idempotency-Key"] = f"{key[:200].rstrip()}-{digest}"
    return case


@schemathesis.hook
def before_call(context, case, kwargs):
    """The window of a valid channel request, kept on its channel's axis. Here, not in
    map_case: the stateful phase fills the path parameters (a run's id, a channel's name from
    its summary) after map_case, and the window depends on both."""
    meta = case.meta
    if meta is None or not meta.generation.mode.is_positive:
        return
    if not case.operation.path.endswith("/channels/{name}") or not case.query:
        return
    query = case.query
    # routes/results.rs (ChannelQuery): a time history takes from_s/to_s, a spectrum
    # (`spectrum:...`) from_hz/to_hz; each window runs upwards.
    spectrum = path_parameter(case, "name").startswith("spectrum:")
    lo, hi = ("from_hz", "to_hz") if spectrum else ("from_s", "to_s")
    for key in ("from_s", "to_s") if spectrum else ("from_hz", "to_hz"):
        query.pop(key, None)
    # checked_window: the window lies on the run's own axis (its duration and its spectrum's
    # last bin, which the document cannot give).
    bounds = channel_axis(case, lo) if lo in query or hi in query else None
    if bounds:
        for key in (lo, hi):
            if isinstance(query.get(key), (int, float)):
                query[key] = min(max(query[key], bounds[0]), bounds[1])
    if lo in query and hi in query and query[lo] > query[hi]:
        query[lo], query[hi] = query[hi], query[lo]
