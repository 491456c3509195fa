"""The validation table of many runs (run_error of each, sorted), convergence orders per scene and variant, and the
table's split into a CSV of scalar columns and JSON details.

Pure functions: paths / DataFrames in, DataFrames / dicts out.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd

from .targets import is_stopped, stop_status
from .validation_errors import run_error


def fit_order(resolution, error):
    """Least-squares fit of error = C * resolution^(-p) in log-log; returns (p, C).

    Uses the finite, positive pairs; NaN, NaN with fewer than two distinct resolutions.
    """
    n = np.asarray(resolution, float).ravel()
    e = np.asarray(error, float).ravel()
    ok = np.isfinite(n) & np.isfinite(e) & (n > 0) & (e > 0)
    n, e = n[ok], e[ok]
    if n.size < 2 or np.unique(n).size < 2:
        return float("nan"), float("nan")
    slope, intercept = np.polyfit(np.log(n), np.log(e), 1)
    return float(-slope), float(math.exp(intercept))


def _stopped_rows(df):
    if "failure" not in df.columns:
        return pd.Series(False, index=df.index)
    return df["failure"].map(is_stopped).astype(bool)


def fit_orders(errors):
    """Per (scene, variant) of the error table: convergence order p of error ~ C n^-p (fit_order).

    Runs a guard stopped have no error and are left out of the fit; column ``stopped`` lists them
    ("n = 50 stopped at t = …: cause"), ``finest_status`` is the stop of the finest run ('' if it finished)."""
    def status(r):
        return stop_status(r.get("failure"), r.get("stopped_at"))

    rows = []
    for (scene, variant), sub in errors.groupby(["scene", "variant"], sort=False):
        sub = sub.sort_values("resolution")
        stop = _stopped_rows(sub)
        ok = sub[~stop]
        p, c = fit_order(ok["resolution"].to_numpy(float), pd.to_numeric(ok["error"], errors="coerce").to_numpy(float))
        stopped = "; ".join(f"n = {int(r['resolution'])} {status(r)}" for _, r in sub[stop].iterrows())
        rows.append({"scene": scene, "variant": variant, "order": p, "C": c, "n_runs": len(sub),
                     "resolution_min": int(sub["resolution"].min()), "resolution_max": int(sub["resolution"].max()),
                     "error_at_finest": float(pd.to_numeric(sub["error"], errors="coerce").iloc[-1]),
                     "stopped": stopped, "finest_status": status(sub.iloc[-1])})
    return pd.DataFrame(rows, columns=["scene", "variant", "order", "C", "n_runs", "resolution_min",
                                       "resolution_max", "error_at_finest", "stopped", "finest_status"])


def plain(value):
    """numpy scalars and nested lists / dicts of them as plain Python, for JSON."""
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [plain(x) for x in value]
    if isinstance(value, dict):
        return {k: plain(x) for k, x in value.items()}
    return value


DETAIL_KEYS = ("path", "scene", "variant", "resolution", "status", "stopped_at")


def split_details(table):
    """The validation table split into its scalar columns (a DataFrame for the CSV, the columns everyone reads
    first) and the per-run extras that are lists or dicts (profile errors, centreline samples), one dict per run
    with DETAIL_KEYS, for the JSON. Returns (scalar, details, extra_column_names)."""
    extras = [c for c in table.columns if table[c].map(lambda v: isinstance(v, (list, tuple, dict))).any()]
    details = []
    for _, row in table.iterrows():
        d = {k: row[k] for k in DETAIL_KEYS if k in table.columns}
        d["resolution"] = int(row["resolution"])
        for c in extras:
            v = row[c]
            d[c] = v if isinstance(v, (list, tuple, dict)) else None
        details.append(plain(d))
    scalar = table.drop(columns=extras)
    front = ["scene", "variant", "resolution", "error", "wall_time_s"]
    scalar = scalar[front + [c for c in scalar.columns if c not in front]]
    return scalar, details, extras


_SORT = ["scene", "kernel", "q0", "h_over_dp", "viscosity", "density", "variant", "re", "resolution"]


def validation_table(paths):
    """run_error of every netCDF path (opened with xarray, closed after) as a DataFrame, one row per run,
    sorted by scene, kernel / variant settings and resolution; column ``path`` holds the file."""
    import xarray as xr

    if isinstance(paths, (str, Path)):
        paths = [paths]
    rows = []
    for p in paths:
        with xr.open_dataset(p) as ds:
            ds.load()
            row = run_error(ds)
        row["path"] = str(p)
        rows.append(row)
    df = pd.DataFrame(rows)
    if df.empty:
        return df
    keys = [k for k in _SORT if k in df.columns]
    order = pd.DataFrame({k: _sort_key(df[k]) for k in keys}).sort_values(keys, kind="stable").index
    return df.loc[order].reset_index(drop=True)


def _sort_key(col):
    """Numeric sort key if every present value is a number, else the string form ('' for missing)."""
    num = pd.to_numeric(col, errors="coerce")
    if num.notna().sum() == col.notna().sum():
        return num.astype(float).fillna(-np.inf)
    return col.map(lambda v: "" if v is None or (isinstance(v, float) and math.isnan(v)) else str(v))
