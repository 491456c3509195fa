"""Conservation and the energy ledger of one run (thesis Sec. 2.9): momentum and energy drifts, the residual of
total energy minus booked work, and the energy the non-physical terms (shifting, density fixes) moved.

Pure functions: ``xarray.Dataset`` in (netCDF layout of docs/interfaces.md), dicts out.
"""
from __future__ import annotations

import numpy as np

from .targets import is_stopped, meets, stop_status
from .validation_fields import scene_name, stopped_at


def _drift(series, reference):
    series = np.asarray(series, float)
    if series.size == 0:
        return float("nan")
    dev = np.max(np.abs(series - series[0]))
    return float(dev / reference) if reference > 0 else (0.0 if dev == 0 else float("inf"))


def conservation_summary(ds):
    """Conservation diagnostics of one run from its time series.

    momentum_{x,y}_drift = max_t |P(t) - P(0)| / (M U), M = mean_density(0) x fluid-region area,
    U = velocity_scale; mechanical_energy_drift = max_t |E(t) - E(0)| / E(0) for E = kinetic + elastic;
    total_energy_drift likewise for total_energy (should be ~0: thesis Sec. 2.9, Eq. 2.9.3).
    When E(0) = 0 (flows started from rest) the energy drifts are relative to max_t |E(t)| instead.
    """
    area = ((float(ds.attrs["domain_xmax"]) - float(ds.attrs["domain_xmin"]))
            * (float(ds.attrs["domain_ymax"]) - float(ds.attrs["domain_ymin"])))
    mass = float(np.asarray(ds["mean_density"].values, float)[0]) * area
    scale = float(ds.attrs.get("velocity_scale", 1.0))
    out = {"scene": scene_name(ds), "mass": mass,
           "momentum_x_drift": _drift(ds["momentum_x"].values, mass * scale),
           "momentum_y_drift": _drift(ds["momentum_y"].values, mass * scale)}
    for key, series in (("mechanical_energy_drift",
                         np.asarray(ds["kinetic_energy"].values, float)
                         + np.asarray(ds["elastic_energy"].values, float)),
                        ("total_energy_drift", np.asarray(ds["total_energy"].values, float))):
        ref = abs(series[0]) if series.size and series[0] != 0 else np.max(np.abs(series), initial=0.0)
        out[key] = _drift(series, ref)
    return out


LEDGER_TERMS = ("viscous_energy", "external_energy", "wall_energy", "anticlump_energy", "shifting_energy",
                "smoothing_energy", "boundary_energy")


NON_PHYSICAL_TERMS = ("shifting_energy", "smoothing_energy")


def non_physical_energy(ds):
    """The largest energy the run's non-physical terms moved at any time: max_t |shifting_energy(t)| plus
    max_t |smoothing_energy(t)| (cumulative work of the shift and of any density fix, which no physical term of
    the thesis' equations does; a sink that a later source cancels still counts). 0 for a run without them."""
    total = 0.0
    for term in NON_PHYSICAL_TERMS:
        if term in ds and ds[term].size:
            total += float(np.nanmax(np.abs(np.asarray(ds[term].values, float))))
    return total


def energy_ledger(ds, tolerance=1e-3):
    """The energy ledger of one run (thesis Sec. 2.9) relative to its energy scale.

    The scale is the largest kinetic energy, or for a forced run (a `forcing_energy` series) the larger of that and
    the forcing's input E_F(t_end): the energy that passed through the run, whose time-discretisation error the
    residual is (the thesis' own criterion for its forced runs: under 0.1 % of the forcing input, Fig. 6.5). A run
    driven by moving walls (a lid, the twin-cam mixer's cams, which feed in ~100 times the fluid's kinetic energy per
    revolution) is scaled likewise by the work its walls did, max |wall_energy| + max |boundary_energy|.
    residual_rel = max_t |energy_residual(t)| / scale, where energy_residual = total_energy(t) -
    total_energy(0) and total_energy = kinetic + elastic + viscous + smoothing - external - wall - anticlump -
    shifting (runs without the variable: total_energy - total_energy(0)); final_residual_rel is its value at
    t_end. Each booked term (LEDGER_TERMS, cumulative work) and the kinetic and elastic energies are given at t_end
    over max KE as <term>_rel (nan when the run does not have it); non_physical_rel is non_physical_energy over the
    same scale. within_tolerance: residual_rel <= tolerance.
    A run with no kinetic energy at all has nan ratios.
    """
    time = np.asarray(ds["time"].values, float)
    ke = np.asarray(ds["kinetic_energy"].values, float)
    ke_max = float(np.nanmax(ke)) if ke.size else float("nan")
    if "energy_residual" in ds:
        res = np.asarray(ds["energy_residual"].values, float)
    else:
        tot = np.asarray(ds["total_energy"].values, float)
        res = tot - tot[0]
    if "forcing_energy" in ds and ds["forcing_energy"].size:
        ke_max = max(ke_max, float(np.asarray(ds["forcing_energy"].values, float)[-1]))
    wall_work = sum(float(np.max(np.abs(np.asarray(ds[k].values, float)))) for k in ("wall_energy", "boundary_energy")
                    if k in ds and ds[k].size)
    ke_max = max(ke_max, wall_work)  # walls that drive the run: their work passed through it
    scale = ke_max if np.isfinite(ke_max) and ke_max > 0 else float("nan")
    out = {"t_end": float(time[-1]) if time.size else float("nan"), "max_kinetic_energy": float(np.nanmax(ke)),
           "energy_scale": scale,
           "residual_rel": float(np.nanmax(np.abs(res)) / scale) if res.size else float("nan"),
           "final_residual_rel": float(res[-1] / scale) if res.size else float("nan"),
           "kinetic_energy_rel": float(ke[-1] / scale) if ke.size else float("nan"),
           "elastic_energy_rel": float(np.asarray(ds["elastic_energy"].values, float)[-1] / scale)
           if "elastic_energy" in ds else float("nan")}
    for term in LEDGER_TERMS:
        out[f"{term}_rel"] = (float(np.asarray(ds[term].values, float)[-1] / scale) if term in ds
                              else float("nan"))
    out["non_physical_rel"] = non_physical_energy(ds) / scale
    out["tolerance"] = float(tolerance)
    out["within_tolerance"] = meets(out["residual_rel"], tolerance)
    out["failure"] = str(ds.attrs.get("failure", ""))
    out["stopped"] = is_stopped(out["failure"])
    out["stopped_at"] = stopped_at(ds) if out["stopped"] else float("nan")
    out["status"] = stop_status(out["failure"], out["stopped_at"])
    if out["stopped"]:  # a stopped run never passes: its ledger ends where the guard stopped it
        out["within_tolerance"] = False
    return out
