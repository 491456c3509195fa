"""Chapter 3's verdict table: every run's slope order of the headroom used over the window all runs reach, at the
scales all resolve, against the main run's; built on summaries whose curves are known lines."""
import numpy as np
import xarray as xr
import yaml

from reports.captions import mixer_verdicts as mc
from reports.mixer_tables import verdict_table

LENGTHS = np.array([0.8, 1.6, 3.2, 7.5])


def _summary(t_end, chambers_rates, inner_rates, resolved, mu=0.005, c0=30.0, walls="force"):
    """Headroom used rising as rate x t at each L (chambers, inner) up to t_end."""
    t = np.arange(0.0, t_end + 1e-9, 10.0)
    used = np.array([[r * t for r in rates] for rates in (chambers_rates, inner_rates)]).transpose(0, 2, 1)
    cfg = {"n_across": 80, "mu": mu, "sound_speed": c0, "boundary": walls, "method": "thesis", "rotation": "co"}
    return xr.Dataset({"headroom_used": (("colouring", "time", "length"), used), "resolved": ("length", resolved)},
                      coords={"time": t, "length": LENGTHS},
                      attrs={"t_end": float(t_end), "scene_config": yaml.safe_dump(cfg)})


def test_orders_are_read_over_the_common_window_at_the_common_scales():
    res = np.array([False, True, True, True])
    main = _summary(400, [9.0, 1.0, 2.0, 3.0], [9.0, 3.0, 2.0, 1.0], res)   # L = 0.8 unresolved: left out
    same = _summary(40, [5.0, 1.0, 1.5, 2.5], [0.0, 2.0, 1.0, 0.5], res, mu=0.05, c0=95.0)
    flip = _summary(40, [0.0, 3.0, 2.0, 1.0], [0.0, 3.0, 2.0, 1.0], np.array([False, False, True, True]),
                    walls="layers")   # resolves only 3.2 and 7.5: the common scales
    counter = _summary(20, [0.0, 3.0, 2.0, 1.0], [0.0, 1.0, 2.0, 3.0], res)   # not a setting: left out
    runs = [({"name": "co", "role": "main"}, main), ({"name": "mu05", "role": "viscosity"}, same),
            ({"name": "layers", "role": "transport"}, flip), ({"name": "counter", "role": "counter"}, counter)]
    t = verdict_table(runs).set_index("run")
    assert list(t.index) == ["co", "mu05", "layers"]
    assert t.attrs["window"] == 40.0 and t.attrs["lengths"] == [3.2, 7.5]
    col = "chambers: slope order"
    assert (t["window (s)"] == "0-40").all()   # the transport run is as short as the rest: one window
    assert t.loc["co", col] == "rises with L" and t.loc["mu05", col] == "rises with L"
    assert t.loc["layers", col] == "falls with L"
    assert t.loc["mu05", "chambers: as the main run"] == "same"
    assert t.loc["layers", "chambers: as the main run"] == "differs"
    assert t.loc["layers", "inner: as the main run"] == "same"   # both fall over 3.2 -> 7.5
    assert t.loc["co", "chambers: headroom used at the window's end"] == "80.00, 120.00"
    caption = mc.verdict_caption(runs)
    assert "chambers differs from the main run's in layers" in caption
    assert "inner as the main run's in every run" in caption


def test_settings_table_names_the_setting_that_changes_an_order():
    from reports.mixer_tables import settings_table

    cases = ["nominal", "ceiling seed 2010", "inner radius 16 mm (other)", "min_length_dp 2.5"]
    slope = np.array([[[9.0, 1.0, 2.0, 3.0], [9.0, 3.0, 2.0, 1.0]],    # chambers rise, inner falls with L
                      [[9.0, 1.1, 2.1, 3.1], [9.0, 3.1, 2.1, 1.1]],
                      [[9.0, 1.0, 2.0, 3.0], [9.0, 1.0, 2.0, 3.0]],    # the smaller inner region: rises
                      [[9.0, 1.0, 2.0, 3.0], [9.0, 3.0, 2.0, 1.0]]])
    resolved = np.array([[False, True, True, True]] * 3 + [[False, False, True, True]])
    main = xr.Dataset({"settings_slope": (("settings_case", "colouring", "length"), slope),
                       "settings_used_end": (("settings_case", "colouring", "length"), np.full(slope.shape, 0.5)),
                       "settings_resolved": (("settings_case", "length"), resolved),
                       "settings_window": ("settings_case", np.full(4, 250.0))},
                      coords={"settings_case": cases, "length": LENGTHS})
    t = settings_table(main).set_index("setting")
    assert t.loc["nominal", "chambers: slope order"] == "rises with L"
    assert t.loc["nominal", "inner: slope order"] == "falls with L"
    assert (t["chambers: as nominal"].iloc[1:] == "same").all()
    assert t.loc["inner radius 16 mm (other)", "inner: as nominal"] == "differs"
    assert t.loc["ceiling seed 2010", "inner: as nominal"] == "same"
    assert t.loc["min_length_dp 2.5", "scales judged, L (mm)"] == "3.2, 7.5"
    main.attrs.update(min_length_dp=1.5, slope_window=250.0)
    text = mc.settings_caption([({"name": "co", "role": "main"}, main)])
    assert "inner (falls with L at the nominal settings): changed by inner radius 16 mm (other)" in text
    assert "chambers (rises with L at the nominal settings): no setting changes it" in text


def test_a_longer_window_over_the_runs_beyond_one_period():
    res = np.array([False, True, True, True])
    main = _summary(400, [9.0, 1.0, 2.0, 3.0], [9.0, 3.0, 2.0, 1.0], res)
    mu05 = _summary(160, [0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 2.0, 3.0], res, mu=0.05)   # inner rises: differs
    c60 = _summary(40, [0.0, 1.0, 2.0, 3.0], [0.0, 3.0, 2.0, 1.0], res, c0=60.0)
    runs = [({"name": "co", "role": "main"}, main), ({"name": "mu05", "role": "viscosity"}, mu05),
            ({"name": "c60", "role": "transport"}, c60)]
    t = verdict_table(runs)
    assert [w for w, _ in t.attrs["windows"]] == [40.0, 160.0]
    long_ = t[t["window (s)"] == "0-160"].set_index("run")
    assert list(long_.index) == ["co", "mu05"]
    assert long_.loc["mu05", "inner: as the main run"] == "differs"
    assert long_.loc["mu05", "chambers: as the main run"] == "same"
    text = mc.verdict_caption(runs)
    assert "over 0-160 s (2 runs" in text and "inner differs from the main run's in mu05" in text
    # a transport run taken to 160 s joins the longer window
    c60_long = _summary(160, [0.0, 1.0, 2.0, 3.0], [0.0, 3.0, 2.0, 1.0], res, c0=60.0)
    t = verdict_table(runs[:2] + [({"name": "c60", "role": "transport"}, c60_long)])
    assert [w for w, _ in t.attrs["windows"]] == [160.0]



def test_the_verdict_against_the_thesis_counts_the_rows_in_its_order():
    import pandas as pd
    rises, falls, mixed = "rises with L", "falls with L", "not monotonic in L"
    table = pd.DataFrame({"chambers: slope order": [rises, rises, rises], "inner: slope order": [mixed, rises, mixed]})
    text = mc.agreement_sentence(table)
    assert "chambers, the thesis' order (rises with L) reproduced in every one of the 3 runs" in text
    assert "inner, the thesis' order (falls with L) not reproduced in any of the 3 runs" in text
    table.loc[1, "inner: slope order"] = falls
    assert "reproduced in 1 of 3 runs, so the verdict depends on them" in mc.agreement_sentence(table)


def test_order_by_walls_says_which_wall_type_moves_an_order_with_c0():
    import pandas as pd
    rises, falls, mixed = "rises with L", "falls with L", "not monotonic in L"
    g = pd.DataFrame({"run": list("abcde"), "method": ["thesis"] * 4 + ["sphmix"],
                      "walls": ["force", "force", "layers", "layers", "layers"],
                      "c0 (tip speeds)": [30.0, 60.0, 30.0, 60.0, 30.0],
                      "chambers: slope order": [rises] * 5, "inner: slope order": [mixed, falls, falls, falls, falls]})
    text = mc.order_by_walls(g)
    assert "chambers" not in text                      # the same in every run: nothing to split
    assert "boundary-force walls not monotonic in L at c0 = 30, falls with L at c0 = 60" in text
    assert "It moves with c0 only with boundary-force walls." in text
    g.loc[1, "inner: slope order"] = mixed             # now each wall type keeps its order at every c0
    assert "Under each wall type it is the same at every c0; the wall type sets it." in mc.order_by_walls(g)


def test_fig_3_12_calls_an_order_undecided_when_the_runs_split_on_it():
    from reports.captions import mixer as mixer_captions
    res = np.array([False, True, True, True])
    main = _summary(160, [9.0, 1.0, 2.0, 3.0], [9.0, 1.0, 3.0, 2.0], res)        # inner not monotonic
    same = _summary(160, [0.0, 1.0, 2.0, 3.0], [0.0, 1.0, 3.0, 2.0], res, c0=60.0)
    runs = [({"name": "co", "role": "main"}, main), ({"name": "c60", "role": "transport"}, same)]
    assert mixer_captions.across_runs(runs) == ""                                 # they agree: nothing to add
    reversed_ = _summary(160, [0.0, 1.0, 2.0, 3.0], [0.0, 3.0, 2.0, 1.0], res, c0=60.0)
    text = mixer_captions.across_runs([runs[0], ({"name": "c60", "role": "transport"}, reversed_)])
    assert "the thesis' order holds in inner 1 of 2 runs" in text and "undecided" in text
