"""What every section builder shares: reading the analysis files (CSV, JSON, netCDF) and placing a figure or table
in the report folder (copied next to index.html, referenced by a relative path)."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pandas as pd
import xarray as xr

from ..html import Figure, Table


def _read_json(path):
    if not path:
        return None
    with open(path) as fh:
        return json.load(fh)


def _read_csv(path):
    return pd.read_csv(path) if path and Path(path).exists() else None


def _copy(src, dest):
    dest = Path(dest)
    dest.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(src, dest)
    return dest


def _rel(dest, index):
    return Path(dest).resolve().relative_to(Path(index).resolve().parent).as_posix()


def _figure(name, figures, report_figures, index, caption, alt):
    if name not in figures:
        return None
    dest = _copy(figures[name], report_figures[name])
    return Figure(src=_rel(dest, index), caption=caption, alt=alt, id=name)


def _table(name, table_files, report_tables, index, caption):
    if name not in table_files:
        return None
    files = table_files[name]
    dest = _copy(files["csv"], report_tables[name])
    fragment = Path(files["html"]).read_text()
    return Table(fragment=fragment, caption=caption, csv=_rel(dest, index), id=f"table-{name}")


def _open_nc(path):
    if not path or not Path(path).exists():
        return None
    with xr.open_dataset(path) as ds:
        return ds.load()


def _table_csv(p, name):
    files = p["tables"].get(name)
    return _read_csv(files["csv"]) if files else None
