"""Section 6.6 diagnostics (analysis.spinning) on fields with known answers: a Stokes layer, parabolic vortices,
and the same flow stored in the box frame and in the lab frame."""
import math

import numpy as np
import pytest

from analysis.spinning import stokes_thickness, vortex_radii, wall_distance, wall_profile


def test_stokes_layer_thickness_is_recovered_from_the_wall_profile(square_lattice):
    """omega(s, t) = W exp(-s/d) cos(f t - s/d) beside every wall: the RMS over a period of the wall-averaged
    profile decays as exp(-s/d), whatever the phase."""
    x, y, dp = square_lattice(200)
    d = 0.03
    s = wall_distance(x, y)
    edges = dp * np.arange(21)
    prof = [wall_profile(s, 5 * np.exp(-s / d) * np.cos(ph - s / d), edges) for ph in np.linspace(0, 2 * np.pi, 16)]
    rms = np.sqrt(np.mean(np.asarray(prof) ** 2, axis=0))
    mid = 0.5 * (edges[1:] + edges[:-1])
    assert stokes_thickness(mid, rms, 0.5 * dp, 3 * d) == pytest.approx(d, rel=0.05)
    assert math.isnan(stokes_thickness(mid, np.ones_like(mid), 0.5 * dp, 3 * d))  # no decay, no thickness


@pytest.mark.parametrize("r0", [0.08, 0.13, 0.2])
def test_parabolic_vortices_give_their_radius_and_peak(square_lattice, r0):
    """Two of Wells' parabolic vortices omega = +-W (1 - (d/r)^2) (and a weak one that stays below threshold):
    radii r0 and peaks W back to a cell."""
    x, y, dp = square_lattice(160)
    w = np.zeros_like(x)
    for cx, cy, amp, r in ((-0.5, 0.4, 20.0, r0), (0.5, -0.3, -18.0, r0), (0.0, 0.0, 5.0, 0.1)):
        d2 = ((x - cx) ** 2 + (y - cy) ** 2) / r ** 2
        w += np.where(d2 < 1, amp * (1 - d2), 0.0)
    rad, peak, xc, yc = vortex_radii(x, y, w, dp)
    assert rad.size == 2
    order = np.argsort(xc)
    assert np.allclose(rad[order], r0, atol=dp) and np.allclose(peak[order], [20, 18], rtol=0.05)
    assert np.allclose(xc[order], [-0.5, 0.5], atol=dp) and np.allclose(yc[order], [0.4, -0.3], atol=dp)


def test_summary_is_the_same_from_a_box_frame_and_a_lab_frame_run(tmp_path):
    """One flow, two frames: the rotating-frame run and the lab-frame run (walls turned) give the same lab
    vorticity measures and wall profile (to the O(dt^2) by which the two discretisations differ)."""
    import solver
    from analysis.io import load_nc
    from analysis.spinning import spinning_summary
    from solver.runner import Runner

    out = {}
    for frame in ("rotating", "lab"):
        cfg = {"n": 16, "t_end": 1.5, "snapshot_times": [0.5, 1.0], "frame": frame, "wall_order": 0,
               "initial_rms": 0.5}
        Runner(solver.build("spinning_box", cfg), tmp_path / f"{frame}.nc", quiet=True).run()
        out[frame] = spinning_summary(load_nc(tmp_path / f"{frame}.nc"), window=(0.0, 1.0), figure_times=[0.2])
    r, lab = out["rotating"], out["lab"]
    assert float(r["omega_max"].max()) > 1.0  # the box has turned (Omega(1.5) = 0.75) and the field is not trivial
    for k in ("omega_max", "omega_rms", "wall_profile_rms"):
        assert np.allclose(r[k].values, lab[k].values, rtol=0.03, equal_nan=True), k
    # the lab picture of the rotating run is the lab run's own picture
    assert np.allclose(np.sort(r["field_x"].values[0]), np.sort(lab["field_x"].values[0]), atol=0.02)
