"""The report's first table (reports.glance): every target beside ours with its verdict, each row linking to its
section, and rows whose run file was made by another solver marked STALE there and in every table they reach."""
import re

import netCDF4
import pytest

import solver
from analysis.validation_tables import validation_table
from reports import glance, report, tables
from solver.runner import Runner

TARGETS = {"taylor_green_decay_rel": 0.5, "taylor_green_nx": 10, "taylor_green_re": 100, "profile_rel": 0.02,
           "cavity_rel": 0.05}


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Two tiny Taylor-Green runs: 'baseline' (its solver_hash rewritten: stale) and 'other' (current)."""
    d = tmp_path_factory.mktemp("glance")
    paths = {"baseline": d / "baseline" / "nx10.nc", "other": d / "other" / "nx10.nc"}
    for p in paths.values():
        p.parent.mkdir()
        Runner(solver.build("taylor_green", {"nx": 10, "t_end": 0.05}), p, quiet=True).run()
    with netCDF4.Dataset(paths["baseline"], "a") as ds:
        ds.setncattr("solver_hash", "0123456789ab")
    return {k: str(v) for k, v in paths.items()}


@pytest.fixture(scope="module")
def errors(runs):
    df = validation_table(list(runs.values()))
    df["variant"] = ["baseline" if p == runs["baseline"] else "other" for p in df["path"]]
    return df


def _build(tmp_path, runs, errors, targets=TARGETS):
    res = tmp_path / "results"
    (res / "analysis").mkdir(parents=True)
    (res / "tables").mkdir()
    errors.to_csv(res / "analysis" / "validation_errors.csv", index=False)
    files = {"csv": res / "tables" / "validation_errors.csv", "html": res / "tables" / "validation_errors.html"}
    tables.write_table(tables.validation_errors_table(errors, "baseline"), files["csv"], files["html"])
    index = res / "report" / "index.html"
    report.build_report(index, title="t", profile="test", targets=targets, reference="baseline",
                        scenes=["taylor_green"], figures={}, report_figures={},
                        tables_={"validation_errors": files},
                        report_tables={"validation_errors": res / "report" / "tables" / "validation_errors.csv"},
                        errors_csv=res / "analysis" / "validation_errors.csv", run_files=list(runs.values()),
                        config={}, repo=str(tmp_path))
    return index.read_text()


def test_glance_is_the_first_section_and_links_to_the_scene(runs, errors, tmp_path):
    page = _build(tmp_path, runs, errors)
    first = re.search(r'<section id="([^"]+)"', page).group(1)
    assert first == "at-a-glance"
    table = page[page.index('id="table-glance"'):]
    table = table[:table.index("</table>")]
    assert '<a href="#validation-taylor_green">Taylor–Green vortex' in table or 'href="#validation-taylor_green"' in table
    assert 'id="validation-taylor_green"' in page  # the link resolves


def test_the_row_from_a_stale_run_says_so(runs, errors, tmp_path):
    page = _build(tmp_path, runs, errors)
    table = page[page.index('id="table-glance"'):]
    row = table[:table.index("</tr>", table.index("Taylor"))]
    assert "STALE (1 run by another solver)" in row
    assert 'class="stale"' in row


def test_every_table_row_from_a_stale_run_is_marked_and_no_other(runs, errors, tmp_path):
    page = _build(tmp_path, runs, errors)
    marked = re.findall(r'<tr class="stale[^"]*" data-run="([^"]+)"><td><span class="stale-mark"', page)
    assert marked == [runs["baseline"]]
    assert f'data-run="{runs["other"]}"><td><span' not in page
    assert re.search(rf'<tr[^>]*data-run="{re.escape(runs["other"])}"><td>', page)


def test_verdicts_met_missed_and_not_run(runs, errors, tmp_path):
    c = glance.validation_rows(errors, TARGETS, "baseline")[0]
    assert c["verdict"] == "met" and c["runs"] == [runs["baseline"]]
    strict = dict(TARGETS, taylor_green_decay_rel=1e-9)
    assert glance.validation_rows(errors, strict, "baseline")[0]["verdict"] == "missed"
    elsewhere = dict(TARGETS, taylor_green_nx=99)
    row = glance.validation_rows(errors, elsewhere, "baseline")[0]
    assert row["verdict"] == "not checked" and "not run" in row["quantity"]


def test_a_fresh_report_has_no_stale_marks(runs, errors, tmp_path):
    fresh = errors[errors.variant == "other"].assign(variant="baseline")
    page = _build(tmp_path, {"other": runs["other"]}, fresh)
    assert "— STALE" not in page and 'class="stale' not in page and '<span class="stale-mark"' not in page


def test_chapter_6_and_7_rows_set_ours_beside_the_thesis():
    """The main run's Table 6.1 numbers (with our power over the thesis') and the q0 sweep's count of R_rho peaks at
    the 2D transform's q* and at q0, from the two tables' CSV columns."""
    import pandas as pd

    forced = pd.DataFrame([{"role": "main", "setting": "96², walls, t ≤ 60", "<f_F.v>": "0.055 ± 0.01",
                            "thesis <f_F.v>": "0.185 ± 0.107", "nu_eff/nu": "9.7 ± 1", "thesis nu_eff/nu": "1.6",
                            "nu_eff/nu corrected ± s.e.": "4.1 ± 0.5", "<omega^2> corrected": "50 ± 5",
                            "verdict, corrected nu_eff vs the thesis' columns": "not reproduced: ours 2.5 × the "
                            "thesis', 5.0 s.e. apart",
                            "thesis <omega^2>": "211.9", "power / thesis power": 0.297},
                           {"role": "sweep", "setting": "64²", "<f_F.v>": "1", "thesis <f_F.v>": "2",
                            "power / thesis power": 1.0}])
    rows = glance.forced_rows(forced, [])
    assert len(rows) == 4 and [r["verdict"] for r in rows] == ["compare", "compare", "not reproduced: ours 2.5 × "
                                                                "the thesis', 5.0 s.e. apart", "compare"]
    assert glance.verdict_class(rows[2]["verdict"]) == "fail" and glance.verdict_class("reproduced (w") == "pass"
    assert "0.055 ± 0.01 (power 0.3 × the thesis')" == rows[0]["ours"] and "0.185" in rows[0]["reference"]
    assert "estimator-corrected" in rows[2]["quantity"] and rows[2]["ours"].startswith("4.1 ± 0.5")
    kern = pd.DataFrame({"q0 (spline point)": [0.5, 0.75, 1.0, 1.5, float("nan")],
                         "R_ρ peak q": [0.77, 1.06, 1.02, 0.51, 0.5],
                         "mechanism": ["predicted", "predicted", "predicted", "predicted", "predicted"]})
    k = glance.kernel_rows(kern, [])
    assert k[0]["ours"] == "4 of 4 at the predicted q*; 1 of 4 at q0"  # only the cubic's peak sits at its q0
