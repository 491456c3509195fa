"""The settings sweep of chapter 3's verdicts (analysis.mixer_settings) on a flow with a known answer: particles
shuffled among a growing random subset, so the colourings mix from none to all and the headroom used climbs from 0
to about 1 at every scale, whatever the setting; and the cases it runs."""
import numpy as np
import pytest
import xarray as xr
import yaml

from analysis.mixer_settings import settings_cases, settings_sweep
from analysis.mixing import mixing_and_segregation
from analysis.twin_cam import MIXING_COLOURINGS, colour_fields
from solver.scenes import twin_cam as geometry
from solver.scenes.params import resolve

SPEC = {"blob_centre": [60.0, 42.0], "blob_radius": 8.0, "rectangle": [53.0, 34.0, 67.0, 50.0],
        "inner_radius": 20.0}


def shuffled_run(n_across=40, steps=6, seed=0):
    p = resolve("twin_cam", geometry.PARAMS, {"boundary": "layers", "n_across": n_across})
    dp = p["width"] / n_across
    x, y = geometry.fluid_lattice(p, dp)
    rng = np.random.default_rng(seed)
    order = rng.permutation(x.size)
    X, Y = [], []
    for k in range(steps + 1):   # at step k the first k/steps of `order` trade places at random
        idx = np.arange(x.size)
        sub = order[: int(round(k / steps * x.size))]
        idx[sub] = rng.permutation(sub)
        X.append(x[idx])
        Y.append(y[idx])
    t = np.linspace(0.0, 100.0, steps + 1)
    ds = xr.Dataset({"x": (("snapshot", "particle"), np.array(X)), "y": (("snapshot", "particle"), np.array(Y)),
                     "kind": ("particle", np.zeros(x.size, np.int8)), "snapshot_time": ("snapshot", t)},
                    attrs={"dp": dp, "config": yaml.safe_dump(p)})
    return ds, p


def summary_of(ds, p, lengths, radius):
    X, Y = ds["x"].values, ds["y"].values
    colours = colour_fields(X[0], Y[0], p, {**SPEC, "inner_radius": radius})
    curves = np.array([[mixing_and_segregation(X[k], Y[k], colours[c], lengths)[0] for k in range(X.shape[0])]
                       for c in MIXING_COLOURINGS])
    return xr.Dataset({"mean_mixing": (("colouring", "time", "length"), curves)},
                      coords={"length": lengths, "colouring": list(MIXING_COLOURINGS)},
                      attrs={"inner_radius": radius, "inner_radius_q25": 18.0, "inner_radius_q75": 24.0,
                             "inner_radius_key": 20.0})


def test_every_setting_sees_the_shuffle_mix_fully():
    ds, p = shuffled_run(n_across=80)
    lengths = np.array([1.0, 4.0, 8.0])   # 1 mm is below a spacing (dp = 1.5 mm): never judged; 4 above 2.5
    s = settings_sweep(ds, summary_of(ds, p, lengths, 22.0), SPEC, slope_window=100.0, seed=2009,
                       min_length_dp=1.5)
    cases = [str(c) for c in s["settings_case"].values]
    assert cases[0] == "nominal" and any("inner radius 16" in c for c in cases)
    ok = s["settings_resolved"].values
    assert not ok[:, 0].any() and ok[:, 1:].all()
    used = s["settings_used_end"].values
    ok3 = np.broadcast_to(ok[:, None, :], used.shape)
    # the last step is a full shuffle, as the ceiling's permutation: near 1 (the sparse inner colouring's M at the
    # largest scale scatters most between two permutations)
    assert np.all(used[ok3] > 0.6) and np.all(used[ok3] < 1.25) and np.isnan(used[~ok3]).all()
    assert np.all(np.abs(used[:, 0][ok]) - 1.0 < 0.1)   # the chambers, half and half
    assert np.all(s["settings_slope"].values[:, :, 1:] > 0)
    assert np.isnan(s["settings_slope"].values[:, :, 0]).all()


def test_settings_cases_move_one_setting_each_and_skip_the_nominal_value():
    attrs = {"inner_radius": 20.0, "inner_radius_q25": 18.0, "inner_radius_q75": float("nan"),
             "inner_radius_key": 20.0}
    cases = dict(settings_cases(attrs, slope_window=250.0, t_end=400.0, seed=7, min_length_dp=1.5))
    assert cases["nominal"] == {} and all(len(c) == 1 for n, c in cases.items() if n != "nominal")
    radii = [c["inner_radius"] for c in cases.values() if "inner_radius" in c]
    assert radii == [18.0, 16.0]   # the key equals the nominal radius, the NaN quartile is left out
    assert sorted(c["slope_window"] for c in cases.values() if "slope_window" in c) == [125.0, 400.0]
    assert {c.get("seed") for c in cases.values()} >= {8, 9}
    assert [c["min_length_dp"] for c in cases.values() if "min_length_dp" in c] == pytest.approx([1.0, 2.5])
