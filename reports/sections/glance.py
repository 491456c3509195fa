"""The At a glance section, the report's first: every target and published number beside ours (rows from
reports.glance), headed by the stale-run warning."""
from __future__ import annotations

from analysis.scaling import scaling_targets

from .. import glance
from ..html import Section, Table, Text
from .common import _read_csv, _table_csv
from .provenance import stale_warning_html
from .validation import _non_physical_bound


def _glance_section(p):
    """The first section: every target and published number beside ours (reports.glance)."""
    rows = []
    if not p["errors"].empty:
        rows += glance.validation_rows(p["errors"], p["targets"], p["reference"])
    rows += glance.ledger_row(_table_csv(p, "energy_ledger"), p["ledger_tolerance"], p["run_files"])
    rows += glance.non_physical_row(_table_csv(p, "energy_ledger"), _non_physical_bound(p), p["run_files"])
    if p["scaling_runs"] is not None:
        rows += glance.scaling_rows(scaling_targets(p["scaling_runs"], p["targets"]), p["run_files"])
    rows += glance.decaying_rows(_table_csv(p, "decaying_comparison"), p["run_files"])
    rows += glance.mixer_rows(_table_csv(p, "mixer_table"), _table_csv(p, "mixer_mixing"), p["run_files"])
    rows += glance.forced_rows(_table_csv(p, "forced_table"), p["run_files"])
    rows += glance.kernel_rows(_table_csv(p, "kernels_table"), p["run_files"])
    rows += glance.same_field_rows(_read_csv((p.get("same_field") or {}).get("table")), p["run_files"],
                                   (p.get("same_field") or {}).get("highlight", "sphmix"))
    blocks = [Text(stale_warning_html(p["stale"]))] if p["stale"] else []
    if rows:
        table = glance.glance_table(rows, p["stale"])
        blocks.append(Table(fragment=glance.glance_html(table), caption=glance.caption(table), id="table-glance"))
    if not blocks:
        return None
    return Section("At a glance", blocks, id="at-a-glance")
