"""Mapping of the physical nu onto each viscosity form (solver/viscosity.py): Taylor-Green vortices must
lose kinetic energy at the Navier-Stokes rate 16 pi^2 nu whatever form carries the viscosity."""
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

import solver
from analysis.validation_errors import run_error
from solver.runner import Runner
from solver.viscosity import first_moment, lattice_ratio, viscosity_parameter

FORMS = ["monaghan_signal", "monaghan_gingold", "cleary", "morris"]
REPO = Path(__file__).resolve().parents[2]


# The project's target for the decay rate (config/config.yaml targets.taylor_green_decay_rel: 3 %, stated at nx = 80
# for the baseline). Measured at the run below (nx = 50, jitter 0.2 as the validation runs, t_end = 0.5,
# continuum mapping), run_error / whole-record polyfit: monaghan_signal (v_sig as printed) +1.9 % / +2.0 %,
# monaghan_gingold -1.7 % / -1.4 %, cleary -2.65 % / -2.35 %, morris -1.0 % / -1.0 %, the same to 0.02 % for
# seeds 1-3 and for t_end = 1. A shorter window is not enough: at t_end = 0.15 the fitted rate still carries
# the early transient (+7 to +10 % for the artificial forms at nx 32-80 without jitter); on the unjittered
# lattice the artificial forms stay 2-8 % fast at nx = 50 (the collapse of the perfect lattice, not the mapping).
TG_TARGET = float(yaml.safe_load((REPO / "config" / "config.yaml").read_text())["targets"]["taylor_green_decay_rel"])
TG_RUN = {"nx": 50, "re": 100.0, "t_end": 0.5, "jitter": 0.2, "seed": 1, "diag_every": 2,
          "viscosity_calibration": "continuum"}  # the continuum mapping itself


@pytest.mark.parametrize("form", FORMS)
def test_taylor_green_decay_rate_matches_nu(form, tmp_path):
    sim = solver.build("taylor_green", dict(TG_RUN, viscosity=form))
    out = tmp_path / "tg.nc"
    Runner(sim, out, quiet=True).run()
    with xr.open_dataset(out) as ds:
        ds.load()
    err = run_error(ds)
    exact = 16.0 * math.pi ** 2 / TG_RUN["re"]
    assert err["decay_rate_exact"] == pytest.approx(exact, rel=1e-12)
    assert err["decay_rate"] == pytest.approx(exact, rel=TG_TARGET)
    # an independent fit over the whole record agrees
    t, ke = ds["time"].values, ds["kinetic_energy"].values
    rate = -np.polyfit(t, np.log(ke), 1)[0]
    assert rate == pytest.approx(exact, rel=TG_TARGET)


# The kernels beyond the thesis (Sec. 7.3), the same run: run_error / polyfit, seed 1, nx = 50, h/dp = 1.95.
# morris: wendland_c4 -0.64 % / -0.65 %, wendland_c6 +0.23 % / -0.03 %, quintic_spline -1.23 % / -1.26 %
# (wendland_c2 -1.03 %); monaghan_signal: wendland_c4 +2.2 % / +2.5 %, quintic_spline +2.4 % / +2.5 %
# (wendland_c2 +1.9 %). wendland_c6 with monaghan_signal misses: +3.9 % / +4.0 % (+4.3 % seed 2). Its first moment
# M = 0.522 (C2 0.667) is integrated right; the excess is the lattice's summation error, larger for the narrower
# kernel: at h/dp = 1.95 the signal form's pair sum at 45 degrees (Taylor-Green's modes) is 1.038 times the
# continuum (C2 1.017, lattice_ratio), and the |w| part of v_sig adds ~1 % (+2.9 % with the linear signal
# velocity, C2 +0.6 %). The lattice calibration uses the orientation average (1.0057) and leaves +3.3 %.
# The quintic's moment must be integrated over its own 3h (over 2h, M and the mapping would be wrong by far).
BEYOND = [("wendland_c4", "morris"), ("wendland_c6", "morris"), ("quintic_spline", "morris"),
          ("wendland_c4", "monaghan_signal"), ("quintic_spline", "monaghan_signal")]


@pytest.mark.parametrize("kernel,form", BEYOND)
def test_taylor_green_decay_rate_with_the_higher_order_kernels(kernel, form, tmp_path):
    sim = solver.build("taylor_green", dict(TG_RUN, viscosity=form, kernel=kernel))
    out = tmp_path / "tg.nc"
    Runner(sim, out, quiet=True).run()
    with xr.open_dataset(out) as ds:
        ds.load()
    exact = 16.0 * math.pi ** 2 / TG_RUN["re"]
    assert run_error(ds)["decay_rate"] == pytest.approx(exact, rel=TG_TARGET)
    t, ke = ds["time"].values, ds["kinetic_energy"].values
    assert -np.polyfit(t, np.log(ke), 1)[0] == pytest.approx(exact, rel=TG_TARGET)


def test_wendland_c6_signal_form_lattice_error_is_what_misses_the_target():
    """Why wendland_c6 + monaghan_signal is left out above: the lattice sum of its pair term at 45 degrees
    exceeds the continuum by more than the 3 % target at h/dp = 1.95, and falls with h/dp."""
    at = lambda k, hd: lattice_ratio("monaghan_signal", k, 1.0, hd, angle=45)
    assert at("wendland_c6", 1.95) > 1.0 + TG_TARGET > at("wendland_c2", 1.95)
    assert at("wendland_c6", 2.5) < 1.0 + TG_TARGET / 2
    assert first_moment("wendland_c6") < first_moment("wendland_c4") < first_moment("wendland_c2")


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


@pytest.mark.parametrize("kernel,q0", [("cubic_spline", 1.0), ("wendland_c2", 1.0), ("generalised_cubic", 1.5),
                                       ("wendland_c4", 1.0), ("wendland_c6", 1.0), ("quintic_spline", 1.0)])
def test_first_moment_of_kernel(kernel, q0):
    """M = int q W(q) dA over the kernel's own support, by a plain midpoint sum on a polar grid (independent of
    scipy quad)."""
    from solver.kernels import KERNEL_SUPPORT, kernel_w

    s = KERNEL_SUPPORT[kernel]
    q = (np.arange(30000) + 0.5) * (s / 30000)
    m = float(np.sum(2 * math.pi * q * q * kernel_w(kernel, q, 1.0, q0=q0)) * (s / 30000))
    assert first_moment(kernel, q0) == pytest.approx(m, rel=1e-7)
    assert 0.0 < first_moment(kernel, q0) < s  # a mean distance within the support


@pytest.mark.parametrize("re,nx,tol", [(25.0, 40, 0.02), (100.0, 40, 0.02), (200.0, 60, 0.04), (400.0, 60, 0.04)])
def test_the_cli_sphmix_preset_decays_at_the_exact_rate(re, nx, tol):
    """`sphmix run taylor_green` as a new user runs it (the scene's sphmix preset: Morris' viscosity, shifting 17, no
    jitter): the decay rate of KE, fitted over 0.1 <= t <= 1, within 2 % of 16 pi^2 / Re for Re 25-100 at nx 40 and
    within 4 % for Re 200-400 at nx 60 (measured -1.2 / -0.95 / -0.2 / +0.5 %; at 40f5b76 the CLI preset used the signal
    viscosity: 4.1 % too fast at Re 50, nx 80, 9.4 % at Re 200, nx 60)."""
    sim = solver.build("taylor_green", {"re": re, "nx": nx, "checkpoint_interval": 0})
    t, ke = [], []
    while sim.time < 1.0 - 1e-12:
        sim.step(sim.next_dt())
        if sim.n_steps % 10 == 0:
            t.append(sim.time)
            ke.append(sim.diagnostics()["kinetic_energy"])
    t, ke = np.array(t), np.array(ke)
    sel = t >= 0.1
    rate = -np.polyfit(t[sel], np.log(ke[sel]), 1)[0]
    assert rate == pytest.approx(16.0 * math.pi ** 2 / re, rel=tol)
