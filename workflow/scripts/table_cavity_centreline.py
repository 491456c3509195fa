"""table_cavity_centreline: SPH against Ghia et al. (1982) at the tabulated points."""
import sys

sys.stderr = sys.stdout = open(snakemake.log[0], "w")  # noqa: F821

import pandas as pd  # noqa: E402

from reports import tables  # noqa: E402

cl = pd.read_csv(snakemake.input.centreline)  # noqa: F821
tables.write_table(tables.cavity_centreline_table(cl, snakemake.params.targets["cavity_rel"]),  # noqa: F821
                   snakemake.output.csv, snakemake.output.html, status_column="meets_target")  # noqa: F821
