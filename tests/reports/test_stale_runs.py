"""Stale runs (issue 9): run files made by another solver than the current one are found from their
solver_hash attribute alone, counted and named in the report's provenance section, announced at the top of the
report, and summed up in the one line `snakemake` prints at start."""
import re

import netCDF4
import pytest

import solver
from reports import report
from reports.provenance import stale_runs, stale_warning
from solver.output import solver_hash
from solver.runner import Runner


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Two tiny real run files; the second one's solver_hash rewritten to another solver's."""
    d = tmp_path_factory.mktemp("runs")
    paths = [d / "fresh.nc", d / "stale.nc"]
    for p in paths:
        Runner(solver.build("taylor_green", {"nx": 10, "t_end": 0.01}), p, quiet=True).run()
    with netCDF4.Dataset(paths[1], "a") as ds:
        ds.setncattr("solver_hash", "0123456789ab")
    return [str(p) for p in paths]


def test_stale_runs_finds_exactly_the_rewritten_file(runs, tmp_path):
    assert stale_runs(runs) == [{"path": runs[1], "solver_hash": "0123456789ab", "current": solver_hash()}]
    assert stale_runs(runs + [str(tmp_path / "not_yet_run.nc")]) == stale_runs(runs)  # missing: not a run yet


def test_a_file_without_solver_hash_is_stale(runs, tmp_path):
    old = tmp_path / "old.nc"
    old.write_bytes(open(runs[0], "rb").read())
    with netCDF4.Dataset(old, "a") as ds:
        ds.delncattr("solver_hash")
    assert stale_runs([runs[0], str(old)]) == [{"path": str(old), "solver_hash": None, "current": solver_hash()}]


def test_the_start_line_names_the_count_the_hash_and_the_command(runs):
    line = stale_warning(stale_runs(runs))
    assert "\n" not in line
    assert line.startswith("sphmix: 1 run file was made by another solver version (solver_hash 0123456789ab")
    assert line.endswith("rerun it with: snakemake --cores 2 --forcerun simulate simulate_decaying")


def _build(tmp_path, run_files, targets):
    index = tmp_path / "report" / "index.html"
    report.build_report(index, title="t", profile="test", targets=targets, reference="baseline",
                        scenes=["taylor_green"], figures={}, report_figures={}, tables_={}, report_tables={},
                        run_files=run_files, config={}, repo=str(tmp_path))
    return index.read_text()


def _provenance(page):
    return page[page.index('id="provenance"'):]


def test_provenance_counts_and_names_the_stale_run(runs, tmp_path, targets):
    page = _build(tmp_path, runs, targets)
    prov = _provenance(page)
    assert re.search(r"Stale runs: 1 of 2 run files were made by another solver", prov)
    assert runs[1] in prov and "0123456789ab" in prov and solver_hash() in prov
    assert runs[0] not in prov  # the fresh run is not listed
    assert "snakemake --cores 2 --forcerun simulate simulate_decaying" in prov
    assert f"snakemake --cores 2 --force {runs[1]}" in prov
    # the warning is at the top of the report, before the provenance section
    warning = page.index('id="stale-warning"')
    assert warning < page.index('id="provenance"')
    assert "1 run file behind this report was made by another solver version" in page


def test_no_warning_when_every_run_is_current(runs, tmp_path, targets):
    page = _build(tmp_path, runs[:1], targets)
    assert 'id="stale-warning"' not in page
    assert "Stale runs: 0 of 1 run files" in _provenance(page)


def test_the_cheap_current_hash_is_the_solvers():
    from reports.provenance import current_solver_hash

    assert current_solver_hash() == solver_hash()


def test_a_stale_chapter_6_or_scaling_run_adds_its_simulate_rule():
    from reports.provenance import rerun_rules

    def stale(path):
        return [{"path": path, "solver_hash": "0123456789ab", "current": solver_hash()}]

    assert rerun_rules(stale("results/runs/forced/forced_box/main/n96.nc"))[-1] == "simulate_forced"
    assert rerun_rules(stale("results/runs/scaling/taylor_green/strong/r1t1.nc"))[-1] == "simulate_scaling"
    assert rerun_rules(stale("results/runs/validation/couette/baseline/ny20.nc")) == ["simulate", "simulate_decaying"]
