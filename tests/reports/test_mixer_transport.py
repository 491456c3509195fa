"""Chapter 3's Stokes comparison in the report: the transport table's numbers recomputed from the positions, the
2 % sound-speed criterion at its boundary, the caption's trends from the table's own rows, and the Fig. 3.4 caption
beside a real run and its reference panels."""
import numpy as np
import pandas as pd
import pytest
import xarray as xr

from reports.captions import mixer as mc, mixer_transport as mt
from reports.mixer_tables import TRANSPORT_CRITERION, transport_table


def _reference(rows, pairs):
    data = {f"run_{k}": ("run", np.array([r[k] for r in rows])) for k in rows[0]}
    data |= {f"pair_{k}": ("pair", np.array([p[k] for p in pairs])) for k in pairs[0]} if pairs else {}
    return xr.Dataset(data)


def _row(run, mu, c0, d, boundary="force"):
    return {"run": run, "mu": mu, "sound_speed": c0, "boundary": boundary, "n_across": 80, "reynolds": 0.0594 / mu,
            "displacement_mm": 30.0, "stokes_difference": d}


def test_the_c0_criterion_is_judged_only_on_pairs_that_differ_in_c0_alone():
    rows = [_row("a", 0.005, 30, 0.20), _row("b", 0.005, 60, 0.18), _row("c", 0.05, 95, 0.10),
            _row("d", 0.005, 30, 0.25, "layers")]
    eps = 1e-9
    pairs = [{"run_a": "b", "run_b": "a", "difference": TRANSPORT_CRITERION - eps},
             {"run_a": "c", "run_b": "a", "difference": 0.01},
             {"run_a": "d", "run_b": "a", "difference": 0.15}]
    t = transport_table(_reference(rows, pairs)).set_index("run")
    assert "meets the 2 % c0 criterion" in t.loc["b", "SPH − SPH pair"]
    assert "criterion" not in t.loc["c", "SPH − SPH pair"] and "criterion" not in t.loc["d", "SPH − SPH pair"]
    pairs[0]["difference"] = TRANSPORT_CRITERION + eps
    assert "misses" in transport_table(_reference(rows, pairs)).set_index("run").loc["b", "SPH − SPH pair"]
    assert t.loc["a", "SPH − SPH pair"] == "–" and t.loc["a", "SPH − Stokes (% of displacement)"] == pytest.approx(20.0)


def test_the_caption_reads_the_trends_from_the_rows():
    rows = [_row("a", 0.005, 30, 0.20), _row("c", 0.05, 30, 0.10), _row("e", 0.5, 30, 0.05),
            _row("b", 0.005, 60, 0.22)]
    text = mt.transport_caption(transport_table(_reference(rows, [])))
    assert "at c0 = 30 (force walls) it falls with μ: 20.0 % at 0.005 Pa s, 10.0 % at 0.05 Pa s, 5.0 % at 0.5" in text
    assert "at μ = 0.005 Pa s (force walls) with c0: 20.0 % at 30, 22.0 % at 60" in text
    assert mt.transport_caption(pd.DataFrame()) == ""


def _median_row(run, mu, c0, median, boundary):
    return _row(run, mu, c0, 0.2, boundary) | {"stokes_difference_median": median}


def test_the_c0_verdict_and_the_steady_wall_type_are_read_from_the_ladders():
    rows = [_median_row("f30", 0.005, 30, 0.08, "force"), _median_row("f60", 0.005, 60, 0.13, "force"),
            _median_row("f120", 0.005, 120, 0.25, "force"), _median_row("l30", 0.005, 30, 0.11, "layers"),
            _median_row("l60", 0.005, 60, 0.10, "layers"), _median_row("l120", 0.005, 120, 0.105, "layers")]
    pairs = [{"run_a": "f60", "run_b": "f30", "difference": 0.19}, {"run_a": "f120", "run_b": "f60",
                                                                      "difference": 0.22},
             {"run_a": "l60", "run_b": "l30", "difference": 0.14}, {"run_a": "l30", "run_b": "f30",
                                                                      "difference": 0.23}]
    table = transport_table(_reference(rows, pairs))
    text = mt.transport_caption(table)
    assert "fixed-layer walls 10.0-11.0 % over c0 = 30-120" in text
    assert "the fixed-layer walls' transport is the one that does not move with c0" in text
    assert "f60 19.0 %, f120 22.0 %, l60 14.0 %" in text and "l30 23" not in text.split("Each doubling")[1]
    assert "No step meets the 2 % criterion" in text and "up to c0 = 120" in text
    pairs[2]["difference"] = 0.01      # one step below the criterion: it is named, and no 'no step' verdict
    text = mt.transport_caption(transport_table(_reference(rows, pairs)))
    assert "within the criterion: l60." in text and "No step meets" not in text


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    """A 30-across twin-cam run at 6 rpm to one flow period (3.33 s), and its Stokes reference."""
    pytest.importorskip("skfem")
    pytest.importorskip("triangle")
    import solver
    from analysis.io import load_nc
    from solver.runner import Runner

    path = tmp_path_factory.mktemp("mixer") / "tiny.nc"
    cfg = {"n_across": 30, "rpm": 6.0, "spin_up": 0.5, "t_end": 20.0 / 6.0,
           "snapshot_times": [0.0, 1.0, 20.0 / 6.0]}
    Runner(solver.build("twin_cam", cfg), path, quiet=True).run()
    return load_nc(path)


def test_transport_numbers_are_the_rms_of_the_positions(tiny_run):
    from analysis import mixer_reference as mr

    params, x0, x1 = mr.run_positions(tiny_run, mr.flow_period({"rpm": 6.0}))
    rows, pairs = mr.transport_table({"tiny": (params, x0, x1), "same": (params, x0, x1)}, 20.0 / 6.0,
                                     [("same", "tiny")], h=8.0, n_angles=4, dt=0.25)
    ref = mr.reference_positions(params, x0, [20.0 / 6.0], h=8.0, n_angles=4, dt=0.25)[0]
    expect = np.sqrt(np.mean(np.sum((x1 - ref) ** 2, 1)) / np.mean(np.sum((ref - x0) ** 2, 1)))
    assert rows[0]["stokes_difference"] == pytest.approx(expect, rel=1e-12) and pairs[0]["difference"] == 0.0
    median = np.median(np.hypot(*(x1 - ref).T)) / np.sqrt(np.mean(np.sum((ref - x0) ** 2, 1)))
    assert rows[0]["stokes_difference_median"] == pytest.approx(median, rel=1e-12)
    assert rows[0]["reynolds"] == pytest.approx(1500 * (2 * np.pi * 6 / 60) * 0.0275 ** 2 / 0.005, rel=1e-12)
    with pytest.raises(ValueError, match="no snapshot at t = 2"):
        mr.run_positions(tiny_run, 2.0)


def test_the_blob_caption_sets_the_reference_beside_sph(tiny_run):
    from analysis import mixer_reference as mr
    from analysis.twin_cam import COLOURINGS  # noqa: F401  (the colourings the summary knows)

    params, x0, _ = mr.run_positions(tiny_run, 0.0)
    spec = {"blob_centre": [60.0, 40.0], "blob_radius": 8.0, "rectangle": [50.0, 30.0, 70.0, 50.0],
            "inner_radius": 20.0}
    panels = mr.reference_panels(params, x0, spec, [0.0, 1.0], background_every=4, h=8.0, n_angles=4, dt=0.25)
    n_dyed = int(((panels["colour_blob"] == 1) | (panels["colour_rectangle"] == 1)).sum())
    assert panels.attrs["panel_marker_n"] == x0.shape[0] and panels.sizes["particle"] >= n_dyed
    np.testing.assert_allclose(panels["panel_x"].values[0], x0[:, 0][_kept(x0, params, spec, 4)])
    text = mc.reference_sentence(panels, panels, [0.0, 1.0], "blob")
    assert "t = 0 s:" in text and "t = 1 s:" in text and "mismatch 0 mm" in text  # itself: no mismatch
    assert "is off in this profile" in mc.reference_sentence(panels, None, [0.0], "blob")


def _kept(x0, params, spec, every):
    from analysis.twin_cam import colour_fields

    c = colour_fields(x0[:, 0], x0[:, 1], params, spec)
    return (c["blob"] == 1) | (c["rectangle"] == 1) | (np.arange(x0.shape[0]) % every == 0)
