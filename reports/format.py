"""The report's shared cell and text helpers, below both the tables (reports/tables.py and the chapter *_tables.py)
and the captions (reports/captions/): how a value reads in a cell, a percentage, the 'met' verdict of a cell, a
stopped run's status, the preset columns of the side-by-side table and a decaying ensemble's smoothing length.

Nothing here writes caption prose, and nothing here imports reports.tables or reports.captions (tests/test_layers.py
checks it): both import this module, never each other's helpers.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from analysis.targets import is_stopped, row_status


def _is_missing(value):
    if value is None:
        return True
    try:
        return bool(pd.isna(value))
    except (TypeError, ValueError):
        return False


def format_value(value, fmt=None):
    """Human-readable cell text: floats to 3 significant digits unless ``fmt`` says otherwise."""
    if isinstance(value, (list, tuple, dict)):
        return str(value)
    if _is_missing(value):
        return "–"
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if fmt is not None:
        try:
            return format(value, fmt)
        except (TypeError, ValueError):
            return str(value)
    if isinstance(value, (int, np.integer)):
        return f"{int(value)}"
    if isinstance(value, (float, np.floating)):
        v = float(value)
        if math.isinf(v):
            return "∞" if v > 0 else "−∞"
        if v != 0 and (abs(v) < 1e-3 or abs(v) >= 1e5):
            return f"{v:.3e}"
        if float(v).is_integer() and abs(v) < 1e5:
            return f"{int(v)}"
        return f"{v:.4g}"
    return str(value)


def pct(x):
    """0.0123 -> '1.23%' (3 significant digits)."""
    if x is None or not np.isfinite(x):
        return "n/a"
    return f"{100 * float(x):.3g}%"


# ----------------------------------------------------------------------------------------------- verdicts


def is_met(value):
    """True only for a real 'met' verdict (True, or 'True' after a CSV round trip); a stopped run's
    'stopped at t = …' text, False, missing values are not."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    return isinstance(value, str) and value.strip() == "True"


def run_status(row):
    """'stopped at t = T: cause' for a row of a guard-stopped run (columns failure, stopped_at), else ''."""
    return row_status(row) if hasattr(row, "get") else ""


def stopped_mask(df):
    """Boolean Series: which rows of an errors / ledger table are runs a guard stopped."""
    if "failure" not in df.columns:
        return pd.Series(False, index=df.index)
    return df["failure"].map(is_stopped).astype(bool)


# ----------------------------------------------------------------------------------------------- method presets


def preset_columns(errors, reference=None):
    """Variant names in display order: the reference, then the variants run with method thesis, then the rest;
    with each one's method preset (from the runs' resolved config, column `method`)."""
    names = list(dict.fromkeys(errors["variant"].astype(str)))
    method = {}
    for name in names:
        vals = errors.loc[errors["variant"].astype(str) == name, "method"] if "method" in errors else []
        vals = [str(v) for v in vals if not _is_missing(v)]
        method[name] = vals[0] if vals else "?"
    rank = {n: (0 if n == str(reference) else (1 if method[n] == "thesis" else 2), i) for i, n in enumerate(names)}
    ordered = sorted(names, key=rank.get)
    return [(n, method[n]) for n in ordered]


def preset_label(variant, method):
    return f"{variant} ({method} preset)"


# ----------------------------------------------------------------------------------------------- chapter 5


def decaying_h(attrs):
    """The smoothing length of a decaying-box ensemble: h/dp * dp with dp = 2/n on [-1, 1]^2 (nan if unknown)."""
    if "h" in attrs:
        return float(attrs["h"])
    if "h_over_dp" in attrs and "n" in attrs:
        return float(attrs["h_over_dp"]) * 2.0 / int(attrs["n"])
    return math.nan
