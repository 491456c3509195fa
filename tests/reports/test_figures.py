"""Figure builders on synthetic analysis outputs: they draw what they are given and save valid PNGs."""
import numpy as np
import pytest

from reports import validation_figures
from reports.check import png_size
from reports.style import save_figure, variant_styles

SCENES = ["taylor_green", "couette", "poiseuille", "lid_driven_cavity"]


def _saved(fig, tmp_path, name="f.png"):
    path = save_figure(fig, tmp_path / name)
    size = png_size(path)
    assert size is not None and min(size) > 100, "not a PNG of a sensible size"
    return path


@pytest.mark.parametrize("scene", SCENES)
def test_error_vs_resolution_lines_and_fitted_orders(errors, orders, scene, tmp_path):
    fig = validation_figures.error_vs_resolution(errors, orders, scene, reference="baseline", target=0.05)
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    # one legend entry per variant with its fitted order (exact power laws: p recovered), plus the target line
    expected = {"baseline": 1.5, "cubic_spline": 1.2, "h1.3": 1.0}
    for name, p in expected.items():
        assert any(lbl.startswith(name) and f"p = {p:.2f}" in lbl for lbl in labels), labels
    assert "target" in labels
    assert labels[0].startswith("baseline"), "reference variant is drawn (and listed) first"
    data_lines = [ln for ln in ax.get_lines() if ln.get_marker() not in ("None", None, "")]
    assert len(data_lines) == 3
    np.testing.assert_allclose(sorted(data_lines[0].get_xdata()), sorted(errors[errors.scene == scene].resolution.unique()))
    _saved(fig, tmp_path)


def test_error_vs_resolution_survives_missing_orders_and_nan(errors, tmp_path):
    df = errors.copy()
    df.loc[0, "error"] = np.nan
    fig = validation_figures.error_vs_resolution(df, None, "taylor_green")
    assert any("p: n/a" in t.get_text() for t in fig.axes[0].get_legend().get_texts())
    _saved(fig, tmp_path)


@pytest.mark.parametrize("scene", SCENES)
def test_error_vs_runtime_uses_wall_time(errors, scene, tmp_path):
    fig = validation_figures.error_vs_runtime(errors, scene, reference="baseline")
    ax = fig.axes[0]
    assert "wall time" in ax.get_xlabel()
    line = [ln for ln in ax.get_lines() if ln.get_label() == "baseline"][0]
    sub = errors[(errors.scene == scene) & (errors.variant == "baseline")].sort_values("resolution")
    np.testing.assert_allclose(line.get_xdata(), sub.wall_time_s)
    np.testing.assert_allclose(line.get_ydata(), sub.error)
    _saved(fig, tmp_path)


def test_runtime_panel_two_by_two(errors, tmp_path):
    fig = validation_figures.runtime_panel(errors, SCENES, reference="baseline")
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == 4
    assert {ax.get_title() for ax in visible} == {
        "Taylor–Green vortex", "Couette flow (start-up)", "Poiseuille flow (start-up)", "Lid-driven cavity"}
    _saved(fig, tmp_path)


def test_runtime_panel_hides_spare_axes(errors, tmp_path):
    fig = validation_figures.runtime_panel(errors, SCENES[:3])
    assert sum(ax.get_visible() for ax in fig.axes) == 3
    _saved(fig, tmp_path)


def test_channel_profiles_one_curve_per_snapshot(profiles, tmp_path):
    fig = validation_figures.channel_profiles(profiles)
    ax = fig.axes[0]
    curves = [ln for ln in ax.get_lines() if ln.get_label().startswith("t = ")]
    assert len(curves) == profiles.sizes["snapshot"]
    assert ax.get_ylim() == (0.0, 1.0)
    _saved(fig, tmp_path)


def test_cavity_centreline_panels(centreline, tmp_path):
    fig = validation_figures.cavity_centreline(centreline, re=100)
    assert len(fig.axes) == 2
    for ax in fig.axes:
        labels = [t.get_text() for t in ax.get_legend().get_texts()]
        assert labels == ["SPH", "Ghia et al. (1982), Re = 100"]
    _saved(fig, tmp_path)


def test_variant_styles_stable_and_distinct():
    names = [f"v{i}" for i in range(12)]
    a, b = variant_styles(names), variant_styles(names)
    assert a == b
    assert len({s["color"] for s in a.values()}) == 12


def test_saved_png_is_reproducible(errors, orders, tmp_path):
    p1 = save_figure(validation_figures.error_vs_resolution(errors, orders, "couette"), tmp_path / "a.png")
    p2 = save_figure(validation_figures.error_vs_resolution(errors, orders, "couette"), tmp_path / "b.png")
    assert p1.read_bytes() == p2.read_bytes()


def test_variant_colours_agree_across_scenes(errors, orders):
    """A variant keeps its colour in every figure, also where a scene runs only some of the variants."""
    some = errors[~((errors.scene == "lid_driven_cavity") & (errors.variant == "cubic_spline"))]
    colour = {}
    for scene in ["taylor_green", "lid_driven_cavity"]:
        fig = validation_figures.error_vs_resolution(some, orders, scene, reference="baseline")
        for ln in fig.axes[0].get_lines():
            name = ln.get_label().split(" (")[0]
            if name in ("baseline", "cubic_spline", "h1.3"):
                colour.setdefault(name, set()).add(ln.get_color())
        fig = validation_figures.runtime_panel(some, ["taylor_green", "lid_driven_cavity"], reference="baseline")
        for ax in fig.axes:
            for ln in ax.get_lines():
                if ln.get_label() in ("baseline", "cubic_spline", "h1.3"):
                    colour.setdefault(ln.get_label(), set()).add(ln.get_color())
    assert all(len(c) == 1 for c in colour.values()), colour
