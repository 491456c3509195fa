"""The spectral reference solver (solver/spectral.py): the no-slip square's Stokes spectrum against the literature,
exact energy conservation of the advection, the energy budget dE/dt = -2 nu Z, and convergence in N and dt."""
import math

import numpy as np
import pytest
from numpy.polynomial import legendre as leg

from solver import spectral as spc

# first eigenvalue of the clamped-plate buckling problem lap^2 psi = -lambda lap psi, psi = d psi/dn = 0 on the unit
# square: 52.344691168 (e.g. Bjorstad & Tjostheim 1999, "High precision solutions of two fourth order eigenvalue
# problems"); on [-1, 1]^2 (side 2) it is a quarter of that
BUCKLING_UNIT_SQUARE = 52.344691168
LAMBDA_1 = BUCKLING_UNIT_SQUARE / 4.0


def smooth_psi(box, seed=0, decay=3.0):
    """Random coefficients falling like (1 + j + k)^-decay, scaled to E = 2 (RMS speed 1 over the box)."""
    k = np.arange(box.nb)
    psi = np.random.default_rng(seed).standard_normal((box.nb, box.nb)) / (1.0 + k[:, None] + k[None, :]) ** decay
    return psi * math.sqrt(2.0 / box.energy(psi))


def test_basis_satisfies_no_slip():
    x = np.array([-1.0, 1.0])
    assert np.abs(spc.basis_values(20, x, 0)).max() < 1e-13
    assert np.abs(spc.basis_values(20, x, 1)).max() < 1e-12
    assert np.abs(spc.basis_values(20, np.array([0.3]), 0)).max() > 0.1


def test_first_stokes_eigenvalue_matches_the_literature():
    lam = spc.SpectralBox(24, 1e-3).stokes_eigenvalues(3)
    assert lam[0] == pytest.approx(LAMBDA_1, rel=2e-8)
    # the second mode is a degenerate pair (x <-> y symmetry)
    assert lam[1] == pytest.approx(lam[2], rel=1e-10) and lam[1] > lam[0] * 1.5


def test_stokes_mode_decays_at_its_eigenvalue():
    nu = 1.0 / 1500.0
    box = spc.SpectralBox(20, nu, advection=False)
    ds = spc.run(box, box.stokes_mode(0), 0.1, 20.0)
    e = ds["energy"].values
    assert e[-1] / e[0] == pytest.approx(math.exp(-2.0 * nu * LAMBDA_1 * 20.0), rel=1e-7)


def test_advection_does_no_work():
    box = spc.SpectralBox(28, 1e-3)
    psi = smooth_psi(box, seed=3, decay=1.5)
    r = box.advection_term(psi)
    assert abs(np.vdot(psi, r)) < 1e-12 * np.abs(r).max() * np.abs(psi).sum()
    assert np.abs(r).max() > 0.1


def test_diagnostics_agree_with_quadrature_on_a_grid():
    box = spc.SpectralBox(24, 1e-3)
    psi = smooth_psi(box, seed=1)
    xq, wq = leg.leggauss(60)
    u, v, w = box.evaluate(psi, xq, xq)  # [y, x]
    wxy = np.outer(wq, wq)
    X, Y = np.meshgrid(xq, xq)
    assert box.energy(psi) == pytest.approx(0.5 * np.sum(wxy * (u * u + v * v)), rel=1e-12)
    assert box.enstrophy(psi) == pytest.approx(0.5 * np.sum(wxy * w * w), rel=1e-12)
    assert box.angular_momentum(psi) == pytest.approx(np.sum(wxy * (X * v - Y * u)), rel=1e-10, abs=1e-12)


def test_projection_recovers_a_field_of_the_space():
    box = spc.SpectralBox(20, 1e-3)
    psi = smooth_psi(box, seed=2)
    x = np.linspace(-1.0, 1.0, 401)
    u, v, _ = box.evaluate(psi, x, x)
    back = box.project_velocity(x, x, u, v)
    assert np.abs(back - psi).max() < 1e-6 * np.abs(psi).max()


def test_energy_budget_closes():
    nu = 1.0 / 1500.0
    box = spc.SpectralBox(32, nu)
    dt = 2e-3
    ds = spc.run(box, smooth_psi(box), dt, 2.0)
    e, z = ds["energy"].values, ds["enstrophy"].values
    dissipated = 2.0 * nu * np.concatenate([[0.0], np.cumsum(0.5 * (z[1:] + z[:-1]) * dt)])
    assert e[-1] < 0.95 * e[0]  # it does decay
    assert np.abs(e - e[0] + dissipated).max() < 1e-6 * e[0]


def test_second_order_in_dt():
    nu = 1.0 / 1500.0
    box = spc.SpectralBox(24, nu)
    psi = smooth_psi(box, decay=2.0)
    e = [spc.run(box, psi, dt, 1.0)["energy"].values[-1] for dt in (0.02, 0.01, 0.005, 0.0025)]
    ratio = (e[0] - e[3]) / (e[1] - e[3]) * (1 - 1 / 4) / (1 - 1 / 16)  # err(dt)/err(dt/2) from a finer reference
    assert 3.0 < ratio < 5.5


def test_converges_spectrally_in_n():
    nu = 1.0 / 100.0  # a Reynolds number whose solution 24 modes resolve
    x = np.linspace(-1.0, 1.0, 201)
    fine = spc.SpectralBox(40, nu)
    k = np.arange(fine.nb)
    psi = np.random.default_rng(0).standard_normal((fine.nb, fine.nb)) * np.exp(-0.4 * (k[:, None] + k[None, :]))
    u, v, _ = fine.evaluate(psi * math.sqrt(2.0 / fine.energy(psi)), x, x)  # analytic: one field for every N
    e1 = {}
    for n in (16, 24, 32, 48):
        box = spc.SpectralBox(n, nu)
        e1[n] = spc.run(box, box.project_velocity(x, x, u, v), 0.005, 1.0)["energy"].values[-1]
    err = [abs(e1[n] - e1[48]) for n in (16, 24, 32)]
    assert err[0] > 5 * err[1] > 25 * err[2]  # geometric convergence (measured: 5.8e-3, 5.5e-4, 3.2e-5)
    assert err[2] < 1e-4 * e1[48]


def test_blow_up_is_reported():
    box = spc.SpectralBox(32, 1e-4)
    with pytest.raises(FloatingPointError, match="blew up"):
        spc.run(box, smooth_psi(box, decay=1.0) * 30.0, 0.05, 2.0)


def _cli(*args):
    import subprocess
    import sys

    return subprocess.run([sys.executable, "-m", "solver.cli", *args], capture_output=True, text=True)


def test_cli_runs_from_a_field_file(tmp_path):
    import xarray as xr

    field = tmp_path / "f.nc"
    assert _cli("field", "quiet", "--n", "41", "--out", str(field)).returncode == 0
    out = tmp_path / "s.nc"
    r = _cli("spectral", "--field", str(field), "--modes", "16", "--t-end", "0.2", "--snapshot-times", "0.1",
             "--grid", "17", "--out", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    with xr.open_dataset(out) as ds:
        assert ds["energy"].values[0] == pytest.approx(2.0, rel=1e-3)  # the quiet field has RMS speed 1 over 4
        assert list(ds["snapshot_time"].values) == pytest.approx([0.0, 0.1, 0.2])
        assert ds["omega"].shape == (3, 17, 17)
        assert np.abs(ds["u"].values[:, 0, :]).max() < 1e-12  # no slip on the wall y = -1
        assert len(ds.attrs["initial_field_sha256"]) == 64


@pytest.mark.parametrize("args, message", [
    (["--modes", "4"], "--modes must be >= 8"),
    (["--re", "-1"], "--re must be > 0"),
    (["--t-end", "0"], "--t-end must be > 0"),
])
def test_cli_bad_arguments_exit_2(tmp_path, args, message):
    field = tmp_path / "f.nc"
    assert _cli("field", "quiet", "--n", "21", "--out", str(field)).returncode == 0
    out = tmp_path / "s.nc"
    r = _cli("spectral", "--field", str(field), "--out", str(out), *args)
    assert r.returncode == 2 and r.stderr.strip() == f"sphmix: {message}"
    assert not out.exists()


def test_cli_bad_field_exit_2(tmp_path):
    bad = tmp_path / "bad.nc"
    bad.write_text("not netcdf")
    out = tmp_path / "s.nc"
    r = _cli("spectral", "--field", str(bad), "--out", str(out))
    assert r.returncode == 2 and r.stderr.count("\n") == 1 and r.stderr.startswith("sphmix: initial_field")
    assert not out.exists()
