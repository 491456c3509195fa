"""plot_decaying_fields: Fig. 5.1 (initial field) and Figs. 5.2 / 5.4 (vorticity of a strong and a no/weak
spin-up run)."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import xarray as xr  # noqa: E402

from reports import figures  # noqa: E402
from reports.style import save_figure  # noqa: E402

out = snakemake.output  # noqa: F821
with xr.open_dataset(snakemake.input.fields) as f:  # noqa: F821
    f.load()
save_figure(figures.decaying_initial_field(f), out.initial)
save_figure(figures.decaying_vorticity(f, "strong"), out.strong)
save_figure(figures.decaying_vorticity(f, "other"), out.weak)
