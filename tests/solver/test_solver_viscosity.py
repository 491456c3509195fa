"""Mapping of the physical nu onto each viscosity form (solver/viscosity.py): Taylor-Green vortices must
lose kinetic energy at the Navier-Stokes rate 16 pi^2 nu whatever form carries the viscosity."""
import math

import numpy as np
import pytest
import xarray as xr

import solver
from analysis.validation import run_error
from solver.runner import Runner
from solver.viscosity import first_moment, viscosity_parameter

FORMS = ["monaghan_signal", "monaghan_gingold", "cleary", "morris"]


@pytest.mark.parametrize("form", FORMS)
def test_taylor_green_decay_rate_matches_nu(form, tmp_path):
    re = 100.0
    sim = solver.build("taylor_green", {"nx": 32, "re": re, "t_end": 0.15, "viscosity": form, "diag_every": 2,
                                        "viscosity_calibration": "continuum"})  # the continuum mapping itself
    out = tmp_path / "tg.nc"
    Runner(sim, out, quiet=True).run()
    with xr.open_dataset(out) as ds:
        ds.load()
    err = run_error(ds)
    exact = 16.0 * math.pi ** 2 / re
    assert err["decay_rate_exact"] == pytest.approx(exact, rel=1e-12)
    assert err["decay_rate"] == pytest.approx(exact, rel=0.10)
    # an independent fit over the whole record agrees
    t, ke = ds["time"].values, ds["kinetic_energy"].values
    rate = -np.polyfit(t, np.log(ke), 1)[0]
    assert rate == pytest.approx(exact, rel=0.10)


def test_inviscid_taylor_green_barely_decays():
    """Control: without viscosity the same run loses far less energy than the viscous decay rate implies,
    so the decay measured above comes from the viscous term and not from numerical dissipation."""
    sim = solver.build("taylor_green", {"nx": 32, "re": 100.0, "viscosity": "none"})
    ke0 = sim.diagnostics()["kinetic_energy"]
    while sim.time < 0.15:
        sim.advance(1)
    ke = sim.diagnostics()["kinetic_energy"]
    viscous_loss = 1 - math.exp(-16 * math.pi ** 2 * 0.01 * sim.time)
    assert 1 - ke / ke0 < 0.1 * viscous_loss


def test_viscosity_parameter_scaling():
    """The mapped parameters scale as the derivations say (alpha ~ nu/(h c), C nu_c = 16 nu, morris: nu)."""
    nu, h, c = 1e-2, 0.05, 10.0
    for form in ("monaghan_signal", "monaghan_gingold"):
        a = viscosity_parameter(form, nu, h, c, "wendland_c2")
        assert viscosity_parameter(form, 2 * nu, h, c, "wendland_c2") == pytest.approx(2 * a, rel=1e-14)
        assert viscosity_parameter(form, nu, 2 * h, c, "wendland_c2") == pytest.approx(a / 2, rel=1e-14)
        assert viscosity_parameter(form, nu, h, 2 * c, "wendland_c2") == pytest.approx(a / 2, rel=1e-14)
    assert viscosity_parameter("monaghan_gingold", nu, h, c, "cubic_spline") == pytest.approx(8 * nu / (h * c))
    assert viscosity_parameter("cleary", nu, h, c, "wendland_c2") == pytest.approx(16 * nu, rel=1e-14)
    assert viscosity_parameter("morris", nu, h, c, "wendland_c2") == nu
    for form in FORMS + ["none"]:
        assert viscosity_parameter(form, 0.0, h, c, "wendland_c2") == 0.0
    assert viscosity_parameter("none", nu, h, c, "wendland_c2") == 0.0


@pytest.mark.parametrize("kernel,q0", [("cubic_spline", 1.0), ("wendland_c2", 1.0), ("generalised_cubic", 1.5)])
def test_first_moment_of_kernel(kernel, q0):
    """M = int q W(q) dA, by a plain midpoint sum on a polar grid (independent of scipy quad)."""
    from solver.kernels import kernel_w

    q = (np.arange(20000) + 0.5) * (2.0 / 20000)
    m = float(np.sum(2 * math.pi * q * q * kernel_w(kernel, q, 1.0, q0=q0)) * (2.0 / 20000))
    assert first_moment(kernel, q0) == pytest.approx(m, rel=1e-7)
    assert 0.0 < first_moment(kernel, q0) < 2.0  # a mean distance within the support
