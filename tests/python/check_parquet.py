"""Reads the Parquet files of a run with pyarrow (as pandas, polars and DuckDB users do) and
compares every value with the full result JSON of the same run.

    python3 tests/python/check_parquet.py run.parquet run.spectra.parquet run.json

Exits non-zero, naming the first difference, when a value, a unit or the summary differs.
"""

import json
import sys

import pyarrow.parquet as pq


def main(histories_path, spectra_path, json_path):
    with open(json_path, encoding="utf-8") as f:
        result = json.load(f)
    th = result["time_histories"]

    table = pq.read_table(histories_path)
    names = table.column_names
    assert names[0] == "time_s", names
    assert sorted(names[1:]) == sorted(th["channels"]), (names, sorted(th["channels"]))
    assert table.column("time_s").to_pylist() == th["time_s"], "time_s differs"
    meta = pq.read_metadata(histories_path).metadata
    units = json.loads(meta[b"rattle.units"])
    assert units["time_s"] == "s", units
    for name in names[1:]:
        column = table.column(name).to_pylist()
        if column != th["channels"][name]:
            i = next(i for i, (a, b) in enumerate(zip(column, th["channels"][name])) if a != b)
            sys.exit(f"{name}[{i}]: parquet {column[i]!r}, json {th['channels'][name][i]!r}")
        assert units[name] == th["units"][name], (name, units[name], th["units"][name])
    summary = json.loads(meta[b"rattle.summary"])
    assert summary["metrics"] == result["metrics"], "summary metrics differ"
    assert meta[b"rattle.model_version"].decode() == result["model_version"]

    spectra = pq.read_table(spectra_path)
    sp = result["spectra"]
    assert spectra.column("frequency_hz").to_pylist() == sp["frequency_hz"], "frequencies differ"
    spectra_units = json.loads(pq.read_metadata(spectra_path).metadata[b"rattle.units"])
    assert spectra_units["frequency_hz"] == "Hz", spectra_units
    for name, values in sp["channels"].items():
        assert spectra.column(name).to_pylist() == values, f"spectrum {name} differs"
        assert spectra_units[name] == th["units"][name], (name, spectra_units[name])

    df = table.to_pandas() if _has_pandas() else None
    rows = table.num_rows if df is None else len(df)
    print(
        f"parquet matches json: {rows} rows x {len(names) - 1} channels, "
        f"{spectra.num_rows} spectrum bins x {len(sp['channels'])} channels"
    )


def _has_pandas():
    try:
        import pandas  # noqa: F401
    except ImportError:
        return False
    return True


if __name__ == "__main__":
    main(*sys.argv[1:4])
