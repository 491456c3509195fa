"""Reading analysis inputs: a netCDF file loaded into memory and closed (so the file is not held open)."""
from __future__ import annotations


def load_nc(path):
    """The dataset at ``path``, loaded and closed."""
    import xarray as xr

    with xr.open_dataset(path) as ds:
        return ds.load()
