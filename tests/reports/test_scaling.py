"""Scaling study on synthetic runs with known times: speed-up, efficiency, the cost model, figure, tables,
captions (thesis Sec. 2.12, Fig. 2.5)."""
import math

import numpy as np
import pytest

from analysis import scaling
from reports import captions, scaling_figures, tables

# plain helper module of this folder (not conftest: `from conftest import` may resolve to another folder's)
from report_helpers import SCALING_T, TARGETS_SCALING


def test_speedup_and_efficiency_from_known_times(scaling_data):
    runs, _, _ = scaling_data
    strong = runs[runs.study == "strong"].set_index(["ranks", "threads"])
    assert strong.loc[(1, 1), "speedup"] == 1.0
    assert strong.loc[(1, 2), "speedup"] == pytest.approx(1.0 / 0.6)
    assert strong.loc[(2, 1), "speedup"] == pytest.approx(1.6)
    assert strong.loc[(2, 1), "efficiency"] == pytest.approx(0.8)
    assert strong.loc[(1, 2), "efficiency"] == pytest.approx(1.0 / 1.2)
    assert strong.loc[(2, 1), "core_ns_per_particle_step"] == pytest.approx(1e9 * 0.625 * 2 / 700 ** 2)
    weak = runs[runs.study == "weak"].set_index("ranks")
    assert list(weak.nx) == [495, 700]
    assert weak.loc[2, "efficiency"] == pytest.approx(0.5 / 0.625)
    assert weak.loc[2, "speedup"] == pytest.approx(2 * 0.5 / 0.625)


def test_step_time_falls_back_to_the_loop_mean():
    rec = scaling.run_record({"ranks": 1, "threads": 1, "n_fluid": 3600, "n_steps": 10, "loop_time_s": 2.0})
    assert rec["step_time_s"] == pytest.approx(0.2) and rec["step_time_source"] == "loop mean"
    assert rec["comm_bytes_per_rank_per_step"] == 0.0 and rec["nx"] == 60 and rec["decomposition"] == "1x1"
    assert math.isnan(rec["ghost_fraction"])
    rec = scaling.run_record({"ranks": 2, "threads": 1, "n_fluid": 3600, "n_steps": 10, "loop_time_s": 2.0,
                              "step_time_median_s": 0.15, "ghost_time_s": 0.5})
    assert rec["step_time_s"] == 0.15 and rec["step_time_source"] == "median"
    assert rec["ghost_fraction"] == pytest.approx(0.25) and math.isnan(rec["comm_bytes_per_rank_per_step"])


@pytest.mark.parametrize("ranks,expected", [(1, (1, 1)), (2, (2, 1)), (4, (2, 2)), (6, (3, 2)), (7, (7, 1)),
                                            (36, (6, 6)), (64, (8, 8))])
def test_blocks_are_as_square_as_possible(ranks, expected):
    assert scaling.square_blocks(ranks) == expected


def test_ghost_counts_follow_the_block_perimeter():
    g1, r1, k1 = scaling.ghost_counts(700, 1, 1, 4)
    assert (r1, k1) == (0.0, 0) and g1 == pytest.approx(4 * 4 * 700 + 4 * 16)
    _, r2, k2 = scaling.ghost_counts(700, 2, 1, 4)
    assert k2 == 2 and r2 == pytest.approx(2 * 4 * 700)  # the two x edges are remote, the y edges periodic
    _, r4, k4 = scaling.ghost_counts(700, 2, 2, 4)
    assert k4 == 8 and r4 == pytest.approx(2 * 4 * 350 * 2 + 4 * 16)
    assert scaling.decomposition_of_record("2x1", 2) == (2, 1) and scaling.decomposition_of_record("", 4) == (2, 2)
    assert scaling.decomposition_of_record("3x1", 2) == (2, 1)  # inconsistent with the ranks: fall back


def test_model_reproduces_its_inputs(scaling_data):
    runs, model, params = scaling_data
    t1 = SCALING_T[(1, 1, 700)]
    assert params["compute_s"] == pytest.approx(t1 * (1 - 0.04))
    # P = 1: compute + ghost building is the measured T(1) exactly, with and without calibration
    assert scaling.model_step_time(params, 1, 700, calibrated=False) == pytest.approx(t1)
    assert scaling.model_step_time(params, 1, 700) == pytest.approx(t1)
    # the measured 2-rank run: its bytes and messages per rank, and (calibrated) its step time
    assert params["calibrated_at_ranks"] == 2 and params["calibrated_decomposition"] == "2x1"
    m = model[(model.study == "strong") & (model.ranks == 2)].iloc[0]
    assert m.comm_bytes_per_rank_per_step == pytest.approx(2.0e6)
    assert m.comm_messages_per_rank_per_step == pytest.approx(6.0)
    assert m.calibrated_step_time_s == pytest.approx(SCALING_T[(2, 1, 700)])
    assert m.speedup_calibrated == pytest.approx(1.6)
    assert m.model_error == pytest.approx(m.model_step_time_s / 0.625 - 1)
    # the plain model is compute/P + ghosts + wire: check at P = 36 by hand
    compute, local, wire = scaling.model_parts(params, 36, 700, (6, 6))
    g, r, k = scaling.ghost_counts(700, 6, 6, params["layers"])
    assert compute == pytest.approx(params["compute_s"] / 36)
    assert local == pytest.approx(params["ghost_cost_s_per_particle"] * g)
    assert wire == pytest.approx(1e-6 * params["messages_per_neighbour"] * k
                                 + params["bytes_per_remote_ghost"] * r / 1e10)
    row = model[(model.study == "strong") & (model.ranks == 36)].iloc[0]
    assert not row.measured and row.decomposition == "6x6"
    assert row.model_step_time_s == pytest.approx(compute + local + wire)
    assert row.calibrated_step_time_s == pytest.approx(compute / params["compute_efficiency"] + local + wire)
    assert 0 < params["compute_efficiency"] < 1  # the synthetic 2-rank run is slower than the plain model
    assert row.speedup_model == pytest.approx(t1 / row.model_step_time_s)
    # weak: the model's own P = 1 is the baseline
    w1 = model[(model.study == "weak") & (model.ranks == 1)].iloc[0]
    assert w1.efficiency_model == pytest.approx(1.0) and w1.nx == 495


def test_model_without_a_multi_rank_run_assumes_the_volume(scaling_data):
    runs, _, _ = scaling_data
    single = runs[runs.ranks == 1]
    params = scaling.fit_model(single, 1e-6, 1e10)
    assert params["calibrated_at_ranks"] is None and params["compute_efficiency"] == 1.0
    assert "assumed" in params["comm_source"]
    assert params["bytes_per_remote_ghost"] == scaling.ASSUMED_BYTES_PER_GHOST
    with pytest.raises(ValueError):
        scaling.fit_model(runs[runs.threads == 2], 1e-6, 1e10)


def test_targets_missed_are_said_plainly(scaling_data):
    runs, _, _ = scaling_data
    check = scaling.scaling_targets(runs, TARGETS_SCALING)
    assert check["speedup"]["met"] is False and check["speedup"]["value"] == pytest.approx(1.6)
    assert check["ghost_fraction"]["met"] is True and check["ghost_fraction"]["value"] == pytest.approx(0.12)
    text = captions.scaling_targets_sentence(check)
    assert "MISSED" in text and "1.6×" in text and "1.7×" in text
    assert "1 s per step on 1 rank" in text and "0.625 s on 2 ranks" in text and "12%" in text
    other = scaling.scaling_targets(runs, {**TARGETS_SCALING, "scaling_nx": 1000})
    assert other["speedup"]["met"] is None
    assert "not checked" in captions.scaling_targets_sentence(other)


def test_figure_has_ideal_line_and_measured_points(scaling_data):
    runs, model, _ = scaling_data
    fig = scaling_figures.scaling_speedup(runs, model, TARGETS_SCALING)
    ax, bx = fig.axes[:2]
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    ideal = lines["ideal (linear)"]
    assert np.allclose(ideal.get_xdata(), ideal.get_ydata())  # speed-up = cores
    mpi = lines["MPI ranks, 1 thread"]
    assert list(mpi.get_xdata()) == [1, 2] and np.allclose(mpi.get_ydata(), [1.0, 1.6])
    assert np.allclose(lines["numba threads, 1 rank"].get_ydata(), [1 / 0.6])
    assert "cost model (MPI ranks)" in lines and max(lines["cost model (MPI ranks)"].get_xdata()) == 36
    assert ax.get_xscale() == "log"
    wl = {ln.get_label(): ln for ln in bx.get_lines()}
    assert np.allclose(wl["ideal"].get_ydata(), 1.0)
    assert np.allclose(wl["measured"].get_ydata(), [1.0, 0.8])


def test_tables_and_captions(scaling_data):
    runs, model, params = scaling_data
    t = tables.scaling_runs_table(runs)
    for col in ("ranks", "threads", "particles", "step_time_s", "core_ns_per_particle_step", "speedup",
                "efficiency", "ghost_fraction", "comm_bytes_per_rank_per_step", "comm_messages_per_rank_per_step"):
        assert col in t.columns
    m = tables.scaling_model_table(model)
    assert {"model_step_time_s", "calibrated_step_time_s", "measured_step_time_s"} <= set(m.columns)
    cap = captions.scaling_figure(runs, model, params)
    assert "36 CPUs" in cap and "1.6×" in cap and "80%" in cap  # thesis statement, our speed-up and efficiency
    assert "T(P) = C/(e·P)" in cap and "1 µs" in cap and "10 GB/s" in cap
    assert "model" in captions.scaling_model_table(model, params)


def test_starved_runs_are_named(scaling_data, tmp_path):
    runs, _, _ = scaling_data
    bench = tmp_path / "b.tsv"
    bench.write_text("s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
                     "20.0\t0:00:20\t1\t1\t1\t1\t0\t0\t60\t24.0\n")
    assert scaling.cores_used(bench) == pytest.approx(1.2)
    assert math.isnan(scaling.cores_used(tmp_path / "missing.tsv"))
    runs = runs.copy()
    runs["cpu_cores_used"] = [1.0 if c == 1 else (1.2 if t == 2 else 1.9) for c, t in zip(runs.cores, runs.threads)]
    text = captions.starved_runs(runs)
    assert "1 × 2 at 700² got 1.2 of its 2 cores" in text and "2 × 1" not in text
    assert captions.starved_runs(runs.assign(cpu_cores_used=runs.cores)) == ""
