"""A guard-stopped run (exit 3, NAME.failed.nc moved onto the rule's output) is never reported as meeting a
target: every validation table, the at-a-glance target table and the captions show "stopped at t = T: cause"
in its place, while finished runs keep their numbers. End to end on real (tiny) solver output."""
import shutil

import numpy as np
import pandas as pd
import pytest
import xarray as xr

import solver
from analysis.validation_ledger import energy_ledger
from analysis.validation_tables import fit_orders, validation_table
from reports import captions, tables
from solver.errors import NumericalFailure
from solver.runner import Runner

CFG = {"nx": 12, "t_end": 0.02}
CAUSE = "density error 0.31 above max_density_error 0.1"


def _run(path, nx, stop_after=None):
    sim = solver.build("taylor_green", dict(CFG, nx=nx))
    runner = Runner(sim, path, quiet=True)
    if stop_after is None:
        runner.run()
        return path
    step = sim.step

    def guarded(dt):  # a guard trips after a few good steps, as solver.simulation raises it
        if sim.n_steps >= stop_after:
            raise NumericalFailure(CAUSE, sim.n_steps, sim.time)
        step(dt)

    sim.step = guarded
    with pytest.raises(NumericalFailure):
        runner.run()
    assert not path.exists() and runner.failed_path.exists()
    shutil.move(runner.failed_path, path)  # what the workflow does with an exit-3 run
    return path


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("stopped")
    return {"stopped": _run(d / "tg_ref_12.nc", 12, stop_after=3),
            "ref10": _run(d / "tg_ref_10.nc", 10),
            "other": _run(d / "tg_other_12.nc", 12)}


@pytest.fixture(scope="module")
def errors(runs):
    df = validation_table([runs["stopped"], runs["ref10"], runs["other"]])
    df = df.rename(columns={"variant": "settings"})
    names = {str(runs["stopped"]): "ref", str(runs["ref10"]): "ref", str(runs["other"]): "other"}
    df["variant"] = [names[p] for p in df["path"]]
    df["method"] = "sphmix"
    return df


@pytest.fixture(scope="module")
def csv_errors(errors, tmp_path_factory):
    """The errors as the workflow hands them on: through validation_errors.csv."""
    path = tmp_path_factory.mktemp("csv") / "validation_errors.csv"
    errors.drop(columns=[c for c in errors.columns
                         if errors[c].map(lambda v: isinstance(v, (list, tuple, dict))).any()]).to_csv(path, index=False)
    return pd.read_csv(path)


@pytest.fixture(scope="module")
def targets(errors):
    re = float(pd.to_numeric(errors["re"], errors="coerce").dropna().iloc[0]) if errors["re"].notna().any() else 100.0
    # generous: the finished runs' errors meet it, so only the stop can keep the reference from meeting it
    return {"taylor_green_decay_rel": 1e6, "taylor_green_nx": 12, "taylor_green_re": re, "profile_rel": 0.02,
            "cavity_rel": 0.05}


def _stop_text(df):
    row = df[df["path"].str.endswith("tg_ref_12.nc")].iloc[0]
    return row


def test_run_error_marks_the_stopped_run(errors, runs):
    with xr.open_dataset(runs["stopped"]) as ds:
        assert ds.attrs["failure"] and "last_good_step" in ds.attrs
        last = float(ds["snapshot_time"].values[-1])
    row = _stop_text(errors)
    assert bool(row["stopped"]) and np.isnan(row["error"])
    assert row["status"].startswith(f"stopped at t = {last:.4g}: ") and CAUSE in row["status"]
    fine = errors[~errors["path"].str.endswith("tg_ref_12.nc")]
    assert not fine["stopped"].any() and np.isfinite(fine["error"]).all()


@pytest.mark.parametrize("source", ["errors", "csv_errors"])
def test_tables_show_the_stop_in_place_of_number_and_verdict(source, request, targets):
    err = request.getfixturevalue(source)
    stopped = err[err["path"].str.endswith("tg_ref_12.nc")].iloc[0]
    text = tables.run_status(stopped)
    assert text.startswith("stopped at t = ") and CAUSE in text
    other_err = float(err.loc[err["path"].str.endswith("tg_other_12.nc"), "error"].iloc[0])

    # validation errors table: the stop in place of the error, the finished runs keep their number
    t = tables.validation_errors_table(err, "ref")
    html = tables.html_table(t)
    assert text in html
    assert list(t["error"]).count(text) == 1
    assert any(isinstance(v, float) and np.isclose(v, other_err) for v in t["error"])

    # at-a-glance targets table: stopped, never met
    g = tables.targets_table(err, targets, "ref", note=captions.target_sentence)
    row = g.iloc[0]
    assert row["ours"] == text and row["meets_target"] == text and not tables.is_met(row["meets_target"])
    gh = tables.html_table(g.drop(columns="note"), status_column="meets_target")
    assert text in gh and 'class="pass"' not in gh and ">yes<" not in gh
    assert "does NOT meet" in row["note"] and text in row["note"]
    g_other = tables.targets_table(err, targets, "other", note=captions.target_sentence).iloc[0]
    assert tables.is_met(g_other["meets_target"]) and g_other["ours"] == captions.pct(other_err)

    # decay table: stopped row's verdict is the stop; the caption does not count it
    d = tables.decay_table(err, targets, "ref")
    verdicts = dict(zip(d["variant"] + "@" + d["nx"].astype(str), d["meets_target"]))
    assert verdicts["ref@12"] == text and tables.is_met(verdicts["other@12"])
    dh = tables.html_table(d, status_column="meets_target")
    assert text in dh and dh.count('class="pass"') == 1
    cap = captions.decay_table(d, targets)
    assert "1 of 2 variants at the target resolution meet it" in cap and text in cap

    # presets table: the stop in the reference column at nx = 12, the other variant's number beside it
    p = tables.validation_presets_table(err, "ref")
    r12 = p[p["resolution"] == 12].iloc[0]
    assert r12[tables.preset_label("ref", "sphmix")] == text
    assert np.isclose(r12[tables.preset_label("other", "sphmix")], other_err)
    captions.validation_presets(p, err, "ref")  # does not choke on the text cell

    # convergence orders: the stopped run is left out of the fit and named; finest shows the stop
    o = fit_orders(err)
    ref = o[o["variant"] == "ref"].iloc[0]
    assert ref["finest_status"] == text and text in ref["stopped"]
    ot = tables.orders_table(o, "ref")
    assert list(ot.loc[ot["variant"] == "ref", "error_at_finest"]) == [text]
    cap = captions.error_vs_resolution(err, o, "taylor_green", targets, "ref")
    assert text in cap and "meets the" not in cap.split("Target:")[-1]


def test_energy_ledger_of_a_stopped_run_is_never_ok(runs, errors):
    rows = []
    for name, path in runs.items():
        with xr.open_dataset(path) as ds:
            ds.load()
            r = energy_ledger(ds, tolerance=1e6)  # generous: only the stop can fail it
        r.update(study="validation", scene="taylor_green", variant=name, resolution=12)
        rows.append(r)
    ledger = pd.DataFrame(rows)
    stop = ledger[ledger["variant"] == "stopped"].iloc[0]
    assert not stop["within_tolerance"] and stop["status"].startswith("stopped at t = ")
    t = tables.energy_ledger_table(ledger, 1e6)
    verdict = t.loc[t["variant"] == "stopped", "within_tolerance"].iloc[0]
    assert isinstance(verdict, str) and verdict.startswith("stopped at t = ") and CAUSE in verdict
    assert list(t.loc[t["variant"] != "stopped", "within_tolerance"]) == [True, True]
    cap = captions.energy_ledger(t, 1e6)
    assert "2 of 3 runs stay below" in cap and CAUSE in cap
