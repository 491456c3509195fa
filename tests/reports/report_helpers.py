"""Synthetic analysis outputs (known numbers) for the figure, table, caption and report tests: the constants and
their builders, as a plain module imported by name (`from report_helpers import ...`, like tests/solver/sph_helpers.py).
tests/reports/conftest.py wraps them in fixtures. They live here and not in conftest.py because `from conftest import`
resolves to whichever folder's conftest.py (tests/analysis, tests/workflow) was imported first in one pytest call."""
import json
import math

import numpy as np
import pandas as pd
import xarray as xr

TARGETS = {"taylor_green_decay_rel": 0.05, "taylor_green_nx": 50, "taylor_green_re": 100, "profile_rel": 0.02,
           "cavity_rel": 0.05, "cavity_re": 100}
TARGETS_SCALING = {"scaling_speedup_2ranks": 1.7, "scaling_ghost_fraction": 0.15, "scaling_nx": 700}
TARGETS.update(TARGETS_SCALING)
SCENES = ["taylor_green", "couette", "poiseuille", "lid_driven_cavity"]
RES = {"taylor_green": [20, 30, 50], "couette": [10, 20, 40], "poiseuille": [10, 20, 40],
       "lid_driven_cavity": [20, 30, 50]}
# error = C n^-p per variant, chosen so the baseline meets every target except the cavity's
VARIANTS = {"baseline": (8.0, 1.5), "cubic_spline": (20.0, 1.2), "h1.3": (5.0, 1.0)}


def synthetic_errors():
    rows = []
    for scene in SCENES:
        for variant, (c, p) in VARIANTS.items():
            scale = 30.0 if scene == "lid_driven_cavity" else 1.0  # the cavity misses its target on purpose
            for n in RES[scene]:
                err = scale * c * n ** (-p) / (10.0 if scene != "taylor_green" else 1.0)
                row = {"scene": scene, "variant": variant, "resolution": n, "error": err,
                       "method": "thesis" if variant == "cubic_spline" else "sphmix",
                       "wall_order": 0 if variant == "cubic_spline" else 1,
                       "anticlump": 0.01 if variant == "cubic_spline" else 0.0, "anticlump_form": "thesis",
                       "wall_time_s": 1e-4 * n ** 3 * (1.5 if variant == "cubic_spline" else 1.0),
                       "loop_time_s": 0.9e-4 * n ** 3, "n_particles": n * n, "n_steps": 10 * n,
                       "kernel": "cubic_spline" if variant == "cubic_spline" else "wendland_c2",
                       "h_over_dp": 1.3 if variant == "h1.3" else 1.95, "viscosity": "monaghan_signal",
                       "re": 100.0, "settings": f"{variant} settings"}
                if scene == "taylor_green":
                    exact = 16 * math.pi ** 2 / 100.0
                    row.update(decay_rate=exact * (1 + err), decay_rate_exact=exact)
                if scene == "lid_driven_cavity":
                    row["max_error"] = 2.0 * err
                rows.append(row)
    return pd.DataFrame(rows)


def synthetic_profiles(scene="couette"):
    times = np.array([0.0225, 0.045, 0.1125, 0.225])
    y_line = np.linspace(0, 1, 51)
    rng = np.random.default_rng(1)
    yp = np.tile(rng.uniform(0, 1, 200), (4, 1))
    shape = (lambda y, t: y * (1 - np.exp(-20 * t))) if scene == "couette" else \
        (lambda y, t: 4 * y * (1 - y) * (1 - np.exp(-20 * t)))
    up = np.stack([shape(yp[i], t) + 0.005 * rng.standard_normal(200) for i, t in enumerate(times)])
    ue = np.stack([shape(y_line, t) for t in times])
    return xr.Dataset(
        {"y_sph": (("snapshot", "particle"), yp), "u_sph": (("snapshot", "particle"), up),
         "u_exact": (("snapshot", "y_line"), ue), "profile_error": (("snapshot",), [0.004, 0.006, 0.011, 0.013])},
        coords={"snapshot_time": (("snapshot",), times), "y_line": (("y_line",), y_line)},
        attrs={"scene": scene, "variant": "baseline", "resolution": 40, "resolution_key": "ny",
               "peak_label": "wall speed" if scene == "couette" else "steady peak speed"})


def synthetic_centreline():
    from analysis.validation_reference import ghia_table

    g = ghia_table()
    rows = []
    s = np.linspace(0, 1, 41)
    interp_u = np.interp(s, g["y"][::-1], g["u_re100"][::-1])
    interp_v = np.interp(s, g["x"][::-1], g["v_re100"][::-1])
    for si, u, v in zip(s, interp_u, interp_v):
        rows.append({"line": "u_vertical", "kind": "dense", "s": si, "sph": 0.97 * u, "ghia": np.nan})
        rows.append({"line": "v_horizontal", "kind": "dense", "s": si, "sph": 0.97 * v, "ghia": np.nan})
    for y, u in zip(g["y"], g["u_re100"]):
        rows.append({"line": "u_vertical", "kind": "ghia", "s": y, "sph": 0.97 * u, "ghia": u})
    for x, v in zip(g["x"], g["v_re100"]):
        rows.append({"line": "v_horizontal", "kind": "ghia", "s": x, "sph": 0.97 * v, "ghia": v})
    df = pd.DataFrame(rows)
    df["re"], df["time"], df["variant"], df["resolution"] = 100.0, 20.0, "baseline", 50
    return df


STABILITY = [
    {"case": "sound_speed_40", "description": "stiff EOS", "overrides": {"sound_speed": 40.0}, "expect": "ran",
     "exit_code": 0, "outcome": "ran", "message": "finished", "wall_time": 1.5},
    {"case": "dt_above_cfl", "description": "dt too large", "overrides": {"dt": 0.02}, "expect": "stopped",
     "exit_code": 3, "outcome": "stopped", "message": "sphmix: numerical failure: <rho> & \"blow-up\"",
     "wall_time": 0.7},
    {"case": "re_0.01", "description": "stiff viscous", "overrides": {"re": 0.01}, "expect": "refused",
     "exit_code": 0, "outcome": "ran", "message": "finished", "wall_time": 9.0},
]


# Scaling runs with known step times: 700^2 strong (1,1) 1.0 s, (1,2) 0.6 s, (2,1) 0.625 s (speed-up 1.6, misses
# the 1.7 target), weak n1 = 495 (P = 1 at 495^2: 0.5 s; P = 2 is the 700^2 2-rank run)
SCALING_T = {(1, 1, 700): 1.0, (1, 2, 700): 0.6, (2, 1, 700): 0.625, (1, 1, 495): 0.5}


def synthetic_scaling_attrs():
    out = []
    for (ranks, threads, nx), t in SCALING_T.items():
        ghost = {1: 0.04, 2: 0.12}[ranks]
        out.append({"ranks": ranks, "threads": threads, "decomposition": f"{ranks}x1", "n_fluid": nx * nx,
                    "n_boundary": 0, "n_steps": 30, "step_time_median_s": t, "loop_time_s": 31 * t,
                    "wall_time_s": 33 * t, "ghost_time_s": ghost * 31 * t, "ghost_fraction": ghost,
                    "comm_bytes_per_rank_per_step": 0.0 if ranks == 1 else 2.0e6,
                    "comm_messages_per_rank_per_step": 0.0 if ranks == 1 else 6.0})
    return out


def synthetic_scaling():
    """(runs table, model table, model params) from synthetic_scaling_attrs, as analyse_scaling builds them."""
    from analysis import scaling

    records = []
    for a in synthetic_scaling_attrs():
        r = scaling.run_record(a)
        r["studies"] = (["strong"] if r["nx"] == 700 else []) + (["weak"] if r["threads"] == 1 and
                                                                  r["nx"] in (495, 700) and
                                                                  (r["ranks"], r["nx"]) != (1, 700) else [])
        records.append(r)
    table = scaling.scaling_table(records, 700, 495, 1)
    params = scaling.fit_model(table, 1e-6, 1e10, 1.95)
    params["network_source"] = "synthetic"
    model = scaling.model_table(params, table, [4, 9, 16, 36], 495)
    return table, model, params


def synthetic_budget():
    """A Taylor-Green budget table (analysis/taylor_green_budget.csv layout) with a |w| part exactly 0.8/nx."""
    from analysis.error_budget import budget_row

    rows = []
    for variant, visc, method in (("baseline", "morris", "sphmix"), ("signal", "monaghan_signal", "sphmix"),
                                  ("thesis", "monaghan_signal", "thesis")):
        for nx in (20, 40, 80):
            w = 0.0 if visc == "morris" else 0.8 / nx
            floor = 0.0 if visc == "morris" else 0.014
            lin = floor - 0.4 / nx ** 2
            row = {"variant": variant, "nx": nx, "method": method, "viscosity": visc,
                   "viscosity_calibration": "lattice" if method == "sphmix" else "continuum",
                   "signal_velocity": "thesis"}
            row.update(budget_row(lin + w + 0.3 / nx, 1.0 + lin + w, 1.0 + lin, 1.0, floor))
            rows.append(row)
    return pd.DataFrame(rows)


def synthetic_anticlump():
    """analysis/anticlump.csv layout: none 40% clumped, thesis 39%, monaghan 0.5%; and the maps dataset."""
    rows = []
    for case, form, eps, tension, frac in (("none", "off", 0.0, 0.0, 0.40), ("thesis", "thesis", 0.01, 0.0, 0.39),
                                           ("monaghan", "monaghan", 0.01, 0.2, 0.005)):
        rows.append({"case": case, "reference_case": "none", "nx": 20, "t_end": 1.0, "kernel": "cubic_spline",
                     "h_over_dp": 1.95, "viscosity": "monaghan_signal", "method": "thesis", "shifting": 0.0,
                     "rho0_ratio": 1.0, "anticlump": eps, "anticlump_n": 4, "anticlump_tension": tension,
                     "anticlump_form": form, "decay_rate_error": 0.1, "residual_rel": 2e-4, "failure": "",
                     "close_fraction": frac, "n_close": int(400 * frac), "n_particles": 400, "R_close": frac,
                     "min_nn_dp": 0.2, "mean_nn_dp": 0.7, "close_distance_dp": 0.5, "time": 1.0, "dp": 0.05,
                     "h": 0.0975})
    summary = pd.DataFrame(rows)
    rng = np.random.default_rng(2)
    q = np.linspace(0.025, 1.975, 40)
    maps = xr.Dataset({"x": (("case", "particle"), rng.uniform(0, 1, (3, 400))),
                       "y": (("case", "particle"), rng.uniform(0, 1, (3, 400))),
                       "nn_dp": (("case", "particle"), rng.uniform(0.1, 1.2, (3, 400))),
                       "R_rho": (("case", "q"), np.tile(np.minimum(q, 1.0), (3, 1)))},
                      coords={"case": ["none", "thesis", "monaghan"], "q": q},
                      attrs={"reference_case": "none", "close_distance_dp": 0.5})
    return summary, maps


def synthetic_ledger():
    """analysis/energy_ledger.csv layout: one run of each study, the decaying one above the 1e-3 tolerance."""
    rows = []
    for study, scene, variant, res, resid in (("validation", "taylor_green", "baseline", 50, 1e-5),
                                              ("validation", "couette", "thesis", 40, 3e-13),
                                              ("anticlump", "taylor_green", "monaghan", 40, 2e-4),
                                              ("decaying", "decaying_box", "thesis/s0_hdp1.95_t30", 56, 2e-3)):
        rows.append({"study": study, "scene": scene, "variant": variant, "resolution": res, "method": "sphmix",
                     "t_end": 1.0, "max_kinetic_energy": 1.0, "residual_rel": resid, "final_residual_rel": -resid,
                     "kinetic_energy_rel": 0.2, "elastic_energy_rel": 0.01, "viscous_energy_rel": 0.8,
                     "external_energy_rel": 0.0, "wall_energy_rel": 0.0, "anticlump_energy_rel": 0.0,
                     "shifting_energy_rel": 0.0, "smoothing_energy_rel": 0.0, "tolerance": 1e-3,
                     "within_tolerance": resid <= 1e-3, "failure": ""})
    return pd.DataFrame(rows)


def write_synthetic_report(root):
    """Lay out results/ like the workflow does, from synthetic data, and build the report. Returns index path."""
    from analysis.validation_tables import fit_orders
    from reports import scaling_figures, tables, validation_figures
    from reports.report import build_report
    from reports.style import save_figure

    root = root / "results"
    for d in ("analysis", "figures", "tables", "benchmarks/simulate/validation/taylor_green/baseline"):
        (root / d).mkdir(parents=True, exist_ok=True)
    errors = synthetic_errors()
    orders = fit_orders(errors)
    errors.to_csv(root / "analysis/validation_errors.csv", index=False)
    orders.to_csv(root / "analysis/validation_orders.csv", index=False)
    figs = {}
    for scene in SCENES:
        for kind, fn in (("resolution",
                          lambda s: validation_figures.error_vs_resolution(errors, orders, s, "baseline", 0.05)),
                         ("runtime", lambda s: validation_figures.error_vs_runtime(errors, s, "baseline", 0.05))):
            name = f"validation_{scene}_error_vs_{kind}"
            figs[name] = str(save_figure(fn(scene), root / f"figures/{name}.png"))
    panel = validation_figures.runtime_panel(errors, SCENES, "baseline")
    figs["validation_error_vs_runtime_panel"] = str(save_figure(panel,
                                                                root / "figures/validation_error_vs_runtime_panel.png"))
    prof_paths = {}
    for scene in ("couette", "poiseuille"):
        prof = synthetic_profiles(scene)
        prof_paths[scene] = str(root / f"analysis/{scene}_profiles.nc")
        prof.to_netcdf(prof_paths[scene])
        figs[f"validation_{scene}_profiles"] = str(save_figure(validation_figures.channel_profiles(prof),
                                                               root / f"figures/validation_{scene}_profiles.png"))
    cl = synthetic_centreline()
    cl.to_csv(root / "analysis/cavity_centreline.csv", index=False)
    figs["validation_cavity_centreline"] = str(save_figure(validation_figures.cavity_centreline(cl),
                                                           root / "figures/validation_cavity_centreline.png"))
    tabs = {}

    def tab(name, df, **kw):
        tabs[name] = {"csv": str(root / f"tables/{name}.csv"), "html": str(root / f"tables/{name}.html")}
        tables.write_table(df, tabs[name]["csv"], tabs[name]["html"], **kw)

    tab("validation_errors", tables.validation_errors_table(errors, "baseline"))
    tab("validation_orders", tables.orders_table(orders, "baseline"))
    tab("taylor_green_decay", tables.decay_table(errors, TARGETS, "baseline"), status_column="meets_target")
    details = [{"scene": "couette", "variant": "baseline", "resolution": 40,
                "profile_errors": [[0.0225, 0.01], [0.045, 0.03]]}]
    tab("channel_profile_errors", tables.channel_profile_errors_table(details, TARGETS), status_column="meets_target")
    tab("cavity_centreline", tables.cavity_centreline_table(cl, 0.05), status_column="meets_target")
    tab("validation_presets", tables.validation_presets_table(errors, "baseline"))
    tab("taylor_green_budget", tables.tg_budget_table(synthetic_budget()))
    ac_summary, ac_maps = synthetic_anticlump()
    ac_summary.to_csv(root / "analysis/anticlump.csv", index=False)
    tab("anticlump", tables.anticlump_table(ac_summary))
    figs["anticlump_particles"] = str(save_figure(validation_figures.anticlump_particles(ac_maps, ac_summary),
                                                  root / "figures/anticlump_particles.png"))
    tab("energy_ledger", tables.energy_ledger_table(synthetic_ledger(), 1e-3), status_column="within_tolerance")
    rev = {"nx": 20, "dt": 0.001, "n_steps": 100, "max_distance_dp": 3e-13, "rms_distance_dp": 1e-13,
           "max_velocity_error": 1e-12}
    cons = {"nx": 20, "t_end": 0.5, "n_steps": 300, "momentum_x_drift": 1e-16, "momentum_y_drift": 2e-16,
            "mechanical_energy_drift": 1e-4, "total_energy_drift": 1e-4}
    (root / "analysis/reversibility.json").write_text(json.dumps(rev))
    (root / "analysis/conservation.json").write_text(json.dumps(cons))
    tab("method_checks", tables.method_checks_table(rev, cons))
    tab("stability", tables.stability_table(STABILITY), status_column="as_expected")
    sc_runs, sc_model, sc_params = synthetic_scaling()
    sc_runs.to_csv(root / "analysis/scaling_runs.csv", index=False)
    sc_model.to_csv(root / "analysis/scaling_model.csv", index=False)
    (root / "analysis/scaling_model.json").write_text(json.dumps({"model": sc_params}))
    figs["scaling_speedup"] = str(save_figure(scaling_figures.scaling_speedup(sc_runs, sc_model, TARGETS_SCALING),
                                              root / "figures/scaling_speedup.png"))
    tab("scaling_runs", tables.scaling_runs_table(sc_runs))
    tab("scaling_model", tables.scaling_model_table(sc_model))
    bench = root / "benchmarks/simulate/validation/taylor_green/baseline/nx20.tsv"
    bench.write_text("s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
                     "1.25\t0:00:01\t250.1\t900\t200\t210\t0\t1\t95\t1.2\n")
    report_dir = root / "report"
    index = report_dir / "index.html"
    build_report(
        index, title="sphmix test report", profile="synthetic", targets=TARGETS, reference="baseline",
        scenes=SCENES, figures=figs,
        report_figures={k: str(report_dir / "figures" / f"{k}.png") for k in figs},
        tables_=tabs, report_tables={k: str(report_dir / "tables" / f"{k}.csv") for k in tabs},
        errors_csv=str(root / "analysis/validation_errors.csv"), orders_csv=str(root / "analysis/validation_orders.csv"),
        profiles=prof_paths, centreline_csv=str(root / "analysis/cavity_centreline.csv"),
        reversibility_json=str(root / "analysis/reversibility.json"),
        conservation_json=str(root / "analysis/conservation.json"),
        benchmarks=[str(bench)], repo=".", config={"profile": "synthetic"}, configfiles=["synthetic.yaml"],
        scaling_runs_csv=str(root / "analysis/scaling_runs.csv"),
        scaling_model_csv=str(root / "analysis/scaling_model.csv"),
        scaling_params_json=str(root / "analysis/scaling_model.json"),
        anticlump_csv=str(root / "analysis/anticlump.csv"), ledger_tolerance=1e-3,
    )
    return index
